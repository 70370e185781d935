"""Seeded ensembles of lattice replicates: config, cases, one replicate, the stored
parts, the runner (lock, resume, an injectable parallel map) and the results files.

- :mod:`.config`     the ensemble config schema; resolve_config, load_config
- :mod:`.cases`      CaseSetup: what every replicate of a case shares
- :mod:`.replicate`  one replicate, a plain function of its seed and inputs
- :mod:`.store`      parts on disk, each recording what it is; the folder's lock
- :mod:`.runner`     run_ensemble: what is missing, in parallel, then the outputs
- :mod:`.results`    the one owner of results.h5 and summary.csv
"""
from blistercli.workflows.ensemble.cases import CaseSetup, case_setups, setups_of  # noqa: F401
from blistercli.config.ensemble import SCHEMA, check_n_jobs, load_config, resolve_config  # noqa: F401
from blistercli.workflows.ensemble.replicate import run_replicate, seed_for  # noqa: F401
from blistercli.store.results import SUMMARY_COLUMNS, alpha_fit, read_summary, stored_rows, summarise  # noqa: F401
from blistercli.workflows.ensemble.runner import run_ensemble, warn_if_defects_overlap  # noqa: F401
