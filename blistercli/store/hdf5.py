"""Self-describing HDF5 outputs (as emcee's ``backends/hdf.py``): every file carries
the stamp of :mod:`.stamps` (package, version, format, kind, input hash) and the
inputs it was made from; every dataset its units and a description."""
import contextlib
from pathlib import Path

import numpy as np

from blistercli.store.atomic import atomic_path
from blistercli.store.stamps import canonical_json, mismatch, provenance, stamp


@contextlib.contextmanager
def atomic_h5(path, inputs, kind):
    """Open a new HDF5 file for writing, stamped as a ``kind`` made from ``inputs``."""
    import h5py                 # here: reading a config or a cache must not pay for h5py
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs.update(stamp(kind, inputs))
            f.attrs["inputs"] = canonical_json(inputs)
            f.attrs["provenance"] = canonical_json(provenance())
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
            return mismatch(f.attrs, kind, inputs)
    except FileNotFoundError:
        return "does not exist"
    except (OSError, KeyError):
        return "is not a readable HDF5 file"


def kind_of(path):
    """The kind a blistercli HDF5 output records ("ensemble", "pv-table", ...); an
    InputError naming the file when it is not readable HDF5 or not the tool's."""
    import h5py

    from blistercli.errors import InputError
    try:
        with h5py.File(path, "r") as f:
            kind, package = f.attrs.get("kind"), f.attrs.get("package")
    except OSError:
        raise InputError("RUN", f"{path} is not a readable HDF5 file",
                         "give an ensemble folder or an .h5 output of blister") from None
    if package != "blistercli" or not kind:
        raise InputError("RUN", f"{path} was not written by blistercli",
                         "give an ensemble folder or an .h5 output of blister")
    return str(kind)


def check_replaceable(path, kind, force=False, field="--out"):
    """Refuse to replace ``path`` unless it is blistercli's own ``kind`` file (whatever its
    version or inputs) or ``force``: the tool never overwrites a file it did not write."""
    import h5py

    from blistercli.errors import InputError
    path = Path(path)
    if force or not path.exists():
        return
    try:
        with h5py.File(path, "r") as f:
            package, got, hdf5 = f.attrs.get("package"), f.attrs.get("kind"), True
    except OSError:
        package = got = None
        hdf5 = False
    if package == "blistercli" and got == kind:
        return
    what = (f"blistercli's {got} file, not a {kind} file" if package == "blistercli" else
            "an HDF5 file blistercli did not write" if hdf5 else "not a file blistercli wrote")
    raise InputError(field, f"{path} exists and is {what}",
                     "choose another path, or pass --force to replace it")
