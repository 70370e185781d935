"""An ensemble's folder on disk: one file per finished replicate (``parts/``), the
resolved config, and a lock.

Every part records what it is (case label, replicate, spawn key, config hash,
package version) and is checked against its name when read: a part that is
damaged, from another config or version, or holds another replicate than its
name says is not reused; the run reports it in one line and recomputes it.
Parts are written atomically.
"""
import contextlib
import logging
from pathlib import Path

import numpy as np

from blistercli import __version__
from blistercli.errors import InputError
from blistercli.store.atomic import atomic_path, check_writable, write_text_atomic
from blistercli.store.hdf5 import config_hash

log = logging.getLogger("blistercli")

STAMP_KEYS = ("config_hash", "package_version", "case_label", "replicate", "spawn_key")
# why a stored part is not reused, as the run reports it
REASONS = {"damaged": "are damaged (unreadable)",
           "stale": "were made by another version or config",
           "misplaced": "hold another replicate than their names say"}


def part_path(folder, label, rep):
    return Path(folder) / "parts" / f"{label}_r{rep:05d}.npz"


def identity(cfg_hash, label, rep, spawn_key):
    """What a part must record to be reused as replicate ``rep`` of case ``label``."""
    return {"config_hash": cfg_hash, "package_version": __version__, "case_label": label,
            "replicate": int(rep), "spawn_key": tuple(int(k) for k in spawn_key)}


def save_part(path, result, ident):
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **{k: np.asarray(v) for k, v in ident.items()},
                     **{k: np.asarray(v) for k, v in result.items()})


def check_part(path, ident, read=None):
    """(status, data): status "ok", "missing", "damaged", "stale" or "misplaced"; data is
    ``read(z)`` of an ok part (default: nothing read beyond the stamps)."""
    if not path.exists():
        return "missing", None
    try:
        with np.load(path, allow_pickle=False) as z:        # lazy: only what is asked is read
            if (str(z["config_hash"]) != ident["config_hash"]
                    or str(z["package_version"]) != ident["package_version"]):
                return "stale", None
            if (str(z["case_label"]) != ident["case_label"] or int(z["replicate"]) != ident["replicate"]
                    or tuple(int(k) for k in z["spawn_key"]) != ident["spawn_key"]):
                return "misplaced", None
            return "ok", (read(z) if read else None)
    except Exception:                 # any failure to read an untrusted file: recompute it
        return "damaged", None


def load_part(path, ident):
    """A finished replicate's arrays, or None if it is not a good part for ``ident``."""
    status, data = check_part(path, ident, lambda z: {k: z[k] for k in z.files if k not in STAMP_KEYS})
    return data if status == "ok" else None


def report_unusable(found):
    """One warning line per reason, naming one example: {reason: [file names]}."""
    for reason, names in found.items():
        if names:
            log.warning("%d stored replicate(s) %s; they are recomputed (e.g. %s)",
                        len(names), REASONS[reason], names[0])


def prepare_folder(folder, cfg, force=False):
    """Create ``folder``; refuse one that holds a different config unless ``force``."""
    import shutil

    import yaml
    folder = Path(folder)
    check_writable(folder / "config.yaml", "--out")
    existing = folder / "config.yaml"
    if existing.exists():
        try:
            old = yaml.safe_load(existing.read_text())
        except (yaml.YAMLError, OSError, UnicodeDecodeError):
            old = None
        if old != cfg:
            if not force:
                raise InputError("--out", f"{folder} holds results of a different config",
                                 "choose another name/--out, or pass --force to replace them")
            shutil.rmtree(folder / "parts", ignore_errors=True)
    (folder / "parts").mkdir(parents=True, exist_ok=True)
    write_text_atomic(folder / "config.yaml", yaml.safe_dump(cfg, sort_keys=True))
    return config_hash(cfg)


@contextlib.contextmanager
def lock(folder):
    """An exclusive lock on ``folder`` for this process (released when it exits)."""
    import fcntl
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fh = open(folder / ".lock", "a")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        raise InputError("--out", f"another blister ensemble is writing to {folder}",
                         "wait for it to finish, or choose another name/--out") from None
    try:
        yield
    finally:
        fcntl.flock(fh, fcntl.LOCK_UN)
        fh.close()
