"""``blister pv-table``: the master P-V curve and dimensional cases, into HDF5
(the layout is store.pvtable's)."""
import logging
from pathlib import Path

import numpy as np

from blistercli.constants import RHO0
from blistercli.errors import InputError
from blistercli.store import curves, hdf5
from blistercli.store import pvtable as table
from blistercli.store.atomic import check_writable

log = logging.getLogger("blistercli")


def case_curve(case, curve, n_points=400):
    """The :class:`~blistercli.store.pvtable.PVCurve` of one :class:`PVCase`."""
    sk = case.skin.at(case.rho_rel * RHO0, case.T_K)
    V = np.geomspace(curve.v[0], max(curve.v[-1], 10.0), n_points) * sk.R0**3
    P, neck = sk.loading_curve(curve, V)
    V_c, P_c = sk.critical(curve)
    V_d, P_d = sk.onset(curve)
    skin = {k: v for k, v in vars(case.skin).items() if k != "gel"}     # the gel is the table's own
    inputs = {"rho_rel": case.rho_rel, "T_K": case.T_K, "skin": skin}
    return table.PVCurve(inputs=inputs, V_m3=V, P_Pa=P, neck_radius_m=neck, E_Pa=sk.E, g0=sk.g0, V_c_m3=V_c,
                         P_c_Pa=P_c, V_d_m3=V_d, P_d_Pa=P_d)


def write_table(path, spec, force=False):
    """Build and write the P-V table of ``spec`` (a PVTableSpec); return ``(path, cached)``.

    A table whose stamp matches the spec (same version, same input hash) is reused as it
    is unless ``force``.
    """
    path = Path(path)
    check_writable(path)
    hdf5.check_replaceable(path, table.KIND, force)
    why = hdf5.describe_stamp(path, spec.resolved, table.KIND) or table.describe_damage(path, len(spec.cases))
    if not force and why is None:
        log.info("%s is up to date (input hash %s); use --force to rebuild", path, spec.hash)
        return path, True
    if path.exists() and not force:
        if why.startswith("was made from other inputs"):
            raise InputError("--out", f"{path} {why}", "choose another --out, or pass --force to replace it")
        log.warning("%s exists but %s; it is rebuilt", path, why)
    curve = curves.master_curve(spec.master_inputs)
    made = [case_curve(c, curve) for c in spec.cases]
    table.write(path, spec, curve, made)
    for c, m in zip(spec.cases, made):
        log.info("case rho %g rho0, %g K: E = %.4g Pa, P_c = %.4g Pa at V_c = %.4g m^3", c.rho_rel, c.T_K,
                 m.E_Pa, m.P_c_Pa, m.V_c_m3)
    if curve.has_maximum:
        log.info("wrote %s (p_max = %.10f at v = %.10f)", path, curve.p_max, curve.v_at_max)
    else:
        from blistercli.physics.skin import CLAMPED_CRITICAL_EXTENSIBILITY
        log.info("wrote %s (no pressure maximum: J_m = %g is below the clamped skin's %g; the knee, "
                 "p = %.10f at v = %.10f, stands for the critical point)", path, curve.extensibility,
                 CLAMPED_CRITICAL_EXTENSIBILITY, curve.p_max, curve.v_at_max)
    return path, False
