"""A calibration applied only where it means what it meant.

A fit's values hold for the model it was fitted under: the same skin, gel, site, specimen
and read, on the same surface (the lattice's spacing, diagonals and spread). A run may
change its conditions, its replicates and its patch size; a change of anything the fit
depended on is refused, naming both values, as is a key that would make a fitted one
inert. The calibration is calibration.h5's; a hand edit of its calibrated.yaml is said.
"""
import copy
import math

import yaml

from blistercli.config import ensemble as ensemble_config
from blistercli.config.observations import run_at
from blistercli.config.sections import fixes_modulus
from blistercli.errors import InputError

# the parts of a resolved config a fit depends on, besides the keys it fitted
DEPENDS_ON = ("skin", "gel", "site", "specimen", "read",
              "lattice.spacing_m", "lattice.diagonal", "lattice.defect_spread")


def _flat(cfg, prefix=""):
    out = {}
    for key, value in cfg.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def _same(a, b):
    if isinstance(a, float) and isinstance(b, float):
        return a == b or math.isclose(a, b, rel_tol=1e-12) or (math.isnan(a) and math.isnan(b))
    return a == b


def fitted_model(cal):
    """The resolved config the fit's best point ran with (its base, the fitted values)."""
    try:
        return run_at(cal.inputs["base"], list(cal.fitted), list(cal.fitted.values()), cal.conditions).resolved
    except InputError as exc:
        raise InputError(f"--calibration ({cal.path})", f"its base no longer resolves: {exc}",
                         "run blister calibrate again with this version") from None


def check_applicable(cal, spec, fit_model=None):
    """Refuse ``spec`` (a RunSpec, PhaseSpec or PVTableSpec with the calibration's values
    applied) where it differs from the model ``cal`` was fitted under, in any key both
    hold, or where a key makes a fitted one inert. ``fit_model``: :func:`fitted_model`'s, if
    the caller has it."""
    fit = _flat(fit_model or fitted_model(cal))
    run = _flat(spec.resolved)
    differ = [k for k in sorted(fit) if k.startswith(DEPENDS_ON) and k not in cal.fitted and k in run
              and not _same(fit[k], run[k])]
    if differ:
        shown = differ[:4]
        more = f" (and {len(differ) - 4} more)" if len(differ) > 4 else ""
        raise InputError("--calibration", "the fit ran with " + ", ".join(f"{k} = {fit[k]!r}" for k in shown)
                         + "; this run has " + ", ".join(repr(run[k]) for k in shown) + more
                         + ", so its values would not mean what they meant",
                         "run with the fit's values, or calibrate under this config")
    where = fixes_modulus(spec.resolved)
    if "skin.modulus_factor" in cal.fitted and where:
        raise InputError("--calibration", f"{where} fixes the modulus, so the fitted skin.modulus_factor "
                         "(and its uncertainty) would be inert", "remove E_Pa to apply the calibration")


def check_calibrated_yaml(cal):
    """calibration.h5 is the calibration; refuse a calibrated.yaml beside it whose fitted
    values were edited, so an edit is never silently ignored."""
    path = cal.folder / "calibrated.yaml"
    if not path.is_file():
        return
    try:
        written = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError):
        return                                       # not ours to read: calibration.h5 decides
    for key, value in cal.fitted.items():
        section, name = key.split(".", 1)
        shown = (written.get(section) or {}).get(name) if isinstance(written.get(section), dict) else None
        if isinstance(shown, (int, float)) and not math.isclose(float(shown), value, rel_tol=1e-9):
            raise InputError("--calibration", f"{path.name} says {key} = {shown:g}, {cal.path.name} {value:g}; "
                             "the calibration is calibration.h5's",
                             f"undo the edit, run ensemble on {path.name} itself (without --calibration), "
                             f"or give --set {key}=VALUE")


def applied(cal, path, settings):
    """The :class:`RunSpec` of the config at ``path`` with ``cal``'s fitted values and then
    ``settings`` (--set) applied, checked against the fit's model."""
    check_calibrated_yaml(cal)
    for key in settings:
        if key in cal.fitted:
            raise InputError("--set", f"{key} is fitted by the calibration: setting it would replace its "
                             "value in every parameter set and drop its uncertainty",
                             f"drop --set {key}, or run without --calibration")
    try:
        spec = ensemble_config.load(path, changes=dict(cal.fitted, **settings))
    except InputError as exc:
        if exc.field in cal.fitted and exc.field not in settings:
            raise InputError(f"--calibration ({cal.path.name}): {exc.field}", exc.problem,
                             "run blister calibrate again") from None
        raise
    check_applicable(cal, spec)
    return spec


def with_calibration(cal, raw, names, resolve):
    """``resolve`` of the user's raw config over the fit's sections ``names``, refused where
    the user's keys change what the fit depended on."""
    check_calibrated_yaml(cal)
    model = fitted_model(cal)                 # the phase diagram's or table's starting point
    merged = ensemble_config.merge_under({n: copy.deepcopy(model[n]) for n in names if n in model}, raw)
    try:
        spec = resolve(merged)
    except InputError as exc:
        raise InputError(f"--calibration ({cal.path.name}) with your keys: {exc.field}", exc.problem, exc.fix) from None
    check_applicable(cal, spec, model)
    return spec
