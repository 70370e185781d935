"""The numbers of paper-comparison.md, computed from what ``blister paper`` ran (its
runs, calibrations, phase diagram and eq. 11) into :class:`PaperNumbers` records, which
reports.paper renders. Nothing here writes a file."""
import math
from dataclasses import dataclass

import numpy as np

from blistercli.calibration import quasistatic
from blistercli.calibration.objective import statement_met
from blistercli.config import observations
from blistercli.constants import RHO0
from blistercli.physics import criteria, delamination, gel, scaling, single_blister
from blistercli.store import ensemble as ensemble_store
from blistercli.workflows.ensemble.summary import alpha_fit

CHI = tuple(gel.CHI_MODELS)            # every chi model, side by side
RHOS, TEMPS = (0.54, 1.0, 1.58, 2.23), (310.0, 320.0, 330.0)      # Fig. 9a's conditions


def _gel_numbers(chi_model, prefactor="paper", T_ref=293.0):
    m = gel.CHI_MODELS[chi_model]
    c = gel.ELASTIC_PREFACTORS[prefactor]
    J_s = gel.swelling_equilibrium(T_ref, RHO0, m, c)
    J = {T: gel.swelling_equilibrium(T, RHO0, m, c) for T in (300.0, 310.0, 330.0)}
    Ts = np.arange(295.0, 320.0, 0.05)
    vs = np.array([1 - gel.swelling_equilibrium(T, RHO0, m, c) / J_s for T in Ts])
    return GelNumbers(chi_300K=float(m.chi(300.0, 1 / J[300.0])), chi_310K=float(m.chi(310.0, 1 / J[310.0])),
                      V_star_300K=float(1 - J[300.0] / J_s), V_star_310K=float(1 - J[310.0] / J_s),
                      V_star_330K=float(1 - J[330.0] / J_s), drop_300_to_310K=float(J[300.0] / J[310.0]),
                      T_transition_K=float(Ts[np.argmax(np.diff(vs))] + 0.025))


def _density_at(folder, x):
    """Mean over replicates and cases of n [1/mm^2] at the first history row with V* >= x
    (alpha cases: x = the fraction of the gel's water injected): {alpha: n}."""
    results = ensemble_store.read_results(folder)
    area = results.area_mm2
    out = {}
    for c in results.cases:
        if c.kind != "alpha":
            continue
        counts = []
        for rep in c.replicates:
            h = rep.history
            i = min(int(np.searchsorted(h.V_star, x)), len(h.t) - 1)
            counts.append(h.n_inflated[i])
        out[c.alpha] = float(np.mean(counts)) / area
    return out


@dataclass(frozen=True, kw_only=True)
class GelNumbers:
    """Eq. 1's swelling at rho0 against Sec. 2.1 and Fig. 2 (J_s at T_ref = 293 K)."""

    chi_300K: float
    chi_310K: float
    V_star_300K: float           # 1 - J/J_s [-]
    V_star_310K: float
    V_star_330K: float
    drop_300_to_310K: float      # J(300 K)/J(310 K) [-]
    T_transition_K: float        # where V* rises fastest


@dataclass(frozen=True, kw_only=True)
class ChiModelNumbers:
    """The paper's model with one chi model: one blister, the statements, the boundary and
    the calibration."""

    gel: GelNumbers
    single_V_star: tuple         # one blister at rho0, (310 K, 320 K)
    single_inflated: tuple
    met_by_gamma: int            # statements met by one blister's criterion
    met_by_lattice: int          # ... by the lattice criterion gamma_L
    met_by_runs: int             # ... by Fig. 9a's integrated lattice (calibration.objective.statement_met)
    boundary_lattice: tuple      # rho_c [rho0] at TEMPS, lattice criterion
    boundary_gamma: tuple        # ... one blister's
    T0_K: float                  # eq. 6's, from the model's own beta fit
    chi_half_T_K: float          # where chi = 1/2 as phi -> 0
    compromise_factor: float     # the lattice criterion's best skin.modulus_factor
    compromise_worst_margin: float
    compromise_missed: tuple     # the statements it misses, in words
    fit: object                  # calibration.result.FitResult on the statements (constant law)


@dataclass(frozen=True, kw_only=True)
class LawNumbers:
    """One modulus law on the statements (paper chi)."""

    modulus_factor: float        # the run's default
    l_over_lc: float
    met_by_criterion: int
    compromise_factor: float
    compromise_worst_margin: float
    met_by_runs: int
    T0_K: float
    fit: object                  # its own calibration (FitResult)


@dataclass(frozen=True, kw_only=True)
class AlphaSweepNumbers:
    """Fig. 8 and Sec. 4: the alpha sweep under the paper's convention."""

    sites: int
    spacing_m: float
    gel_volume_m3: float
    replicates: int
    fit: object                  # workflows.ensemble.summary.AlphaFit, or None (too few cases)
    narrower: dict               # {alpha_max: AlphaFit or None}
    at_half: object              # the fit to densities read at half the injection
    inflated_at_3: float         # fraction of sites inflated at alpha = 3, or None
    volume_slope: float          # d log(mean volume) / d log(alpha), alpha <= 1


@dataclass(frozen=True, kw_only=True)
class Fig9Row:
    """One of Fig. 9a's conditions [1/mm^2]; None where a run or a statement has none."""

    rho_rel: float
    T_K: float
    blisters_observed: bool
    mean: float
    std: float
    late_mean: float
    late_std: float
    eq11: float
    cai_suo_mean: float
    collapse_mean: float = None
    collapse_std: float = None


@dataclass(frozen=True, kw_only=True)
class Fig9Numbers:
    """Fig. 9a's lattice (the default one) and its twelve conditions."""

    sites: int
    spacing_m: float
    gel_volume_m3: float
    replicates: int
    stall_fraction: float
    settle_max_tau: float
    l_over_lc: float
    rows: tuple                  # Fig9Row per condition


@dataclass(frozen=True, kw_only=True)
class PaperNumbers:
    """Every number paper-comparison.md shows (reports.paper renders it)."""

    quick: bool
    temperatures: tuple          # TEMPS [K]
    n_statements: int
    lattice_sites: int
    gel_volume_m3: float
    p_max: float                 # the master curve's maximum, and where
    v_at_max: float
    onset_g0: float              # Fig. 4's g0 at rho0, 320 K, and its delamination onset
    onset_v: float
    onset_p: float
    ratio_needed: float          # 2.23/1.58: what the statements need of rho_c(330)/rho_c(310)
    chi: dict                    # {chi model: ChiModelNumbers}
    laws: dict                   # {"constant" | "collapse": LawNumbers}
    collapse_exponents: tuple    # ((label, statements met, worst margin), ...); () under --quick
    coverage: float              # pi R0^2 / l^2
    cap_per_mm2: float
    blistering_fractions: tuple  # (least, largest) density / cap among cases that blister
    alpha: AlphaSweepNumbers
    fig9: Fig9Numbers
    eq11: object                 # workflows.paper.Eq11Prediction
    skins: object = None         # workflows.combinations.SkinScan


ONSET_G0 = 0.0091                # Fig. 4: G0 = 0.05 Pa m at rho0, 320 K, E = 3 rho R T, R0 = 1 mm


def paper_numbers(curve, pd_spec, runs, fits, pred, quick=False, skins=None):
    """:class:`PaperNumbers` of what ``make_paper`` ran."""
    lattice, model = pd_spec.lattice, pd_spec.model
    statements = observations.statements()
    bounds = {"skin.modulus_factor": observations.fit_bounds()["skin.modulus_factor"]}
    chi = {}
    for m in CHI:
        mm = model.with_values({"gel.chi": gel.CHI_MODELS[m]})
        v, inflated = single_blister.reached_equilibrium(mm, curve, np.array([RHO0, RHO0]), np.array([310.0, 320.0]))
        def met(criterion):
            return int(np.sum(quasistatic.margins(mm, curve, lattice, statements, criterion=criterion) > 0))

        def boundary(criterion):
            return tuple(float(x) for x in criteria.boundary(mm, curve, TEMPS, criterion=criterion, lattice=lattice) / RHO0)
        best, margins, _ = quasistatic.best_compromise(mm, curve, lattice, statements, bounds)
        chi_model = gel.CHI_MODELS[m]
        chi[m] = ChiModelNumbers(
            gel=_gel_numbers(m), single_V_star=tuple(float(x) for x in v), single_inflated=tuple(bool(x) for x in inflated),
            met_by_gamma=met("gamma"), met_by_lattice=met("lattice"),
            met_by_runs=_met_by_runs(runs["fig9" if m == "paper" else "fig9cs"][1], statements),
            boundary_lattice=boundary("lattice"), boundary_gamma=boundary("gamma"),
            T0_K=float(scaling.boundary_T0(single_blister.fit_eq5(*_beta_grid(mm, curve))[0])),
            chi_half_T_K=float((0.5 - chi_model.a0) / chi_model.b0),
            compromise_factor=float(best.skin.modulus_factor), compromise_worst_margin=float(margins.min()),
            compromise_missed=tuple(f"{r:g} rho0 {t:g} K" for (r, t, _), x in zip(statements, margins) if x < 0),
            fit=fits["constant", m])
    laws = {law: _law_numbers(runs["fig9" if law == "constant" else "fig9collapse"], fits[law, "paper"], curve,
                              lattice, statements, bounds) for law in ("constant", "collapse")}
    collapse_model = runs["fig9collapse"][0].model
    exponents = []
    for nu, label in () if quick else ((1.0 / 3.0, "1/3 (affine)"), (2.0, "2"), (2.25, "9/4"), (2.5, "5/2"), (3.0, "3")):
        _, m, _ = quasistatic.best_compromise(collapse_model.with_values({"skin.collapse_exponent": nu}),
                                              curve, lattice, statements, bounds)
        exponents.append((label, int(np.sum(m > 0)), float(m.min())))
    spec_c = runs["fig9collapse"][0]
    cap = spec_c.full_density_per_mm2
    fractions = [r["density_mean_per_mm2"] / cap for r in ensemble_store.read_summary(runs["fig9collapse"][1])
                 if r["density_mean_per_mm2"] > 0]
    onset_v = float(delamination.onset_volume(curve, ONSET_G0))
    return PaperNumbers(
        quick=quick, temperatures=TEMPS, n_statements=len(statements), lattice_sites=lattice.sites,
        gel_volume_m3=model.gel_volume_m3, p_max=curve.p_max, v_at_max=curve.v_at_max, onset_g0=ONSET_G0,
        onset_v=onset_v, onset_p=float(curve.pressure(onset_v)), ratio_needed=2.23 / 1.58, chi=chi, laws=laws,
        collapse_exponents=tuple(exponents), coverage=float(np.pi * spec_c.model.skin.R0_m ** 2 / spec_c.lattice.spacing_m ** 2),
        cap_per_mm2=cap, blistering_fractions=(min(fractions, default=math.nan), max(fractions, default=math.nan)),
        alpha=_alpha_numbers(*runs["fig8"]), fig9=_fig9_numbers(runs, pred, statements), eq11=pred, skins=skins)


def _law_numbers(run, fit, curve, lattice, statements, bounds):
    spec, folder = run
    best, margins, _ = quasistatic.best_compromise(spec.model, curve, lattice, statements, bounds)
    return LawNumbers(
        modulus_factor=spec.model.skin.modulus_factor, l_over_lc=spec.l_over_lc,
        met_by_criterion=int(np.sum(quasistatic.margins(spec.model, curve, lattice, statements) > 0)),
        compromise_factor=float(best.skin.modulus_factor), compromise_worst_margin=float(margins.min()),
        met_by_runs=_met_by_runs(folder, statements),
        T0_K=float(scaling.boundary_T0(single_blister.fit_eq5(*_beta_grid(spec.model, curve))[0])), fit=fit)


def _alpha_numbers(spec, folder):
    rows = ensemble_store.read_summary(folder)
    half = alpha_fit([dict(r, density_mean_per_mm2=n) for r, n in zip(rows, _density_at(folder, 0.5).values())])
    a = np.array([r["alpha"] for r in rows])
    vol = np.array([np.nan if r["mean_volume_mm3"] is None else r["mean_volume_mm3"] for r in rows])
    at3 = [r["inflated_fraction"] for r in rows if abs(r["alpha"] - 3.0) < 1e-9]
    lin = a <= 1.0
    return AlphaSweepNumbers(
        sites=spec.lattice.sites, spacing_m=spec.lattice.spacing_m, gel_volume_m3=spec.model.gel_volume_m3,
        replicates=spec.replicates, fit=alpha_fit(rows), narrower={top: alpha_fit(rows, alpha_max=top) for top in (1.0, 0.3)},
        at_half=half, inflated_at_3=at3[0] if at3 else None,
        volume_slope=float(np.polyfit(np.log(a[lin]), np.log(vol[lin]), 1)[0]) if lin.sum() > 1 else math.nan)


def _fig9_numbers(runs, pred, statements):
    def table(key):
        return {(r["rho_rel"], r["T_K"]): r for r in ensemble_store.read_summary(runs[key][1])}
    paper_chi, cai_suo, collapse = table("fig9"), table("fig9cs"), table("fig9collapse")
    said = {(r, t): b for r, t, b in statements}
    rows = []
    for r in RHOS:
        for t in TEMPS:
            row, cs, co = paper_chi.get((r, t)), cai_suo.get((r, t)), collapse.get((r, t))
            if row is None:
                continue
            rows.append(Fig9Row(rho_rel=r, T_K=t, blisters_observed=said.get((r, t)), mean=row["density_mean_per_mm2"],
                                std=row["density_std_per_mm2"], late_mean=row["density_late_mean_per_mm2"],
                                late_std=row["density_late_std_per_mm2"], eq11=pred.at[r, t],
                                cai_suo_mean=cs["density_mean_per_mm2"] if cs else math.nan,
                                collapse_mean=co["density_mean_per_mm2"] if co else None,
                                collapse_std=co["density_std_per_mm2"] if co else None))
    spec = runs["fig9"][0]
    return Fig9Numbers(sites=spec.lattice.sites, spacing_m=spec.lattice.spacing_m, gel_volume_m3=spec.model.gel_volume_m3,
                       replicates=spec.replicates, stall_fraction=spec.read.stall_fraction,
                       settle_max_tau=spec.read.settle_max_tau, l_over_lc=spec.l_over_lc, rows=tuple(rows))


def _beta_grid(model, curve):
    rho = np.linspace(0.4, 2.4, 21) * RHO0
    T = np.linspace(305.0, 335.0, 13)
    R, TT = np.meshgrid(rho, T, indexing="ij")
    return R, TT, single_blister.beta(model, curve, R, TT)[0]


def _met_by_runs(folder, statements):
    """Statements an ensemble run meets at its read point (calibration.objective.statement_met)."""
    fractions = {(c.rho_rel, c.T_K): float(np.mean([rep.inflated.sum() > 0 for rep in c.replicates]))
                 for c in ensemble_store.read_results(folder).cases if c.kind == "rho-T"}
    return sum(statement_met(want, fractions[r, t]) for r, t, want in statements if (r, t) in fractions)


