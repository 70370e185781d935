"""paper-comparison.md: the paper's quoted numbers beside the tool's, rendered from
``blister paper``'s :class:`~blistercli.workflows.paper.PaperNumbers` alone (every number
is computed before a line is written)."""
import math

from blistercli.physics.ranges import SKIN_MODULUS
from blistercli.reports.calibration import interval_text

PAPER, CAI_SUO = "paper", "cai-suo"


def _fmt(xs, spec=".2f"):
    return " / ".join(format(x, spec) for x in xs)


def _yes(flag):
    return "yes" if flag else "no"


def _best(fit):
    return ", ".join(f"{v:.4g}" for v in fit.fit.values())


def _intervals(fit):
    """The 95 % interval of every fitted key, with whether the data constrain it."""
    if not fit.intervals:
        return "not computed (--quick)"
    out = []
    for key, ivs in fit.intervals.items():
        out.append(f"{key.split('.')[-1]} {interval_text(ivs['95'], digits=3)} (constrained: {fit.constrained[key]})")
    return "; ".join(out)


def _missed(fit):
    out = [f"{o['rho_rel']:g} rho0 {o['T_K']:g} K" for o, ok in zip(fit.observations, fit.met) if not ok]
    return ", ".join(out) or "none"


def comparison(numbers):
    """The whole of paper-comparison.md."""
    P, C = numbers.chi[PAPER], numbers.chi[CAI_SUO]
    gp, gc = P.gel, C.gel
    n = numbers.n_statements
    temps = " / ".join(f"{t:g}" for t in numbers.temperatures)
    lines = [
        "# The paper's quoted numbers against blistercli", "",
        "Written by `blister paper` (`make paper`)" + (" with --quick (small lattices, few seeds)" if numbers.quick else "")
        + ". The paper's model: its neo-Hookean skin with the calibration of docs/model.md (the tool's "
        "default skin is the last section's); T_ref = 293 K, eq. 1 as printed "
        "(E = 3 rho R T), one as-prepared J_s for every rho, no delamination. Columns: the paper's "
        "first-order chi (`paper`, the default) and Cai & Suo's chi(T, phi) (`cai-suo`, "
        "everything else unchanged). The experiments' statements (Sec. 2.1) are "
        "`configs/observations/paper-experiment.yaml`; the paper's model results are labelled as such.", "",
        "## Gel, skin and one blister", "",
        "| paper | quantity | quoted | tool, paper chi | tool, Cai-Suo chi | note |",
        "|---|---|---|---|---|---|",
        f"| Sec. 2.1 | chi at 300 K | 0.51 | {gp.chi_300K:.3f} | {gc.chi_300K:.3f} | chi0 + chi1 T gives 0.571: the quoted value does not follow from the quoted chi0, chi1; Cai-Suo's is at the equilibrium phi |",
        f"| Sec. 2.1 | chi at 310 K | 0.92 | {gp.chi_310K:.3f} | {gc.chi_310K:.3f} | as above |",
        f"| Fig. 2 | V* at 300 K | 0.06 | {gp.V_star_300K:.3f} | {gc.V_star_300K:.3f} | neither model keeps the gel swollen at 300 K when J_s is at 293 K; Cai-Suo is closer |",
        f"| Fig. 2 | V* at 310 K | 0.93 | {gp.V_star_310K:.3f} | {gc.V_star_310K:.3f} | both near; Cai-Suo has already collapsed |",
        f"| Fig. 2 | V* above the transition (330 K) | 0.98 | {gp.V_star_330K:.3f} | {gc.V_star_330K:.3f} | Cai-Suo settles near 0.98, as quoted |",
        f"| Sec. 2.1 | volume drop 300 K -> 310 K | > 10-fold | {gp.drop_300_to_310K:.1f}-fold | {gc.drop_300_to_310K:.1f}-fold | only Cai-Suo gives the sharp transition |",
        f"| Sec. 1 | LCST | 305.15 K | {gp.T_transition_K:.1f} K (steepest) | {gc.T_transition_K:.1f} K (jump) | Cai-Suo jumps between its three roots |",
        f"| Sec. 3.1, Fig. 3d | P-V has a maximum P_c; larger neck: lower P_c at larger V | qualitative | p_max = {numbers.p_max:.10f} at v = {numbers.v_at_max:.10f}; P_c ~ 1/R, V_c ~ R^3 | same | exact by scaling |",
        f"| Sec. 3.1, Fig. 4 | delamination at G = G0 = 0.05 Pa m; frozen shape after onset | qualitative | g0 = {numbers.onset_g0:g} at rho0, 320 K, E = 3 rho R T: onset v = {numbers.onset_v:.3f}, p = {numbers.onset_p:.3f} (far below p_max) | same | frozen V/R^3 after onset, P ~ V^(-1/3) (tested); the calibrated defaults do not delaminate |",
        f"| Fig. 5a (model) | single blister at rho0, 310 K: V*, inflated | 0.07, no | {P.single_V_star[0]:.3f}, {_yes(P.single_inflated[0])} | {C.single_V_star[0]:.3f}, {_yes(C.single_inflated[0])} | the paper's model result, not an experiment; V_g from the specimen ({numbers.gel_volume_m3 * 1e9:.2f} mm^3 per site) |",
        f"| Fig. 5a (model) | single blister at rho0, 320 K: V*, inflated | 0.93, yes | {P.single_V_star[1]:.3f}, {_yes(P.single_inflated[1])} | {C.single_V_star[1]:.3f}, {_yes(C.single_inflated[1])} | |",
        "", "## The experiments' statements (Sec. 2.1)", "",
        f"Twelve conditions: none at 2.23 rho0 (\"fully hindered\"), blisters at the other nine "
        f"(at 310 K read strictly: only 2.23 rho0 is said to have none). Counted as met by the single "
        f"blister (gamma), by the lattice's quasi-static criterion (gamma_L, {numbers.lattice_sites} x "
        f"{numbers.lattice_sites} sites), and by the integrated lattice (Fig. 9a's run below: met where "
        f"every replicate agrees at the read point).", "",
        "| | tool, paper chi | tool, Cai-Suo chi |", "|---|---|---|",
        f"| met by one blister (gamma), of {n} | {P.met_by_gamma} | {C.met_by_gamma} |",
        f"| met by the lattice criterion (gamma_L), of {n} | {P.met_by_lattice} | {C.met_by_lattice} |",
        f"| met by the integrated lattice, of {n} | {P.met_by_runs} | {C.met_by_runs} |",
        f"| lattice boundary rho_c at {temps} K (rho0) | {_fmt(P.boundary_lattice)} | {_fmt(C.boundary_lattice)} |",
        f"| one blister's boundary at {temps} K (rho0) | {_fmt(P.boundary_gamma)} | {_fmt(C.boundary_gamma)} |",
        f"| T0 of eq. 6, rho_c ~ (T - T0) [K] | {P.T0_K:.1f} | {C.T0_K:.1f} |",
        f"| the temperature where chi = 1/2 (phi -> 0) [K] | {P.chi_half_T_K:.1f} | {C.chi_half_T_K:.1f} |",
        f"| rho_c(330 K)/rho_c(310 K) = (330 - T0)/(310 - T0) | {(330 - P.T0_K) / (310 - P.T0_K):.2f} | {(330 - C.T0_K) / (310 - C.T0_K):.2f} |",
        f"| needed by the statements: below 2.23/1.58 | {numbers.ratio_needed:.2f} | {numbers.ratio_needed:.2f} |",
        f"| best compromise by the lattice criterion: skin.modulus_factor, worst margin | {P.compromise_factor:.1f}, {P.compromise_worst_margin:.3f} | {C.compromise_factor:.1f}, {C.compromise_worst_margin:.3f} |",
        f"| ... statements it misses | {', '.join(P.compromise_missed) or 'none'} | {', '.join(C.compromise_missed) or 'none'} |",
        f"| `blister calibrate` on the statements (ensembles): skin.modulus_factor | {P.fit.fit['skin.modulus_factor']:.1f} | {C.fit.fit['skin.modulus_factor']:.1f} |",
        f"| ... worst margin, statements missed | {P.fit.worst_margin:.3f}, {_missed(P.fit)} | {C.fit.worst_margin:.3f}, {_missed(C.fit)} |",
        f"| ... 95 % intervals (profile likelihood, widened by the seeds' spread) | {_intervals(P.fit)} | {_intervals(C.fit)} |",
        "",
        "No parameter of the skin meets every statement: the boundary of eq. 6, rho_c = (beta1 + "
        "beta2 T)/(1 - beta0), grows as (T - T0) with T0 = -beta1/beta2 fixed by the gel alone "
        "(for the paper's chi, near the temperature where chi = 1/2), so blisters at 1.58 rho0 and "
        "310 K with none at 2.23 rho0 and 330 K would need the ratio above to be below "
        f"{numbers.ratio_needed:.2f}. The calibration's reports: `runs/paper/calibrate-*/report.md`.",
        *laws_section(numbers),
        *alpha_section(numbers.alpha, numbers.fig9, numbers.eq11),
        *fig9_section(numbers.fig9, numbers.eq11),
        "", "Reproduced: the balloon instability and its scaling; delamination with a frozen "
        "shape; inflation favoured by T and hindered by rho (one blister and the lattice); the "
        "two interaction regimes of Fig. 7; n rising with alpha and saturating with every site "
        "inflated; mean volume falling with alpha. Not reproduced: the quoted chi values and "
        "V* at 300 K (inconsistent with the quoted chi0, chi1); every experimental statement "
        "at once (above); where eq. 11 and the lattice differ, the lattice is the model's "
        "answer and eq. 11 its scaling estimate.", ""]
    if numbers.skins is not None:
        lines += skins_section(numbers.skins) + [""]
    return "\n".join(line for line in lines if line is not None)


def laws_section(numbers):
    """The paper's constant modulus law beside the collapse law, on the same statements."""
    c, k = numbers.laws["constant"], numbers.laws["collapse"]
    n = numbers.n_statements
    delta = c.fit.objective - k.fit.objective
    exponents = ("; ".join(f"{label}: {met} ({worst:+.3f})" for label, met, worst in numbers.collapse_exponents)
                 if numbers.collapse_exponents else "not computed (--quick)")

    def trends(fit):
        checks = fit.trend_checks()
        return f"{sum(t.met for t in checks)} of {len(checks)}"
    lo, hi = numbers.blistering_fractions
    return [
        "", "## The two modulus laws on the same statements", "",
        "The paper's skin has E = m 3 rho R T (`skin.modulus_law: constant`); the collapse law "
        "stiffens it as its gel collapses, E = m 3 rho R T (phi_eq(T)/phi_eq(310 K))^(9/4) "
        "(`collapse`, docs/model.md). Each law with its own calibration (paper chi, the same "
        "observations, base and search); Fig. 9a's twelve cases run with each law's defaults.", "",
        "| | constant (the paper's) | collapse |", "|---|---|---|",
        f"| defaults: skin.modulus_factor, site.l_over_lc | {c.modulus_factor:g}, {c.l_over_lc:g} | {k.modulus_factor:g}, {k.l_over_lc:g} |",
        f"| statements met by the lattice criterion (gamma_L) at the defaults, of {n} | {c.met_by_criterion} | {k.met_by_criterion} |",
        f"| best compromise by the criterion: skin.modulus_factor, worst margin | {c.compromise_factor:.1f}, {c.compromise_worst_margin:+.3f} | {k.compromise_factor:.1f}, {k.compromise_worst_margin:+.3f} |",
        f"| statements met by the integrated lattice at the defaults (every replicate), of {n} | {c.met_by_runs} | {k.met_by_runs} |",
        f"| T0 of eq. 6 from the model's own beta fit [K] | {c.T0_K:.1f} | {k.T0_K:.1f} |",
        f"| `blister calibrate`: observations met | {sum(c.fit.met)} of {len(c.fit.met)} | {sum(k.fit.met)} of {len(k.fit.met)} |",
        f"| ... trends met | {trends(c.fit)} | {trends(k.fit)} |",
        f"| ... best skin.modulus_factor, site.l_over_lc | {_best(c.fit)} | {_best(k.fit)} |",
        f"| ... 95 % intervals | {_intervals(c.fit)} | {_intervals(k.fit)} |",
        f"| ... minimum chi^2 | {c.fit.objective:.4g} | {k.fit.objective:.4g} |",
        f"| the collapse exponent nu: statements met by the criterion at its best factor, of {n} (worst margin) | | {exponents} |",
        f"| defect coverage pi R0^2/l^2; densities that blister, as a fraction of the cap 1/l^2 = {numbers.cap_per_mm2:.3f} /mm^2 | {numbers.coverage:.2f} | {numbers.coverage:.2f}; {lo:.2f} - {hi:.2f} |", "",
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


def alpha_section(a, fig9, eq11):
    """Fig. 8 and Sec. 4's lattice numbers."""
    fit = a.fit
    lines = ["", "## The lattice (Sec. 4, Fig. 8), under the paper's convention", "",
             f"{a.sites} x {a.sites} sites on a 5 cm square (l = {a.spacing_m * 1e3:.2f} mm), each "
             f"fed by the specimen's gel under it (V_g = {a.gel_volume_m3 * 1e9:.2f} mm^3); "
             f"{a.replicates} seeded replicates per alpha, {fig9.replicates} per rho-T case.", "",
             "| paper | quantity | quoted | tool | note |", "|---|---|---|---|---|"]
    if fit and a.at_half:
        lines.append(f"| Fig. 8d (model) | n = S alpha before saturation | S = 0.13 /mm^2 | S = {fit.S_per_mm2:.3f} /mm^2 over alpha {fit.alpha_min:g}-{fit.alpha_max:g} ({fit.cases} cases with at most 80 % of sites inflated), R^2 = {fit.R2:.3f}, chi^2/dof = {fit.line_chi2_per_dof:.3g} | read when the gel's water is in (V* = 1 of the injection); read at half of it S = {a.at_half.S_per_mm2:.3f} /mm^2 |")
    else:
        lines.append("| Fig. 8d (model) | n = S alpha | 0.13 /mm^2 | too few cases | |")
    if fit:
        lines.append("| Fig. 8d (model) | ... S over a narrower range | | " + "; ".join(
            f"alpha <= {top:g}: {f.S_per_mm2:.3f} /mm^2" for top, f in a.narrower.items() if f)
            + " | n(alpha) is not a line, so S depends on the range fitted |")
        if math.isfinite(fit.exponent):
            lines.append(f"| Fig. 8d (model) | n ~ alpha^p over the same cases | p = 1 (a line) | p = {fit.exponent:.3f} +- {fit.exponent_se:.3f}, chi^2/dof = {fit.power_chi2_per_dof:.3g} (the line's: {fit.line_chi2_per_dof:.3g}) | weighted by the seeds' standard errors |")
    if a.inflated_at_3 is not None:
        lines.append(f"| Sec. 4 (model) | every site inflates at alpha = 3 | yes | {a.inflated_at_3 * 100:.0f} % of sites | |")
    lines += [f"| Sec. 4 (model) | mean blister volume ~ 1/alpha | slope -1 | slope {a.volume_slope:.2f} (alpha <= 1) | |",
              f"| Sec. 4 (model) | l / l_c that fits the experiments | 0.79 | {fig9.l_over_lc:g} (calibrated to the experiments' trends; eq. 9's l/V_c^(1/3): {eq11.l_over_lc_geometric:.2f} on the default lattice) | |"]
    return lines


def fig9_section(f, eq11):
    """Fig. 9a's twelve conditions: the lattice at both read points, eq. 11, the variants."""
    lines = ["", "## Fig. 9a: blister density at the twelve conditions [1/mm^2]", "",
             f"On the default lattice ({f.sites} x {f.sites} patch at the default spacing, l = "
             f"{f.spacing_m * 1e3:.2f} mm, V_g = {f.gel_volume_m3 * 1e9:.2f} mm^3, "
             f"{f.replicates} seeded replicates): the lattice (paper chi) read when the gel stalls "
             f"(influx below {f.stall_fraction:g} of its peak, after any plateau) and at its "
             f"end state (integrated on until the count settles, or to {f.settle_max_tau:g} tau: "
             f"a neo-Hookean count never settles and drains to about one blister a patch), mean +- seed "
             f"standard deviation; eq. 11 from "
             f"this model's own beta0, beta1, beta2 = {eq11.coef[0]:.4f}, {eq11.coef[1]:.1f} mol/m^3, "
             f"{eq11.coef[2]:.3f} mol/(m^3 K) (T0 = {eq11.T0_K:.1f} K) and S = {eq11.S_per_mm2:.3f} /mm^2 "
             f"of the same alpha sweep on this lattice, l/l_c = {eq11.l_over_lc:g} (negative: 0, capped at "
             f"every site, {eq11.cap_per_mm2:.3f} /mm^2); the Cai-Suo lattice at the read point; the lattice "
             "under the collapse modulus law (its own calibration) at the read point; and what "
             "the experiment says.", "",
             "| rho/rho0 | T [K] | experiment | lattice, read point | lattice, end state | eq. 11 | lattice, Cai-Suo | lattice, collapse law |",
             "|---:|---:|---|---:|---:|---:|---:|---:|"]
    for r in f.rows:
        seen = "-" if r.blisters_observed is None else "blisters" if r.blisters_observed else "none"
        collapse = f"{r.collapse_mean:.3f} +- {r.collapse_std:.3f} |" if r.collapse_mean is not None else "- |"
        lines.append(f"| {r.rho_rel:g} | {r.T_K:g} | {seen} | {r.mean:.3f} +- {r.std:.3f} | "
                     f"{r.late_mean:.3f} +- {r.late_std:.3f} | {r.eq11:.3f} | {r.cai_suo_mean:.3f} | " + collapse)
    return lines


def boundary_shape(rho_c, T):
    """In words: how the lattice boundary rho_c(T) [rho0] runs over ``T`` [K]."""
    finite = [math.isfinite(x) for x in rho_c]
    if not any(finite):
        return "none: blisters at every rho"
    if not all(finite):
        return "crosses only at " + ", ".join(f"{t:g}" for t, ok in zip(T, finite) if ok) + " K"
    d = [b - a for a, b in zip(rho_c, rho_c[1:])]
    if all(x > 0 for x in d):
        return "rises with T"
    if all(x < 0 for x in d):
        return "falls with T"
    i = min(range(len(rho_c)), key=rho_c.__getitem__)
    return f"U-shaped, least {rho_c[i]:.2f} rho0 at {T[i]:g} K" if 0 < i < len(T) - 1 else "not monotone"


def skins_section(scan):
    """A physical skin: the combinations of workflows.combinations.scan (a SkinScan)."""
    rows, n_stat = scan.rows, scan.n_statements
    T = scan.boundary_T_K
    lines = ["## A physical skin: every combination within bounds, and the default", "",
             f"Each skin material x modulus law x chi model, its modulus factor chosen on a log grid up to "
             f"E = {SKIN_MODULUS.high:g} Pa at every condition (the top of a polymer skin's range, docs/glossary.md) to "
             f"meet the most of the {n_stat} statements by the lattice criterion, l/l_c = {scan.l_over_lc:g} "
             f"(the paper's, Sec. 4); and the shipped default (`default`: Gent at J_m = 97.2, the paper's "
             f"E = 3 rho R T and l/l_c, nothing fitted). Each ran as a {scan.sites} x {scan.sites} ensemble at the "
             f"{n_stat} conditions, {scan.replicates} replicates (seed {scan.seed}), read at the settled end state: "
             "statements met by the ensembles (every replicate agrees, as everywhere in this table), the settled "
             "fraction (worst condition), the largest pole stretch against the network's limit, the largest dome "
             "coverage, whether n rises with T and falls with rho at 0.54-1.58 rho0, and the lattice boundary "
             f"over {T[0]:g}-{T[-1]:g} K.", "",
             "| skin | factor (top in range) | met, criterion | met, ensembles | E [MPa] | P_c [MPa] | "
             "settled | largest pole stretch (limit) | coverage | rises with T | falls with rho | "
             "n [1/mm^2] | boundary |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = "default: " if r.chosen == "default" else ""
        lines.append(
            f"| {name}{r.material}, {r.modulus_law}, {r.chi_model} chi | {r.modulus_factor:.3g} ({r.factor_top:.3g}) | "
            f"{r.met_criterion} of {n_stat} | {r.met_ensembles} of {n_stat} | {r.E_Pa[0] / 1e6:.2g}-{r.E_Pa[1] / 1e6:.2g} | "
            f"{r.P_c_Pa[0] / 1e6:.2g}-{r.P_c_Pa[1] / 1e6:.2g} | {r.settled_fraction:.2f} | "
            f"{r.largest_pole_stretch:.3g} ({r.stretch_limit:.3g}) | {r.dome_coverage:.2f} | "
            f"{_yes(r.rises_with_T)} | {_yes(r.falls_with_rho)} | "
            f"{r.density_per_mm2[0]:.3f}-{r.density_per_mm2[1]:.3f} | {boundary_shape(list(r.boundary_rho_rel), list(T))} |")
    best = max(r.met_ensembles for r in rows)
    physical = [r for r in rows if r.largest_pole_stretch < r.stretch_limit and r.settled_fraction == 1.0]
    pc = max(r.P_c_Pa[1] for r in rows)
    drive = (min(r.gel_pressure_Pa[0] for r in rows), max(r.gel_pressure_Pa[1] for r in rows))
    verdict = ("No combination within the physical range meets all the statements" if best < n_stat
               else "A combination within the physical range meets every statement")
    lines += ["", f"{verdict}: the most any meets is {best} of {n_stat}; "
              f"{len(physical)} of {len(rows)} also keep every stretch below the limit and settle. "
              f"The largest critical pressure any of them reaches is {pc / 1e6:.2g} MPa, while the gel's drive "
              f"(eq. 1 at the swollen state) is {drive[0] / 1e6:.2g}-{drive[1] / 1e6:.2g} MPa: within bounds, "
              "every skin blisters at the twelve conditions, 2.23 rho0 included."]
    return lines
