"""The profile likelihood against a case with a known answer: a correlated Gaussian."""
import numpy as np
import pytest

from blistercli.calibration.uncertainty import LEVELS, interval, most_evaluations, profile


def gaussian_chi2(mu, cov):
    """(chi^2 = (u - mu)' C^-1 (u - mu), the list its calls are counted in)."""
    precision = np.linalg.inv(cov)
    calls = []

    def chi2(u):
        calls.append(1)
        d = np.asarray(u) - mu
        return float(d @ precision @ d)
    return chi2, calls


@pytest.mark.parametrize("correlation, sd", [(0.0, (0.05, 0.3)), (0.9, (0.05, 0.3)), (-0.95, (0.2, 0.02))])
def test_profile_intervals_are_those_of_a_gaussian_likelihood(correlation, sd):
    """chi^2 = (u - mu)' C^-1 (u - mu): key j's profile is (u_j - mu_j)^2 / C_jj, so its
    intervals are mu_j +- sqrt(level C_jj) whatever the correlation (the ridge the inner
    minimisation follows moves by up to 10 units of the other key per unit of this one)."""
    mu = np.array([0.3, -1.0])
    cov = np.array([[sd[0] ** 2, correlation * sd[0] * sd[1]], [correlation * sd[0] * sd[1], sd[1] ** 2]])
    chi2, calls = gaussian_chi2(mu, cov)
    lo, hi = np.array([-2.0, -3.0]), np.array([2.0, 1.0])
    for j in range(2):
        prof = profile(chi2, mu, lo, hi, j)
        for name, level in LEVELS.items():
            iv = prof.intervals[name]
            a, b, open_lo, open_hi = iv.low, iv.high, iv.open_low, iv.open_high
            half = np.sqrt(level * cov[j, j])
            assert (a, b) == pytest.approx((mu[j] - half, mu[j] + half), rel=1e-3, abs=1e-3 * half)
            assert not (open_lo or open_hi)
        assert prof.constrained() == "yes"
    assert len(calls) <= 130                      # both profiles: about 4 evaluations a point
    assert len(calls) <= 2 * most_evaluations(2)  # within what the progress bar expects


def test_an_interval_reaching_a_bound_is_open_and_a_flat_profile_unconstrained():
    grid = np.linspace(0.0, 1.0, 11)
    iv = interval(grid, (grid - 0.9) ** 2 / 0.01, 1.0)
    assert iv.high == 1.0 and iv.open_high and not iv.open_low and iv.low == pytest.approx(0.8)
    flat = interval(grid, np.zeros_like(grid), 3.84)
    assert flat.open_low and flat.open_high and flat.constrained == "no"


def test_three_keys_profile_within_two_per_cent_of_a_gaussian_and_within_the_bar():
    """More than one other key: Nelder-Mead minimises over them (a small budget a point),
    so the intervals are close, not exact; each profile stays within most_evaluations."""
    mu, sd = np.array([0.3, -1.0, 0.5]), np.array([0.05, 0.3, 0.1])
    cov = np.array([[1.0, 0.5, -0.3], [0.5, 1.0, 0.2], [-0.3, 0.2, 1.0]]) * np.outer(sd, sd)
    chi2, calls = gaussian_chi2(mu, cov)
    lo, hi = np.array([-2.0, -3.0, -1.0]), np.array([2.0, 1.0, 2.0])
    for j in range(3):
        before = len(calls)
        prof = profile(chi2, mu, lo, hi, j)
        assert len(calls) - before <= most_evaluations(3)
        for name, level in LEVELS.items():
            half = np.sqrt(level * cov[j, j])
            assert (prof.intervals[name].low, prof.intervals[name].high) == pytest.approx((mu[j] - half, mu[j] + half), abs=0.03 * half)
