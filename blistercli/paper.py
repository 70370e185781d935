"""`blister paper`: every figure of the paper, and the side-by-side table of quoted numbers.

The configs are shipped in the package (``blistercli/configs/paper``, one per
figure). Ensembles and the phase diagram are cached by their own mechanisms
(parts, input hash); a figure is redrawn only when its inputs changed
(figures/.stamps.json), so a second run with nothing changed returns in seconds.
"""
import json
import logging
from pathlib import Path

import numpy as np

from . import parameters, phasediagram, plots
from .constants import RHO0
from .ensemble import results
from .ensemble.config import resolve_config
from .ensemble.runner import run_ensemble
from .io import hdf5
from .io.atomic import write_text_atomic
from .io.resources import shipped
from .io.schema import load_yaml
from .physics import delamination, gel, master
from .physics import calibration, single_blister

log = logging.getLogger("blistercli")


def _load(name):
    return load_yaml(shipped(f"paper/{name}.yaml"), f"configs/paper/{name}.yaml")


class _Figures:
    """Redraw a figure only when the hash of its inputs changed."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.stamp_file = self.folder / ".stamps.json"
        try:
            self.stamps = json.loads(self.stamp_file.read_text())
        except (OSError, ValueError):
            self.stamps = {}
        self.paths = []

    def draw(self, names, inputs, fn):
        key = hdf5.config_hash(inputs)
        targets = [self.folder / n for n in names]
        if all(self.stamps.get(t.name) == key and t.exists() for t in targets):
            self.paths += targets
            return
        fn()
        for t in targets:
            self.stamps[t.name] = key
        self.paths += targets
        write_text_atomic(self.stamp_file, json.dumps(self.stamps, indent=1))


def _mtime(path):
    return Path(path).stat().st_mtime_ns


def make_paper(out="runs/paper", quick=False):
    out = Path(out)
    figs = _Figures(out / "figures")
    curve = master.load_or_build()
    from . import __version__
    stamp = {"version": __version__}

    c2 = _load("fig2b")
    for chi in ("paper", "cai-suo"):
        figs.draw([f"fig2b-{chi}.png"], dict(c2, chi=chi, **stamp), lambda chi=chi: plots.gel_figure(
            figs.folder / f"fig2b-{chi}.png", chi_model=chi, prefactor="paper", T_ref=c2["T_ref_K"],
            rho=c2["rho_rel"] * RHO0, temperatures=c2["temperatures_K"]))
    c3 = _load("fig3d")
    figs.draw(["fig3d.png"], dict(c3, **stamp), lambda: plots.pv_neck_figure(
        figs.folder / "fig3d.png", curve, c3["neck_ratios"]))
    c4 = _load("fig4")
    figs.draw(["fig4.png"], dict(c4, **stamp), lambda: plots.delamination_figure(
        figs.folder / "fig4.png", curve, c4["g0"]))
    c7 = _load("fig7")
    figs.draw(["fig7.png"], dict(c7, **stamp), lambda: plots.two_blister_figure(
        figs.folder / "fig7.png", curve, c7["radii"], c7["alpha"]))

    c6 = _load("fig6")
    if quick:
        c6 = dict(c6, grid=dict(c6.get("grid", {}), rho_points=20, T_points=16))
    pd_cfg = phasediagram.resolve(c6)
    pd_path = out / "phase-diagram.h5"
    phasediagram.run(pd_cfg, pd_path)
    model = parameters.blister_model(pd_cfg)

    def draw_phase():
        plots.phase_figures(pd_path)
        for name in ("fig5a", "fig6a", "fig6bc"):
            (out / f"phase-diagram-{name}.png").replace(figs.folder / f"{name}.png")
    figs.draw(["fig5a.png", "fig6a.png", "fig6bc.png"], dict(pd_cfg, h5=_mtime(pd_path), **stamp), draw_phase)

    runs = {}
    for name in ("fig8", "fig9"):
        raw = _load(name)
        if quick:
            raw = dict(raw, replicates=2, lattice=dict(raw.get("lattice", {}), sites=8))
        cfg = resolve_config(raw)
        folder = out / cfg["name"]
        run_ensemble(cfg, folder)
        runs[name] = (cfg, folder)
    # the same rho-T cases with the Cai-Suo chi model, for the comparison table
    cfg9, _ = runs["fig9"]
    cfg9cs = resolve_config(dict(cfg9, name="paper-fig9-cai-suo", gel=dict(cfg9["gel"], chi_model="cai-suo")))
    run_ensemble(cfg9cs, out / cfg9cs["name"])
    runs["fig9cs"] = (cfg9cs, out / cfg9cs["name"])

    f8 = runs["fig8"][1]
    figs.draw(["fig8c.png", "fig8d.png"], {"h5": _mtime(f8 / "results.h5"), **stamp}, lambda: [
        p.replace(figs.folder / p.name.replace("ensemble-", "")) for p in
        plots.ensemble_figures(f8, figs.folder / "ensemble")])
    f9 = runs["fig9"][1]
    figs.draw(["fig9a.png", "fig9b.png"], {"h5": _mtime(f9 / "results.h5"), **stamp}, lambda: [
        p.replace(figs.folder / p.name.replace("ensemble-", "")) for p in
        plots.ensemble_figures(f9, figs.folder / "ensemble", surface_cases=_surface_cases(runs["fig9"][0]))])

    doc = comparison(curve, model, parameters.lattice(pd_cfg["lattice"]), runs)
    write_text_atomic(out / "paper-comparison.md", doc)
    return figs.paths + [out / "paper-comparison.md"]


def _surface_cases(cfg):
    """Cases A-F of Fig. 9b: rho rising at 330 K (A-C), then T falling at 1.58 rho0 (C-E), F: 2.23 at 320 K."""
    want = [(0.54, 330), (1.0, 330), (1.58, 330), (1.58, 320), (1.58, 310), (2.23, 320)]
    labels = []
    for r, T in want:
        for i, c in enumerate(cfg["cases"]):
            if abs(c["rho_rel"] - r) < 1e-9 and abs(c["T_K"] - T) < 1e-9:
                labels.append(f"rhoT_{i:03d}")
    return labels


# ---------------------------------------------------------------------------- the table

def _gel_numbers(chi_model, prefactor="paper", T_ref=293.0):
    m = gel.chi_model(chi_model)
    c = gel.ELASTIC_PREFACTORS[prefactor]
    J_s = gel.swelling_equilibrium(T_ref, RHO0, m, c)
    J = {T: gel.swelling_equilibrium(T, RHO0, m, c) for T in (300.0, 310.0, 330.0)}
    Ts = np.arange(295.0, 320.0, 0.05)
    vs = np.array([1 - gel.swelling_equilibrium(T, RHO0, m, c) / J_s for T in Ts])
    return {"chi300": m.chi(300.0, 1 / J[300.0]), "chi310": m.chi(310.0, 1 / J[310.0]),
            "V300": 1 - J[300.0] / J_s, "V310": 1 - J[310.0] / J_s, "V330": 1 - J[330.0] / J_s,
            "ratio": J[300.0] / J[310.0], "T_transition": float(Ts[np.argmax(np.diff(vs))] + 0.025)}


def comparison(curve, model, lattice, runs):
    g = {m: _gel_numbers(m) for m in ("paper", "cai-suo")}
    single, models = {}, {}
    for m in ("paper", "cai-suo"):
        p = models[m] = model.with_values({"gel.chi": gel.CHI_MODELS[m]})
        v, inf = single_blister.reached_equilibrium(p, curve, np.array([RHO0, RHO0]), np.array([310.0, 320.0]))
        single_m = calibration.margins(p, curve, lattice, criterion="gamma")
        lattice_m = calibration.margins(p, curve, lattice, criterion="lattice")
        single[m] = (v, inf, int(np.sum(single_m > 0)), single_m.size, int(np.sum(lattice_m > 0)))
    bnd = {(m, c): single_blister.boundary(models[m], curve, [310.0, 320.0, 330.0], criterion=c,
                                           lattice=lattice) / RHO0
           for m in ("paper", "cai-suo") for c in ("gamma", "lattice")}
    rows8 = results.read_summary(runs["fig8"][1])
    fit8 = results.alpha_fit(rows8)
    a = np.array([r["alpha"] for r in rows8])
    vol = np.array([np.nan if r["mean_volume_mm3"] is None else r["mean_volume_mm3"] for r in rows8])
    frac3 = [r["inflated_fraction"] for r in rows8 if abs(r["alpha"] - 3.0) < 1e-9]
    lin = a <= 1.0
    vslope = np.polyfit(np.log(a[lin]), np.log(vol[lin]), 1)[0] if lin.sum() > 1 else np.nan

    def n_table(key):
        rows = results.read_summary(runs[key][1])
        return {(r["rho_rel"], r["T_K"]): r["density_mean_per_mm2"] for r in rows}
    n9 = {"paper": n_table("fig9"), "cai-suo": n_table("fig9cs")}
    cfg9 = runs["fig9"][0]
    V_c = float(single_blister.critical_point(model, curve, RHO0, 320.0)[0])
    l_over_lc = cfg9["lattice"]["spacing_m"] / np.cbrt(V_c)

    def trend(n, T):
        vals = [n.get((r, T), np.nan) for r in (0.54, 1.0, 1.58, 2.23)]
        return " / ".join(f"{x:.2f}" for x in vals)

    def yes(b):
        return "yes" if b else "no"

    def fmt(xs):
        return " / ".join(f"{x:.2f}" for x in xs)
    P, C = "paper", "cai-suo"
    n223 = [n9[P].get((2.23, T), np.nan) for T in (310.0, 320.0, 330.0)]
    none_at_223 = all(x == 0.0 for x in n223)
    lines = [
        "# The paper's quoted numbers against blistercli", "",
        "Written by `blister paper` (`make paper`). Defaults: the calibration of docs/model.md "
        "(on the lattice's criterion); T_ref = 293 K, eq. 1 as printed (E = 3 rho R T), one "
        "as-prepared J_s for every rho. Columns: the "
        "paper's first-order chi (`paper`, the calibrated default) and Cai & Suo's chi(T, phi) "
        "(`cai-suo`, everything else unchanged). Lattice numbers are seeded ensemble means "
        f"({cfg9['replicates']} replicates, {cfg9['lattice']['sites']} x {cfg9['lattice']['sites']} sites).", "",
        "| paper | quantity | quoted | tool, paper chi | tool, Cai-Suo chi | note |",
        "|---|---|---|---|---|---|",
        f"| Sec. 2.1 | chi at 300 K | 0.51 | {g[P]['chi300']:.3f} | {g[C]['chi300']:.3f} | chi0 + chi1 T gives 0.571: the quoted value does not follow from the quoted chi0, chi1 (docs/model.md); Cai-Suo's is at the equilibrium phi |",
        f"| Sec. 2.1 | chi at 310 K | 0.92 | {g[P]['chi310']:.3f} | {g[C]['chi310']:.3f} | as above |",
        f"| Fig. 2 | V* at 300 K | 0.06 | {g[P]['V300']:.3f} | {g[C]['V300']:.3f} | neither model keeps the gel swollen at 300 K when J_s is at 293 K; Cai-Suo is closer |",
        f"| Fig. 2 | V* at 310 K | 0.93 | {g[P]['V310']:.3f} | {g[C]['V310']:.3f} | both near; Cai-Suo has already collapsed |",
        f"| Fig. 2 | V* above the transition (330 K) | 0.98 | {g[P]['V330']:.3f} | {g[C]['V330']:.3f} | Cai-Suo settles near 0.98, as quoted |",
        f"| Sec. 2.1 | volume drop 300 K -> 310 K | > 10-fold | {g[P]['ratio']:.1f}-fold | {g[C]['ratio']:.1f}-fold | only Cai-Suo gives the sharp transition |",
        f"| Sec. 1 | LCST | 305.15 K | {g[P]['T_transition']:.1f} K (steepest) | {g[C]['T_transition']:.1f} K (jump) | Cai-Suo jumps between its three roots |",
        f"| Sec. 3.1, Fig. 3d | P-V has a maximum P_c; larger neck: lower P_c at larger V | qualitative | p_max = {curve.p_max:.6f} at v = {curve.v_at_max:.6f}; P_c ~ 1/R, V_c ~ R^3 | same | exact by scaling (docs/model.md) |",
        f"| Sec. 3.1, Fig. 4 | delamination at G = G0 = 0.05 Pa m; frozen shape after onset | qualitative | g0 = 0.0091 at rho0, 320 K, E = 3 rho R T; onset v = {delamination.onset_volume(curve, 0.0091):.3f}, p = 0.078 (far below p_max) | same | frozen V/R^3 after onset, P ~ V^(-1/3) (tested); the calibrated defaults do not delaminate |",
        f"| Fig. 5a | single blister V* at 310 K (uninflated) | 0.07, no | {single[P][0][0]:.3f}, {yes(single[P][1][0])} | {single[C][0][0]:.3f}, {yes(single[C][1][0])} | the calibration is for the paper chi; Cai-Suo with the same skin does not meet it |",
        f"| Fig. 5a | single blister V* at 320 K (inflated) | 0.93, yes | {single[P][0][1]:.3f}, {yes(single[P][1][1])} | {single[C][0][1]:.3f}, {yes(single[C][1][1])} | |",
        f"| Sec. 2.1, Sec. 3.3 | observations met by the single blister, gamma (of {single[P][3]}) | {single[P][3]} | {single[P][2]} | {single[C][2]} | none at 2.23 rho0; some at 0.54, 1.0 rho0 at 320/330 K and 1.58 rho0 at 330 K; rho0 flat at 310 K |",
        f"| Sec. 2.1, Sec. 3.3 | observations met by the lattice's largest defect, gamma_L (of {single[P][3]}) | {single[P][3]} | {single[P][4]} | {single[C][4]} | the calibration target (docs/model.md); blisters at 1.58 rho0, 320 K are not met by any parameter set |",
        f"| Fig. 6a | boundary rho_c at 310 / 320 / 330 K (rho0), one blister | not quoted | {fmt(bnd[P, 'gamma'])} | {fmt(bnd[C, 'gamma'])} | nan: no crossing in [0.05, 20] rho0 |",
        f"| Fig. 6a, Sec. 4 | boundary rho_c at 310 / 320 / 330 K (rho0), lattice's median largest defect | not quoted | {fmt(bnd[P, 'lattice'])} | {fmt(bnd[C, 'lattice'])} | 'the critical crosslink density can be found from the phase diagram' |",
        f"| Fig. 8d | n = S alpha before saturation | S = 0.13 /mm^2 | S = {fit8[0]:.3f} /mm^2, R^2 = {fit8[1]:.3f} | (alpha cases do not involve the gel) | density depends on the spacing convention (docs/model.md): 20 x 500 um sites give at most 4 /mm^2 |" if fit8 else "| Fig. 8d | n = S alpha | 0.13 /mm^2 | too few cases | | |",
        f"| Sec. 4 | every site inflates at alpha = 3 | yes | {frac3[0] * 100:.0f} % of sites | | |" if frac3 else "",
        f"| Sec. 4 | mean blister volume ~ 1/alpha | slope -1 | slope {vslope:.2f} (alpha <= 1) | | |",
        f"| Fig. 9a | n at 310 K, rho = 0.54 / 1.0 / 1.58 / 2.23 rho0 [/mm^2] | rises with T, falls with rho | {trend(n9[P], 310.0)} | {trend(n9[C], 310.0)} | |",
        f"| Fig. 9a | n at 320 K [/mm^2] | | {trend(n9[P], 320.0)} | {trend(n9[C], 320.0)} | |",
        f"| Fig. 9a | n at 330 K [/mm^2] | | {trend(n9[P], 330.0)} | {trend(n9[C], 330.0)} | |",
        f"| Sec. 2.1 | no blisters at 2.23 rho0 | n = 0 at 310-330 K | {n9[P].get((2.23, 310.0), np.nan):.2f} / {n9[P].get((2.23, 320.0), np.nan):.2f} / {n9[P].get((2.23, 330.0), np.nan):.2f} | {n9[C].get((2.23, 310.0), np.nan):.2f} / {n9[C].get((2.23, 320.0), np.nan):.2f} / {n9[C].get((2.23, 330.0), np.nan):.2f} | {'reproduced' if none_at_223 else 'not reproduced'} with the paper chi |",
        f"| Sec. 4 | l / l_c that fits the experiments | 0.79 | {l_over_lc:.2f} (l = 500 um, l_c = V_c^(1/3)) | | R0 = 1 mm gives l_c = 1.4 mm |",
        "", "Statements reproduced: the balloon instability and its scaling; delamination with a "
        "frozen shape; inflation favoured by T and hindered by rho (single blister and lattice); "
        "the two interaction regimes of Fig. 7; n rising with alpha and saturating with every "
        "site inflated; mean volume falling with alpha. Not reproduced: the quoted chi values "
        "and V* at 300 K (inconsistent with the quoted chi0, chi1); S = 0.13 /mm^2 (depends "
        "on the domain convention); blisters at 1.58 rho0 and 320 K; the gradual fall of n "
        "with rho (the lattice's n jumps from 0 to most sites across the boundary)"
        + ("" if none_at_223 else "; n = 0 at 2.23 rho0 in the lattice") + ".", ""]
    return "\n".join(l for l in lines if l is not None)
