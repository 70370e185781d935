import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session")
def curve():
    """The default master curve, built once per test session."""
    from blistercli import master
    return master.build_master_curve()


@pytest.fixture(scope="session")
def ref_curve():
    """A tighter reference: more nodes, same volumes."""
    from blistercli import master
    return master.build_master_curve(nodes=64, tol=1e-13)
