"""Fitting parameters to observations: one search (:mod:`.search`) and how sure the fit
is (:mod:`.uncertainty`), for both evaluators of an observation file: the lattice
ensembles (workflows.calibrate, a chi^2 on a log scale of each fitted key) and the
quasi-static criteria (:mod:`.quasistatic`, the worst yes/no margin). The search and the
intervals know nothing of ensembles or configs; the quasi-static evaluator calls physics."""
