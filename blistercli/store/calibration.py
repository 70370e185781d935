"""A calibration's folder: the evaluations kept as they finish (the resume) and the
trace ``calibration.h5``; the one owner of both formats."""
import hashlib
import json
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from blistercli.store import hdf5
from blistercli.store.atomic import atomic_path
from blistercli.store.stamps import KEYS, mismatch, stamp

log = logging.getLogger("blistercli")


# what a calibration folder of this tool holds
OWN = {"calibration.json", "calibrated.yaml", "report.md", "calibration.h5", "evaluations", ".lock"}


def prepare(folder, inputs_hash, force=False):
    """Make ``folder`` this calibration's: refuse one that holds another calibration or
    files the tool did not write, unless ``force`` (then the other calibration's
    evaluations are removed). The folder's ``calibration.json`` records whose it is."""
    import shutil

    from blistercli.errors import InputError
    from blistercli.store.atomic import remove_stale_temporaries, write_text_atomic
    folder = Path(folder)
    stamp_path = folder / "calibration.json"
    try:
        recorded = json.loads(stamp_path.read_text())
    except (OSError, ValueError):
        recorded = None
    if isinstance(recorded, dict) and mismatch(recorded, "calibration") is None:
        if recorded.get("input_hash") != inputs_hash:
            if not force:
                raise InputError("--out", f"{folder} holds another calibration (of other observations, "
                                 "base or bounds)", "choose another --out, or pass --force to replace it")
            shutil.rmtree(folder / "evaluations", ignore_errors=True)
    elif folder.is_dir() and not force:
        foreign = sorted(p.name for p in folder.iterdir()
                         if p.name not in OWN and not (p.name.startswith(".") and p.name.endswith(".tmp")))
        if foreign or (recorded is not None) or any((folder / n).exists() for n in OWN - {".lock"}):
            what = foreign[0] if foreign else "calibration.json" if recorded is not None else "an older calibration"
            raise InputError("--out", f"{folder} holds files this version did not write (e.g. {what})",
                             "choose another --out, or pass --force to replace them")
    folder.mkdir(parents=True, exist_ok=True)
    for where in (folder, folder / "evaluations"):      # a killed writer's leftovers (the caller holds the lock)
        remove_stale_temporaries(where)
    write_text_atomic(stamp_path, json.dumps(stamp("calibration", input_hash=inputs_hash), sort_keys=True))


class Evaluations:
    """Evaluations on disk (one small file each, written atomically, stamped with the
    fit's inputs): the resume."""

    def __init__(self, folder, inputs_hash):
        self.folder = Path(folder) / "evaluations"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.hash = inputs_hash

    def _path(self, x):
        key = hashlib.sha256((self.hash + json.dumps([float(f"{v:.12g}") for v in x])).encode()).hexdigest()[:16]
        return self.folder / f"{key}.npz"

    def get(self, x):
        """The stored values at ``x``, or None: missing, of another fit or version, holding
        another x than its name says, or damaged (the last two are reported)."""
        path = self._path(x)
        if not path.exists():
            return None
        try:
            with np.load(path, allow_pickle=False) as z:
                if mismatch({k: z[k] for k in KEYS if k in z.files}, "evaluation", input_hash=self.hash):
                    return None
                if not np.allclose(z["x"], np.asarray(x, float), rtol=1e-11, atol=0.0):
                    log.warning("evaluation %s holds x = %s, not %s; it is recomputed", path.name,
                                np.array2string(z["x"]), np.array2string(np.asarray(x, float)))
                    return None
                n = int(z["conditions"])
                values = [tuple(z[f"{k}_{c}"] for k in ("dens", "late", "margin")) for c in range(n)]
                if not all(np.all(np.isfinite(v[0])) for v in values):
                    raise ValueError("non-finite densities")
                return values
        except Exception as exc:          # any failure to read an untrusted file: evaluate again
            log.warning("evaluation %s is damaged (%s); it is recomputed", path.name, type(exc).__name__)
            return None

    def put(self, x, values):
        arrays = {f"{k}_{c}": v for c, vals in enumerate(values) for k, v in zip(("dens", "late", "margin"), vals)}
        with atomic_path(self._path(x)) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **stamp("evaluation", input_hash=self.hash), conditions=len(values),
                         x=np.asarray(x, float), **arrays)


def write_trace(path, inputs, result):
    """calibration.h5 of a finished fit (calibration.result.FitResult ``result``)."""
    keys = list(result.fit)
    with hdf5.atomic_h5(path, inputs, "calibration") as f:
        trace = result.trace
        x = np.array([t.x for t in trace]).reshape(len(trace), len(keys))
        hdf5.add_dataset(f, "x", x, "config units", "parameter values evaluated, columns in the order of attribute fit_keys")
        hdf5.add_dataset(f, "objective", [t.objective for t in trace], "1", "objective at each evaluation")
        hdf5.add_dataset(f, "terms", np.array([t.terms for t in trace]), "1",
                         "each observation's term, then each trend's, at each evaluation, in the file's order")
        hdf5.add_dataset(f, "worst_margin", [t.worst_margin for t in trace], "1",
                         "worst yes/no margin (log gamma_L, signed) at each evaluation")
        dens = np.array([[v[0].mean() for v in t.values] for t in trace])
        hdf5.add_dataset(f, "density_mean_per_mm2", dens, "1/mm^2",
                         "model density at each condition (attribute conditions) at each evaluation")
        best = _nearest(x, [result.fit[k] for k in keys])
        hdf5.add_dataset(f, "best_replicates_per_mm2", np.array([v[0] for v in trace[best].values], float),
                         "1/mm^2", "each replicate's density at each condition at the fitted values")
        for key, prof in result.profiles.items():
            g = f.create_group(f"profiles/{key}")
            hdf5.add_dataset(g, "log_value", prof.grid, "log(config units)", f"the profile's grid of log {key}")
            hdf5.add_dataset(g, "chi2", prof.values, "1", "the objective minimised over the other keys")
            for level, iv in result.intervals[key].items():
                g.attrs[f"interval_{level}"] = [iv.low, iv.high]
                g.attrs[f"interval_{level}_open"] = [bool(iv.open_low), bool(iv.open_high)]
            g.attrs["constrained"] = result.constrained[key]
        if result.correlation is not None:
            hdf5.add_dataset(f, "correlation", result.correlation, "1",
                             "correlation of the fitted keys' log values (likelihood-weighted evaluations)")
        if result.samples is not None:
            hdf5.add_dataset(f, "samples", result.samples, "config units",
                             "parameter sets drawn from the intervals and the correlation: what predictions run")
        f.attrs["converged"] = bool(result.converged)
        f.attrs["search"] = result.search
        if result.optimum_checked is not None:       # the profiles found no better point
            f.attrs["optimum_checked"] = bool(result.optimum_checked)
        f.attrs["fit_keys"] = json.dumps(keys)
        f.attrs["conditions"] = json.dumps(result.conditions)
        f.attrs["fitted"] = json.dumps(result.fit)
        f.attrs["best_objective"] = result.objective
        f.attrs["seconds"] = result.seconds


@dataclass(frozen=True, kw_only=True)
class Calibration:
    """What a finished ``blister calibrate`` recorded (its calibration.h5), read once and
    checked whole: every command that applies or draws a calibration reads this."""

    path: Path                 # the calibration.h5
    fit_keys: tuple            # the dotted keys fitted, in the trace's column order
    fitted: dict               # {key: best value} [config units]
    samples: tuple             # ({key: value}, ...) drawn from the intervals; () if none computed
    inputs: dict               # {"base", "fit", "observations", "trends"}: what the fit ran on
    conditions: tuple          # ((rho_rel, T_K), ...) evaluated
    x: np.ndarray              # [evaluations, keys] the trace's points
    density_per_mm2: np.ndarray   # [evaluations, conditions] the model's density at each
    has_intervals: bool
    input_hash: str = ""       # the hash of its inputs, as its stamp records it
    best_replicates: np.ndarray = None   # [conditions, replicates] at the fitted values; None before 0.12

    @property
    def folder(self):
        return self.path.parent

    def reference(self):
        """{path, input_hash}: what a run that applies it records."""
        return {"path": str(self.path.resolve()), "input_hash": self.input_hash}

    def best_density(self):
        """The model's density at each condition at the fitted values."""
        return self.density_per_mm2[_nearest(self.x, [self.fitted[k] for k in self.fit_keys])]


def _nearest(x, values):
    """The row of the trace ``x`` [evaluations, keys] nearest ``values`` in log space: the
    evaluation at the fitted values."""
    return int(np.argmin(np.max(np.abs(np.log(x) - np.log(values)), axis=1)))


def calibration_path(where, field="--calibration"):
    """calibration.h5 of a calibration folder, or the file itself."""
    from blistercli.errors import InputError
    where = Path(where)
    path = where if where.suffix == ".h5" and not where.is_dir() else where / "calibration.h5"
    if not path.is_file():
        raise InputError(field, f"{where} holds no calibration.h5" if path != where else f"{where} does not exist",
                         "give the --out folder of a finished blister calibrate")
    return path


def read_calibration(where, field="--calibration"):
    """The :class:`Calibration` in ``where`` (a calibration folder or its calibration.h5).
    A file of another version, or missing any part a command needs, is refused in one line
    naming what is wrong."""
    import h5py

    from blistercli.errors import InputError
    path = calibration_path(where, field)

    def damaged(what):
        return InputError(field, f"{path} is damaged: {what}", "run blister calibrate again")
    try:
        with h5py.File(path, "r") as f:
            why = mismatch(f.attrs, "calibration")
            if why:
                raise InputError(field, f"{path} {why}", "run blister calibrate again with this version")
            for attr in ("fit_keys", "fitted", "inputs", "conditions"):
                if attr not in f.attrs:
                    raise damaged(f"it has no attribute {attr}")
            for name in ("x", "density_mean_per_mm2"):
                if name not in f:
                    raise damaged(f"it has no dataset {name}")
            keys = tuple(json.loads(f.attrs["fit_keys"]))
            fitted = {str(k): float(v) for k, v in json.loads(f.attrs["fitted"]).items()}
            inputs = json.loads(f.attrs["inputs"])
            conditions = tuple(tuple(c) for c in json.loads(f.attrs["conditions"]))
            x, dens = f["x"][()], f["density_mean_per_mm2"][()]
            has_intervals = "profiles" in f
            samples = f["samples"][()] if "samples" in f else None
            input_hash = str(f.attrs.get("input_hash", ""))
            replicates = f["best_replicates_per_mm2"][()] if "best_replicates_per_mm2" in f else None
    except InputError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise damaged(str(exc)) from None
    if set(fitted) != set(keys) or not keys:
        raise damaged(f"its fitted keys {sorted(fitted)} are not its fit_keys {list(keys)}")
    if not isinstance(inputs, dict) or not {"base", "fit", "observations"} <= set(inputs):
        raise damaged("its inputs lack the base, fit or observations")
    if x.ndim != 2 or x.shape[1] != len(keys) or dens.ndim != 2 or dens.shape != (len(x), len(conditions)):
        raise damaged(f"its trace has shape {x.shape}, densities {dens.shape}, for {len(keys)} keys "
                      f"and {len(conditions)} conditions")
    if has_intervals and samples is None:
        raise damaged("it has intervals but no parameter samples")
    if samples is not None and (samples.ndim != 2 or samples.shape[1] != len(keys)):
        raise damaged(f"its samples have shape {samples.shape}, for {len(keys)} keys")
    if samples is not None and not np.all(np.isfinite(samples) & (samples > 0)):
        raise damaged("its samples hold values that are not finite and positive")
    if not all(np.isfinite(v) and v > 0 for v in fitted.values()):
        raise damaged("a fitted value is not finite and positive")
    rows = () if samples is None else tuple({k: float(v) for k, v in zip(keys, row)} for row in samples)
    if replicates is not None and (replicates.ndim != 2 or len(replicates) != len(conditions)):
        raise damaged(f"its best replicates have shape {replicates.shape}, for {len(conditions)} conditions")
    return Calibration(path=path, fit_keys=keys, fitted=fitted, samples=rows, inputs=inputs, conditions=conditions,
                       x=x, density_per_mm2=dens, has_intervals=has_intervals, input_hash=input_hash,
                       best_replicates=replicates)


def read_fit(folder):
    """{dotted key: fitted value} of the calibration in ``folder`` (its calibration.h5)."""
    return dict(read_calibration(folder).fitted)


def read_samples(folder):
    """[{dotted key: value}, ...]: the parameter sets the calibration in ``folder`` drew
    from its intervals and correlation (empty if it computed no intervals)."""
    return [dict(s) for s in read_calibration(folder).samples]


@dataclass(frozen=True)
class ProfileCurve:
    """One key's profile as calibration.h5 records it: its values [config units], Delta
    chi^2 there, the intervals {level: (low, high)} and whether the data constrain it."""

    values: np.ndarray
    d_chi2: np.ndarray
    intervals: dict
    constrained: str


def read_profiles(folder):
    """({key: :class:`ProfileCurve`}, {key: best value}) of the calibration in ``folder``."""
    import h5py
    cal = read_calibration(folder)
    out = {}
    try:
        with h5py.File(cal.path, "r") as f:
            for key in cal.fit_keys:
                g = f[f"profiles/{key}"]
                chi2 = g["chi2"][()]
                out[key] = ProfileCurve(np.exp(g["log_value"][()]), chi2 - chi2.min(),
                                        {level: tuple(g.attrs[f"interval_{level}"]) for level in ("68", "95")},
                                        str(g.attrs["constrained"]))
    except (KeyError, OSError) as exc:
        from blistercli.errors import InputError
        raise InputError("calibration", f"{cal.path} has no complete profile of every key ({exc})",
                         "run blister calibrate again with its intervals") from None
    return out, dict(cal.fitted)


def read_comparison(folder):
    """(observations, conditions [(rho_rel, T_K)], the model's density [1/mm^2] at each
    condition at the fitted values, each replicate's there [conditions, replicates] or
    None) of the calibration in ``folder``: what its observations figure draws."""
    cal = read_calibration(folder)
    return (cal.inputs["observations"], [tuple(c) for c in cal.conditions], cal.best_density(),
            cal.best_replicates)
