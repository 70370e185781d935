"""What every stored thing records about itself, and the one check of it.

A stamp says which package and version wrote a file, which format and kind it is,
and the hash of the inputs it was made from. Every output (HDF5), cache (npz),
replicate part, calibration evaluation and figure is stamped with :func:`stamp`
and checked with :func:`mismatch` when read, so the rule that decides whether a
stored thing may be reused is written once.
"""
import hashlib
import json

import numpy as np

from blistercli import __version__

PACKAGE = "blistercli"
# One format version per kind of file: bump a kind's when its layout changes.
FORMATS = {"ensemble": 4, "pv-table": 3, "phase-diagram": 3, "calibration": 3, "part": 1,
           "master-curve": 1, "lattice-analysis": 1, "evaluation": 1, "figure": 1}
KEYS = ("package", "package_version", "format_version", "kind", "input_hash")


def canonical_json(obj):
    """Stable JSON text of a config (sorted keys, floats as repr)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_jsonable)


def _jsonable(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, tuple):
        return list(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def config_hash(obj):
    """SHA-256 of the canonical JSON of ``obj`` (hex, 16 characters)."""
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()[:16]


def stamp(kind, inputs=None, input_hash=None):
    """{package, package_version, format_version, kind, input_hash} of a ``kind`` made
    from ``inputs`` (or their ``input_hash``)."""
    return {"package": PACKAGE, "package_version": __version__, "format_version": FORMATS[kind],
            "kind": kind, "input_hash": input_hash if input_hash is not None else config_hash(inputs)}


def provenance():
    """Where and how an output was made, for a reader of it (not for reuse checks): the
    versions of the libraries the numbers depend on, the platform, the command line and
    the time (UTC). Versions are read from the installed metadata, so nothing is imported."""
    import platform
    import sys
    import time
    from importlib import metadata
    versions = {}
    for name in ("numpy", "scipy", "numba", "h5py", "joblib"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return {"versions": versions, "python": platform.python_version(), "platform": platform.platform(),
            "command": sys.argv, "made_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def _text(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    return value


def mismatch(recorded, kind, inputs=None, input_hash=None):
    """None if ``recorded`` (a mapping: HDF5 attributes, npz arrays, a dict) is the stamp
    of a ``kind`` made by this version from ``inputs``; else why not, in a few words."""
    got = {k: _text(recorded[k]) if k in recorded else None for k in KEYS}
    if got["package"] != PACKAGE and not (got["package"] is None and got["package_version"]):
        return "is not a blistercli file"
    if got["package_version"] != __version__ and got["kind"] is None:    # before kinds were stamped
        return f"was made by version {got['package_version']} (this is {__version__})"
    if got["kind"] != kind:
        return f"is a {got['kind']} file, not a {kind} file"
    if got["package_version"] != __version__:
        return f"was made by version {got['package_version']} (this is {__version__})"
    if got["format_version"] != FORMATS[kind]:
        return f"has format {got['format_version']} (this version writes {FORMATS[kind]})"
    want = input_hash if input_hash is not None else (None if inputs is None else config_hash(inputs))
    if want is not None and got["input_hash"] != want:
        return f"was made from other inputs (hash {got['input_hash']})"
    return None
