"""Self-describing, atomically written outputs.

Every file is written to a temporary name in its destination folder and then
renamed over the target (``os.replace`` is atomic on POSIX), so an interrupted
or failed write never leaves a partial file and never damages the previous one.
"""
import contextlib
import hashlib
import json
import os
import tempfile
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from .errors import InputError

FORMAT_VERSION = 2


def canonical_json(obj):
    """Stable JSON text of a config (sorted keys, floats as repr)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_jsonable)


def _jsonable(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def config_hash(obj):
    """SHA-256 of the canonical JSON of ``obj`` (hex, 16 characters)."""
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()[:16]


def check_writable(path, field="--out"):
    """Fail early, before any computation, if ``path`` cannot be written."""
    path = Path(path)
    if path.exists() and path.is_dir():
        raise InputError(field, f"{path} is a directory", "give a file path")
    parent = path.parent if str(path.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(field, f"cannot create folder {parent}: {exc.strerror}",
                         "choose a writable location") from None
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(field, f"folder {parent} is not writable", "choose a writable location")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it over ``path`` on success."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text_atomic(path, text):
    with atomic_path(path) as tmp:
        tmp.write_text(text)


@contextlib.contextmanager
def atomic_h5(path, inputs, kind):
    """Open a new HDF5 file for writing, stamped with version, inputs and hash."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["package"] = "blistercli"
            f.attrs["package_version"] = __version__
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["kind"] = kind
            f.attrs["inputs"] = canonical_json(inputs)
            f.attrs["input_hash"] = config_hash(inputs)
            yield f


def add_dataset(group, name, data, units, description, dtype=np.float64):
    ds = group.create_dataset(name, data=np.asarray(data, dtype=dtype))
    ds.attrs["units"] = units
    ds.attrs["description"] = description
    return ds


def stamp_matches(path, inputs, kind):
    """True if ``path`` is a readable output of this version made from ``inputs``."""
    path = Path(path)
    if not path.is_file():
        return False
    try:
        with h5py.File(path, "r") as f:
            return (f.attrs.get("kind") == kind
                    and f.attrs.get("package_version") == __version__
                    and f.attrs.get("format_version") == FORMAT_VERSION
                    and f.attrs.get("input_hash") == config_hash(inputs))
    except (OSError, KeyError):
        return False


def describe_stamp(path, inputs, kind):
    """Why ``path`` does not match: another kind, version or input hash."""
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("kind") != kind:
                return f"is not a {kind} file"
            if f.attrs.get("package_version") != __version__:
                return f"was made by version {f.attrs.get('package_version')} (this is {__version__})"
            if f.attrs.get("input_hash") != config_hash(inputs):
                return f"was made from other inputs (hash {f.attrs.get('input_hash')})"
            return "does not match"
    except OSError:
        return "is not a readable HDF5 file"
