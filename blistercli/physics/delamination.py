"""Delamination of the skin at the neck when G reaches G0 (eq. 4, Fig. 4).

Work in units of the *initial* defect radius R0: v0 = V/R0^3,
p0 = P R0/(mu H), neck ratio n = R/R0 >= 1. For a neck of radius R the state is
on the master curve at v0/n^3 (nothing in eqs. 2-4 carries a length), so

    p0 = p_master(v0 / n^3) / n.

The neck does not move while g = G/(mu H) < g0. Once g reaches g0 at
v_d = master-curve volume where g(v_d) = g0, the neck grows keeping g = g0,
i.e. v0/n^3 = v_d: the shape is frozen, R grows like V^(1/3) and P falls like
V^(-1/3). Growth is irreversible: a peeled neck does not re-adhere, n never
decreases, and a deflating blister follows the curve of its larger neck.
"""
import numpy as np



def onset_volume(curve, g0):
    """Master-curve volume v_d where g first reaches ``g0`` (inf if it never does).

    ``g0`` = G0 / (mu H) [-], a number or an array (vectorised: the phase diagram
    asks for thousands at once). g increases monotonically along the fixed-neck
    curve and saturates near 2.4 at large inflation. Inside the table v_d is the
    root of the interpolated g, bracketed by the samples and bisected to round-off.
    """
    scalar = np.ndim(g0) == 0
    g0 = np.atleast_1d(np.asarray(g0, float))
    if np.any(g0 < 0) or np.any(np.isnan(g0)):
        raise ValueError(f"dimensionless adhesion energy g0 must be >= 0, got {g0.min()}")
    out = np.full(g0.shape, np.inf)
    below = g0 <= curve.g[0]
    # g ~ v^4 at small v; no adhesion at all (g0 = 0) peels at once: a tiny positive
    # onset keeps the neck growth law finite
    out[below] = curve.v[0] * np.maximum(g0[below] / curve.g[0], 1e-40) ** 0.25
    inside = ~below & (g0 < curve.g[-1])
    if inside.any():
        target = g0[inside]
        i = np.searchsorted(curve.g, target)
        lo, hi = curve.v[i - 1].copy(), curve.v[i].copy()
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            rising = curve.energy_release_rate(mid) < target
            lo, hi = np.where(rising, mid, lo), np.where(rising, hi, mid)
            if np.all(hi - lo <= 4 * np.finfo(float).eps * hi):
                break
        out[inside] = 0.5 * (lo + hi)
    return float(out[0]) if scalar else out


def critical_point(curve, g0):
    """(v_c, p_c): the peak of the delaminating curve, in units of R0 (vectorised in g0).

    With early delamination (onset below the fixed-neck maximum) the pressure peaks
    at the onset; otherwise at the fixed-neck maximum. This peak is the P_c of
    eqs. 5 and 8 (docs/model.md).
    """
    return peak(curve, onset_volume(curve, g0))


def peak(curve, v_d):
    """(v_c, p_c) of :func:`critical_point` from the onset volumes ``v_d``."""
    scalar = np.ndim(v_d) == 0
    v_d = np.atleast_1d(np.asarray(v_d, float))
    early = v_d < curve.v_at_max
    v_c = np.where(early, v_d, curve.v_at_max)
    p_c = np.where(early, curve.pressure(np.where(early, v_d, 1.0)), curve.p_max)
    if scalar:
        return float(v_c[0]), float(p_c[0])
    return v_c, p_c


def neck_ratio(v0, v_d, previous=1.0):
    """Neck radius R/R0 after reaching volume v0 = V/R0^3 (irreversible)."""
    v0 = np.asarray(v0, float)
    grown = np.cbrt(np.maximum(v0, 0.0) / v_d) if np.isfinite(v_d) else np.ones_like(v0)
    return np.maximum(np.maximum(previous, 1.0), grown)


def pressure(curve, v0, neck):
    """p0 = P R0/(mu H) at v0 = V/R0^3 for a neck ratio ``neck`` = R/R0."""
    return curve.pressure(v0 / neck**3) / neck


def pressure_slope(curve, v0, neck):
    """d p0 / d v0 at fixed neck."""
    return curve.pressure_slope(v0 / neck**3) / neck**4


def loading_curve(curve, v0, g0):
    """P-V curve of a blister inflated monotonically from zero, with delamination.

    Returns ``(p0, neck)`` arrays for the volumes ``v0`` [V/R0^3].
    """
    v0 = np.asarray(v0, float)
    v_d = onset_volume(curve, g0)
    n = neck_ratio(v0, v_d)
    return pressure(curve, v0, n), n
