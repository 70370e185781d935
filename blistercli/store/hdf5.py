"""Self-describing HDF5 outputs (as emcee's ``backends/hdf.py``): every file carries
the package and format version, its kind, the inputs it was made from and their
hash; every dataset its units and a description."""
import contextlib
import hashlib
import json

import numpy as np

from blistercli import __version__
from blistercli.store.atomic import atomic_path

FORMAT_VERSION = 3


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


@contextlib.contextmanager
def atomic_h5(path, inputs, kind):
    """Open a new HDF5 file for writing, stamped with version, inputs and hash."""
    import h5py                 # here: reading a config or a cache must not pay for h5py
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
    return describe_stamp(path, inputs, kind) is None


def describe_stamp(path, inputs, kind):
    """None if ``path`` matches; else why not: missing, another kind, version or input hash."""
    import h5py
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("kind") != kind:
                return f"is not a {kind} file"
            if f.attrs.get("package_version") != __version__:
                return f"was made by version {f.attrs.get('package_version')} (this is {__version__})"
            if f.attrs.get("format_version") != FORMAT_VERSION:
                return f"has format {f.attrs.get('format_version')} (this version writes {FORMAT_VERSION})"
            if f.attrs.get("input_hash") != config_hash(inputs):
                return f"was made from other inputs (hash {f.attrs.get('input_hash')})"
            return None
    except FileNotFoundError:
        return "does not exist"
    except (OSError, KeyError):
        return "is not a readable HDF5 file"
