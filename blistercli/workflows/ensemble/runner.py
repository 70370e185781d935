"""Seeded lattice ensembles: cases x replicates, in parallel, resumable.

Replicate k of case c draws its defect radii from ``SeedSequence(seed,
spawn_key=(c, k))``, so its numbers do not depend on how many workers run or in
what order. Every finished replicate is written at once (atomically) to
``parts/`` (store.ensemble); a re-run computes only what is missing. The parallel map
is injected (``mapper``): joblib processes by default (adaptive_map: this process
runs what is quicker to run than to start workers for), a Dask cluster, or any
callable ``mapper(fn, arg_tuples)`` that yields ``fn(*args)`` in any order.
"""
import contextlib
import logging
import os

from blistercli.config.ensemble import check_n_jobs
from blistercli.errors import InputError
from blistercli.store import ensemble as store
from blistercli.workflows.ensemble import cases, magnitudes, replicate, summary

log = logging.getLogger("blistercli")

# results kept in memory for write_results, up to this many bytes (past it, they are
# read back from the parts)
FRESH_BUDGET_BYTES = 256 * 2**20


def _task(setup, lattice, integrator, read, curve, seed, case_index, rep, path, ident):
    import time
    from dataclasses import replace
    started = time.time()
    result = replicate.run_replicate(setup, lattice, integrator, read, curve,
                                     replicate.seed_for(seed, case_index, rep))
    # when it ran (unix time), for provenance and the start-up benchmark; not in results.h5
    result = replace(result, started_at=started, seconds=time.time() - started)
    store.save_part(path, result, ident)
    return case_index, rep, result


def serial_map(fn, arg_tuples):
    for args in arg_tuples:
        yield fn(*args)


def joblib_map(n_jobs):
    """A mapper on joblib's process pool, results as they finish."""
    def mapper(fn, arg_tuples):
        from joblib import Parallel, delayed
        yield from Parallel(n_jobs=n_jobs, return_as="generator_unordered")(
            delayed(fn)(*args) for args in arg_tuples)
    return mapper


# Starting joblib's workers costs about this much wall time on a warm machine (spawn,
# imports, each worker loading the compiled kernels; docs/benchmarks.md, "Start-up")
POOL_START_S = 1.5


def _workers(n_jobs):
    return max(os.cpu_count() or 1, 1) + 1 + n_jobs if n_jobs < 0 else n_jobs


def adaptive_map(n_jobs):
    """joblib_map, but replicates run in this process while the rest of them would take
    less, in series, than starting the workers would save: a small run then finishes in
    the time one worker needs to start, and a large one hands over after one or two
    replicates. The first replicate's time may include loading the kernels, so it only
    decides alone when it is longer than that budget. Results do not depend on where a
    replicate ran (its seed is its own)."""
    def mapper(fn, arg_tuples):
        import statistics
        import time
        pending = list(arg_tuples)
        workers = _workers(n_jobs)
        budget = POOL_START_S * workers / max(workers - 1, 1)
        times = []
        while pending:
            t = time.perf_counter()
            yield fn(*pending.pop(0))
            times.append(time.perf_counter() - t)
            rest = times[0] if len(times) == 1 else statistics.median(times[1:]) * len(pending)
            if rest > budget:
                break
        if pending:
            log.debug("%d replicates in this process, %d to %d workers", len(times), len(pending), workers)
            yield from joblib_map(n_jobs)(fn, pending)
    return mapper


def dask_map(scheduler, n_jobs):
    """A mapper on a Dask cluster at ``scheduler`` (or a local one), through joblib's
    Dask backend; its workers must see the output folder. The client (and a local
    cluster) start on the first call and serve every later one until ``close()``: a
    calibration maps once per evaluation."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        raise InputError("--backend", "dask is not installed",
                         "pip install 'blistercli[dask]' or use --backend joblib") from None
    if scheduler:
        _check_reachable(scheduler)
    return DaskMapper(scheduler, n_jobs)


class DaskMapper:
    """``mapper(fn, arg_tuples)`` on one Dask client, kept open until :meth:`close`."""

    def __init__(self, scheduler, n_jobs):
        self.scheduler, self.n_jobs, self._stack = scheduler, n_jobs, None

    def _start(self):
        from dask.distributed import Client, LocalCluster
        stack = contextlib.ExitStack()
        if self.scheduler:
            try:
                client = stack.enter_context(Client(self.scheduler, timeout="5s"))
            except (OSError, TimeoutError) as exc:
                stack.close()
                raise InputError("--scheduler", f"cannot reach {self.scheduler}: {exc}",
                                 "check the address, or omit it for a local cluster") from None
        else:
            workers = self.n_jobs if self.n_jobs and self.n_jobs > 0 else (os.cpu_count() or 1)
            cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1,
                                                       processes=True, dashboard_address=None))
            client = stack.enter_context(Client(cluster))
        log.info("dask backend: %s", self.scheduler or client.dashboard_link)
        self._stack = stack

    def __call__(self, fn, arg_tuples):
        import joblib
        if self._stack is None:
            self._start()
        with joblib.parallel_config(backend="dask"):
            yield from joblib_map(-1)(fn, arg_tuples)

    def close(self):
        if self._stack is not None:
            self._stack.close()
            self._stack = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# how long a scheduler has to answer the handshake before the address is refused
SCHEDULER_TIMEOUT_S = 5.0


def _check_reachable(scheduler, seconds=None):
    """Refuse, within ``seconds``, an address nothing listens on, one that accepts but
    never answers, or one that answers in another protocol (a dashboard's HTTP port):
    Dask's client can wait on such a handshake with no end, whatever its timeout."""
    import asyncio
    import socket
    from urllib.parse import urlparse

    from distributed.core import rpc
    seconds = SCHEDULER_TIMEOUT_S if seconds is None else seconds
    address = scheduler if "://" in scheduler else f"tcp://{scheduler}"
    where = urlparse(address)
    if where.scheme in ("tcp", "tls"):   # nothing listening: refused at once
        try:
            with socket.create_connection((where.hostname, where.port or 8786), timeout=seconds):
                pass
        except (OSError, ValueError) as exc:
            raise InputError("--scheduler", f"cannot reach {scheduler}: {getattr(exc, 'strerror', None) or exc}",
                             "check the address, or omit it for a local cluster") from None

    async def identity():
        r = rpc(address, timeout=seconds)
        try:
            return await r.identity()
        finally:
            await r.close_rpc()
    try:
        info = asyncio.run(asyncio.wait_for(identity(), seconds))
    except (asyncio.TimeoutError, TimeoutError):
        raise InputError("--scheduler", f"{scheduler} did not answer as a Dask scheduler within {seconds:g} s",
                         "check the address (the scheduler's port, not its dashboard's), or omit it "
                         "for a local cluster") from None
    except Exception as exc:            # refused, reset, garbled: whatever it is, not a scheduler
        why = getattr(exc, "strerror", None) or str(exc).splitlines()[0][:120] or type(exc).__name__
        raise InputError("--scheduler", f"cannot reach a Dask scheduler at {scheduler}: {why}",
                         "check the address, or omit it for a local cluster") from None
    if not isinstance(info, dict) or info.get("type") != "Scheduler":
        raise InputError("--scheduler", f"{scheduler} answers, but not as a Dask scheduler",
                         "give the scheduler's address (tcp://host:8786)")


# About what a fresh install's first compile of a time loop takes on the bench machine
# (docs/benchmarks.md, "Start-up"): said before compiling, so the wait is expected
COMPILE_ESTIMATE_S = 25.0


def _compile_first(method):
    """Compile the time loop of ``method`` once in this process, saying so, if this machine
    has not compiled it for these sources yet (then replicates and workers load it)."""
    from blistercli.lattice import kernels
    if kernels.is_compiled(method):
        return
    from blistercli.lattice.integrate import warm_up
    log.info("compiling the lattice kernels (%s) once for this installation: about %.0f s; "
             "later runs load them", method, COMPILE_ESTIMATE_S)
    seconds = warm_up((method,))[method]
    log.info("compiled in %.1f s", seconds)


def warn_if_defects_overlap(spec):
    """Say so when neighbouring mean defects overlap (2 R0 > l): the lattice never uses a
    site's footprint (each is a pressure-volume reservoir, eq. 7), so it still runs, but
    not as a film of separate blisters."""
    from blistercli.workflows.ensemble.cases import case_model
    R0 = max([spec.model.skin.R0_m] + [case_model(spec.model, c).skin.R0_m for c in spec.cases])
    l = spec.lattice.spacing_m
    if 2.0 * R0 > l:
        log.warning("skin.R0_m = %g m is more than half lattice.spacing_m = %g m: neighbouring "
                    "defects overlap (2 R0 = %.3g l), and each site is treated as a point reservoir "
                    "(docs/model.md). For separate defects set lattice.spacing_m to at least %.3g "
                    "or skin.R0_m to at most %.3g", R0, l, 2.0 * R0 / l, 2.0 * R0, 0.5 * l)
        return True
    return False


def run_ensemble(spec, folder, n_jobs=None, force=False, progress=False, curve=None,
                 backend="joblib", scheduler=None, mapper=None, extra=None, observations=None, calibration=None):
    """Run every missing replicate of ``spec`` (a :class:`RunSpec`) into ``folder``, then
    write results.h5 and summary.csv; returns the per-case summary rows.

    Holds the folder's lock, so two runs never mix files. ``backend``: "joblib"
    (local processes) or "dask" (a cluster at ``scheduler``, or a local one);
    ``mapper`` replaces both. ``progress``: True for a bar of its own, or a bar (tqdm) to
    advance by every replicate of the run, kept ones at once (a prediction's one bar over its
    runs). ``extra``: {case label: {column: value}} for the summary rows
    (a prediction's pooled columns); ``observations``: what a calibration was fitted to,
    recorded in results.h5 for its figures; ``calibration``: {path, input_hash} of the
    calibration a run applied, recorded beside them.
    """
    folder = store.EnsembleFolder(folder)
    folder.check_writable()
    n_jobs = spec.n_jobs if n_jobs is None else check_n_jobs(n_jobs, "--n-jobs")
    with folder.lock():
        return _run_locked(spec, folder, n_jobs, force, progress, curve, backend, scheduler, mapper, extra or {},
                           observations, calibration)


def _run_locked(spec, folder, n_jobs, force, progress, curve, backend, scheduler, mapper, extra, observations=None,
                calibration=None):
    from blistercli.store import curves
    folder.prepare(spec.resolved, force)
    curve = spec.model.skin.check_curve(curve or curves.master_curve(spec.model.skin.curve_inputs()))
    setups = cases.case_setups(spec, curve)
    reps = spec.replicates

    def ident(c, r):
        return store.identity(spec.hash, setups[c].label, r, (c, r), spec.lattice.n_sites)

    todo, unusable = [], {reason: [] for reason in store.REASONS}
    for c, s in enumerate(setups):
        for r in range(reps):
            status, _ = folder.check_part(s.label, r, ident(c, r))
            if status != "ok":
                todo.append((c, r))
                unusable.get(status, []).append(folder.part_path(s.label, r).name)
    store.report_unusable(unusable)
    total = len(setups) * reps
    owns_mapper = mapper is None
    if mapper is None and todo:
        # connect first: a bad scheduler address is an input error, reported before any work
        parallel = backend == "dask" or (n_jobs != 1 and len(todo) > 1)
        mapper = (dask_map(scheduler, n_jobs) if backend == "dask" else
                  adaptive_map(n_jobs) if parallel else serial_map)
        _compile_first(spec.integrator.method)      # in one process, before any worker starts
    if todo:
        warn_if_defects_overlap(spec)
    log.info("%d of %d replicates to run (%d kept from an earlier run)", len(todo), total,
             total - len(todo))
    bar, own_bar = None, progress is True
    if own_bar and todo:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), unit="replicate", desc=spec.name, leave=False)
    elif progress is not None and not isinstance(progress, bool):
        bar = progress
        bar.update(total - len(todo))           # kept from an earlier run: done already
    fresh, kept_bytes = {}, 0
    opened = mapper if isinstance(mapper, DaskMapper) and owns_mapper else None
    try:
        args = ((setups[c], spec.lattice, spec.integrator, spec.read, curve, spec.seed, c, r,
                 folder.part_path(setups[c].label, r), ident(c, r)) for c, r in todo)
        for c, r, result in (mapper(_task, args) if todo else ()):
            size = sum(a.nbytes for a in result.arrays().values())
            if kept_bytes + size <= FRESH_BUDGET_BYTES:
                fresh[c, r] = result
                kept_bytes += size
            if bar is not None:
                bar.update()
    finally:
        if bar is not None and own_bar:
            bar.close()
        if opened:
            opened.close()
    labels = [s.label for s in setups]
    if not todo:
        why = folder.up_to_date(spec.resolved, labels, reps)
        if why is None and extra and any(
                row.get(k) != v for row in folder.stored_rows(labels) for k, v in extra.get(row["case"], {}).items()):
            why = "the prediction's columns changed"
        if why is None:
            log.info("%s is up to date", folder.path)      # checked: leave the outputs as they are
            return folder.stored_rows(labels)
        if folder.results_path.exists():
            log.warning("%s; the outputs are written again from the parts", why)

    def case_records():
        for c, s in enumerate(setups):
            parts = [fresh.pop((c, r), None) or folder.load_part(s.label, r, ident(c, r)) for r in range(reps)]
            if any(p is None for p in parts):
                raise RuntimeError(f"replicate of {s.label} missing after the run")
            yield s, dict(summary.summarise(spec.lattice, s, parts, curve), **extra.get(s.label, {})), parts
    def attrs(rows):
        out = summary.fit_attrs(rows)
        import json
        if observations:
            out["observations"] = json.dumps(observations)
        if calibration:
            out["calibration"] = json.dumps(calibration, sort_keys=True)
        return out
    rows = folder.write_results(spec.resolved, spec.seed, case_records(), attrs=attrs)
    magnitudes.warn_outside(rows)
    return rows
