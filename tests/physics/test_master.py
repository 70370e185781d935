"""The master curve: table accuracy, the pressure maximum, extension past the table."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from blistercli.physics import fixed_neck


def test_table_spans_what_the_lattice_needs(curve):
    assert np.all(np.diff(curve.v) > 0)
    assert curve.v[0] <= 1e-3 and curve.v[-1] >= 500
    assert np.all(np.isfinite(curve.p)) and np.all(curve.p > 0)


def test_cubic_spline_through_samples_is_within_1e_6(curve):
    grid = fixed_neck.Grid.build(64)
    v_test = np.geomspace(0.05, 8.0, 120)[1:-1] * 1.0007   # between samples
    exact = np.array([s.p for s in fixed_neck.continuation(v_test, grid, 1e-13)])
    spline = CubicSpline(curve.v, curve.p)
    assert np.max(np.abs(spline(v_test) / exact - 1)) < 1e-6
    assert np.max(np.abs(curve.pressure(v_test) / exact - 1)) < 1e-6


def test_pressure_maximum_to_1e_7(curve, ref_curve):
    assert curve.p_max == pytest.approx(ref_curve.p_max, rel=1e-7)
    assert curve.v_at_max == pytest.approx(ref_curve.v_at_max, rel=1e-6)
    # it is the maximum of the sampled curve too, and dp/dv changes sign there
    assert curve.p_max >= curve.p.max()
    i = np.searchsorted(curve.v, curve.v_at_max)
    assert curve.dp_dv[i - 1] > 0 > curve.dp_dv[i]


def test_pinned_regression_values(curve):
    # computed with this solver (40 nodes) and confirmed with 64 nodes; a change means the physics moved
    assert curve.p_max == pytest.approx(1.8791734687564, rel=1e-9)
    assert curve.v_at_max == pytest.approx(2.7966723467645, rel=1e-8)
    exact = fixed_neck.continuation(np.geomspace(1e-3, 1.0, 30), fixed_neck.Grid.build(40))[-1].p
    assert exact == pytest.approx(1.0668735684398, rel=1e-11)
    assert float(curve.pressure(1.0)) == pytest.approx(exact, rel=1e-8)


def test_energy_release_rate_is_monotone_and_saturates(curve):
    assert np.all(np.diff(curve.g) > 0)
    assert 2.3 < curve.g[-1] < 2.5


def test_extension_is_continuous_and_follows_power_laws(curve):
    v_hi, v_lo = curve.v[-1], curve.v[0]
    assert float(curve.pressure(v_hi * (1 + 1e-12))) == pytest.approx(curve.p[-1], rel=1e-9)
    assert float(curve.pressure(v_lo * (1 - 1e-12))) == pytest.approx(curve.p[0], rel=1e-9)
    k = np.log(curve.pressure(8 * v_hi) / curve.pressure(2 * v_hi)) / np.log(4)
    assert k == pytest.approx(-1 / 3, abs=2e-3)
    assert float(curve.pressure(v_lo / 10)) == pytest.approx(curve.p[0] / 1000, rel=1e-9)


def test_tabulated_slope_matches_finite_differences(curve):
    i = slice(50, 350, 37)
    fd = np.gradient(curve.p, curve.v)[i]
    np.testing.assert_allclose(curve.dp_dv[i], fd, rtol=2e-3, atol=2e-3 * np.max(np.abs(fd)))
