"""Fitting parameters to observations, as plain functions of an objective: the search
(:mod:`.search`) and how sure the fit is (:mod:`.uncertainty`). They know nothing of
ensembles or configs: workflows.calibrate hands them the objective, a chi^2 on a log
scale of each fitted key."""
