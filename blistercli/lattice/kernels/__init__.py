"""Compiled inner loops of the lattice (numba), one concept per module:

- :mod:`.vecmath`  vectorisable log and exp
- :mod:`.site`     the master-curve lookup, site pressures, eq. 1 for the gel, the right-hand side
- :mod:`.ldl`      the supernodal L Delta L^T of the symmetrised Newton matrix and its solves
- :mod:`.krylov`   MINRES on the same matrix, for large lattices
- :mod:`.linear`   factor/solve: either of the two, with the gel's rank-one coupling
- :mod:`.newton`   chord Newton, and what the loops do after a step
- :mod:`.trbdf2`   the TR-BDF2 / backward-Euler time loop
- :mod:`.bdf`      the variable-order BDF time loop

Why compiled: a 20 x 20 replicate takes about 10^3 Newton iterations on 400 unknowns;
in numpy each iteration is some twenty array calls whose overhead dominates, here it
is one right-hand side and one pair of triangular solves. Every function is a plain
function of its arguments (no global state) and writes into arrays it is given.

The cache: numba keeps compiled code on disk (``cache=True``) but checks only the
source file of the function itself, not of the callees it compiled in; with the
kernels in several files, an edit to one would leave stale callers. So the cache
folder is keyed by a hash of every kernel source (and numba's version): any edit
starts a fresh folder. It is ``$BLISTERCLI_NUMBA_CACHE_DIR``, else
``$NUMBA_CACHE_DIR``, else the user cache folder's ``numba/``. :func:`is_compiled`
and :func:`mark_compiled` record, per time loop, that it is in there (and how long it took to compile).
"""
import hashlib
import json
import os
from pathlib import Path

_HERE = Path(__file__).parent


def _source_key():
    import numba
    h = hashlib.sha256(numba.__version__.encode())
    for path in sorted(_HERE.glob("*.py")):
        if path.name != "__init__.py":
            h.update(path.name.encode() + path.read_bytes())
    return h.hexdigest()[:16]


def cache_folder():
    """Where the compiled kernels of these sources live."""
    base = os.environ.get("BLISTERCLI_NUMBA_CACHE_DIR") or os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        from blistercli.store.cache import cache_dir
        base = cache_dir() / "numba"
    return Path(base).expanduser() / f"kernels-{KEY}"


KEY = _source_key()


def _import_kernels():
    """Import the kernel modules with numba's cache folder pointed at :func:`cache_folder`
    (numba picks a function's cache folder when it is decorated)."""
    import importlib

    from numba.core import config
    before = config.CACHE_DIR
    config.CACHE_DIR = str(cache_folder())
    try:
        for name in ("vecmath", "site", "ldl", "krylov", "linear", "newton", "trbdf2", "bdf"):
            importlib.import_module(f"blistercli.lattice.kernels.{name}")
    finally:
        config.CACHE_DIR = before


_import_kernels()

# the names the lattice code and the tests use, in one place
from blistercli.lattice.kernels.bdf import (BDF_ALPHA, BDF_ERROR_CONST, BDF_GAMMA, BDF_GROWTH_BAND,  # noqa: E402,F401
                                            BDF_MAX_ORDER, BDF_REUSE, BDF_SAFETY, bdf_change_D,
                                            integrate_bdf)
from blistercli.lattice.kernels.krylov import (KRYLOV_MAX_ITER, KRYLOV_RTOL, KRYLOV_VECTORS,  # noqa: E402,F401
                                               krylov_setup, krylov_solve)
from blistercli.lattice.kernels.ldl import ldl_refactor, ldl_solve  # noqa: E402,F401
from blistercli.lattice.kernels.linear import SLOPE_FLOOR, factor, solve  # noqa: E402,F401
from blistercli.lattice.kernels.newton import NEWTON_SITE_CAP, after_step, newton  # noqa: E402,F401
from blistercli.lattice.kernels.site import (gel_pressure, grow_necks, master_log_eval, rhs,  # noqa: E402,F401
                                             site_pressures)
from blistercli.lattice.kernels.trbdf2 import (BE_REUSE, FINISHED, FIXED_STEP_FAILED, STEP_UNDERFLOW,  # noqa: E402,F401
                                               TOO_MANY_STEPS, TRBDF2_GAMMA, TRBDF2_REUSE, integrate_loop)
from blistercli.lattice.kernels.vecmath import EXP_CEILING, EXP_FLOOR, vector_exp, vector_log  # noqa: E402,F401


def _marker(method):
    return cache_folder() / f"compiled-{method}.json"


def is_compiled(method):
    """Whether the time loop of ``method`` is compiled for these sources on this machine."""
    return _marker(method).exists()


def mark_compiled(method, seconds):
    """Record that ``method``'s loop is compiled (and in how long); a cache folder that
    cannot be written only means the next run checks again."""
    from blistercli.store.atomic import write_text_atomic
    try:
        _marker(method).parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(_marker(method), json.dumps({"seconds": round(float(seconds), 2)}))
    except OSError:
        pass
