"""Axisymmetric hyperelastic skin over a circular defect at fixed neck (eqs. 2-3).

The membrane is flat and unstretched in its reference state, a disk of radius
R (the neck). In material coordinate x = r0/R in [0, 1] the unknowns are the
meridional stretch a = l_s, the hoop stretch b = l_phi and the meridian angle
psi (0 at the pole, pi/2 for a vertical wall). Equilibrium (eq. 2 in material
coordinates; the paper's d/dr is along the current radius):

    x dt_s/dx + t_s = t_phi cos(psi)              (tangential, d(x t_s)/dx)
    x db/dx + b   = a cos(psi)                    (r = x b, dr/dx = a cos psi)
    x t_s dpsi/dx + t_phi sin(psi) = x a b p      (normal)

with b(0) = a(0), psi(0) = 0 at the pole (regularity) and b(1) = 1 at the neck.
The problem is solved *at fixed volume* v = V/R^3 (the pressure p = P R/(mu H)
is an unknown), so the curve is followed smoothly through its pressure maximum.

The skin's material is neo-Hookean (the paper's) or Gent with extensibility J_m
(``jm``; :mod:`blistercli.physics.membrane`): only the tensions change.

Discretisation: Chebyshev collocation on N Gauss-Lobatto points, Newton with
an analytic Jacobian, continuation in v with a tangent predictor. The
solution is smooth, so the error falls spectrally with N.
"""
from dataclasses import dataclass

import numpy as np

from blistercli.errors import ConvergenceError
from blistercli.physics.membrane import energy_release_rate, first_invariant, nominal_tensions, tension_jacobian

DEFAULT_NODES = 40


def chebyshev_nodes(n):
    """Gauss-Lobatto nodes on [0, 1] (x[0] = 0 pole, x[-1] = 1 neck) and D."""
    k = np.arange(n)
    t = np.cos(np.pi * k / (n - 1))  # 1 .. -1
    c = np.ones(n)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** k
    dt = t[:, None] - t[None, :]
    d = np.outer(c, 1.0 / c) / (dt + np.eye(n))
    d -= np.diag(d.sum(axis=1))
    # x = (1 - t)/2 maps t=1 -> x=0; dx = -dt/2, so d/dx = -2 d/dt
    return (1.0 - t) / 2.0, -2.0 * d


def clenshaw_curtis_weights(n):
    """Quadrature weights on [0, 1] for the nodes of :func:`chebyshev_nodes`."""
    m = n - 1
    theta = np.pi * np.arange(n) / m
    w = np.zeros(n)
    v = np.ones(n - 2)
    if m % 2 == 0:
        w[0] = w[-1] = 1.0 / (m**2 - 1)
        for k in range(1, m // 2):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
        v -= np.cos(m * theta[1:-1]) / (m**2 - 1)
    else:
        w[0] = w[-1] = 1.0 / m**2
        for k in range(1, (m - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
    w[1:-1] = 2.0 * v / m
    return w / 2.0  # [-1, 1] -> [0, 1]


@dataclass
class Grid:
    """Collocation nodes and the operators built from them once."""

    x: np.ndarray
    D: np.ndarray
    w: np.ndarray

    def __post_init__(self):
        n = self.x.size
        self.xD = self.x[:, None] * self.D
        self.volume_weights = np.pi * self.w * self.x**2
        size = 3 * n + 1
        k = np.arange(n)
        self.diag = [[(i * n + k) * size + j * n + k for j in range(3)] for i in range(3)]

    @classmethod
    def build(cls, n=DEFAULT_NODES):
        x, d = chebyshev_nodes(n)
        return cls(x, d, clenshaw_curtis_weights(n))

    @property
    def n(self):
        return self.x.size


@dataclass
class SkinState:
    """One equilibrium of the fixed-neck skin (all dimensionless, R = 1)."""

    v: float            # V / R^3
    p: float            # P R / (mu H)
    a: np.ndarray       # meridional stretch at the nodes
    b: np.ndarray       # hoop stretch at the nodes
    psi: np.ndarray     # meridian angle [rad]
    dU_dv: np.ndarray   # tangent of the solution branch (for continuation)
    grid: Grid
    jm: float = np.inf  # Gent extensibility J_m (inf: neo-Hookean)

    @property
    def dp_dv(self):
        return float(self.dU_dv[-1])

    @property
    def pole_stretch(self):
        return float(self.a[0])

    @property
    def neck_stretch(self):
        return float(self.a[-1])

    @property
    def neck_angle(self):
        return float(self.psi[-1])

    @property
    def g(self):
        """Energy release rate at the neck, G / (mu H) (eq. 4)."""
        return float(energy_release_rate(self.a[-1], self.psi[-1], self.jm))

    @property
    def largest_invariant(self):
        """max over the skin of I1 - 3 (Gent's lock is at J_m)."""
        return float(np.max(first_invariant(self.a, self.b)) - 3.0)

    def profile(self):
        """Current shape (r, z) / R from pole to neck."""
        r = self.grid.x * self.b
        integrand = self.a * np.sin(self.psi)
        # z(x) = int_x^1 a sin(psi) dx', by the spectral integration D z = -f, z(1) = 0
        d = self.grid.D.copy()
        rhs = -integrand
        d[-1, :] = 0.0
        d[-1, -1] = 1.0
        rhs[-1] = 0.0
        return r, np.linalg.solve(d, rhs)


def volume(grid, a, b, psi):
    """Enclosed volume V / R^3 = pi int r^2 dz."""
    return float(np.pi * np.dot(grid.w, grid.x**2 * b**2 * a * np.sin(psi)))


def _residual_and_jacobian(grid, U, v_target, jm=np.inf):
    n = grid.n
    x, D, xD = grid.x, grid.D, grid.xD
    a, b, psi, p = U[:n], U[n:2 * n], U[2 * n:3 * n], U[-1]
    t_s, t_phi = nominal_tensions(a, b, jm)
    dts_da, dts_db, dtp_da, dtp_db = tension_jacobian(a, b, jm)
    c, s = np.cos(psi), np.sin(psi)
    dpsi = D @ psi

    res = np.empty(3 * n + 1)
    # Product rule written out: with D applied to x*f the pole value of f would
    # be multiplied by x=0 and drop out of the discrete system.
    res[:n] = x * (D @ t_s) + t_s - t_phi * c
    res[n:2 * n] = x * (D @ b) + b - a * c
    res[2 * n:3 * n] = x * t_s * dpsi + t_phi * s - x * a * b * p
    res[-1] = b[-1] - 1.0

    jac = np.zeros((3 * n + 1, 3 * n + 1))
    A, B, P = slice(0, n), slice(n, 2 * n), slice(2 * n, 3 * n)
    jac[A, A] = xD * dts_da
    jac[A, B] = xD * dts_db
    jac[B, B] = xD
    jac[P, P] = xD * t_s[:, None]
    diag = grid.diag            # flat indices of the diagonal of block (i, j)
    flat = jac.reshape(-1)
    flat[diag[0][0]] += dts_da - dtp_da * c
    flat[diag[0][1]] += dts_db - dtp_db * c
    flat[diag[0][2]] = t_phi * s
    flat[diag[1][0]] = -c
    flat[diag[1][1]] += 1.0
    flat[diag[1][2]] = a * s
    flat[diag[2][0]] = x * dts_da * dpsi + dtp_da * s - x * b * p
    flat[diag[2][1]] = x * dts_db * dpsi + dtp_db * s - x * a * p
    flat[diag[2][2]] += t_phi * c
    jac[P, -1] = -x * a * b
    jac[-1, 2 * n - 1] = 1.0

    # Pole rows: the volume constraint takes the (redundant) tangential row,
    # regularity gives b(0) = a(0) and psi(0) = 0.
    q = grid.volume_weights
    res[0] = np.dot(q, b**2 * a * s) - v_target
    jac[0, :] = 0.0
    jac[0, A] = q * b**2 * s
    jac[0, B] = 2.0 * q * b * a * s
    jac[0, P] = q * b**2 * a * c
    res[n] = a[0] - b[0]
    jac[n, :] = 0.0
    jac[n, 0], jac[n, n] = 1.0, -1.0
    res[2 * n] = psi[0]
    jac[2 * n, :] = 0.0
    jac[2 * n, 2 * n] = 1.0
    return res, jac


def small_deflection_guess(grid, v):
    """A shallow-cap guess good enough for Newton at small v."""
    x = grid.x
    w0 = 2.0 * v / np.pi                 # paraboloid of height w0 has volume pi w0/2
    slope = 2.0 * w0 * x                 # -dz/dx of z = w0 (1 - x^2)
    psi = np.arctan(slope)
    strain = (w0**2) * (0.55 - 0.25 * x**2)  # Hencky-like: hoop strain vanishes at the neck
    a = 1.0 + strain + 0.5 * slope**2 * 0.3
    b = 1.0 + (w0**2) * 0.55 * (1.0 - x**2)
    a[0] = b[0]
    p = 8.0 * w0**3                      # membrane law p ~ w0^3 (order of magnitude)
    return np.concatenate([a, b, psi, [p]])


def solve_at_volume(v, grid=None, guess=None, tol=1e-11, max_iter=30, jm=np.inf):
    """Equilibrium of the fixed-neck skin at dimensionless volume ``v``.

    Parameters
    ----------
    v : float
        V / R^3, R the neck radius [-].
    grid : Grid, optional
        Collocation grid (default :data:`DEFAULT_NODES` nodes).
    guess : ndarray, optional
        Starting vector [a, b, psi, p]; a shallow cap when omitted.
    tol : float
        Newton stops when the update's max-norm is below ``tol``.
    jm : float
        Gent extensibility J_m [-]; inf (the default): neo-Hookean.

    Returns
    -------
    SkinState

    Raises
    ------
    ConvergenceError
        When Newton does not converge; never returns an unconverged state.
    """
    from scipy.linalg import lu_factor, lu_solve
    grid = grid or Grid.build()
    U = small_deflection_guess(grid, v) if guess is None else np.array(guess, float)
    n = grid.n
    prev = np.inf
    for _ in range(max_iter):
        res, jac = _residual_and_jacobian(grid, U, v, jm)
        lu = lu_factor(jac, check_finite=False)
        dU = -lu_solve(lu, res, check_finite=False)
        # damp steps that would make a stretch non-positive
        step = 1.0
        while step > 1e-4 and outside(U + step * dU, n, jm):
            step *= 0.5
        U = U + step * dU
        size, scale = np.max(np.abs(dU)), max(1.0, np.max(np.abs(U)))
        # Converged; or stalled at round-off (a tolerance below what doubles
        # resolve); or quadratically convergent with a next correction ~ size^2
        # already below tol, which saves the confirming iteration.
        if step == 1.0 and (size < tol * scale
                            or (size < 1e-12 * scale and size > 0.5 * prev)
                            or (size < 1e-7 * scale and size < 0.1 * prev
                                and size**2 / prev < tol * scale)):
            break
        prev = size
    else:
        raise ConvergenceError(
            f"skin solver did not converge at v={v:.6g} after {max_iter} Newton "
            f"iterations (last update {np.max(np.abs(dU)):.2e}); "
            "refine the continuation step or increase the number of nodes")
    if not np.all(np.isfinite(U)):
        raise ConvergenceError(f"skin solver produced non-finite values at v={v:.6g}")
    # Tangent of the branch, J dU/dv = e_0 (d res/dv = -e_0). The factorisation
    # of the last Newton iterate is accurate to the Newton tolerance.
    rhs = np.zeros(3 * n + 1)
    rhs[0] = 1.0
    dU_dv = lu_solve(lu, rhs, check_finite=False)
    return SkinState(v=v, p=float(U[-1]), a=U[:n].copy(), b=U[n:2 * n].copy(), psi=U[2 * n:3 * n].copy(),
                     dU_dv=dU_dv, grid=grid, jm=jm)


def outside(U, n, jm):
    """A Newton step leaves the admissible stretches: one non-positive, or (Gent) past the lock."""
    a, b = U[:n], U[n:2 * n]
    if np.any(a <= 0.05) or np.any(b <= 0.05):
        return True
    return bool(np.isfinite(jm) and np.max(first_invariant(a, b)) - 3.0 >= jm * (1.0 - 1e-9))


def _pack(state):
    return np.concatenate([state.a, state.b, state.psi, [state.p]])


def continuation(v_values, grid=None, tol=1e-11, jm=np.inf):
    """Solve along increasing volumes with a tangent predictor.

    Returns a list of :class:`SkinState`, one per entry of ``v_values``.
    """
    grid = grid or Grid.build()
    v_values = np.asarray(v_values, float)
    if np.any(np.diff(v_values) <= 0):
        raise ValueError("v_values must be strictly increasing")
    states = []
    prev = None
    for v in v_values:
        guess = None if prev is None else _pack(prev) + prev.dU_dv * (v - prev.v)
        prev = solve_at_volume(v, grid, guess, tol, jm=jm)
        states.append(prev)
    return states
