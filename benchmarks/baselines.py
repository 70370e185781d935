"""What a researcher would write instead of the collocation solver.

(i)  scipy.integrate.solve_bvp on [eps, 1] with the pressure as an unknown
     parameter and continuation in v (previous solution as the next guess);
(ii) shooting: for each pole stretch, solve_ivp from the pole and brentq on
     the pressure until the hoop stretch at the neck is 1.
Both use the same equations as blistercli.physics.fixed_neck (non-conservative form),
with the pole series psi ~ x lambda^2 p / (2 t) to start off the singular point.
"""
import numpy as np
from scipy.integrate import solve_bvp, solve_ivp
from scipy.optimize import brentq

from blistercli.physics.membrane import nominal_tensions, tension_jacobian

EPS = 1e-4


def rhs(x, y, p):
    a, b, psi = y[0], y[1], y[2]
    t_s, t_phi = nominal_tensions(a, b)
    dts_da, dts_db, _, _ = tension_jacobian(a, b)
    c, s = np.cos(psi), np.sin(psi)
    db = (a * c - b) / x
    da = ((t_phi * c - t_s) / x - dts_db * db) / dts_da
    dpsi = a * b * p / t_s - t_phi * s / (t_s * x)
    dV = np.pi * x**2 * b**2 * a * s
    return np.vstack([da, db, dpsi, dV]) if np.ndim(a) else np.array([da, db, dpsi, dV])


def _pole_slope(lam, p):
    t, _ = nominal_tensions(lam, lam)
    return lam**2 * p / (2.0 * t)


def bvp_curve(volumes, tol=1e-6, nodes=60):
    """p at each volume by solve_bvp with continuation; returns (p, n_failed)."""
    x = np.linspace(EPS, 1.0, nodes)
    w0 = 2 * volumes[0] / np.pi
    e = 0.3 * w0**2                      # shallow-cap stretches, off the t_s = 0 state
    y = np.vstack([(1 + e) * np.ones_like(x), 1 + e * (1 - x**2), np.arctan(2 * w0 * x),
                   volumes[0] * x**2])
    p_guess = np.array([8 * w0**3])
    out, failed = [], 0
    for v in volumes:
        def bc(ya, yb, p, v=v):
            return np.array([ya[0] - ya[1], ya[2] - EPS * _pole_slope(ya[0], p[0]), ya[3],
                             yb[1] - 1.0, yb[3] - v])
        sol = solve_bvp(lambda xx, yy, pp: rhs(xx, yy, pp[0]), bc, x, y, p_guess,
                        tol=tol, max_nodes=20000)
        failed += not sol.success
        x, y, p_guess = sol.x, sol.y, sol.p
        out.append(sol.p[0])
    return np.array(out), failed


def shoot(lam, p, rtol):
    """Integrate from the pole; returns (b(1) - 1, v)."""
    y0 = [lam, lam, EPS * _pole_slope(lam, p), 0.0]
    sol = solve_ivp(lambda x, y: rhs(x, y, p), (EPS, 1.0), y0, method="DOP853",
                    rtol=rtol, atol=rtol * 1e-3)
    if not sol.success or not np.all(np.isfinite(sol.y[:, -1])) or sol.t[-1] < 1.0:
        return -1.0, np.nan                # blew up: the pressure overshot (b(1) < 1 side)
    return sol.y[1, -1] - 1.0, sol.y[3, -1]


def shooting_point(lam, rtol, p_bracket):
    f = lambda p: shoot(lam, p, rtol)[0]
    p = brentq(f, *p_bracket, xtol=rtol * 1e-2, rtol=max(rtol, 4e-16))
    return p, shoot(lam, p, rtol)[1]


def shooting_curve(stretches, rtol=1e-8):
    """(v, p) for each pole stretch; the bracket on p follows the previous root."""
    vs, ps = [], []
    p_prev = None
    for lam in stretches:
        if p_prev is None:                  # scan up from a tiny pressure
            lo = 1e-12
            hi = lo * 2
            while shoot(lam, hi, rtol)[0] > 0:
                lo, hi = hi, hi * 2
        else:
            lo, hi = p_prev * 0.5, p_prev * 1.6 + 1e-9
            # widen until the residual changes sign
            for _ in range(20):
                flo, fhi = shoot(lam, lo, rtol)[0], shoot(lam, hi, rtol)[0]
                if np.isfinite(flo) and np.isfinite(fhi) and flo * fhi < 0:
                    break
                lo, hi = lo * 0.7, hi * 1.3
        p, v = shooting_point(lam, rtol, (lo, hi))
        ps.append(p)
        vs.append(v)
        p_prev = p
    return np.array(vs), np.array(ps)


# ---------------------------------------------------------------------------- the lattice with CVODE

def numpy_site_pressures(curve, v_c, p_c, radii):
    """p(v), dp/dv of every site as a user would write them in numpy (no delamination):
    the master curve's own lookup, scaled by each site's radius (lattice.SiteModel's law)."""
    v_scale, p_scale = v_c / radii**3, 1.0 / (radii * p_c)

    def pressures(v):
        x = np.maximum(v, 0.0) * v_scale
        p, dp = curve.pressure_and_slope(x)
        return p * p_scale, dp * v_scale * p_scale
    return pressures


def cvode_lattice(pressures, K, alpha, t_end, rtol):
    """Final volumes and right-hand-side count of the alpha-feed lattice by SUNDIALS CVODE
    (scikit-sundae: BDF, sparse SuperLU_MT, analytic Jacobian J = K diag(p')).

    ``pressures(v)`` -> (p, dp/dv): numpy (:func:`numpy_site_pressures`) or the project's
    compiled kernel (lattice.SiteModel.pressure).
    """
    import warnings

    import sksundae as sun
    K = K.tocsc()
    K.sort_indices()
    col = np.repeat(np.arange(K.shape[0]), np.diff(K.indptr))      # column of each entry (CSC)
    data = K.data.copy()

    def rhs(t, y, yp):
        yp[:] = K @ pressures(y)[0] + alpha

    def jac(t, y, yp, JJ):
        JJ[:] = data * pressures(y)[1][col]
    with warnings.catch_warnings():      # its own sparse approximation is replaced by jacfn: said once
        warnings.simplefilter("ignore", UserWarning)
        solver = sun.cvode.CVODE(rhs, jacfn=jac, sparsity=K, linsolver="sparse", rtol=rtol,
                                 atol=0.1 * rtol, max_num_steps=10**6)
    soln = solver.solve(np.array([0.0, t_end]), np.zeros(K.shape[0]))
    if not soln.success:
        raise RuntimeError(f"CVODE failed: {soln.message}")
    return soln.y[-1], soln.nfev
