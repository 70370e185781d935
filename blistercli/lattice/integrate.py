"""N x N periodic lattice of interacting blisters (eqs. 7-11, Figs. 7-9).

Units (so that eq. 8's alpha is the only rate parameter): volumes in the mean
defect's critical volume V_c = v_c R0^3, pressures in its critical pressure
P_c (the peak of the curve actually used: the delamination onset when it
comes first), time in
tau = l V_c / (kappa P_c). Then eq. 7 reads

    dv_I/dt = sum_J w_IJ (p_J - p_I) + q_I

with w_IJ = 1 for the 4 edge neighbours and w_diag for the 4 diagonal ones
(1 as in the paper, or 1/sqrt(2) for the geometric distance sqrt(2) l), and
q_I = alpha (prescribed influx, eq. 8) or q_I = (l/l_c)(p_G(V*) - p_I) (Darcy
influx from the gel, eq. 9). Site I has radius r_I R0 and its own neck ratio
n_I (it never shrinks: a peeled skin does not re-adhere); its pressure is the
master curve scaled by
its radius: p_I = p_master(v_I v_c / (r_I n_I)^3) / (r_I n_I p_c).

The time loop, Newton and the linear algebra run compiled (:mod:`.kernels`);
this module sets them up. Nothing here touches global state: the radii come in,
the random generator stays with the caller; the one cache,
:func:`.network.cached_analysis`, holds read-only arrays that depend only on N.
"""
from dataclasses import dataclass, field

import numpy as np

from blistercli.errors import ConvergenceError
from blistercli.lattice.network import factor_workspace, iterative_analysis


def draw_radii(rng, n_sites, spread):
    """Defect radii r = R/R0 ~ Normal(1, spread), truncated to stay positive.

    Truncation by redrawing: values below 0.05 are drawn again, so the
    distribution is the normal conditioned on r > 0.05.
    """
    r = 1.0 + spread * rng.standard_normal(n_sites)
    bad = r < 0.05
    while np.any(bad):
        r[bad] = 1.0 + spread * rng.standard_normal(int(bad.sum()))
        bad = r < 0.05
    return r


def _kernel():
    """The compiled kernels, imported on first use: numba's import (~0.4 s) is
    then paid only by commands that integrate a lattice."""
    from blistercli.lattice import kernels
    return kernels


@dataclass
class SiteModel:
    """Per-site pressure from the master curve (vectorised over sites)."""

    curve: object          # MasterCurve
    v_c: float             # critical V/R0^3 of the mean defect
    p_c: float             # critical P R0/(mu H) of the mean defect
    v_d: float             # delamination onset V/R^3 (inf: none)
    radii: np.ndarray      # r_I = R_I / R0

    def __post_init__(self):
        self.radii = np.ascontiguousarray(self.radii, float)
        self.r3 = self.radii**3
        # the kernels' per-site scales, once per model: pressure() is called per f-eval
        self._scales = (float(self.v_c) / self.r3, 1.0 / (self.radii * float(self.p_c)))

    @property
    def kernel_args(self):
        """(v_c / r^3, 1 / (r p_c), v_d, s0, h, coef, k_hi): the site model as the kernels
        take it."""
        from blistercli.lattice.kernels.records import Site
        return Site(*self._scales, float(self.v_d), *self.curve.lookup_table)

    def pressure(self, v, neck):
        """(p, dp/dv, grown neck) at volumes v [V_c] with previous necks ``neck``.

        While a neck grows, V/R^3 = v_d is frozen and p ~ v^(-1/3).
        """
        v = np.ascontiguousarray(v, float)
        p, dp, grown = np.empty_like(v), np.empty_like(v), np.empty_like(v)
        _kernel().site_pressures(v, np.ascontiguousarray(neck, float), *self.kernel_args, p, dp, grown,
                                 np.empty_like(v))
        return p, dp, grown

    def critical_volume(self):
        """Each site's own critical volume [V_c]: v_c r_I^3."""
        return self.r3


@dataclass
class Feed:
    """How the gel feeds the sites.

    ``alpha`` set: q_I = alpha. Otherwise Darcy (eq. 9): q_I = (l/l_c) (p_G(V*) - p_I),
    V* = sum(v) * vc_over_vs, with the gel's pressure (eq. 1) from
    ``gel`` = (J_s, c rho R T, R T / v_w, chi0, chi1, P_c) in SI units: chi =
    chi0 + chi1 phi at the case's T, p_G in units of P_c (kernels.site.gel_pressure).
    """

    alpha: float = None
    l_over_lc: float = 1.0
    vc_over_vs: float = 0.0
    gel: tuple = None

    @property
    def darcy(self):
        return self.alpha is None

    @property
    def kernel_args(self):
        """(alpha, l/l_c, vc_over_vs, J_s, elastic, osmotic, chi0, chi1, P_c); alpha < 0: Darcy."""
        from blistercli.lattice.kernels.records import FeedTerms
        if self.alpha is not None:
            return FeedTerms(float(self.alpha), 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0)
        return FeedTerms(-1.0, float(self.l_over_lc), float(self.vc_over_vs), *(float(x) for x in self.gel))


@dataclass(frozen=True)
class Integrator:
    """How a lattice is integrated (the ``integrator`` config section, resolved).

    Parameters
    ----------
    method : str         one of METHODS
    rtol : float         local error tolerance [-]
    linear_solver : str  "direct" (factorised) or "iterative" (MINRES); network.LINEAR_SOLVERS
    """

    method: str
    rtol: float
    linear_solver: str

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"unknown integration method {self.method!r}; one of {', '.join(METHODS)}")


@dataclass(frozen=True)
class EarlierRead:
    """The state where the influx first fell below ``read_fraction`` of its peak (the gel
    stalled): its time [tau], steps, V* [-], sites inflated, volumes [V_c] and necks."""

    t: float
    steps: int
    V_star: float
    n_inflated: int
    v: np.ndarray
    neck: np.ndarray


@dataclass(frozen=True, kw_only=True)
class Result:
    v: np.ndarray                 # final volumes [V_c]
    neck: np.ndarray              # final neck ratios R/R0
    t: float                      # final time [tau]
    steps: int
    rejected: int
    newton_iterations: int
    factorisations: int
    given: float                  # total water the gel gave [V_c]
    history: dict = field(default_factory=dict)   # t, V_star, n_inflated, injected, influx
    rejections: dict = field(default_factory=dict)  # newton / negative volume / error test
    read: EarlierRead = None      # the state at the earlier read point (read_fraction), if reached
    linear_iterations: int = 0    # MINRES iterations (linear_solver "iterative"), over all solves


METHODS = ("tr-bdf2", "backward-euler", "bdf")
NEWTON_TOL = 0.01                    # Newton's default tolerance, x rtol
# bdf's, at rtol <= 1e-4 (where configs allow bdf). Its f comes from the accepted iterate,
# not from a stage equation, so Newton's error does not enter its error estimate over c
# as it enters TR-BDF2's. Looser saves iterations at the same errors in that range
# (tests/lattice/test_lattice.py measures it); at rtol 1e-2 it moved the delamination test
# lattice's count (tests/lattice/test_stress.py), hence the limit.
BDF_NEWTON_TOL = 0.03
BDF_NEWTON_TOL_MAX_RTOL = 1e-4


def integrate(model, K, feed, *, method, rtol, t_end=np.inf, stall_fraction=None, atol=None, dt0=None,
              max_steps=200000, newton_tol=None, fixed_dt=None, v0=None, record_every=1, analysis=None,
              read_fraction=None, linear_solver="direct", neck0=None):
    """Integrate the lattice from ``v0`` (default empty; necks ``neck0``, default 1) with an
    implicit method.

    ``method`` and ``rtol`` have no defaults here: the ``integrator`` config section
    holds the only ones (an :class:`Integrator` carries them). ``stall_fraction`` is
    required with a Darcy feed. ``analysis``: :func:`symbolic_analysis` of K, if
    already at hand (:meth:`.network.Lattice.analysis` keeps one per lattice).

    ``method``:
      * ``"backward-euler"`` (the paper's scheme, first order): local error
        estimated as dt/2 |f(v_new) - f(v_old)|;
      * ``"tr-bdf2"`` (second order, L-stable; Hosea & Shampine 1996): a
        trapezoidal stage to t + gamma dt and a BDF2 stage to t + dt, both with
        the matrix I - (gamma/2) dt J; the error estimate from the second
        divided difference of f is filtered through that matrix, so stiff
        components are not over-estimated;
      * ``"bdf"`` (variable order 1-5, quasi-constant step: the NDF scheme of
        scipy's solve_ivp BDF, compiled; kernels.bdf): fewer steps
        than TR-BDF2 at tight tolerances (rtol <= 1e-4; docs/benchmarks.md). Not A-stable above order
        2; while the sites are on their rising branches (p' > 0), where the
        stiffness lies, K diag(p') is similar to a symmetric matrix and its
        eigenvalues are real, inside every order's stability sector. No
        ``fixed_dt``.
    All solve their stages by chord Newton on the sparse Jacobian
    I - c (K diag(p') + diag(q')) with the Darcy term's dependence on V* as a
    rank-one update (Sherman-Morrison) (``linear_solver`` "direct": factorised,
    L Delta L^T; "iterative": MINRES, kernels.krylov, for large lattices; an
    ``analysis`` brings its own), and keep the error below
    rtol |v| + atol per step, with a PI step controller (bdf: scipy's order
    and step rule; ``fixed_dt`` turns adaptivity off, for the stability
    tests). A step whose Newton iteration fails, or that makes a volume
    negative, is cut by 4 and retried, never accepted. Newton stops when its
    estimated error is below ``newton_tol`` (1 + max |v|) at every site, and
    below 30 ``newton_tol`` (|v_i| + atol/rtol) at site i (kernels.newton.NEWTON_SITE_CAP;
    with the default ``NEWTON_TOL`` rtol, 0.3 of the error test's tolerance; bdf at
    rtol <= 1e-4: ``BDF_NEWTON_TOL`` rtol, 0.9 of it). The loops run compiled
    (kernels.trbdf2, kernels.bdf).

    Stops at ``t_end``, or (Darcy feed) when the gel's total influx has been below
    ``stall_fraction`` of its peak for two steps running: the gel no longer drives
    flow. With ``read_fraction`` (> ``stall_fraction``), the state at the start of the
    last stall below that fraction (two steps running) is kept as ``Result.read``: an
    earlier read point of the same run, after any plateau the blisters' cascade ends. The history records, per step, t, V*, the number inflated, the
    total volume and the gel's total influx.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}")
    if feed.darcy and stall_fraction is None:
        raise ValueError("a Darcy feed stops when the gel stalls: give stall_fraction")
    stall_fraction = 0.0 if stall_fraction is None else stall_fraction
    if method == "bdf" and fixed_dt:
        raise ValueError("bdf chooses its own steps and orders: use tr-bdf2 or backward-euler "
                         "for fixed_dt")
    kernel = _kernel()
    atol = 0.1 * rtol if atol is None else atol              # volumes are O(1) in V_c
    if newton_tol is None:
        loose = method == "bdf" and rtol <= BDF_NEWTON_TOL_MAX_RTOL
        newton_tol = (BDF_NEWTON_TOL if loose else NEWTON_TOL) * rtol
    n = K.shape[0] if K is not None else analysis.n_sites     # K may be left out with its analysis
    v = np.zeros(n) if v0 is None else np.array(v0, float)
    neck = np.ones(n) if neck0 is None else np.array(neck0, float)    # a restart keeps its peeled necks
    if analysis is None and linear_solver == "iterative":
        analysis = iterative_analysis(K)
    net, work = factor_workspace(K, analysis)
    records = max_steps // max(record_every, 1) + 2
    from blistercli.lattice.kernels.records import HistoryBuffer, ReadState
    hist = HistoryBuffer(np.empty(records), np.empty(records), np.empty(records, np.int64), np.empty(records),
                         np.empty(records))
    read = ReadState(float(read_fraction or 0.0), np.zeros(n), np.ones(n), np.zeros(7))
    counters = np.zeros(5, np.int64)
    crit = np.ascontiguousarray(model.critical_volume(), float)
    if method == "bdf":
        outcome, t, steps, rejected, given, kept = kernel.integrate_bdf(
            v, neck, crit, float(t_end), float(rtol), float(atol), float(newton_tol),
            float(dt0 or 0.0), float(stall_fraction), int(max_steps), int(record_every),
            model.kernel_args, net, feed.kernel_args, work, hist, read, counters)
    else:
        outcome, t, steps, rejected, given, kept = kernel.integrate_loop(
            v, neck, crit, float(t_end), float(rtol), float(atol), float(newton_tol),
            float(fixed_dt or dt0 or 0.0), bool(fixed_dt), float(stall_fraction), int(max_steps),
            int(record_every), 1 if method == "backward-euler" else 2,
            model.kernel_args, net, feed.kernel_args, work, hist, read, counters)
    if outcome == kernel.FIXED_STEP_FAILED:
        raise ConvergenceError(f"{method}: Newton failed at t={t:.4g} with the fixed step "
                               f"{fixed_dt:g}; use an adaptive step")
    if outcome == kernel.STEP_UNDERFLOW:
        raise ConvergenceError(f"{method}: step size underflow at t={t:.6g}")
    if outcome == kernel.TOO_MANY_STEPS:
        raise ConvergenceError(f"lattice integration did not finish in {max_steps} steps "
                               f"(t={t:.4g} of {t_end:.4g})")
    history = {k: x[:kept].copy() for k, x in hist._asdict().items()}
    why = {"newton": int(counters[2]), "negative": int(counters[3]), "error": int(counters[4])}
    info = read.info
    taken = None if info[0] == 0.0 else EarlierRead(float(info[1]), int(info[2]), float(info[3]), int(info[4]),
                                                     read.v, read.neck)
    return Result(v=v, neck=neck, t=t, steps=steps, rejected=rejected, newton_iterations=int(counters[0]),
                  factorisations=int(counters[1]), given=given, history=history, rejections=why, read=taken,
                  linear_iterations=int(work.memory[3]))


def warm_up(methods=METHODS):
    """Compile, or load from numba's on-disk cache, the time loops of ``methods`` on a 2 x 2
    lattice with both feeds, and record each as compiled (kernels.mark_compiled). The
    ensemble runner calls it once before its workers start, so that they load the compiled
    code instead of each compiling it. Returns {method: seconds it took}."""
    import time

    from blistercli.physics.master import build_master_curve
    from blistercli.lattice.network import neighbour_matrix
    kernels = _kernel()
    curve = build_master_curve(np.geomspace(1e-3, 8.0, 40))
    model = SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, np.array([0.9, 1.0, 1.1, 1.2]))
    K = neighbour_matrix(2)
    gel_terms = (10.0, 1e6, 1.4e8, 0.5, 0.0, 1e6)
    took = {}
    for method in methods:
        started = time.perf_counter()
        for feed in (Feed(alpha=1.0), Feed(l_over_lc=0.5, vc_over_vs=0.01, gel=gel_terms)):
            integrate(model, K, feed, t_end=1.0, method=method, rtol=1e-4, stall_fraction=1e-4)
        took[method] = time.perf_counter() - started
        if not kernels.is_compiled(method):
            kernels.mark_compiled(method, took[method])
    return took
