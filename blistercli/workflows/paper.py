"""`blister paper`: every figure of the paper, and the side-by-side table of quoted numbers.

The configs are shipped in the package (``blistercli/configs/paper``, one per
figure; ``configs/observations`` for the statements). Ensembles, the phase diagram
and the calibrations are cached by their own mechanisms (parts, input hash,
evaluations); a figure is redrawn only when its inputs changed
(figures/.stamps.json), so a second run with nothing changed returns in seconds.
The experiments' statements (Sec. 2.1) and the paper's model results (Figs. 5-9)
are kept apart in the table, whose numbers are workflows.paper_numbers' and whose text
is reports.paper's.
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
from blistercli.physics import scaling, single_blister
from blistercli.store import curves
from blistercli.store import ensemble as ensemble_store
from blistercli.store.atomic import write_text_atomic
from blistercli.reports.paper import comparison
from blistercli.store.stamps import config_hash
from blistercli.workflows import combinations, phasediagram
from blistercli.workflows.calibrate import calibrate
from blistercli.workflows.ensemble.runner import run_ensemble
from blistercli.workflows.ensemble.summary import alpha_fit, describe_run
from blistercli.workflows.paper_numbers import RHOS, TEMPS, paper_numbers

log = logging.getLogger("blistercli")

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
