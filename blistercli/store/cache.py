"""The user's cache folder: ``$BLISTERCLI_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/blistercli``, else ``~/.cache/blistercli``. It holds what any
command may reuse and nothing else can lose (the master P-V curve)."""
import os
from pathlib import Path

ENV = "BLISTERCLI_CACHE_DIR"


def cache_dir():
    if os.environ.get(ENV):
        return Path(os.environ[ENV]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "blistercli"


def read_arrays(path, stamp):
    """{name: array} of the cache file ``path`` if it was written with this ``stamp``
    ({name: text}, e.g. the package version) and the current package; else None (missing,
    damaged, or made by another version or from other inputs)."""
    import numpy as np

    from blistercli import __version__
    stamp = dict(stamp, package_version=__version__)
    try:
        with np.load(path, allow_pickle=False) as z:
            if all(str(z[k]) == v for k, v in stamp.items()):
                return {k: z[k] for k in z.files if k not in stamp}
    except (OSError, KeyError, ValueError, EOFError):
        pass
    return None


def write_arrays(path, stamp, arrays):
    """Write ``arrays`` with ``stamp`` to the cache file ``path``, atomically. An OSError
    (a read-only or full cache folder) is the caller's to report or ignore."""
    import numpy as np

    from blistercli import __version__
    from blistercli.store.atomic import atomic_path
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **dict(stamp, package_version=__version__), **arrays)
