"""An ensemble's folder on disk: one file per finished replicate (``parts/``), the
resolved config, and a lock. Parts are written atomically and stamped with the
config hash and package version, so a resumed run reuses only what this config
and version made.
"""
from pathlib import Path

import numpy as np

from . import io
from .errors import InputError


def part_path(folder, setup, rep):
    return Path(folder) / "parts" / f"{setup.label}_r{rep:05d}.npz"


def save_part(path, result, cfg_hash):
    from . import __version__
    with io.atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, config_hash=cfg_hash, package_version=__version__,
                     **{k: np.asarray(v) for k, v in result.items()})


STAMP_KEYS = ("config_hash", "package_version")


def _read_part(path, cfg_hash, stale, read):
    """read(z) of the part at ``path`` if this config and version made it, else None.

    A part from another config or package version is never reused; it is counted in
    ``stale`` (a list), as an unreadable one is, so the run can say so.
    """
    from . import __version__
    if not path.exists():
        return None
    try:
        with np.load(path) as z:                 # lazy: only what ``read`` asks for is read
            if str(z["config_hash"]) == cfg_hash and str(z["package_version"]) == __version__:
                return read(z)
    except (OSError, ValueError, KeyError, EOFError):
        pass                                     # unreadable part: recompute it
    if stale is not None:
        stale.append(path.name)
    return None


def part_is_current(path, cfg_hash, stale=None):
    """True if ``path`` holds a replicate this config and version made, reading only its
    stamps (0.29 against 1.1 ms for a whole rho-T part)."""
    return _read_part(path, cfg_hash, stale, lambda z: True) is not None


def load_part(path, cfg_hash, stale=None):
    """A finished replicate, or None if missing, unreadable or made otherwise."""
    return _read_part(path, cfg_hash, stale, lambda z: {k: z[k] for k in z.files if k not in STAMP_KEYS})


def prepare_folder(folder, cfg, force=False):
    """Create ``folder``; refuse one that holds a different config unless ``force``."""
    import shutil

    import yaml
    folder = Path(folder)
    io.check_writable(folder / "config.yaml", "--out")
    cfg_hash = io.config_hash(cfg)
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
    io.write_text_atomic(folder / "config.yaml", yaml.safe_dump(cfg, sort_keys=True))
    return cfg_hash


def lock(folder):
    """An exclusive lock on ``folder`` for this process (released when it exits)."""
    import contextlib
    import fcntl
    folder.mkdir(parents=True, exist_ok=True)
    fh = open(folder / ".lock", "a")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        raise InputError("--out", f"another blister ensemble is writing to {folder}",
                         "wait for it to finish, or choose another name/--out") from None

    @contextlib.contextmanager
    def held():
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)
            fh.close()
    return held()
