"""What ``blister calibrate`` found, as one record: the computing returns it, the report
(reports.calibration), the trace file (store.calibration) and the terminal read it."""
from dataclasses import dataclass, field

import numpy as np

from blistercli.calibration.objective import check_trend, observation_met


@dataclass(frozen=True)
class TraceEntry:
    """One evaluation of a fit, as the search made it and calibration.h5 stores it."""

    x: np.ndarray               # the fitted keys' values [config units]
    objective: float
    terms: np.ndarray           # each observation's term, then each trend's
    worst_margin: float         # the worst yes/no margin (log gamma_L, signed)
    values: list                # per condition: (densities, late densities, margins) per replicate


@dataclass(frozen=True, kw_only=True)
class FitResult:
    """A finished fit.

    ``values`` are per condition (densities, late densities, log gamma_L margins), one per
    replicate, at the fitted values; ``intervals`` {key: {level: Interval}} [config
    units] are the profiles' widened by the seeds' spread, ``profile_intervals`` the
    profiles' alone; ``constrained`` {key: "yes" | "one side" | "no"} at 95 %. Without
    intervals (a quick fit) those maps are empty and ``samples`` is None."""

    fit: dict                      # {key: best value} [config units]
    bounds: dict                   # {key: (low, high)} [config units]
    objective: float               # chi^2 at the best values
    terms: np.ndarray              # each observation's term, then each trend's
    worst_margin: float            # the worst yes/no margin (log gamma_L, signed; inf without one)
    values: list
    observations: list             # as the observations file gives them
    trends: list
    conditions: list               # [(rho_rel, T_K)] evaluated, in the values' order
    spec: object                   # the RunSpec at the fitted values (its cases: the conditions)
    config: dict                   # calibrated.yaml's content
    trace: tuple                   # every evaluation (:class:`TraceEntry`), in order
    reused: int = 0                # evaluations read back from an earlier run
    seconds: float = 0.0           # this run's time [s]
    converged: bool = False
    search: str = ""               # how the search ended, in words
    optimum_checked: bool = None   # the profiles found no clearly better point (None: no profiles)
    intervals: dict = field(default_factory=dict)
    profile_intervals: dict = field(default_factory=dict)
    constrained: dict = field(default_factory=dict)
    profiles: dict = field(default_factory=dict)     # {key: calibration.uncertainty.Profile}
    correlation: np.ndarray = None                    # of the fitted keys' log values
    samples: np.ndarray = None                        # [sets, keys] drawn for predictions

    @property
    def evaluations(self):
        return len(self.trace)

    def densities_at(self, o):
        """The model's replicates' densities [1/mm^2] at an observation's condition."""
        return self.values[self.conditions.index((o["rho_rel"], o["T_K"]))][0]

    @property
    def met(self):
        """Whether each observation is met (calibration.objective.observation_met)."""
        return tuple(observation_met(o, self.densities_at(o)) for o in self.observations)

    def trend_checks(self):
        """calibration.objective.TrendCheck of each trend, at the read point."""
        means = {c: float(v[0].mean()) for c, v in zip(self.conditions, self.values)}
        return tuple(check_trend(t, means) for t in self.trends)
