"""An ensemble's folder, the one owner of its files: ``parts/`` (one file per finished
replicate), ``config.yaml`` (the resolved config), ``results.h5``, ``summary.csv``
and the lock. Everything else, figures, the paper, tests and benchmarks included,
reads them through this module.

Parts: every part records what it is (its stamp, case label, replicate, spawn key)
and is checked against its name when read: a part that is damaged, from another
config or version, or holds another replicate than its name says is not reused; the
run reports it in one line and recomputes it. Parts are written atomically.

results.h5: per case ``cases/<label>/``, one row per replicate (``volume``,
``inflated``, ``neck_radius`` at the read point, ``volume_late``, ``inflated_late``
at the later one, ``read_V_star``, ``late_V_star``, ``read_t``, ``late_t``,
``defect_radius``, ``skipped``, ``steps``, ``seed_spawn_key``), the histories of all
replicates one after another (``history`` with ``history_offsets``; columns
:data:`HISTORY_COLUMNS`), the case's statistics as attributes ``summary_<column>``;
at the root the stamp, the resolved config, its hash and the seed. Every dataset has
``units`` and ``description`` attributes.
"""
import csv
import json
import logging
from dataclasses import MISSING, dataclass, fields
from pathlib import Path

import numpy as np

from blistercli.errors import InputError
from blistercli.store.atomic import atomic_path, check_writable, folder_lock, remove_stale_temporaries, write_text_atomic
from blistercli.store.hdf5 import add_dataset, atomic_h5, stamp_matches
from blistercli.store.stamps import KEYS, mismatch, stamp

log = logging.getLogger("blistercli")

KIND = "ensemble"
HISTORY_COLUMNS = ("t", "V_star", "n_inflated", "influx")
SUMMARY_COLUMNS = ["case", "rho_rel", "T_K", "alpha", "replicates", "density_mean_per_mm2",
                   "density_std_per_mm2", "density_q16_per_mm2", "density_q50_per_mm2",
                   "density_q84_per_mm2", "blistering_fraction", "prediction_q16_per_mm2",
                   "prediction_q50_per_mm2", "prediction_q84_per_mm2", "prediction_blistering_fraction",
                   "prediction_parameter_sets", "density_late_mean_per_mm2",
                   "density_late_std_per_mm2", "density_stall_mean_per_mm2", "density_stall_std_per_mm2",
                   "settled_fraction", "end_over_stall_time", "read_V_star", "late_V_star", "mean_volume_mm3",
                   "inflated_fraction", "skipped_replicates", "E_Pa", "P_c_Pa", "gel_pressure_Pa",
                   "largest_pole_stretch", "stretch_limit", "largest_blister_radius_m", "dome_coverage"]
_INTEGER_COLUMNS = ("replicates", "skipped_replicates", "prediction_parameter_sets")
CONFIG_HEADER = "# written by blister ensemble: the resolved config of the run in this folder\n"
RESOLVED_KEYS = {"name", "seed", "replicates", "n_jobs", "lattice", "cases", "alpha", "skin", "gel",
                 "integrator", "read"}


# what a run writes at the top of its folder
OUTPUT_NAMES = ("config.yaml", "results.h5", "summary.csv", "parts", "figures")


def _own_name(name):
    """What this tool leaves in a folder before its config.yaml is there: the lock, a
    prediction's sub-runs (each with a config.yaml of its own), and an interrupted atomic
    write. Anything else there (whatever its name) is not its own."""
    return name in (".lock", "parameter-samples") or (name.startswith(".") and name.endswith(".tmp"))
# why a stored part is not reused, as the run reports it
REASONS = {"damaged": "are damaged (unreadable)",
           "stale": "were made by another version or config",
           "misplaced": "hold another replicate than their names say"}


# ---------------------------------------------------------------------------- named records

@dataclass(frozen=True)
class History:
    """One replicate's history, a row per recorded step: time [tau], V* [-], the number
    of inflated sites [-] and the gel's total influx [V_c/tau]."""

    t: np.ndarray
    V_star: np.ndarray
    n_inflated: np.ndarray
    influx: np.ndarray

    @classmethod
    def from_array(cls, a):
        a = np.asarray(a, float).reshape(-1, len(HISTORY_COLUMNS))
        return cls(*(a[:, j] for j in range(len(HISTORY_COLUMNS))))

    def as_array(self):
        return np.column_stack([getattr(self, k) for k in HISTORY_COLUMNS])


@dataclass(frozen=True, kw_only=True)
class ReplicateResult:
    """One replicate, as a part stores it. Volumes in the mean defect's V_c, radii in R0.

    ``v``, ``neck``, ``inflated`` at the read point (``read.at``: the end state or the
    stall); ``v_late``, ``inflated_late`` at the end state, where the run stops (alpha:
    the read point); ``read_t``/``late_t`` [tau] and ``read_V_star``/``late_V_star`` [-]
    of the two (nan: not integrated); ``stall_count``, ``stall_t``, ``stall_V_star`` the
    count when the gel stalled; ``settled`` whether the end state is one (the count no
    longer changed) or the settling stopped at its cap;
    ``given`` the water the gel gave [V_c]; ``started_at`` (unix time) and ``seconds``
    when and how long it ran (not in results.h5)."""

    radii: np.ndarray
    v: np.ndarray
    neck: np.ndarray
    inflated: np.ndarray
    v_late: np.ndarray
    inflated_late: np.ndarray
    skipped: bool
    t: float
    steps: int
    given: float
    read_t: float
    read_V_star: float
    late_t: float
    late_V_star: float
    history: History
    started_at: float = np.nan
    seconds: float = np.nan
    stall_count: int = 0
    stall_t: float = np.nan
    stall_V_star: float = np.nan
    settled: bool = True

    def arrays(self):
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["history"] = self.history.as_array()
        return {k: np.asarray(v) for k, v in out.items()}

    @classmethod
    def from_arrays(cls, z):
        kw = {}
        for f in fields(cls):
            if f.name not in z:
                if f.default is not MISSING:
                    continue
                raise KeyError(f.name)
            value = z[f.name]
            kw[f.name] = (History.from_array(value) if f.name == "history" else
                          value if np.ndim(value) else value.item() if hasattr(value, "item") else value)
        kw["skipped"] = bool(kw["skipped"])
        kw["steps"] = int(kw["steps"])
        for name, kind in (("settled", bool), ("stall_count", int)):
            if name in kw:
                kw[name] = kind(kw[name])
        return cls(**kw)


@dataclass(frozen=True)
class StoredReplicate:
    """A replicate as results.h5 holds it: dimensional, at the read point."""

    volume_m3: np.ndarray
    inflated: np.ndarray
    defect_radius_m: np.ndarray
    history: History
    neck_radius_m: np.ndarray = None


@dataclass(frozen=True)
class CaseResults:
    """One case of results.h5: what it is, its summary row and its replicates."""

    label: str
    kind: str               # "rho-T" or "alpha"
    rho_rel: float
    T_K: float
    alpha: float
    V_c_m3: float           # the mean defect's critical volume [m^3] and pressure [Pa]
    P_c_Pa: float
    summary: dict           # the summary.csv row (SUMMARY_COLUMNS)
    replicates: list        # of StoredReplicate

    @property
    def density(self):
        return self.summary["density_mean_per_mm2"]

    @property
    def density_std(self):
        return self.summary["density_std_per_mm2"]


@dataclass(frozen=True)
class EnsembleResults:
    """results.h5, read: its cases, the lattice they ran on (N sites a side at spacing
    [m]) and the resolved config it was made from."""

    cases: list             # of CaseResults
    sites: int
    spacing_m: float
    config: dict
    observations: list = ()  # a prediction's: what its calibration was fitted to
    calibration: dict = None  # a run that applied a calibration: its {path, input_hash}

    @property
    def area_mm2(self):
        """The lattice's area [mm^2]: densities are counts over it."""
        return (self.sites * self.spacing_m * 1e3) ** 2

    def case(self, label):
        for c in self.cases:
            if c.label == label:
                return c
        raise KeyError(label)


# ---------------------------------------------------------------------------- the folder

class EnsembleFolder:
    """The files of one ensemble run under ``path``."""

    def __init__(self, path):
        self.path = Path(path)
        self.config_path = self.path / "config.yaml"
        self.results_path = self.path / "results.h5"
        self.summary_path = self.path / "summary.csv"
        self.parts = self.path / "parts"

    def check_writable(self):
        check_writable(self.config_path, "--out")

    def lock(self):
        """An exclusive lock on the folder (store.atomic.folder_lock)."""
        return folder_lock(self.path, "blister ensemble")

    def prepare(self, resolved, force=False):
        """Create the folder and record ``resolved``; refuse a folder that holds a
        different config unless ``force`` (then its parts are removed)."""
        import shutil

        import yaml
        old = self.check_can_hold(resolved, force)
        if old is not None and old != resolved:
            shutil.rmtree(self.parts, ignore_errors=True)
        for where in (self.path, self.parts):     # a killed writer's leftovers (we hold the lock)
            remove_stale_temporaries(where)
        self.parts.mkdir(parents=True, exist_ok=True)
        write_text_atomic(self.config_path, CONFIG_HEADER + yaml.safe_dump(resolved, sort_keys=True))

    def check_can_hold(self, resolved, force=False):
        """Refuse, writing nothing, a folder that holds files this tool did not write or
        (without ``force``) results of a different config; returns its own recorded config
        (None if there is none)."""
        self.check_writable()
        old = self._own_config()
        if old is None:
            foreign = sorted(p.name for p in self.path.iterdir() if not _own_name(p.name)) if self.path.is_dir() else []
            # files at the names a run writes would be replaced: never, --force or not
            clash = [name for name in foreign if name in OUTPUT_NAMES]
            if clash:
                raise InputError("--out", f"{self.path} holds {', '.join(clash)}, which blistercli did not write "
                                 "and a run would replace", "move them, or choose another name/--out "
                                 "(--force does not replace files it did not write)")
            if foreign and not force:
                shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
                raise InputError("--out", f"{self.path} holds files blistercli did not write ({shown})",
                                 "choose another name/--out, or pass --force to write beside them")
        if old is not None and old != resolved and not force:
            raise InputError("--out", f"{self.path} holds results of a different config",
                             "choose another name/--out, or pass --force to replace them")
        return old

    def _own_config(self):
        """The resolved config in config.yaml if this tool wrote it (its header, or, from
        before the header, a complete resolved config); None otherwise."""
        import yaml
        try:
            text = self.config_path.read_text()
            data = yaml.safe_load(text)
        except (OSError, UnicodeDecodeError, yaml.YAMLError):
            return None
        if not isinstance(data, dict):
            return None
        return data if text.startswith(CONFIG_HEADER) or RESOLVED_KEYS <= set(data) else None

    # ------------------------------------------------------------------ parts

    def part_path(self, label, rep):
        return self.parts / f"{label}_r{rep:05d}.npz"

    def check_part(self, label, rep, ident):
        return check_part(self.part_path(label, rep), ident)

    def load_part(self, label, rep, ident):
        return load_part(self.part_path(label, rep), ident)

    # ------------------------------------------------------------------ outputs

    def up_to_date(self, resolved, labels, replicates):
        """None if results.h5 is this config's and whole (every case ``labels``, every
        dataset one row per replicate) and summary.csv holds the rows it records; else what
        is wrong, in words."""
        if not self.results_path.exists():
            return "results.h5 is missing"
        if not stamp_matches(self.results_path, resolved, KIND):
            return "results.h5 is of another config or version"
        import h5py
        try:
            with h5py.File(self.results_path, "r") as f:
                for label in labels:
                    g = f[f"cases/{label}"]
                    for name in _PER_REPLICATE:
                        if g[name].shape[0] != replicates:
                            return f"results.h5's {label}/{name} has {g[name].shape[0]} rows, not {replicates}"
                    offsets = g["history_offsets"][()]
                    if offsets.shape != (replicates + 1,) or offsets[-1] != g["history"].shape[0]:
                        return f"results.h5's {label}/history does not match its offsets"
            rows = self.stored_rows(labels)
        except (KeyError, OSError, ValueError) as exc:
            return f"results.h5 is damaged ({exc})"
        try:
            if self.summary_path.read_text() != summary_text(rows):
                return "summary.csv differs from results.h5"
        except (OSError, UnicodeDecodeError):
            return "summary.csv is missing or unreadable"
        return None

    def write_results(self, resolved, seed, cases, attrs=None):
        """results.h5 and summary.csv. ``cases`` yields (setup, row, replicates) per case:
        a :class:`CaseSetup` (its R0_m scales the radii), its summary row and its
        :class:`ReplicateResult`s in replicate order; ``attrs`` more root attributes
        (the run's statistics). Returns the rows."""
        from blistercli.store.stamps import config_hash
        rows = []
        with atomic_h5(self.results_path, resolved, KIND) as f:
            f.attrs["config_hash"] = config_hash(resolved)
            f.attrs["seed"] = seed
            for c, (setup, row, parts) in enumerate(cases):
                _write_case(f.create_group(f"cases/{setup.label}"), c, setup, row, parts, setup.R0_m)
                rows.append(row)
            f.attrs.update(attrs(rows) if callable(attrs) else attrs or {})
        write_summary_csv(self.summary_path, rows)
        return rows

    def stored_rows(self, labels):
        """The summary rows of cases ``labels`` as :meth:`write_results` stored them."""
        import h5py
        rows = []
        with h5py.File(self.results_path, "r") as f:
            for g in (f["cases"][label] for label in labels):
                rows.append(_row_of(g.attrs))
        return rows

    def read_summary(self):
        return read_summary(self.path)

    def read_results(self):
        return read_results(self.path)


# results.h5's datasets with one row per replicate
_PER_REPLICATE = ("volume", "volume_late", "defect_radius", "neck_radius", "inflated", "inflated_late",
                  "read_V_star", "late_V_star", "read_t", "late_t", "skipped", "steps", "seed_spawn_key")


def _row_of(attrs):
    row = {}
    for key in SUMMARY_COLUMNS:
        value = attrs[f"summary_{key}"]
        value = value.item() if isinstance(value, np.generic) else value
        row[key] = None if isinstance(value, float) and np.isnan(value) else value
    return row


def _write_case(g, c, s, row, parts, R0):
    g.attrs["kind"] = s.kind
    for key in ("rho_rel", "T_K", "alpha", "V_c_m3", "P_c_Pa", "v_c", "p_c", "l_over_lc", "J_s"):
        g.attrs[key] = getattr(s, key)
    for key, value in row.items():
        g.attrs[f"summary_{key}"] = np.nan if value is None else value

    def stack(key):
        return np.stack([np.asarray(getattr(p, key)) for p in parts])
    radii = stack("radii")
    add_dataset(g, "volume", stack("v") * s.V_c_m3, "m^3", "blister volumes at the read point")
    add_dataset(g, "volume_late", stack("v_late") * s.V_c_m3, "m^3",
                "blister volumes at the later read point (alpha: the read point)")
    add_dataset(g, "defect_radius", radii * R0, "m", "defect radii")
    add_dataset(g, "neck_radius", stack("neck") * radii * R0, "m", "neck radii at the read point")
    add_dataset(g, "inflated", stack("inflated"), "1",
                "1 where the site is past its own critical volume at the read point")
    add_dataset(g, "inflated_late", stack("inflated_late"), "1",
                "1 where the site is past its own critical volume at the later read point")
    for key, what in (("read_V_star", "V* at the read point"), ("late_V_star", "V* at the later read point")):
        add_dataset(g, key, stack(key), "1", what + " (rho-T: water the gel lost over V_s; alpha: "
                    "injected over the gel's water)")
    for key, what in (("read_t", "time of the read point"), ("late_t", "time of the later read point")):
        add_dataset(g, key, stack(key), "tau", what + " [l V_c/(kappa P_c)]; nan: not integrated")
    add_dataset(g, "skipped", stack("skipped"), "1",
                "1 where the skip rule answered the replicate without integrating", dtype=np.int8)
    add_dataset(g, "steps", stack("steps"), "1", "accepted time steps", dtype=np.int64)
    add_dataset(g, "seed_spawn_key", [(c, r) for r in range(len(parts))], "1",
                "SeedSequence(seed, spawn_key=(case, replicate)) drew the radii", dtype=np.int64)
    histories = [p.history.as_array() for p in parts]
    offsets = np.concatenate([[0], np.cumsum([len(h) for h in histories])])
    add_dataset(g, "history", np.concatenate(histories), "tau, 1, 1, V_c/tau",
                "columns: time [l V_c/(kappa P_c)], V*, number inflated, the gel's total "
                "influx; replicate r's rows are history_offsets[r]:history_offsets[r + 1]")
    add_dataset(g, "history_offsets", offsets, "1", "where each replicate's history starts", dtype=np.int64)


# ---------------------------------------------------------------------------- parts on disk

def identity(cfg_hash, label, rep, spawn_key, n_sites):
    """What a part must record to be reused as replicate ``rep`` of case ``label`` on a
    lattice of ``n_sites`` (its arrays are checked against that size)."""
    return {"config_hash": cfg_hash, "case_label": label, "replicate": int(rep),
            "spawn_key": tuple(int(k) for k in spawn_key), "n_sites": int(n_sites)}


def save_part(path, result, ident):
    """Write ``result`` (a :class:`ReplicateResult`) stamped with ``ident``, atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **stamp("part", input_hash=ident["config_hash"]),
                     **{k: np.asarray(v) for k, v in ident.items() if k not in ("config_hash", "n_sites")},
                     **result.arrays())


def check_part(path, ident, read=None):
    """(status, data): status "ok", "missing", "damaged", "stale" or "misplaced"; data is
    ``read(z)`` of an ok part (default: nothing read beyond the stamps)."""
    if not path.exists():
        return "missing", None
    try:
        with np.load(path, allow_pickle=False) as z:        # lazy: only what is asked is read
            if mismatch({k: z[k] for k in KEYS if k in z.files}, "part", input_hash=ident["config_hash"]):
                return "stale", None
            if (str(z["case_label"]) != ident["case_label"] or int(z["replicate"]) != ident["replicate"]
                    or tuple(int(k) for k in z["spawn_key"]) != ident["spawn_key"]):
                return "misplaced", None
            for name in ("radii", "v", "v_late"):            # whole, for this lattice
                a = z[name]
                if a.shape != (ident["n_sites"],) or not np.all(np.isfinite(a)):
                    return "damaged", None
            return "ok", (read(z) if read else None)
    except Exception:                 # any failure to read an untrusted file: recompute it
        return "damaged", None


def load_part(path, ident):
    """A finished replicate (:class:`ReplicateResult`), or None if it is not a good part
    for ``ident``."""
    status, data = check_part(path, ident, ReplicateResult.from_arrays)
    return data if status == "ok" else None


def report_unusable(found):
    """One warning line per reason, naming one example: {reason: [file names]}."""
    for reason, names in found.items():
        if names:
            log.warning("%d stored replicate(s) %s; they are recomputed (e.g. %s)",
                        len(names), REASONS[reason], names[0])


# ---------------------------------------------------------------------------- readers

def summary_text(rows, columns=SUMMARY_COLUMNS):
    """summary.csv's text for ``rows`` (numbers to 10 significant digits)."""
    lines = [",".join(columns)]
    for row in rows:
        lines.append(",".join("" if row[k] is None else (f"{row[k]:.10g}" if isinstance(row[k], float)
                                                          else str(row[k])) for k in columns))
    return "\n".join(lines) + "\n"


def write_summary_csv(path, rows, columns=SUMMARY_COLUMNS):
    write_text_atomic(path, summary_text(rows, columns))


def read_summary(folder):
    """summary.csv as rows of numbers (None where a column does not apply)."""
    with open(Path(folder) / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))

    def value(k, v):
        if k == "case":
            return v
        if v == "":
            return None
        return int(v) if k in _INTEGER_COLUMNS else float(v)
    return [{k: value(k, v) for k, v in row.items()} for row in rows]


def read_results(folder):
    """results.h5 of a run as an :class:`EnsembleResults`."""
    import h5py
    cases = []
    with h5py.File(Path(folder) / "results.h5", "r") as f:
        config = json.loads(f.attrs["inputs"])
        observations = json.loads(f.attrs["observations"]) if "observations" in f.attrs else []
        calibration = json.loads(f.attrs["calibration"]) if "calibration" in f.attrs else None
        for label, g in f["cases"].items():
            vol, inflated, radius = g["volume"][()], g["inflated"][()], g["defect_radius"][()]
            neck = g["neck_radius"][()]
            hist, at = g["history"][()], g["history_offsets"][()]
            reps = [StoredReplicate(vol[r], inflated[r], radius[r], History.from_array(hist[at[r]:at[r + 1]]),
                                    neck[r]) for r in range(len(vol))]
            cases.append(CaseResults(label, str(g.attrs["kind"]), *(float(g.attrs[k]) for k in
                                     ("rho_rel", "T_K", "alpha", "V_c_m3", "P_c_Pa")), _row_of(g.attrs), reps))
    lattice = config.get("lattice", {})
    return EnsembleResults(cases, int(lattice.get("sites", 0)), float(lattice.get("spacing_m", 0.0)), config,
                           observations, calibration)


def part_start_times(folder):
    """When each stored replicate of the run in ``folder`` started (unix time), as the
    parts record it (for the start-up benchmark)."""
    out = []
    for path in sorted(EnsembleFolder(folder).parts.glob("*.npz")):
        with np.load(path, allow_pickle=False) as z:
            out.append(float(z["started_at"]))
    return out
