"""What a run imports and reuses: start-up stays short because the run path needs
neither scipy's heavy modules nor SuperLU once the caches are warm, and the numpy
replacements are the scipy routines they stand in for."""
import subprocess
import sys

import numpy as np
import pytest
import yaml


def test_the_numpy_hermite_is_scipys_cubic_hermite_spline():
    from scipy.interpolate import CubicHermiteSpline

    from blistercli.physics.master import Hermite
    rng = np.random.default_rng(0)
    x = np.sort(rng.uniform(0, 10, 50))
    y, m = rng.normal(size=50), rng.normal(size=50)
    xs = np.concatenate([rng.uniform(x[0], x[-1], 5000), x])
    for nu in (0, 1):
        np.testing.assert_allclose(Hermite(x, y, m)(xs, nu), CubicHermiteSpline(x, y, m)(xs, nu),
                                   rtol=1e-12, atol=1e-12)


def test_brentq_is_scipys_to_the_last_bit():
    from scipy.optimize import brentq as scipy_brentq

    from blistercli.physics.roots import brentq
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(300):
        c = rng.normal(size=4)

        def f(x):
            return c[0] * x**3 + c[1] * x + c[2] + np.sin(c[3] * x)
        if np.sign(f(-5.0)) == np.sign(f(5.0)):
            continue
        for xtol, rtol in ((2e-12, 8.881784197001252e-16), (1e-14, 1e-12)):
            assert brentq(f, -5.0, 5.0, xtol=xtol, rtol=rtol) == scipy_brentq(f, -5.0, 5.0, xtol=xtol, rtol=rtol)
            checked += 1
    assert checked > 100
    with pytest.raises(ValueError):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)


def test_the_cached_lattice_analysis_is_the_analysis(tmp_path, curve):
    from blistercli import lattice
    from blistercli.lattice import network
    fresh = network.symbolic_analysis(network.neighbour_matrix(7))
    network._ANALYSES.clear()
    first = network.cached_analysis(7, cache_dir=tmp_path)       # computed and written
    network._ANALYSES.clear()
    again = network.cached_analysis(7, cache_dir=tmp_path)       # read back
    assert list(tmp_path.glob("lattice-7-*.npz"))
    assert fresh.kmax == first.kmax == again.kmax
    assert all(not a.flags.writeable for a in again.arrays())            # shared: read-only
    for x, y, z in zip(fresh.arrays(), first.arrays(), again.arrays(), strict=True):
        np.testing.assert_array_equal(np.asarray(x), np.asarray(z))
        np.testing.assert_array_equal(np.asarray(y), np.asarray(z))
    network._ANALYSES.clear()
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf,
                              lattice.draw_radii(np.random.default_rng(0), 49, 0.1))
    K = lattice.neighbour_matrix(7)
    a = lattice.integrate(model, K, lattice.Feed(alpha=1.0), t_end=5.0, method="bdf", rtol=1e-4)
    b = lattice.integrate(model, None, lattice.Feed(alpha=1.0), t_end=5.0, method="bdf", rtol=1e-4,
                          analysis=again)
    np.testing.assert_array_equal(a.v, b.v)


@pytest.mark.slow
def test_a_warm_run_imports_no_heavy_scipy_module(tmp_path):
    """The second run of a config: scipy.sparse, scipy.optimize and scipy.interpolate stay
    unimported (they cost ~0.6 s of start-up together). (scipy.linalg is numba's: its
    arraymath checks for BLAS through it.)"""
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"replicates": 1, "n_jobs": 1, "lattice": {"sites": 4}, "alpha": [1.0],
                                   "cases": [{"rho_rel": 1.0, "T_K": 320.0}]}))
    code = ("import sys; from blistercli.commands.main import main; "
            f"main(['-q', 'ensemble', {str(cfg)!r}, '--out', sys.argv[1]]); "
            "print(sorted(m for m in sys.modules if m.split('.')[:2] in "
            "(['scipy', 'sparse'], ['scipy', 'optimize'], ['scipy', 'interpolate'])))")
    subprocess.run([sys.executable, "-c", code, str(tmp_path / "first")], check=True, capture_output=True)
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "second")], check=True,
                         capture_output=True, text=True).stdout
    assert out.strip().splitlines()[-1] == "[]", out
