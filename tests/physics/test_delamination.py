"""Delamination: onset at g = g0, frozen shape afterwards, irreversible neck."""
import numpy as np
import pytest

from blistercli.physics import delamination
from blistercli.physics.skin import Skin, skin_modulus


def test_onset_is_where_g_reaches_g0(curve):
    for g0 in (1e-3, 0.0091, 0.3, 2.0):
        v_d = delamination.onset_volume(curve, g0)
        assert float(curve.energy_release_rate(v_d)) == pytest.approx(g0, rel=1e-9)
    assert delamination.onset_volume(curve, 10.0) == np.inf


def test_loading_curve_is_continuous_and_frozen_after_onset(curve):
    g0 = 0.0091
    v_d = delamination.onset_volume(curve, g0)
    v = np.geomspace(v_d / 10, v_d * 1000, 400)
    p, n = delamination.loading_curve(curve, v, g0)
    before, after = v < v_d, v > v_d
    np.testing.assert_allclose(p[before], curve.pressure(v[before]))
    np.testing.assert_allclose(n[before], 1.0)
    # frozen shape: V/R^3 = v_d, R ~ V^(1/3), P ~ V^(-1/3)
    np.testing.assert_allclose(v[after] / n[after] ** 3, v_d, rtol=1e-12)
    np.testing.assert_allclose(p[after], float(curve.pressure(v_d)) * (v_d / v[after]) ** (1 / 3), rtol=1e-10)
    # no jump at onset
    p_lo, p_hi = delamination.loading_curve(curve, v_d * np.array([1 - 1e-9, 1 + 1e-9]), g0)[0]
    assert p_hi == pytest.approx(p_lo, rel=1e-8)


def test_peak_is_onset_for_early_delamination_and_fixed_neck_max_otherwise(curve):
    v_c, p_c = delamination.critical_point(curve, 0.0091)
    assert v_c < curve.v_at_max and p_c < 0.1 * curve.p_max
    assert delamination.critical_point(curve, np.inf) == (curve.v_at_max, curve.p_max)
    v_c, p_c = delamination.critical_point(curve, 2.3)
    assert p_c == curve.p_max


def test_neck_never_shrinks():
    n = delamination.neck_ratio(np.array([0.5, 0.1]), 0.2, previous=np.array([1.7, 1.7]))
    assert np.all(n >= 1.7)


def test_dimensional_scaling(curve):
    E = skin_modulus(103.02, 320.0)
    s1, s2 = Skin(1e-3, 20e-6, E, 0.05), Skin(2e-3, 20e-6, E, 0.05)
    V1, P1 = s1.critical(curve)
    V2, P2 = s2.critical(curve)
    assert V2 == pytest.approx(8 * V1) and P2 == pytest.approx(P1 / 2)
    assert s1.g0 == pytest.approx(0.05 / (E / 3 * 20e-6))


@pytest.mark.parametrize("field, kwargs", [("R0", dict(R0=0.0)), ("H", dict(H=-1.0)),
                                           ("E", dict(E=np.nan)), ("G0", dict(G0=-0.1))])
def test_bad_skin_inputs_name_the_quantity(field, kwargs):
    # the physics speaks in its own terms; only the config layer names config fields
    args = dict(R0=1e-3, H=20e-6, E=1e6, G0=0.05) | kwargs
    with pytest.raises(ValueError, match=f" {field} must be"):
        Skin(**args)
