"""Independent reference for the small-deflection limit: Foppl's membrane.

Linear-elastic, moderate-rotation (Foppl-Hencky) clamped circular membrane
under pressure q = P R/(E H), Poisson ratio nu; solved by shooting from the
centre (solve_ivp + brentq on the centre stress). The equations are
homogeneous in q, so w0/R = K(nu) q^(1/3) exactly; Hencky's classical
constant is K(0.3) = 0.662.
"""
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def _shoot(n0, nu, q=1.0, eps=1e-9):
    C = 1.0 / (1.0 - nu**2)     # E H = 1

    def rhs(r, y):
        u, n_r, _ = y
        wp = -q * r / (2.0 * n_r)
        up = n_r / C - 0.5 * wp**2 - nu * u / r
        n_t = C * (1 - nu**2) * u / r + nu * n_r
        return [up, (n_t - n_r) / r, -wp]

    c1 = n0 / (C * (1.0 + nu))
    sol = solve_ivp(rhs, (eps, 1.0), [c1 * eps, n0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-14)
    return sol.y[0, -1], sol.y[2, -1]   # u(1), w0 = int_0^1 -w' dr


def hencky_constant(nu):
    """K with w0/R = K (P R/(E H))^(1/3) for the clamped Foppl membrane."""
    n0 = brentq(lambda n: _shoot(n, nu)[0], 0.05, 5.0, xtol=1e-14)
    return float(_shoot(n0, nu)[1])
