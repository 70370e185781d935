"""Seeded ensembles of lattice replicates: the cases, one replicate, the statistics
and the runner (lock, resume, an injectable parallel map). The files they write are
store.ensemble's.

- :mod:`.cases`      CaseSetup: what every replicate of a case shares
- :mod:`.replicate`  one replicate, a plain function of its seed and inputs
- :mod:`.summary`    a case's statistics; n = S alpha
- :mod:`.runner`     run_ensemble: what is missing, in parallel, then the outputs
"""
from blistercli.workflows.ensemble.cases import CaseSetup, case_setups  # noqa: F401
from blistercli.workflows.ensemble.replicate import run_replicate, seed_for  # noqa: F401
from blistercli.workflows.ensemble.runner import run_ensemble, warn_if_defects_overlap  # noqa: F401
from blistercli.workflows.ensemble.summary import alpha_fit, summarise  # noqa: F401
