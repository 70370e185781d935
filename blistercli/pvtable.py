"""P-V lookup tables in HDF5 (``blister pv-table``) and the master-curve cache.

Layout::

    /master            the universal fixed-neck curve (dimensionless)
        v, p, dp_dv, g, pole_stretch, neck_stretch, neck_angle
        attrs: p_max, v_at_max, nodes, extension
    /cases/<name>      one dimensional case each (optional)
        V_m3, P_Pa, neck_radius_m
        attrs: inputs, V_c_m3, P_c_Pa, V_d_m3, P_d_Pa, E_Pa, g0

Root attributes: package version, format version, the inputs and their hash.
"""
import logging
from pathlib import Path

import h5py
import numpy as np

from . import io, master, skin
from .config import Field, validate
from .constants import RHO0, T_RANGE_K
from .errors import InputError
from .skinmodel import Skin, skin_modulus

log = logging.getLogger("blistercli")

KIND = "pv-table"
EXTENSION = ("below v[0]: p = p[0] (v/v[0])^3 (small deflection); above v[-1]: "
             "p = p[-1] (v/v[-1])^k with k = dlog p/dlog v at v[-1] (-> -1/3)")

CASE_SCHEMA = {
    "R0_m": Field(float, low=1e-9, high=1.0, help="defect radius [m]"),
    "H_m": Field(float, low=1e-9, high=1.0, help="skin thickness [m]"),
    "E_Pa": Field(float, low=1e-3, high=1e12, optional=True, help="skin Young's modulus [Pa]"),
    "rho_rel": Field(float, low=0.01, high=100.0, optional=True, help="rho / rho0, for E = 3 rho R T"),
    "T_K": Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1], optional=True, help="temperature [K]"),
    "G0_J_per_m2": Field(float, low=0.0, high=float("inf"), default=0.05,
                         help="critical energy release rate [J/m^2]; .inf: no delamination"),
}
MASTER_SCHEMA = {
    "nodes": Field(int, default=skin.DEFAULT_NODES, low=8, high=200, help="collocation nodes"),
    "v_min": Field(float, default=master.V_MIN, low=1e-6, high=0.05, help="first table volume"),
    "v_max": Field(float, default=master.V_MAX, low=8.0, high=1e4, help="last table volume"),
    "points_per_decade": Field(int, default=master.POINTS_PER_DECADE[0], low=5, high=2000),
}
TABLE_SCHEMA = dict(MASTER_SCHEMA, cases=Field(list, default=[], items=CASE_SCHEMA))


def master_inputs(nodes=skin.DEFAULT_NODES, v_min=master.V_MIN, v_max=master.V_MAX,
                  points_per_decade=master.POINTS_PER_DECADE[0]):
    return {"nodes": int(nodes), "v_min": float(v_min), "v_max": float(v_max),
            "points_per_decade": int(points_per_decade)}


def build_master(inputs):
    per_decade = (inputs["points_per_decade"],
                  max(5, inputs["points_per_decade"] // 3))
    volumes = master.default_volumes(inputs["v_min"], master.V_KNEE, inputs["v_max"], per_decade)
    return master.build_master_curve(volumes, nodes=inputs["nodes"])


def case_skin(case):
    """The :class:`Skin` of one validated case dict."""
    if case.get("E_Pa") is not None:
        E = case["E_Pa"]
    elif case.get("rho_rel") is not None and case.get("T_K") is not None:
        E = skin_modulus(case["rho_rel"] * RHO0, case["T_K"])
    else:
        raise InputError("cases", "each case needs E_Pa, or rho_rel and T_K",
                         "add E_Pa: <Pa> or rho_rel: <x> and T_K: <K>")
    return Skin(case["R0_m"], case["H_m"], E, case["G0_J_per_m2"])


def write_master(group, curve):
    io.add_dataset(group, "v", curve.v, "1", "V/R^3, volume over neck radius cubed (strictly increasing)")
    io.add_dataset(group, "p", curve.p, "1", "P R/(mu H), pressure at fixed neck")
    io.add_dataset(group, "dp_dv", curve.dp_dv, "1", "dp/dv along the curve (exact, from the branch tangent)")
    io.add_dataset(group, "g", curve.g, "1", "G/(mu H), energy release rate at the neck (eq. 4)")
    io.add_dataset(group, "pole_stretch", curve.pole_stretch, "1", "stretch at the pole")
    io.add_dataset(group, "neck_stretch", curve.neck_stretch, "1", "meridional stretch at the neck")
    io.add_dataset(group, "neck_angle", curve.neck_angle, "rad", "meridian angle at the neck (peel angle)")
    group.attrs["p_max"] = curve.p_max
    group.attrs["v_at_max"] = curve.v_at_max
    group.attrs["nodes"] = curve.nodes
    group.attrs["extension"] = EXTENSION


def read_master(group):
    return master.MasterCurve(
        v=group["v"][()], p=group["p"][()], dp_dv=group["dp_dv"][()], g=group["g"][()],
        pole_stretch=group["pole_stretch"][()], neck_stretch=group["neck_stretch"][()],
        neck_angle=group["neck_angle"][()], p_max=float(group.attrs["p_max"]),
        v_at_max=float(group.attrs["v_at_max"]), nodes=int(group.attrs["nodes"]))


def write_case(group, case, sk, curve, n_points=400):
    v_hi = max(curve.v[-1], 10.0)
    V = np.geomspace(curve.v[0], v_hi, n_points) * sk.R0**3
    P, neck = sk.loading_curve(curve, V)
    io.add_dataset(group, "V_m3", V, "m^3", "blister volume")
    io.add_dataset(group, "P_Pa", P, "Pa", "blister pressure along monotone inflation")
    io.add_dataset(group, "neck_radius_m", neck, "m", "neck radius (grows after delamination onset)")
    V_c, P_c = sk.critical(curve)
    V_d, P_d = sk.onset(curve)
    group.attrs["inputs"] = io.canonical_json(case)
    for key, value in (("E_Pa", sk.E), ("g0", sk.g0), ("V_c_m3", V_c), ("P_c_Pa", P_c),
                       ("V_d_m3", V_d), ("P_d_Pa", P_d)):
        group.attrs[key] = value


def resolve_table_inputs(raw):
    """Validate a pv-table config mapping (from YAML or the CLI)."""
    inputs = validate(raw, TABLE_SCHEMA)
    for i, case in enumerate(inputs["cases"]):
        try:
            case_skin(case)
        except InputError as exc:
            raise InputError(f"cases[{i}].{exc.field}", exc.problem, exc.fix) from None
    return inputs


def write_table(path, inputs, force=False):
    """Build and write a P-V table; return ``(path, cached)``.

    A table whose stamp matches ``inputs`` (same version, same input hash) is
    reused as it is unless ``force``.
    """
    path = Path(path)
    io.check_writable(path)
    if not force and io.stamp_matches(path, inputs, KIND):
        log.info("%s is up to date (input hash %s); use --force to rebuild",
                 path, io.config_hash(inputs))
        return path, True
    if path.exists() and not force:
        log.warning("%s exists but %s; it is rebuilt", path, io.describe_stamp(path, inputs, KIND))
    curve = load_or_build_master(master_inputs(**{k: inputs[k] for k in MASTER_SCHEMA}))
    with io.atomic_h5(path, inputs, KIND) as f:
        write_master(f.create_group("master"), curve)
        cases = f.create_group("cases")
        for i, case in enumerate(inputs["cases"]):
            write_case(cases.create_group(f"case_{i:03d}"), case, case_skin(case), curve)
    log.info("wrote %s (p_max = %.10f at v = %.10f)", path, curve.p_max, curve.v_at_max)
    return path, False


_MEMORY_CACHE = {}


def default_cache_dir():
    return Path("runs") / ".cache"


def load_or_build_master(inputs=None, cache_dir=None):
    """The master curve for ``inputs``: from memory, the on-disk cache, or a solve."""
    inputs = inputs or master_inputs()
    key = io.config_hash(inputs)
    if key in _MEMORY_CACHE:
        return _MEMORY_CACHE[key]
    cache_dir = Path(cache_dir) if cache_dir else default_cache_dir()
    path = cache_dir / f"master-{key}.h5"
    curve = None
    if io.stamp_matches(path, inputs, "master-cache"):
        try:
            with h5py.File(path, "r") as f:
                curve = read_master(f["master"])
        except (OSError, KeyError):
            curve = None
    if curve is None:
        curve = build_master(inputs)
        try:
            cache_dir.mkdir(parents=True, exist_ok=True)
            with io.atomic_h5(path, inputs, "master-cache") as f:
                write_master(f.create_group("master"), curve)
        except OSError as exc:  # a read-only cache is not an error
            log.warning("could not write master-curve cache %s: %s", path, exc)
    _MEMORY_CACHE[key] = curve
    return curve
