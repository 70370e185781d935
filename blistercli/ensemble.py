"""Seeded lattice ensembles: cases x replicates, in parallel, resumable.

A *case* is one (rho, T) pair (Darcy influx from the gel) or one alpha value
(prescribed influx). Replicate k of case c draws its defect radii from
``SeedSequence(seed, spawn_key=(c, k))``, so its numbers do not depend on how
many workers run or in what order. Every finished replicate is written at
once (atomically) to ``parts/`` (store.py); a re-run computes only what is
missing. Replicates whose answer is known are not integrated (skiprule.py).
"""
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import delamination, gel, io, lattice, pvtable, skiprule, store
from .config import Field, load_yaml, validate
from .constants import CALIBRATED, GAS_CONSTANT, RHO0, SKIN_THICKNESS, T_RANGE_K, WATER_MOLAR_VOLUME
from .errors import InputError

log = logging.getLogger("blistercli")

LATTICE_SCHEMA = {
    "sites": Field(int, default=20, low=2, high=400, help="N, for an N x N lattice"),
    "spacing_m": Field(float, default=500e-6, low=1e-7, high=1.0, help="defect spacing l [m]"),
    "diagonal": Field(str, default="paper", choices=("paper", "geometric"),
                      help="diagonal neighbours at l (paper) or sqrt(2) l (geometric)"),
    "defect_spread": Field(float, default=0.1, low=0.0, high=0.3, help="std of R/R0"),
}
# Defaults are the single-blister calibration (constants.CALIBRATED), so that the
# lattice and `blister phase-diagram` describe the same gel and skin.
SKIN_SCHEMA = {
    "R0_m": Field(float, default=CALIBRATED["R0_m"], low=1e-7, high=0.1, help="mean defect radius [m]"),
    "H_m": Field(float, default=SKIN_THICKNESS, low=1e-8, high=0.01, help="skin thickness [m]"),
    "G0_J_per_m2": Field(float, default=CALIBRATED["G0_J_per_m2"], low=0.0, high=float("inf"),
                         help="adhesion energy [J/m^2]; .inf: no delamination"),
    "modulus_factor": Field(float, default=CALIBRATED["skin_modulus_factor"], low=1e-3, high=1e6,
                            help="skin E = modulus_factor x 3 rho R T of the case (Sec. 3.3)"),
    "E_Pa": Field(float, optional=True, low=1.0, high=1e12,
                  help="skin modulus [Pa]; overrides modulus_factor"),
}
GEL_SCHEMA = {
    "chi_model": Field(str, default=CALIBRATED["chi_model"], choices=tuple(gel.CHI_MODELS)),
    "elastic_prefactor": Field(str, default=CALIBRATED["elastic_prefactor"],
                               choices=tuple(gel.ELASTIC_PREFACTORS)),
    "T_ref_K": Field(float, default=CALIBRATED["T_ref_K"], low=T_RANGE_K[0], high=T_RANGE_K[1]),
    "gel_volume_per_site_m3": Field(float, default=CALIBRATED["gel_volume_m3"], low=1e-20, high=1.0,
                                    help="swollen gel volume V_g feeding one site [m^3]"),
    "reference_swelling": Field(str, default=CALIBRATED["reference_swelling"], choices=("per-rho", "rho0"),
                                help="swollen state J_s: each rho's own equilibrium at T_ref, or rho0's for all"),
    "l_over_lc": Field(float, optional=True, low=1e-3, high=1e3,
                       help="l / l_c of eq. 9; default l / V_c^(1/3)"),
}
BDF_MAX_RTOL = 1e-4
# The default: BDF at rtol 1e-4. On the shipped sweeps it costs what TR-BDF2 at 1e-3
# costs (the same wall time, the same median replicate) and lands 5-16x closer to a
# tight reference (docs/model.md, "Choosing the default"). A method named without an
# rtol keeps the rtol it had before that choice.
DEFAULT_RTOL = {"auto": 1e-4, "bdf": 1e-4, "tr-bdf2": 1e-3, "backward-euler": 1e-3}
INTEGRATOR_SCHEMA = {
    "method": Field(str, default="auto", choices=("auto",) + lattice.METHODS,
                    help="auto (default: bdf at rtol <= 1e-4, tr-bdf2 above), tr-bdf2 (2nd order, "
                         "L-stable), backward-euler (the paper's) or bdf (orders 1-5; rtol <= 1e-4)"),
    "rtol": Field(float, optional=True, low=1e-8, high=0.1,
                  help="local error tolerance; default 1e-4 for auto and bdf, 1e-3 for the others"),
    "stop_injected_per_site_Vc": Field(float, default=20.0, low=0.1, high=1e6,
                                       help="alpha cases stop at this injected volume per site"),
    "stall_fraction": Field(float, default=1e-3, low=1e-9, high=0.5,
                            help="rho-T cases stop when the gel influx falls below this fraction of its peak"),
}
ALPHA_REF_SCHEMA = {
    "rho_rel": Field(float, default=1.0, low=0.01, high=100.0),
    "T_K": Field(float, default=320.0, low=T_RANGE_K[0], high=T_RANGE_K[1]),
}
CASE_SCHEMA = {
    "rho_rel": Field(float, low=0.01, high=100.0, help="rho / rho0"),
    "T_K": Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1], help="bath temperature [K]"),
}
SCHEMA = {
    "name": Field(str, default="default"),
    "seed": Field(int, default=12345, low=0, high=2**63 - 1),
    "replicates": Field(int, default=20, low=1, high=100000),
    "n_jobs": Field(int, default=1, low=-1, high=1024),
    "lattice": Field(dict, default={}, items=LATTICE_SCHEMA),
    "cases": Field(list, default=[], items=CASE_SCHEMA),
    "alpha": Field(list, default=[], items=Field(float, low=1e-4, high=1e4)),
    "alpha_reference": Field(dict, default={}, items=ALPHA_REF_SCHEMA),
    "skin": Field(dict, default={}, items=SKIN_SCHEMA),
    "gel": Field(dict, default={}, items=GEL_SCHEMA),
    "integrator": Field(dict, default={}, items=INTEGRATOR_SCHEMA),
}


def resolve_config(raw):
    """Validated config with every default filled in (what ``config.yaml`` records)."""
    cfg = validate(raw, SCHEMA)
    for key in ("lattice", "alpha_reference", "skin", "gel", "integrator"):
        cfg[key] = validate(cfg[key], SCHEMA[key].items, key)
    check_n_jobs(cfg["n_jobs"], "n_jobs")
    it = cfg["integrator"]
    if it["rtol"] is None:
        it["rtol"] = DEFAULT_RTOL[it["method"]]
    if it["method"] == "auto":                       # the resolved config names the method run
        it["method"] = "bdf" if it["rtol"] <= BDF_MAX_RTOL else "tr-bdf2"
    if it["method"] == "bdf" and it["rtol"] > BDF_MAX_RTOL:
        # at rtol 1e-2 its low orders let the count drift (tests/test_lattice.py); at 1e-3
        # the Darcy counts were up to 3 % off those at 1e-4, where tr-bdf2 stays within 1 %
        raise InputError("integrator.rtol", f"{it['rtol']:g} is too loose for method bdf",
                         f"give rtol <= {BDF_MAX_RTOL:g}, or use method tr-bdf2")
    if not cfg["cases"] and not cfg["alpha"]:
        raise InputError("cases", "no cases and no alpha values", "add cases: [...] or alpha: [...]")
    return cfg


def check_n_jobs(n_jobs, field):
    if n_jobs == 0 or n_jobs < -1:
        raise InputError(field, f"{n_jobs} workers is not a number joblib can use",
                         "give 1 or more, or -1 for all cores")
    return n_jobs


def load_config(path):
    return resolve_config(load_yaml(path, "config"))


@dataclass(frozen=True)
class CaseSetup:
    """Everything one case's replicates share (computed once per case)."""

    label: str
    kind: str               # "rho-T" or "alpha"
    rho_rel: float
    T_K: float
    alpha: float
    v_c: float              # critical V/R0^3 of the mean defect
    p_c: float              # critical P R0/(mu H)
    v_d: float
    V_c_m3: float
    P_c_Pa: float
    k: float                # l / l_c
    vc_over_vs: float
    J_s: float
    t_end: float


def case_setups(cfg, curve):
    sk, lat, g = cfg["skin"], cfg["lattice"], cfg["gel"]
    out = []

    def skin_scale(rho_rel, T):
        E = sk["E_Pa"] if sk["E_Pa"] is not None else (
            sk["modulus_factor"] * 3.0 * rho_rel * RHO0 * GAS_CONSTANT * T)
        mu = E / 3.0
        g0 = sk["G0_J_per_m2"] / (mu * sk["H_m"])
        v_d = delamination.onset_volume(curve, g0)
        v_c, p_c = delamination.critical_point(curve, g0)
        return v_c, p_c, v_d, v_c * sk["R0_m"] ** 3, p_c * mu * sk["H_m"] / sk["R0_m"]

    for i, case in enumerate(cfg["cases"]):
        v_c, p_c, v_d, V_c, P_c = skin_scale(case["rho_rel"], case["T_K"])
        k = g["l_over_lc"] if g["l_over_lc"] is not None else lat["spacing_m"] / np.cbrt(V_c)
        model = gel.chi_model(g["chi_model"])
        rho_ref = RHO0 if g["reference_swelling"] == "rho0" else case["rho_rel"] * RHO0
        J_s = gel.swelling_equilibrium(g["T_ref_K"], rho_ref, model,
                                       gel.ELASTIC_PREFACTORS[g["elastic_prefactor"]])
        out.append(CaseSetup(f"rhoT_{i:03d}", "rho-T", case["rho_rel"], case["T_K"], np.nan,
                             # V* = sum(V_I) / V_s with V_s = N^2 V_g: all sites share the gel
                             v_c, p_c, v_d, V_c, P_c, k,
                             V_c / (g["gel_volume_per_site_m3"] * lat["sites"] ** 2), J_s,
                             np.inf))
    ref = cfg["alpha_reference"]
    v_c, p_c, v_d, V_c, P_c = skin_scale(ref["rho_rel"], ref["T_K"])
    stop = cfg["integrator"]["stop_injected_per_site_Vc"]
    for i, a in enumerate(cfg["alpha"]):
        out.append(CaseSetup(f"alpha_{i:03d}", "alpha", np.nan, np.nan, a, v_c, p_c, v_d, V_c, P_c,
                             1.0, 0.0, np.nan, stop / a))
    return out


def gel_terms(cfg, setup):
    """(J_s, c rho R T, R T / v_w, chi0, chi1, P_c) of eq. 1 at the case's T: lattice.Feed's gel."""
    g = cfg["gel"]
    model = gel.chi_model(g["chi_model"])
    c = gel.ELASTIC_PREFACTORS[g["elastic_prefactor"]]
    T = setup.T_K
    return (setup.J_s, c * setup.rho_rel * RHO0 * GAS_CONSTANT * T, GAS_CONSTANT * T / WATER_MOLAR_VOLUME,
            model.a0 + model.b0 * T, model.a1 + model.b1 * T, setup.P_c_Pa)


def run_replicate(cfg, setup, curve, seed_seq, allow_skip=True):
    """One replicate: a plain function of its inputs (no global state).

    ``allow_skip=False`` integrates even where :func:`skiprule.can_inflate` knows n = 0
    (for the test that checks the skip rule against the integration).
    """
    rng = np.random.default_rng(seed_seq)
    lat = cfg["lattice"]
    n_sites = lat["sites"] ** 2
    radii = lattice.draw_radii(rng, n_sites, lat["defect_spread"])
    base = {"radii": radii}
    if allow_skip and not skiprule.can_inflate(cfg, setup, curve, radii):
        v = skiprule.resting_state(cfg, setup, curve, radii)   # not integrated: no history
        return dict(base, v=v, neck=np.ones(n_sites), inflated=np.zeros(n_sites, bool),
                    skipped=True, t=0.0, steps=0, given=float(np.sum(v)),
                    history=np.zeros((1, 3)))
    K, analysis = lattice.lattice_operator(lat["sites"], 1.0 if lat["diagonal"] == "paper" else 1 / np.sqrt(2))
    model = lattice.SiteModel(curve, setup.v_c, setup.p_c, setup.v_d, radii)
    if setup.kind == "alpha":
        feed = lattice.Feed(alpha=setup.alpha)
    else:
        feed = lattice.Feed(k=setup.k, vc_over_vs=setup.vc_over_vs, gel=gel_terms(cfg, setup))
    it = cfg["integrator"]
    res = lattice.integrate(model, K, feed, t_end=setup.t_end, rtol=it["rtol"],
                            stall_fraction=it["stall_fraction"], method=it["method"],
                            analysis=analysis)
    h = res.history
    if setup.kind == "alpha":
        v_star = h["injected"] / (n_sites * it["stop_injected_per_site_Vc"])
    else:
        v_star = h["V_star"]
    return dict(base, v=res.v, neck=res.neck, inflated=res.v > model.critical_volume(),
                skipped=False, t=res.t, steps=res.steps, given=res.given,
                history=np.column_stack([h["t"], v_star, h["n_inflated"]]))


# --------------------------------------------------------------------------- runner

def seed_for(cfg, case_index, replicate):
    """Independent stream for (case, replicate), whatever the worker layout."""
    return np.random.SeedSequence(cfg["seed"], spawn_key=(case_index, replicate))


def _task(cfg, setup, curve, case_index, rep, path, cfg_hash):
    result = run_replicate(cfg, setup, curve, seed_for(cfg, case_index, rep))
    store.save_part(path, result, cfg_hash)
    return case_index, rep, {k: np.asarray(v) for k, v in result.items()}   # as a part loads


# results kept in memory for write_outputs, up to this many bytes (past it, read back from
# the parts): reading 480 rho-T parts back took 0.6 s
FRESH_BUDGET_BYTES = 256 * 2**20


def _dask_context(scheduler, n_jobs):
    """A joblib backend on a Dask cluster: at ``scheduler``, or a local one."""
    import contextlib

    import joblib
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise InputError("--backend", "dask is not installed",
                         "pip install 'blistercli[dask]' or use --backend joblib") from None
    stack = contextlib.ExitStack()
    if scheduler:
        try:
            client = stack.enter_context(Client(scheduler, timeout="5s"))
        except (OSError, TimeoutError) as exc:
            stack.close()
            raise InputError("--scheduler", f"cannot reach {scheduler}: {exc}",
                             "check the address, or omit it for a local cluster") from None
    else:
        workers = max(1, n_jobs if n_jobs and n_jobs > 0 else (__import__("os").cpu_count() or 1))
        cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1,
                                                   processes=True, dashboard_address=None))
        client = stack.enter_context(Client(cluster))
    log.info("dask backend: %s", client.dashboard_link if scheduler is None else scheduler)
    stack.enter_context(joblib.parallel_config(backend="dask"))
    return stack


def warn_if_defects_overlap(cfg):
    """Say so when neighbouring mean defects overlap (2 R0 > l): the lattice never uses a
    site's footprint (each is a pressure-volume reservoir, eq. 7), so it still runs, but
    not as a film of separate blisters. The paper's R0 = 1 mm at l = 500 um is 2 R0 = 4 l."""
    R0, l = cfg["skin"]["R0_m"], cfg["lattice"]["spacing_m"]
    if 2.0 * R0 > l:
        log.warning("skin.R0_m = %g m is more than half lattice.spacing_m = %g m: neighbouring "
                    "defects overlap (2 R0 = %.3g l); each site is treated as a point reservoir, "
                    "as in the paper (docs/model.md)", R0, l, 2.0 * R0 / l)
        return True
    return False


def run_ensemble(cfg, folder, n_jobs=None, force=False, progress=False, curve=None,
                 backend="joblib", scheduler=None):
    """Run :func:`_run_locked` holding the folder's lock (two runs never mix files)."""
    folder = Path(folder)
    io.check_writable(folder / "config.yaml", "--out")
    with store.lock(folder):
        return _run_locked(cfg, folder, n_jobs, force, progress, curve, backend, scheduler)


def _run_locked(cfg, folder, n_jobs=None, force=False, progress=False, curve=None,
                backend="joblib", scheduler=None):
    """Run every missing replicate, then write results.h5 and summary.csv.

    ``backend``: "joblib" (local processes) or "dask" (a Dask cluster at
    ``scheduler``, or a local one; workers must see the output folder).
    Returns the list of per-case summary rows.
    """
    import contextlib

    from joblib import Parallel, delayed

    folder = Path(folder)
    cfg_hash = store.prepare_folder(folder, cfg, force)
    curve = curve or pvtable.load_or_build_master()
    setups = case_setups(cfg, curve)
    stale = []
    todo = [(c, r) for c, s in enumerate(setups) for r in range(cfg["replicates"])
            if not store.part_is_current(store.part_path(folder, s, r), cfg_hash, stale)]
    if stale:
        log.warning("%d stored replicate(s) were made by another version or config, or are "
                    "unreadable; they are recomputed (e.g. %s)", len(stale), stale[0])
    total = len(setups) * cfg["replicates"]
    n_jobs = cfg["n_jobs"] if n_jobs is None else check_n_jobs(n_jobs, "--n-jobs")
    # connect first: a bad scheduler address is an input error, reported before any work
    context = _dask_context(scheduler, n_jobs) if backend == "dask" and todo else contextlib.nullcontext()
    if todo:
        warn_if_defects_overlap(cfg)
    log.info("%d of %d replicates to run (%d kept from an earlier run)", len(todo), total,
             total - len(todo))
    bar = None
    if progress and todo:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), unit="replicate", desc=cfg["name"], leave=False)
    fresh, kept_bytes = {}, 0

    def finished(out):
        nonlocal kept_bytes
        c, r, result = out
        size = sum(a.nbytes for a in result.values())
        if kept_bytes + size <= FRESH_BUDGET_BYTES:
            fresh[c, r] = result
            kept_bytes += size
        if bar:
            bar.update()
    try:
        jobs = (delayed(_task)(cfg, setups[c], curve, c, r, store.part_path(folder, setups[c], r), cfg_hash)
                for c, r in todo)
        if backend == "joblib" and (n_jobs == 1 or len(todo) <= 1):
            for job in jobs:
                finished(job[0](*job[1], **job[2]))
        else:
            with context:
                runner = Parallel(n_jobs=n_jobs if backend == "joblib" else -1,
                                  return_as="generator_unordered")
                for out in runner(jobs):
                    finished(out)
    finally:
        if bar:
            bar.close()
    if not todo and io.stamp_matches(folder / "results.h5", cfg, "ensemble") \
            and (folder / "summary.csv").exists():
        log.info("%s is up to date", folder)          # nothing new: leave the outputs as they are
        return stored_rows(folder / "results.h5", [s.label for s in setups])
    return write_outputs(cfg, folder, setups, cfg_hash, fresh)


def stored_rows(path, labels):
    """The summary rows of cases ``labels`` as :func:`write_outputs` stored them in results.h5."""
    import h5py
    rows = []
    with h5py.File(path, "r") as f:
        for g in (f["cases"][label] for label in labels):
            row = {}
            for key in SUMMARY_COLUMNS:
                value = g.attrs[f"summary_{key}"]
                value = value.item() if isinstance(value, np.generic) else value
                row[key] = None if isinstance(value, float) and np.isnan(value) else value
            rows.append(row)
    return rows


def summarise(cfg, setup, parts):
    lat = cfg["lattice"]
    area_mm2 = (lat["sites"] * lat["spacing_m"] * 1e3) ** 2
    counts = np.array([p["inflated"].sum() for p in parts], float)
    dens = counts / area_mm2
    vols = np.concatenate([p["v"][p["inflated"]] for p in parts]) * setup.V_c_m3 * 1e9
    return {
        "case": setup.label,
        "rho_rel": setup.rho_rel if setup.kind == "rho-T" else None,
        "T_K": setup.T_K if setup.kind == "rho-T" else None,
        "alpha": setup.alpha if setup.kind == "alpha" else None,
        "replicates": len(parts),
        "density_mean_per_mm2": float(dens.mean()),
        "density_std_per_mm2": float(dens.std(ddof=1)) if len(parts) > 1 else 0.0,
        "mean_volume_mm3": float(vols.mean()) if vols.size else None,
        "inflated_fraction": float(counts.mean() / lat["sites"] ** 2),
        "skipped_replicates": int(sum(bool(p["skipped"]) for p in parts)),
    }


SUMMARY_COLUMNS = ["case", "rho_rel", "T_K", "alpha", "replicates", "density_mean_per_mm2",
                   "density_std_per_mm2", "mean_volume_mm3", "inflated_fraction",
                   "skipped_replicates"]


def alpha_fit(rows, saturation=0.8):
    """n = S alpha through the origin, over the cases before saturation.

    Cases whose inflated fraction exceeds ``saturation`` are left out (every
    site inflated: n no longer grows with alpha). Returns (S [/mm^2], R^2, used).
    """
    pts = [(r["alpha"], r["density_mean_per_mm2"]) for r in rows
           if r["alpha"] is not None and r["inflated_fraction"] <= saturation]
    if len(pts) < 2:
        return None
    a, n = np.array(pts).T
    S = float(a @ n / (a @ a))
    ss_res = float(np.sum((n - S * a) ** 2))
    ss_tot = float(np.sum((n - n.mean()) ** 2))
    return S, (1.0 - ss_res / ss_tot) if ss_tot > 0 else 1.0, len(pts)


def write_outputs(cfg, folder, setups, cfg_hash, fresh=None):
    """results.h5 and summary.csv from every replicate: from ``fresh`` ({(case, replicate):
    result}, this run's, still in memory) or else from its stored part."""
    fresh = fresh or {}
    rows = []
    R0 = cfg["skin"]["R0_m"]
    with io.atomic_h5(folder / "results.h5", cfg, "ensemble") as f:
        f.attrs["config_hash"] = cfg_hash
        f.attrs["seed"] = cfg["seed"]
        for c, s in enumerate(setups):
            parts = [fresh.pop((c, r), None) or store.load_part(store.part_path(folder, s, r), cfg_hash)
                     for r in range(cfg["replicates"])]
            if any(p is None for p in parts):
                raise RuntimeError(f"replicate of {s.label} missing after the run")
            g = f.create_group(f"cases/{s.label}")
            for key in ("kind",):
                g.attrs[key] = s.kind
            for key in ("rho_rel", "T_K", "alpha", "V_c_m3", "P_c_Pa", "v_c", "p_c", "k", "J_s"):
                g.attrs[key] = getattr(s, key)
            row = summarise(cfg, s, parts)
            for key, value in row.items():
                g.attrs[f"summary_{key}"] = np.nan if value is None else value
            rows.append(row)
            # one array per quantity, row r = replicate r: a few datasets per case, not five
            # per replicate (writing 2 400 small datasets was a third of a rho-T run)
            def stack(key):
                return np.stack([np.asarray(p[key]) for p in parts])
            radii = stack("radii")
            io.add_dataset(g, "volume", stack("v") * s.V_c_m3, "m^3", "final blister volumes")
            io.add_dataset(g, "defect_radius", radii * R0, "m", "defect radii")
            io.add_dataset(g, "neck_radius", stack("neck") * radii * R0, "m", "final neck radii")
            io.add_dataset(g, "inflated", stack("inflated"), "1",
                           "1 where the site is past its own critical volume")
            io.add_dataset(g, "skipped", stack("skipped"), "1",
                           "1 where the skip rule answered the replicate without integrating",
                           dtype=np.int8)
            io.add_dataset(g, "steps", stack("steps"), "1", "accepted time steps", dtype=np.int64)
            io.add_dataset(g, "seed_spawn_key", [(c, r) for r in range(len(parts))], "1",
                           "SeedSequence(seed, spawn_key=(case, replicate)) drew the radii",
                           dtype=np.int64)
            offsets = np.concatenate([[0], np.cumsum([len(p["history"]) for p in parts])])
            io.add_dataset(g, "history", np.concatenate([p["history"] for p in parts]), "tau, 1, 1",
                           "columns: time [l V_c/(kappa P_c)], V*, number inflated; replicate r's "
                           "rows are history_offsets[r]:history_offsets[r + 1]")
            io.add_dataset(g, "history_offsets", offsets, "1", "where each replicate's history starts",
                           dtype=np.int64)
        fit = alpha_fit(rows)
        if fit:
            f.attrs["alpha_fit_S_per_mm2"], f.attrs["alpha_fit_R2"], f.attrs["alpha_fit_cases"] = fit
            log.info("n = S alpha before saturation: S = %.4g /mm^2, R^2 = %.4f (%d cases)", *fit)
    lines = [",".join(SUMMARY_COLUMNS)]
    for row in rows:
        lines.append(",".join("" if row[k] is None else (f"{row[k]:.10g}" if isinstance(row[k], float)
                                                          else str(row[k])) for k in SUMMARY_COLUMNS))
    io.write_text_atomic(folder / "summary.csv", "\n".join(lines) + "\n")
    return rows
