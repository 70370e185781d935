"""P-V lookup tables in HDF5: what ``blister pv-table`` writes.

Layout::

    /master            the universal fixed-neck curve (dimensionless)
        v, p, dp_dv, g, pole_stretch, neck_stretch, neck_angle
        attrs: p_max, v_at_max, nodes, extension
    /cases/case_NNN    one dimensional case each (optional)
        V_m3, P_Pa, neck_radius_m
        attrs: inputs (rho_rel, T_K and the resolved skin), V_c_m3, P_c_Pa, V_d_m3,
               P_d_Pa, E_Pa, g0

Root attributes: package version, format version, the inputs and their hash. A
case is a crosslink density and temperature with the shared ``skin`` section
(docs/glossary.md), so the same case here, in ``phase-diagram`` and in
``ensemble`` is the same skin with the same critical point.
"""
import copy
import logging
from dataclasses import replace as _replace
from itertools import product
from pathlib import Path

import numpy as np

from blistercli.config import sections as parameters
from blistercli.constants import RHO0
from blistercli.store import hdf5
from blistercli.store.atomic import check_writable
from blistercli.config.schema import Field, validate
from blistercli.physics import fixed_neck, master

log = logging.getLogger("blistercli")

KIND = "pv-table"
# a case's own skin keys replace those of the top-level skin section
SKIN_OVERRIDES = {k: _replace(f, default=None, optional=True) for k, f in parameters.SKIN.items()}
CASE_SCHEMA = {
    "rho_rel": _replace(parameters.CASE["rho_rel"], default=1.0),
    "T_K": _replace(parameters.CASE["T_K"], default=320.0),
    "skin": Field(dict, items=SKIN_OVERRIDES, help="skin keys that differ from the top-level skin"),
}
SCHEMA = {
    "nodes": Field(int, default=fixed_neck.DEFAULT_NODES, low=8, high=200, help="collocation nodes"),
    "v_min": Field(float, default=master.V_MIN, low=1e-6, high=0.05, help="first table volume V/R^3"),
    "v_max": Field(float, default=master.V_MAX, low=8.0, high=1e4, help="last table volume V/R^3"),
    "points_per_decade": Field(int, default=master.POINTS_PER_DECADE[0], low=5, high=2000),
    "skin": parameters.section_fields("skin"),
    "cases": Field(list, default=[], items=CASE_SCHEMA),
}
MOVED = {f"cases[].{k}": f"cases[].skin.{k}" for k in parameters.SKIN}


def cases_from_options(rho_rel=(), T_K=(), **skin_values):
    """The cartesian product of repeated options as case dicts: every crosslink density
    and temperature with every combination of the skin values given (lists per skin key,
    e.g. ``R0_m=[1e-3, 2e-3]``)."""
    keys = [k for k, v in skin_values.items() if v]
    combos = product(*(skin_values[k] for k in keys)) if keys else [()]
    return [{"rho_rel": r, "T_K": t, "skin": dict(zip(keys, combo))}
            for combo in combos for r in (rho_rel or [1.0]) for t in (T_K or [320.0])]


def resolve_inputs(raw):
    """Validated pv-table inputs; every case records its whole resolved skin."""
    inputs = validate(raw, SCHEMA, moved=MOVED)
    for i, case in enumerate(inputs["cases"]):
        merged = copy.deepcopy(inputs["skin"])
        merged.update({k: v for k, v in case["skin"].items() if v is not None})
        case["skin"] = validate(merged, parameters.SKIN, f"cases[{i}].skin")
    return inputs


def master_of(inputs):
    return master.master_inputs(**{k: inputs[k] for k in ("nodes", "v_min", "v_max", "points_per_decade")})


def case_skin(case):
    """The :class:`Skin` of one resolved case."""
    return parameters.skin_params(case["skin"]).at(case["rho_rel"] * RHO0, case["T_K"])


def write_case(group, case, curve, n_points=400):
    sk = case_skin(case)
    v_hi = max(curve.v[-1], 10.0)
    V = np.geomspace(curve.v[0], v_hi, n_points) * sk.R0**3
    P, neck = sk.loading_curve(curve, V)
    hdf5.add_dataset(group, "V_m3", V, "m^3", "blister volume")
    hdf5.add_dataset(group, "P_Pa", P, "Pa", "blister pressure along monotone inflation")
    hdf5.add_dataset(group, "neck_radius_m", neck, "m", "neck radius (grows after delamination onset)")
    V_c, P_c = sk.critical(curve)
    V_d, P_d = sk.onset(curve)
    group.attrs["inputs"] = hdf5.canonical_json(case)
    for key, value in (("E_Pa", sk.E), ("g0", sk.g0), ("V_c_m3", V_c), ("P_c_Pa", P_c),
                       ("V_d_m3", V_d), ("P_d_Pa", P_d)):
        group.attrs[key] = value


def write_table(path, inputs, force=False):
    """Build and write a P-V table; return ``(path, cached)``.

    A table whose stamp matches ``inputs`` (same version, same input hash) is
    reused as it is unless ``force``.
    """
    path = Path(path)
    check_writable(path)
    why = hdf5.describe_stamp(path, inputs, KIND)
    if not force and why is None:
        log.info("%s is up to date (input hash %s); use --force to rebuild", path, hdf5.config_hash(inputs))
        return path, True
    if path.exists() and not force:
        log.warning("%s exists but %s; it is rebuilt", path, why)
    curve = master.load_or_build(master_of(inputs))
    with hdf5.atomic_h5(path, inputs, KIND) as f:
        master.write_group(f.create_group("master"), curve)
        cases = f.create_group("cases")
        for i, case in enumerate(inputs["cases"]):
            write_case(cases.create_group(f"case_{i:03d}"), case, curve)
    log.info("wrote %s (p_max = %.10f at v = %.10f)", path, curve.p_max, curve.v_at_max)
    return path, False


def read_master(path):
    """The master curve stored in a P-V table."""
    import h5py
    with h5py.File(path) as f:
        return master.read_group(f["master"])
