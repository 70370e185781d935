"""`blister paper`: every figure of the paper, and the side-by-side table of quoted numbers.

The configs are shipped in the package (``blistercli/configs/paper``, one per
figure; ``configs/observations`` for the statements). Ensembles, the phase diagram
and the calibrations are cached by their own mechanisms (parts, input hash,
evaluations); a figure is redrawn only when its inputs changed
(figures/.stamps.json), so a second run with nothing changed returns in seconds.
The experiments' statements (Sec. 2.1) and the paper's model results (Figs. 5-9)
are kept apart in the table.
"""
import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.calibration import quasistatic
from blistercli.calibration.objective import statement_met
from blistercli.config import ensemble as ensemble_config
from blistercli.config import observations
from blistercli.config import phase as phase_config
from blistercli.config.resources import shipped
from blistercli.config.schema import load_yaml
from blistercli.constants import RHO0
from blistercli.physics import criteria, delamination, gel, scaling, single_blister
from blistercli.store import curves
from blistercli.store import ensemble as ensemble_store
from blistercli.store.atomic import write_text_atomic
from blistercli.store.stamps import config_hash
from blistercli.reports.paper import comparison
from blistercli.workflows import combinations, phasediagram
from blistercli.workflows.calibrate import calibrate
from blistercli.workflows.ensemble.runner import run_ensemble
from blistercli.workflows.ensemble.summary import alpha_fit, describe_run

log = logging.getLogger("blistercli")

CHI = tuple(gel.CHI_MODELS)            # every chi model, side by side
RHOS, TEMPS = (0.54, 1.0, 1.58, 2.23), (310.0, 320.0, 330.0)
FITS = (("constant", "paper"), ("constant", "cai-suo"), ("collapse", "paper"))      # (modulus law, chi model)
# Cases A-F of Fig. 9b: rho rising at 330 K (A-C), then T falling at 1.58 rho0 (C-E), F: 2.23 at 320 K
SURFACE_CASES = ((0.54, 330), (1.0, 330), (1.58, 330), (1.58, 320), (1.58, 310), (2.23, 320))


@dataclass(frozen=True, kw_only=True)
class PaperRuns:
    """What ``blister paper`` computed: the figure configs, the phase diagram, the
    ensemble runs ({name: (RunSpec, folder)}), the calibrations ({(law, chi): FitResult}),
    eq. 11, Fig. 7's paths, the comparison's numbers and its path. viz.paper draws the
    figures from it."""

    out: Path
    curve: object
    figure_configs: dict
    phase_spec: object
    phase_path: Path
    runs: dict
    fits: dict
    eq11: dict
    two_blisters: tuple
    surface_labels: list
    comparison_path: Path
    numbers: object            # PaperNumbers: what reports.paper renders
    statements: list = ()      # the experiments' yes/no statements, as dicts (rho_rel, T_K, blisters)
    descriptions: dict = None  # {run: what its figures say about it}


def _load(name):
    return load_yaml(shipped(f"paper/{name}.yaml"), f"configs/paper/{name}.yaml")


def _small(raw, sites=8):
    """The quick variant of an ensemble config: an 8 x 8 patch at the same spacing, 2 seeds."""
    return ensemble_config.with_changes(raw, {"replicates": 2, "lattice.sites": sites})


def two_blister_paths(curve, radii, alphas, legs=60):
    """Fig. 7: two neighbouring sites filled at each alpha, integrated in short legs so that
    each blister's (V, P) path can be drawn: (SiteModel, [(alpha, volumes [legs + 1, 2])])."""
    from blistercli import lattice
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, np.array(radii, float))
    K = lattice.pair_matrix()
    panels = []
    for alpha in alphas:
        v, path, t_end = np.zeros(2), [np.zeros(2)], 3.0 / alpha
        for _ in range(legs):
            v = lattice.integrate(model, K, lattice.Feed(alpha=alpha), method="tr-bdf2", rtol=1e-6,
                                  t_end=t_end / legs, v0=v).v
            path.append(v.copy())
        panels.append((alpha, np.array(path)))
    return model, panels


def make_paper(out="runs/paper", quick=False, n_jobs=None):
    """Run everything the paper's figures and table need into ``out``; returns
    :class:`PaperRuns` (the figures are viz.paper's)."""
    out = Path(out)
    curve = curves.master_curve()
    figure_configs = {name: _load(name) for name in ("fig2b", "fig3d", "fig4", "fig7")}
    c7 = figure_configs["fig7"]
    two = two_blister_paths(curve, c7["radii"], c7["alpha"])

    c6 = _load("fig6")
    if quick:
        c6 = dict(c6, grid=dict(c6.get("grid", {}), rho_points=20, T_points=16))
    pd_spec = phase_config.resolve(c6)
    pd_path = out / "phase-diagram.h5"
    phasediagram.run(pd_spec, pd_path, curve=curve, replace_other=True)      # the paper's folder is its own

    runs = {}
    fig8 = _load("fig8")
    # Fig. 8 under the paper's convention (S against its 0.13 /mm^2), and the same sweep on
    # the default lattice for eq. 11 beside Fig. 9's
    specimen8 = ensemble_config.with_changes(fig8, {"name": "paper-fig8-specimen", "lattice.spacing_m": None})
    for name, raw in (("fig8", fig8), ("fig8-specimen", specimen8), ("fig9", _load("fig9"))):
        spec = ensemble_config.resolve(_small(raw) if quick else raw)
        # the paper's folders are its own: a changed figure config replaces its run
        run_ensemble(spec, out / spec.name, n_jobs=n_jobs, force=True, curve=curve)
        runs[name] = (spec, out / spec.name)
    # the same rho-T cases with the Cai-Suo chi model, and with the collapse law (each with
    # its own calibration), everything else unchanged
    for key, name, change in (("fig9cs", "paper-fig9-cai-suo", {"gel.chi_model": "cai-suo"}),
                              ("fig9collapse", "paper-fig9-collapse", {"skin.modulus_law": "collapse"})):
        spec = ensemble_config.resolve(ensemble_config.with_changes(
            _small(_load("fig9")) if quick else _load("fig9"), dict(change, name=name)))
        run_ensemble(spec, out / spec.name, n_jobs=n_jobs, force=True, curve=curve)
        runs[key] = (spec, out / spec.name)

    # blister calibrate on the experiments' statements: the constant law for both chi
    # models, the collapse law for the paper's
    fits = {}
    base = load_yaml(shipped("calibration.yaml"))
    for law, chi in FITS:
        b = ensemble_config.with_changes(base, {"gel.chi_model": chi, "skin.modulus_law": law})
        if quick:
            b = _small(b, sites=6)
        tag = chi if law == "constant" else f"{law}-{chi}"
        base_path = out / f"calibration-base-{tag}.yaml"
        import yaml
        write_text_atomic(base_path, yaml.safe_dump(b))
        fits[law, chi] = calibrate(shipped("observations/paper-experiment.yaml"), out / f"calibrate-{tag}",
                                   base_override=base_path, n_jobs=n_jobs, curve=curve,
                                   max_evaluations=4 if quick else None, force=True,   # the paper's own folders
                                   intervals=not quick)

    # every skin within physical bounds, and the default (the paper's folders are its own)
    size = dict(sites=6, replicates=2) if quick else dict(sites=20, replicates=combinations.REPLICATES)
    skins = combinations.scan(out / "combinations", n_jobs=n_jobs, factors=9 if quick else 41, **size)
    pred = eq11(runs["fig9"][0], runs["fig8-specimen"][1], curve)
    numbers = paper_numbers(curve, pd_spec, runs, fits, pred, quick, skins)
    write_text_atomic(out / "paper-comparison.md", comparison(numbers))
    statements = [{"rho_rel": r, "T_K": t, "blisters": b} for r, t, b in observations.statements()]
    return PaperRuns(out=out, curve=curve, figure_configs=figure_configs, phase_spec=pd_spec, phase_path=pd_path,
                     runs=runs, fits=fits, eq11=pred, two_blisters=two, surface_labels=surface_labels(runs["fig9"][0]),
                     comparison_path=out / "paper-comparison.md", numbers=numbers, statements=statements,
                     descriptions={key: describe_run(spec) for key, (spec, _) in runs.items()})



def surface_labels(spec):
    """The case labels of Fig. 9b's cases A-F in a run of ``spec``."""
    from blistercli.workflows.ensemble.cases import case_labels
    names = case_labels(spec)
    labels = []
    for r, T in SURFACE_CASES:
        for i, c in enumerate(spec.cases):
            if abs(c.rho_rel - r) < 1e-9 and abs(c.T_K - T) < 1e-9:
                labels.append(names[i])
    return labels


# ---------------------------------------------------------------------------- eq. 11

@dataclass(frozen=True, kw_only=True)
class Eq11Prediction:
    """Eq. 11 on a lattice: its beta fit, S and l/l_c, and the densities it predicts."""

    coef: tuple                  # beta0 [-], beta1 [mol/m^3], beta2 [mol/(m^3 K)] of eq. 5
    S_per_mm2: float             # Fig. 8d's slope of the same lattice's alpha sweep
    l_over_lc: float             # the run's
    l_over_lc_geometric: float   # eq. 9's l / V_c^(1/3) at rho0, 320 K
    cap_per_mm2: float           # every site inflated
    rho_rel: np.ndarray          # the curves' rho/rho0
    n: dict                      # {T [K]: density [1/mm^2] at each rho_rel}
    at: dict                     # {(rho_rel, T_K): density [1/mm^2]} at Fig. 9a's conditions
    T0_K: float                  # eq. 6's T0 of the beta fit
    key: str                     # a hash of what the curves depend on (redraws the figure)


def eq11(spec, alpha_folder, curve):
    """Eq. 11 for the lattice of ``spec``, from the model's own beta fit (eq. 5 on a grid,
    with the lattice's V_g) and S of the alpha sweep in ``alpha_folder`` (same domain)."""
    model, lattice = spec.model, spec.lattice
    rho = np.linspace(0.4, 2.4, 41) * RHO0
    T = np.linspace(305.0, 335.0, 31)
    R, TT = np.meshgrid(rho, T, indexing="ij")
    coef = single_blister.fit_eq5(R, TT, single_blister.beta(model, curve, R, TT)[0])[0]
    fit = alpha_fit(ensemble_store.read_summary(alpha_folder))
    S = fit.S_per_mm2 if fit else np.nan
    V_c = float(model.skin.critical(curve, RHO0, 320.0)[0])
    k_geometric = lattice.spacing_m / np.cbrt(V_c)
    k = spec.l_over_lc
    cap = 1.0 / lattice.area_per_site_m2 / 1e6
    rho_rel = np.linspace(0.4, 2.4, 101)
    n = {t: scaling.eq11_density(S, k, coef, rho_rel * RHO0, t, cap) for t in TEMPS}
    at = {(r, t): float(scaling.eq11_density(S, k, coef, r * RHO0, t, cap)) for r in RHOS for t in TEMPS}
    return Eq11Prediction(coef=tuple(float(c) for c in coef), S_per_mm2=float(S), l_over_lc=float(k),
                          l_over_lc_geometric=float(k_geometric), cap_per_mm2=float(cap), rho_rel=rho_rel, n=n,
                          at=at, T0_K=float(scaling.boundary_T0(coef)), key=config_hash([list(coef), S, k]))


# ---------------------------------------------------------------------------- the table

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
    eq11: Eq11Prediction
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


