"""The user's cache folder and its stamped, checked .npz files.

The folder is ``$BLISTERCLI_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/blistercli``,
else ``~/.cache/blistercli``. It holds what any command may reuse and nothing else
can lose (the master P-V curve, lattice analyses, numba's compiled kernels). A cache
file is stamped (:mod:`.stamps`) with its kind and the hash of its inputs, and its
arrays are checked when read: a file that is damaged, of another kind or inputs, or
whose arrays fail the check is reported in one line and rebuilt, never used.
"""
import logging
import os
from pathlib import Path

from blistercli.store.stamps import KEYS, mismatch, stamp

log = logging.getLogger("blistercli")

ENV = "BLISTERCLI_CACHE_DIR"


def cache_dir():
    if os.environ.get(ENV):
        return Path(os.environ[ENV]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "blistercli"


def read_arrays(path, kind, inputs, check=None):
    """{name: array} of the cache file ``path`` if it is a ``kind`` made by this version
    from ``inputs`` and ``check(arrays)`` (which raises ValueError or KeyError with what
    is wrong) accepts its arrays; else None. A file that exists but fails is reported."""
    import numpy as np
    path = Path(path)
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            why = mismatch({k: z[k] for k in KEYS if k in z.files}, kind, inputs)
            if why is None:
                arrays = {k: z[k] for k in z.files if k not in KEYS}
                if check is not None:
                    check(arrays)
                return arrays
    except (KeyError, ValueError) as exc:
        why = f"holds unexpected arrays ({exc})"
    except Exception as exc:          # any failure to read an untrusted file: rebuild it
        why = f"is damaged ({type(exc).__name__})"
    log.warning("cache %s %s; it is rebuilt", path, why)
    return None


def write_arrays(path, kind, inputs, arrays):
    """Write ``arrays`` stamped as a ``kind`` made from ``inputs`` to the cache file
    ``path``, atomically. An OSError (a read-only or full cache folder) is the caller's
    to report or ignore."""
    import numpy as np

    from blistercli.store.atomic import atomic_path
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **stamp(kind, inputs), **arrays)


def require(arrays, names, length=None, finite=()):
    """Raise ValueError unless ``arrays`` has every one of ``names``, each of ``length``
    rows where given, and finite values in ``finite``."""
    import numpy as np
    missing = [n for n in names if n not in arrays]
    if missing:
        raise ValueError(f"missing {', '.join(missing)}")
    if length is not None:
        short = [n for n in names if np.ndim(arrays[n]) == 0 or len(arrays[n]) != length]
        if short:
            raise ValueError(f"{', '.join(short)} not of length {length}")
    bad = [n for n in finite if not np.all(np.isfinite(arrays[n]))]
    if bad:
        raise ValueError(f"non-finite values in {', '.join(bad)}")
