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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.config import ensemble as ensemble_config
from blistercli.config import observations
from blistercli.config import phase as phase_config
from blistercli.config.resources import shipped
from blistercli.config.schema import load_yaml
from blistercli.constants import RHO0
from blistercli.calibration import quasistatic
from blistercli.physics import criteria, delamination, gel, scaling, single_blister
from blistercli.store import curves
from blistercli.store import ensemble as ensemble_store
from blistercli.store.atomic import write_text_atomic
from blistercli.store.stamps import config_hash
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


@dataclass
class PaperRuns:
    """What ``blister paper`` computed: the figure configs, the phase diagram, the
    ensemble runs ({name: (RunSpec, folder)}), the calibrations, eq. 11, Fig. 7's paths,
    and the comparison table's path. viz.paper draws the figures from it."""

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
    scanned = combinations.scan(out / "combinations", n_jobs=n_jobs, factors=9 if quick else 41, **size)
    skins = combinations.table_lines(scanned, **size)
    pred = eq11(runs["fig9"][0], runs["fig8-specimen"][1], curve)
    doc = comparison(curve, pd_spec, runs, fits, pred, quick, skins)
    write_text_atomic(out / "paper-comparison.md", doc)
    statements = [{"rho_rel": r, "T_K": t, "blisters": b} for r, t, b in observations.statements()]
    return PaperRuns(out, curve, figure_configs, pd_spec, pd_path, runs, fits, pred, two,
                     surface_labels(runs["fig9"][0]), out / "paper-comparison.md", statements,
                     {key: describe_run(spec) for key, (spec, _) in runs.items()})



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
    return {"coef": coef, "S": S, "k": k, "k_geometric": k_geometric, "cap": cap, "rho_rel": rho_rel, "n": n, "at": at,
            "T0": scaling.boundary_T0(coef), "key": config_hash([list(coef), S, k])}


# ---------------------------------------------------------------------------- the table

def _gel_numbers(chi_model, prefactor="paper", T_ref=293.0):
    m = gel.CHI_MODELS[chi_model]
    c = gel.ELASTIC_PREFACTORS[prefactor]
    J_s = gel.swelling_equilibrium(T_ref, RHO0, m, c)
    J = {T: gel.swelling_equilibrium(T, RHO0, m, c) for T in (300.0, 310.0, 330.0)}
    Ts = np.arange(295.0, 320.0, 0.05)
    vs = np.array([1 - gel.swelling_equilibrium(T, RHO0, m, c) / J_s for T in Ts])
    return {"chi300": m.chi(300.0, 1 / J[300.0]), "chi310": m.chi(310.0, 1 / J[310.0]),
            "V300": 1 - J[300.0] / J_s, "V310": 1 - J[310.0] / J_s, "V330": 1 - J[330.0] / J_s,
            "ratio": J[300.0] / J[310.0], "T_transition": float(Ts[np.argmax(np.diff(vs))] + 0.025)}


def _fmt(xs, spec=".2f"):
    return " / ".join(format(x, spec) for x in xs)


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


def comparison(curve, pd_spec, runs, fits, pred, quick=False, skins=()):
    lattice, model = pd_spec.lattice, pd_spec.model
    statements = observations.statements()
    bounds = {"skin.modulus_factor": observations.fit_bounds()["skin.modulus_factor"]}
    g = {m: _gel_numbers(m) for m in CHI}
    models = {m: model.with_values({"gel.chi": gel.CHI_MODELS[m]}) for m in CHI}
    single, met, compromise, bnd = {}, {}, {}, {}
    for m in CHI:
        v, inf = single_blister.reached_equilibrium(models[m], curve, np.array([RHO0, RHO0]),
                                                    np.array([310.0, 320.0]))
        single[m] = (v, inf)
        for c in quasistatic.CRITERIA:
            met[m, c] = int(np.sum(quasistatic.margins(models[m], curve, lattice, statements, criterion=c) > 0))
        best, margins, _ = quasistatic.best_compromise(models[m], curve, lattice, statements, bounds)
        failing = [f"{r:g} rho0 {t:g} K" for (r, t, _), mm in zip(statements, margins) if mm < 0]
        Ts = np.array(TEMPS)
        rc = criteria.boundary(best, curve, Ts, criterion="lattice", lattice=lattice) / RHO0
        compromise[m] = (best.skin.modulus_factor, float(margins.min()), failing, rc)
        for c in ("gamma", "lattice"):
            bnd[m, c] = criteria.boundary(models[m], curve, TEMPS, criterion=c, lattice=lattice) / RHO0
    T0 = {m: scaling.boundary_T0(single_blister.fit_eq5(*_beta_grid(models[m], curve))[0]) for m in CHI}

    spec8, folder8 = runs["fig8"]
    rows8 = ensemble_store.read_summary(folder8)
    fit8 = alpha_fit(rows8)
    ranges8 = {top: alpha_fit(rows8, alpha_max=top) for top in (1.0, 0.3)}
    half = alpha_fit([dict(r, density_mean_per_mm2=n) for r, n in
                              zip(rows8, _density_at(folder8, 0.5).values())])
    a = np.array([r["alpha"] for r in rows8])
    vol = np.array([np.nan if r["mean_volume_mm3"] is None else r["mean_volume_mm3"] for r in rows8])
    frac3 = [r["inflated_fraction"] for r in rows8 if abs(r["alpha"] - 3.0) < 1e-9]
    lin = a <= 1.0
    vslope = np.polyfit(np.log(a[lin]), np.log(vol[lin]), 1)[0] if lin.sum() > 1 else np.nan
    lat8 = spec8.lattice

    def table(key):
        return {(r["rho_rel"], r["T_K"]): r for r in ensemble_store.read_summary(runs[key][1])}
    n9 = {"paper": table("fig9"), "cai-suo": table("fig9cs")}
    n9_collapse = table("fig9collapse")
    spec9 = runs["fig9"][0]
    lat9 = spec9.lattice
    P, C = CHI
    ratio_needed = 2.23 / 1.58
    lines = [
        "# The paper's quoted numbers against blistercli", "",
        "Written by `blister paper` (`make paper`)" + (" with --quick (small lattices, few seeds)" if quick else "")
        + ". The paper's model: its neo-Hookean skin with the calibration of docs/model.md (the tool's "
        "default skin is the last section's); T_ref = 293 K, eq. 1 as printed "
        "(E = 3 rho R T), one as-prepared J_s for every rho, no delamination. Columns: the paper's "
        "first-order chi (`paper`, the default) and Cai & Suo's chi(T, phi) (`cai-suo`, "
        "everything else unchanged). The experiments' statements (Sec. 2.1) are "
        "`configs/observations/paper-experiment.yaml`; the paper's model results are labelled as such.", "",
        "## Gel, skin and one blister", "",
        "| paper | quantity | quoted | tool, paper chi | tool, Cai-Suo chi | note |",
        "|---|---|---|---|---|---|",
        f"| Sec. 2.1 | chi at 300 K | 0.51 | {g[P]['chi300']:.3f} | {g[C]['chi300']:.3f} | chi0 + chi1 T gives 0.571: the quoted value does not follow from the quoted chi0, chi1; Cai-Suo's is at the equilibrium phi |",
        f"| Sec. 2.1 | chi at 310 K | 0.92 | {g[P]['chi310']:.3f} | {g[C]['chi310']:.3f} | as above |",
        f"| Fig. 2 | V* at 300 K | 0.06 | {g[P]['V300']:.3f} | {g[C]['V300']:.3f} | neither model keeps the gel swollen at 300 K when J_s is at 293 K; Cai-Suo is closer |",
        f"| Fig. 2 | V* at 310 K | 0.93 | {g[P]['V310']:.3f} | {g[C]['V310']:.3f} | both near; Cai-Suo has already collapsed |",
        f"| Fig. 2 | V* above the transition (330 K) | 0.98 | {g[P]['V330']:.3f} | {g[C]['V330']:.3f} | Cai-Suo settles near 0.98, as quoted |",
        f"| Sec. 2.1 | volume drop 300 K -> 310 K | > 10-fold | {g[P]['ratio']:.1f}-fold | {g[C]['ratio']:.1f}-fold | only Cai-Suo gives the sharp transition |",
        f"| Sec. 1 | LCST | 305.15 K | {g[P]['T_transition']:.1f} K (steepest) | {g[C]['T_transition']:.1f} K (jump) | Cai-Suo jumps between its three roots |",
        f"| Sec. 3.1, Fig. 3d | P-V has a maximum P_c; larger neck: lower P_c at larger V | qualitative | p_max = {curve.p_max:.10f} at v = {curve.v_at_max:.10f}; P_c ~ 1/R, V_c ~ R^3 | same | exact by scaling |",
        f"| Sec. 3.1, Fig. 4 | delamination at G = G0 = 0.05 Pa m; frozen shape after onset | qualitative | g0 = 0.0091 at rho0, 320 K, E = 3 rho R T: onset v = {delamination.onset_volume(curve, 0.0091):.3f}, p = {float(curve.pressure(delamination.onset_volume(curve, 0.0091))):.3f} (far below p_max) | same | frozen V/R^3 after onset, P ~ V^(-1/3) (tested); the calibrated defaults do not delaminate |",
        f"| Fig. 5a (model) | single blister at rho0, 310 K: V*, inflated | 0.07, no | {single[P][0][0]:.3f}, {'yes' if single[P][1][0] else 'no'} | {single[C][0][0]:.3f}, {'yes' if single[C][1][0] else 'no'} | the paper's model result, not an experiment; V_g from the specimen ({model.gel_volume_m3 * 1e9:.2f} mm^3 per site) |",
        f"| Fig. 5a (model) | single blister at rho0, 320 K: V*, inflated | 0.93, yes | {single[P][0][1]:.3f}, {'yes' if single[P][1][1] else 'no'} | {single[C][0][1]:.3f}, {'yes' if single[C][1][1] else 'no'} | |",
        "", "## The experiments' statements (Sec. 2.1)", "",
        f"Twelve conditions: none at 2.23 rho0 (\"fully hindered\"), blisters at the other nine "
        f"(at 310 K read strictly: only 2.23 rho0 is said to have none). Counted as met by the single "
        f"blister (gamma), by the lattice's quasi-static criterion (gamma_L, {lattice.sites} x "
        f"{lattice.sites} sites), and by the integrated lattice (Fig. 9a's run below: met where "
        f"every replicate agrees at the read point).", "",
        "| | tool, paper chi | tool, Cai-Suo chi |", "|---|---|---|",
        f"| met by one blister (gamma), of {len(statements)} | {met[P, 'gamma']} | {met[C, 'gamma']} |",
        f"| met by the lattice criterion (gamma_L), of {len(statements)} | {met[P, 'lattice']} | {met[C, 'lattice']} |",
        f"| met by the integrated lattice, of {len(statements)} | {_met_by_runs(runs['fig9'][1], statements)} | {_met_by_runs(runs['fig9cs'][1], statements)} |",
        f"| lattice boundary rho_c at 310 / 320 / 330 K (rho0) | {_fmt(bnd[P, 'lattice'])} | {_fmt(bnd[C, 'lattice'])} |",
        f"| one blister's boundary at 310 / 320 / 330 K (rho0) | {_fmt(bnd[P, 'gamma'])} | {_fmt(bnd[C, 'gamma'])} |",
        f"| T0 of eq. 6, rho_c ~ (T - T0) [K] | {T0[P]:.1f} | {T0[C]:.1f} |",
        f"| the temperature where chi = 1/2 (phi -> 0) [K] | {(0.5 - gel.CHI_MODELS[P].a0) / gel.CHI_MODELS[P].b0:.1f} | {(0.5 - gel.CHI_MODELS[C].a0) / gel.CHI_MODELS[C].b0:.1f} |",
        f"| rho_c(330 K)/rho_c(310 K) = (330 - T0)/(310 - T0) | {(330 - T0[P]) / (310 - T0[P]):.2f} | {(330 - T0[C]) / (310 - T0[C]):.2f} |",
        f"| needed by the statements: below 2.23/1.58 | {ratio_needed:.2f} | {ratio_needed:.2f} |",
        f"| best compromise by the lattice criterion: skin.modulus_factor, worst margin | {compromise[P][0]:.1f}, {compromise[P][1]:.3f} | {compromise[C][0]:.1f}, {compromise[C][1]:.3f} |",
        f"| ... statements it misses | {', '.join(compromise[P][2]) or 'none'} | {', '.join(compromise[C][2]) or 'none'} |",
        f"| `blister calibrate` on the statements (ensembles): skin.modulus_factor | {fits['constant', P].fit['skin.modulus_factor']:.1f} | {fits['constant', C].fit['skin.modulus_factor']:.1f} |",
        f"| ... worst margin, statements missed | {fits['constant', P].worst_margin:.3f}, {_missed(fits['constant', P])} | {fits['constant', C].worst_margin:.3f}, {_missed(fits['constant', C])} |",
        f"| ... 95 % intervals (profile likelihood, widened by the seeds' spread) | {_intervals(fits['constant', P])} | {_intervals(fits['constant', C])} |",
        "",
        "No parameter of the skin meets every statement: the boundary of eq. 6, rho_c = (beta1 + "
        "beta2 T)/(1 - beta0), grows as (T - T0) with T0 = -beta1/beta2 fixed by the gel alone "
        "(for the paper's chi, near the temperature where chi = 1/2), so blisters at 1.58 rho0 and "
        "310 K with none at 2.23 rho0 and 330 K would need the ratio above to be below "
        f"{ratio_needed:.2f}. The calibration's reports: `runs/paper/calibrate-*/report.md`.",
        *_laws_section(curve, lattice, statements, bounds, runs, fits, quick),
        "", "## The lattice (Sec. 4, Fig. 8), under the paper's convention", "",
        f"{lat8.sites} x {lat8.sites} sites on a 5 cm square (l = {lat8.spacing_m * 1e3:.2f} mm), each "
        f"fed by the specimen's gel under it (V_g = {spec8.model.gel_volume_m3 * 1e9:.2f} mm^3); "
        f"{spec8.replicates} seeded replicates per alpha, {spec9.replicates} per rho-T case.", "",
        "| paper | quantity | quoted | tool | note |", "|---|---|---|---|---|",
        (f"| Fig. 8d (model) | n = S alpha before saturation | S = 0.13 /mm^2 | S = {fit8.S_per_mm2:.3f} /mm^2 over alpha {fit8.alpha_min:g}-{fit8.alpha_max:g} ({fit8.cases} cases with at most 80 % of sites inflated), R^2 = {fit8.R2:.3f}, chi^2/dof = {fit8.line_chi2_per_dof:.3g} | read when the gel's water is in (V* = 1 of the injection); read at half of it S = {half.S_per_mm2:.3f} /mm^2 |"
         if fit8 and half else "| Fig. 8d (model) | n = S alpha | 0.13 /mm^2 | too few cases | |"),
        (f"| Fig. 8d (model) | ... S over a narrower range | | " + "; ".join(
            f"alpha <= {top:g}: {f.S_per_mm2:.3f} /mm^2" for top, f in ranges8.items() if f) + " | n(alpha) is not a line, so S depends on the range fitted |"
         if fit8 else None),
        (f"| Fig. 8d (model) | n ~ alpha^p over the same cases | p = 1 (a line) | p = {fit8.exponent:.3f} +- {fit8.exponent_se:.3f}, chi^2/dof = {fit8.power_chi2_per_dof:.3g} (the line's: {fit8.line_chi2_per_dof:.3g}) | weighted by the seeds' standard errors |"
         if fit8 and np.isfinite(fit8.exponent) else None),
        (f"| Sec. 4 (model) | every site inflates at alpha = 3 | yes | {frac3[0] * 100:.0f} % of sites | |" if frac3 else None),
        f"| Sec. 4 (model) | mean blister volume ~ 1/alpha | slope -1 | slope {vslope:.2f} (alpha <= 1) | |",
        f"| Sec. 4 (model) | l / l_c that fits the experiments | 0.79 | {spec9.l_over_lc:g} (calibrated to the experiments' trends; eq. 9's l/V_c^(1/3): {pred['k_geometric']:.2f} on the default lattice) | |",
        "", "## Fig. 9a: blister density at the twelve conditions [1/mm^2]", "",
        f"On the default lattice ({lat9.sites} x {lat9.sites} patch at the default spacing, l = "
        f"{lat9.spacing_m * 1e3:.2f} mm, V_g = {spec9.model.gel_volume_m3 * 1e9:.2f} mm^3, "
        f"{spec9.replicates} seeded replicates): the lattice (paper chi) read when the gel stalls "
        f"(influx below {spec9.read.stall_fraction:g} of its peak, after any plateau) and at its "
        f"end state (integrated on until the count settles, or to {spec9.read.settle_max_tau:g} tau: "
        f"a neo-Hookean count never settles and drains to about one blister a patch), mean +- seed "
        f"standard deviation; eq. 11 from "
        f"this model's own beta0, beta1, beta2 = {pred['coef'][0]:.4f}, {pred['coef'][1]:.1f} mol/m^3, "
        f"{pred['coef'][2]:.3f} mol/(m^3 K) (T0 = {pred['T0']:.1f} K) and S = {pred['S']:.3f} /mm^2 "
        f"of the same alpha sweep on this lattice, l/l_c = {pred['k']:g} (negative: 0, capped at "
        f"every site, {pred['cap']:.3f} /mm^2); the Cai-Suo lattice at the read point; the lattice "
        "under the collapse modulus law (its own calibration) at the read point; and what "
        "the experiment says.", "",
        "| rho/rho0 | T [K] | experiment | lattice, read point | lattice, end state | eq. 11 | lattice, Cai-Suo | lattice, collapse law |",
        "|---:|---:|---|---:|---:|---:|---:|---:|"]
    for r in RHOS:
        for t in TEMPS:
            row, cs, co = n9[P].get((r, t)), n9[C].get((r, t)), n9_collapse.get((r, t))
            if row is None:
                continue
            seen = "none" if r == 2.23 else "blisters"
            lines.append(f"| {r:g} | {t:g} | {seen} | {row['density_mean_per_mm2']:.3f} +- "
                         f"{row['density_std_per_mm2']:.3f} | {row['density_late_mean_per_mm2']:.3f} +- "
                         f"{row['density_late_std_per_mm2']:.3f} | {pred['at'][r, t]:.3f} | "
                         f"{cs['density_mean_per_mm2'] if cs else float('nan'):.3f} | "
                         + (f"{co['density_mean_per_mm2']:.3f} +- {co['density_std_per_mm2']:.3f} |" if co else "- |"))
    lines += ["", "Reproduced: the balloon instability and its scaling; delamination with a frozen "
              "shape; inflation favoured by T and hindered by rho (one blister and the lattice); the "
              "two interaction regimes of Fig. 7; n rising with alpha and saturating with every site "
              "inflated; mean volume falling with alpha. Not reproduced: the quoted chi values and "
              "V* at 300 K (inconsistent with the quoted chi0, chi1); every experimental statement "
              "at once (above); where eq. 11 and the lattice differ, the lattice is the model's "
              "answer and eq. 11 its scaling estimate.", ""]
    lines += list(skins) + ([""] if skins else [])
    return "\n".join(line for line in lines if line is not None)


def _laws_section(curve, lattice, statements, bounds, runs, fits, quick=False):
    """The paper's constant modulus law beside the collapse law, on the same statements
    (``quick``: without the scan over the collapse exponent)."""
    laws = ("constant", "collapse")
    rows = {}
    for law in laws:
        spec = runs["fig9" if law == "constant" else "fig9collapse"][0]
        model = spec.model
        best, margins, _ = quasistatic.best_compromise(model, curve, lattice, statements, bounds)
        coef = single_blister.fit_eq5(*_beta_grid(model, curve))[0]
        fit = fits[law, "paper"]
        trends = fit.trend_checks()
        rows[law] = {
            "criterion": int(np.sum(quasistatic.margins(model, curve, lattice, statements) > 0)),
            "compromise": f"{best.skin.modulus_factor:.1f}, {margins.min():+.3f}",
            "runs": _met_by_runs(runs["fig9" if law == "constant" else "fig9collapse"][1], statements),
            "fit": fit, "T0": scaling.boundary_T0(coef),
            "trends": f"{sum(t.met for t in trends)} of {len(trends)}",
            "met": f"{sum(fit.met)} of {len(fit.met)}", "chi2": fit.objective,
            "defaults": f"{model.skin.modulus_factor:g}, {spec.l_over_lc:g}"}
    c, k = rows["constant"], rows["collapse"]
    delta = c["chi2"] - k["chi2"]
    # which exponents of the collapse law can meet the statements (the criterion's best factor)
    collapse_model = runs["fig9collapse"][0].model
    exponents = ["not computed (--quick)"] if quick else []
    for nu, label in () if quick else ((1.0 / 3.0, "1/3 (affine)"), (2.0, "2"), (2.25, "9/4"), (2.5, "5/2"), (3.0, "3")):
        _, m, _ = quasistatic.best_compromise(collapse_model.with_values({"skin.collapse_exponent": nu}),
                                              curve, lattice, statements, bounds)
        exponents.append(f"{label}: {int(np.sum(m > 0))} ({m.min():+.3f})")
    spec9 = runs["fig9collapse"][0]
    coverage = np.pi * spec9.model.skin.R0_m ** 2 / spec9.lattice.spacing_m ** 2
    cap = spec9.full_density_per_mm2
    fractions = [r["density_mean_per_mm2"] / cap for r in ensemble_store.read_summary(runs["fig9collapse"][1])
                 if r["density_mean_per_mm2"] > 0]
    n = len(statements)
    lines = [
        "", "## The two modulus laws on the same statements", "",
        "The paper's skin has E = m 3 rho R T (`skin.modulus_law: constant`); the collapse law "
        "stiffens it as its gel collapses, E = m 3 rho R T (phi_eq(T)/phi_eq(310 K))^(9/4) "
        "(`collapse`, docs/model.md). Each law with its own calibration (paper chi, the same "
        "observations, base and search); Fig. 9a's twelve cases run with each law's defaults.", "",
        "| | constant (the paper's) | collapse |", "|---|---|---|",
        f"| defaults: skin.modulus_factor, site.l_over_lc | {c['defaults']} | {k['defaults']} |",
        f"| statements met by the lattice criterion (gamma_L) at the defaults, of {n} | {c['criterion']} | {k['criterion']} |",
        f"| best compromise by the criterion: skin.modulus_factor, worst margin | {c['compromise']} | {k['compromise']} |",
        f"| statements met by the integrated lattice at the defaults (every replicate), of {n} | {c['runs']} | {k['runs']} |",
        f"| T0 of eq. 6 from the model's own beta fit [K] | {c['T0']:.1f} | {k['T0']:.1f} |",
        f"| `blister calibrate`: observations met | {c['met']} | {k['met']} |",
        f"| ... trends met | {c['trends']} | {k['trends']} |",
        f"| ... best skin.modulus_factor, site.l_over_lc | {_best(c['fit'])} | {_best(k['fit'])} |",
        f"| ... 95 % intervals | {_intervals(c['fit'])} | {_intervals(k['fit'])} |",
        f"| ... minimum chi^2 | {c['chi2']:.4g} | {k['chi2']:.4g} |",
        f"| the collapse exponent nu: statements met by the criterion at its best factor, of {n} (worst margin) | | {'; '.join(exponents)} |",
        f"| defect coverage pi R0^2/l^2; densities that blister, as a fraction of the cap 1/l^2 = {cap:.3f} /mm^2 | {coverage:.2f} | {coverage:.2f}; {min(fractions):.2f} - {max(fractions):.2f} |", "",
        f"Comparison: the collapse law's exponent counts as a parameter. The two keys fitted "
        f"are the same, but nu = 9/4 was kept from a scan of five exponents (the row above: "
        f"three of them miss a statement), so the collapse law has 3 parameters to the constant "
        f"law's 2. Delta chi^2 = chi^2(constant) - chi^2(collapse) = {delta:.3g}; Akaike's "
        f"criterion, 2 per parameter, gives Delta AIC = {delta - 2.0:.3g} in favour of "
        f"{'collapse' if delta - 2.0 > 0 else 'constant'}. The yes/no terms are a convention "
        "(a term of 1 at the criterion's boundary), so read it as a ranking, not a p-value. "
        "Both laws here are the neo-Hookean skin's, calibrated to moduli above a polymer "
        "skin's range (the next section); the default is the physical skin of that section, "
        "and `blister paper` reproduces the paper's figures with the constant law."]
    return lines


def _best(fit):
    return ", ".join(f"{v:.4g}" for v in fit.fit.values())


def _intervals(fit):
    """The 95 % interval of every fitted key, with whether the data constrain it."""
    if not fit.intervals:
        return "not computed (--quick)"
    out = []
    for key, ivs in fit.intervals.items():
        iv = ivs["95"]
        out.append(f"{key.split('.')[-1]} {'<' if iv.open_low else ''}{iv.low:.3g} - {iv.high:.3g}"
                   f"{'>' if iv.open_high else ''} (constrained: {fit.constrained[key]})")
    return "; ".join(out)


def _beta_grid(model, curve):
    rho = np.linspace(0.4, 2.4, 21) * RHO0
    T = np.linspace(305.0, 335.0, 13)
    R, TT = np.meshgrid(rho, T, indexing="ij")
    return R, TT, single_blister.beta(model, curve, R, TT)[0]


def _met_by_runs(folder, statements):
    """Statements met by an ensemble run: every replicate agrees at the read point."""
    counts = {(c.rho_rel, c.T_K): [int(rep.inflated.sum()) for rep in c.replicates]
              for c in ensemble_store.read_results(folder).cases if c.kind == "rho-T"}
    met = 0
    for r, t, want in statements:
        got = counts.get((r, t))
        if got is not None:
            met += all((n > 0) == want for n in got)
    return met


def _missed(fit):
    out = [f"{o['rho_rel']:g} rho0 {o['T_K']:g} K" for o, ok in zip(fit.observations, fit.met) if not ok]
    return ", ".join(out) or "none"
