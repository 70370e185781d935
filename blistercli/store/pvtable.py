"""P-V lookup tables in HDF5: the one owner of what ``blister pv-table`` writes.

Layout::

    /master            the universal fixed-neck curve (dimensionless)
        v, p, dp_dv, g, pole_stretch, neck_stretch, neck_angle
        attrs: p_max, v_at_max, nodes, extension
    /cases/case_NNN    one dimensional case each (optional)
        V_m3, P_Pa, neck_radius_m
        attrs: inputs (rho_rel, T_K and the resolved skin), V_c_m3, P_c_Pa, V_d_m3,
               P_d_Pa, E_Pa, g0

Root attributes: the stamp (package, version, format, kind) and the inputs with their hash.
"""
import json
from dataclasses import dataclass

import numpy as np

from blistercli.store import curves, hdf5
from blistercli.store.stamps import canonical_json

KIND = "pv-table"
CASE_ATTRS = ("E_Pa", "g0", "V_c_m3", "P_c_Pa", "V_d_m3", "P_d_Pa")


@dataclass(frozen=True, kw_only=True)
class PVCurve:
    """One dimensional case of a table: its inputs, P-V arrays [SI] and critical points."""

    inputs: dict
    V_m3: np.ndarray
    P_Pa: np.ndarray
    neck_radius_m: np.ndarray
    E_Pa: float
    g0: float
    V_c_m3: float
    P_c_Pa: float
    V_d_m3: float
    P_d_Pa: float


@dataclass(frozen=True)
class PVTable:
    """A P-V table, read: the inputs it was made from, the master curve and its cases."""

    inputs: dict
    master: object          # physics.master.MasterCurve
    cases: list             # of PVCurve


def write(path, spec, curve, cases):
    """Write the table of ``spec`` (a PVTableSpec): the master ``curve`` and ``cases``, one
    :class:`PVCurve` per spec case, atomically."""
    with hdf5.atomic_h5(path, spec.resolved, KIND) as f:
        curves.write_group(f.create_group("master"), curve)
        group = f.create_group("cases")
        for i, case in enumerate(cases):
            g = group.create_group(f"case_{i:03d}")
            hdf5.add_dataset(g, "V_m3", case.V_m3, "m^3", "blister volume")
            hdf5.add_dataset(g, "P_Pa", case.P_Pa, "Pa", "blister pressure along monotone inflation")
            hdf5.add_dataset(g, "neck_radius_m", case.neck_radius_m, "m",
                             "neck radius (grows after delamination onset)")
            g.attrs["inputs"] = canonical_json(case.inputs)
            for key in CASE_ATTRS:
                g.attrs[key] = getattr(case, key)


def read(path):
    """The :class:`PVTable` at ``path`` (KeyError/ValueError name what is missing)."""
    import h5py
    with h5py.File(path, "r") as f:
        cases = []
        for name in sorted(f.get("cases", {})):
            g = f["cases"][name]
            cases.append(PVCurve(inputs=json.loads(g.attrs["inputs"]), V_m3=g["V_m3"][()], P_Pa=g["P_Pa"][()],
                                 neck_radius_m=g["neck_radius_m"][()], **{k: float(g.attrs[k]) for k in CASE_ATTRS}))
        return PVTable(json.loads(f.attrs["inputs"]), curves.read_group(f["master"]), cases)


def describe_damage(path, n_cases):
    """None if the table at ``path`` reads whole with ``n_cases`` cases; else what is wrong."""
    try:
        t = read(path)
    except (KeyError, ValueError, OSError) as exc:
        return f"is damaged ({exc})"
    if len(t.cases) != n_cases:
        return f"holds {len(t.cases)} cases, not {n_cases}"
    return None
