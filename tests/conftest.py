"""Shared fixtures; BLAS threads pinned and the cache folder isolated for the session.

These variables are set before numpy is imported (pytest imports this file first),
and reach the console-script subprocesses through the environment. Without the
pin, BLAS's own threads fight the second test process or joblib worker for the
two cores (the energy-minimisation tests then took 15-100 s instead of 0.5 s).
"""
import os
import shutil
import sys
import tempfile
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
# compiled kernels are a pure function of their sources (their folder is keyed by them):
# the tests share the user's, which `make venv` warms, instead of compiling every session
if "BLISTERCLI_NUMBA_CACHE_DIR" not in os.environ:
    from blistercli.store.cache import cache_dir  # noqa: E402  (imports no numpy)
    os.environ["BLISTERCLI_NUMBA_CACHE_DIR"] = str(cache_dir() / "numba")
_CACHE = tempfile.mkdtemp(prefix="blistercli-test-cache-")
os.environ["BLISTERCLI_CACHE_DIR"] = _CACHE

import pytest  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))                 # helpers
sys.path.insert(0, str(Path(__file__).parent / "reference"))   # the independent solvers


def pytest_unconfigure(config):
    shutil.rmtree(_CACHE, ignore_errors=True)


@pytest.fixture(scope="session")
def curve():
    """The neo-Hookean master curve (the paper's skin), built once per test session (and
    cached on disk for the commands the tests run)."""
    from blistercli.store import curves
    from blistercli.physics import master
    return curves.master_curve()


@pytest.fixture(scope="session")
def default_curve():
    """The master curve of the default skin (Gent's), for tests of the default model."""
    from blistercli.config import ensemble
    from blistercli.store import curves
    return curves.master_curve(ensemble.resolve({"alpha": [1.0]}).model.skin.curve_inputs())


@pytest.fixture(scope="session")
def ref_curve():
    """A tighter reference: more nodes, same volumes."""
    from blistercli.physics import master
    return master.build_master_curve(nodes=64, tol=1e-13)


@pytest.fixture(autouse=True)
def figures_pass_review(monkeypatch):
    """Every figure a test makes the tool save is reviewed as a journal would
    (blistercli.viz.layout): the test fails, naming each figure and its defects, if any
    has one."""
    from blistercli.viz import common, layout
    save, found, seen = common.save, [], set()

    def reviewed(fig, path, style=None):
        # a figure saved again under its name (another format, a --force) is the same
        # layout: reviewed once per test
        key = str(Path(path).with_suffix(""))
        if key in seen:
            return save(fig, path, style)
        seen.add(key)
        defects = layout.layout_defects(fig, common.saved_canvas(fig))
        written = save(fig, path, style)
        if written.suffix == ".png":
            defects += layout.border_ink(written)
        if defects:
            found.append(f"{written.name}: " + "; ".join(defects))
        return written
    monkeypatch.setattr(common, "save", reviewed)
    yield
    if found:
        pytest.fail("figures a reviewer would send back:\n" + "\n".join(found), pytrace=False)
