"""Observation files: what ``blister calibrate OBSERVATIONS.yaml`` reads.

The format (fixed, so users can write their own)::

    base: ../rho-T.yaml              # optional ensemble config: the starting point
    fit:                             # dotted config keys to fit, with bounds
      skin.modulus_factor: [10, 1000]
      site.l_over_lc: [0.1, 3]
    observations:                    # any mix of the two kinds
      - {rho_rel: 2.23, T_K: 330, blisters: false}
      - {rho_rel: 1.0, T_K: 320, density_per_mm2: 0.12, std_per_mm2: 0.02}
    trends:                          # optional: density orderings, fitted as penalties
      - {density: rises_with_T, rho_rel: [0.54, 1.0, 1.58]}
    budget:                          # optional: how much the fit may spend
      max_evaluations: null          # the search's (null: 30 for one key, 40 per key)
      parameter_sets: 8              # drawn from the intervals for predictions

:func:`run_at` gives the :class:`RunSpec` of the base config with the fitted keys at
given values and the observed conditions as its cases: the one place a calibration
touches a config.
"""
import copy
import math
from dataclasses import dataclass
from pathlib import Path

from blistercli.calibration.objective import trend_pairs
from blistercli.config import ensemble as ensemble_config
from blistercli.config import sections
from blistercli.config.schema import Field, check_value, load_yaml, validate
from blistercli.errors import InputError

OBSERVATION = dict(sections.CASE, **{
    "blisters": Field(bool, optional=True, help="blisters seen (true) or fully hindered (false)"),
    "density_per_mm2": Field(float, optional=True, low=0.0, high=1e6, unit="1/mm^2"),
    "std_per_mm2": Field(float, optional=True, low=1e-12, high=1e6, unit="1/mm^2"),
    "note": Field(str, optional=True, help="where the observation comes from"),
})
TRENDS = ("rises_with_T", "falls_with_rho")
TREND = {
    "density": Field(str, choices=TRENDS),
    "rho_rel": Field(list, optional=True, items=sections.RHO_REL),
    "T_K": Field(list, optional=True, items=sections.T_K),
    "note": Field(str, optional=True),
}
PARAMETER_SETS = 8
BUDGET = {
    "max_evaluations": Field(int, optional=True, low=4, high=100000, unit="evaluations",
                             help="the search's budget (null: 30 for one key, 40 per key for more); the "
                                  "intervals' profiles are evaluated on top of it"),
    "parameter_sets": Field(int, default=PARAMETER_SETS, low=2, high=1000, unit="sets",
                            help="parameter sets drawn from the intervals for predictions, each a "
                                 "sub-run of an ensemble run with --calibration"),
}
FILE = {
    "base": Field(str, optional=True, help="ensemble config to start from (relative to this file)"),
    "fit": Field(dict, items={}, help="dotted config keys to fit, each with [low, high] (checked apart)"),
    "observations": Field(list, items=OBSERVATION),
    "trends": Field(list, default=[], items=TREND),
    "budget": Field(dict, default={}, items=BUDGET, help="how much the fit may spend"),
}


@dataclass(frozen=True)
class ObservationsFile:
    """An observations file, checked: the base config as written (validated, so that what
    it leaves to be derived is derived again for every fitted value), the keys to fit
    with their bounds, the observations and trends, and the budget."""

    base: dict
    fit: dict                  # {dotted key: (low, high)} [config units]
    observations: list
    trends: list
    max_evaluations: int = None
    parameter_sets: int = PARAMETER_SETS

    @property
    def inputs(self):
        """What the fit's result depends on (its hash names the calibration)."""
        return {"base": self.base, "fit": self.fit, "observations": self.observations, "trends": self.trends}


def fit_fields():
    """{dotted key: Field} of every number a fit may move (the ensemble config's floats)."""
    out = {}
    for section, f in ensemble_config.SCHEMA.items():
        if section in sections.SECTIONS:
            for key, g in f.items.items():
                if g.kind is float:
                    out[f"{section}.{key}"] = g
    return out


def _check_observations(observations):
    if not observations:
        raise InputError("observations", "is empty", "add at least one observation")
    for i, o in enumerate(observations):
        kinds = (o["blisters"] is not None) + (o["density_per_mm2"] is not None)
        if kinds != 1:
            raise InputError(f"observations[{i}]", "needs exactly one of blisters or density_per_mm2",
                             "write blisters: true/false, or density_per_mm2 with std_per_mm2")
        if o["density_per_mm2"] is not None and o["std_per_mm2"] is None:
            raise InputError(f"observations[{i}].std_per_mm2", "is required with density_per_mm2",
                             "give the measured spread (it weighs the residual)")


def measurements(path, field="--observations"):
    """The observations of a file, alone (what a figure draws): a file of measurements
    needs no fit: section, and a base: or fit: it names is not read."""
    raw = load_yaml(path, field)
    if "observations" not in raw:
        raise InputError(field, f"{Path(path).name} has no observations: list",
                         "write observations: [{rho_rel: 1, T_K: 320, density_per_mm2: 0.1, std_per_mm2: 0.02}]")
    data = validate({"observations": raw["observations"]}, {"observations": FILE["observations"]})
    _check_observations(data["observations"])
    return data["observations"]


def load_observations(path, base_override=None):
    """The :class:`ObservationsFile` at ``path``; ``base_override`` replaces its base:."""
    import difflib
    path = Path(path)
    raw = load_yaml(path, "OBSERVATIONS.yaml")
    if not isinstance(raw.get("fit"), dict) or not raw["fit"]:
        raise InputError("fit", "must map dotted config keys to [low, high]",
                         "write e.g. fit: {skin.modulus_factor: [10, 1000]}")
    fit_raw = raw.pop("fit")
    data = validate(dict(raw, fit={}), FILE)
    fields, fit = fit_fields(), {}
    for key, bounds in fit_raw.items():
        name = f"fit.{key}"
        if key in sections.MOVED:
            raise InputError(name, "is no longer a key", f"fit {sections.MOVED[key]}")
        if key not in fields:
            near = difflib.get_close_matches(str(key), list(fields), n=1, cutoff=0.6)
            raise InputError(name, "is not a number in an ensemble config",
                             f"did you mean {near[0]!r}?" if near else
                             f"fit one of {', '.join(sorted(fields))}")
        if not isinstance(bounds, list) or len(bounds) != 2:
            raise InputError(name, f"must be [low, high], got {bounds!r}", "give two numbers")
        lo, hi = (check_value(b, fields[key], f"{name}[{i}]") for i, b in enumerate(bounds))
        if not (0.0 < lo < hi < math.inf):
            raise InputError(name, f"bounds [{lo:g}, {hi:g}] are not 0 < low < high < inf",
                             "give a positive low below high (the search is on a log scale)")
        fit[key] = (lo, hi)
    _check_observations(data["observations"])
    if base_override is not None:
        base_path = Path(base_override)
        field = "--config"
    elif data["base"]:
        base_path = (path.parent / data["base"]).resolve()
        field = "base"
    else:
        base_path, field = None, "base"
    base = ensemble_config.load_raw(base_path, field) if base_path else {}
    base = dict(base, cases=[], alpha=[])
    try:
        run_at(base, [], [], conditions_of(data["observations"], data["trends"]))
    except InputError as exc:
        where = base_path.name if base_path else "the defaults"
        raise InputError(f"{field} ({where}): {exc.field}", exc.problem, exc.fix) from None
    budget = data["budget"]
    return ObservationsFile(base, fit, data["observations"], data["trends"], budget["max_evaluations"],
                            budget["parameter_sets"])


def conditions_of(observations, trends=()):
    """The distinct (rho_rel, T_K) of the observations and the trends, in first-seen order."""
    seen = []
    keys = [(o["rho_rel"], o["T_K"]) for o in observations]
    for t in trends:
        for pair in trend_pairs(t, keys):
            keys += list(pair)
    for key in keys:
        if key not in seen:
            seen.append(key)
    return seen


def run_at(base, fit_keys, x, conditions):
    """The :class:`RunSpec` of ``base`` (as written) with the fitted keys at ``x`` and the
    observed conditions as its cases. It is resolved after the values are set, so a
    fitted spacing or specimen carries a derived V_g with it."""
    raw = copy.deepcopy(base)
    for key, value in zip(fit_keys, x):
        section, name = key.split(".", 1)
        if not isinstance(raw.get(section), dict):
            raw[section] = {}
        raw[section][name] = float(value)
    raw["cases"] = [{"rho_rel": r, "T_K": T} for r, T in conditions]
    raw.pop("grid", None)                  # the base's own conditions are not observed ones
    raw["alpha"] = []
    return ensemble_config.resolve(raw)


def value_at(spec, key):
    """The resolved value of a dotted config key (e.g. skin.modulus_factor) in ``spec``."""
    section, name = key.split(".", 1)
    return spec.resolved[section][name]


def statements(path=None):
    """The yes/no observations of an observations file as (rho_rel, T_K, blisters) tuples;
    default: the shipped experiment file (configs/observations/paper-experiment.yaml)."""
    from blistercli.config.resources import shipped
    raw = load_yaml(path or shipped("observations/paper-experiment.yaml"))
    return tuple((float(o["rho_rel"]), float(o["T_K"]), bool(o["blisters"]))
                 for o in raw["observations"] if "blisters" in o)


def fit_bounds(path=None):
    """{dotted key: (low, high)} of an observations file's ``fit`` (default: the shipped
    experiment file)."""
    from blistercli.config.resources import shipped
    raw = load_yaml(path or shipped("observations/paper-experiment.yaml"))
    return {k: tuple(float(b) for b in v) for k, v in raw["fit"].items()}
