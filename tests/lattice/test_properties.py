"""Property-based tests (hypothesis) of the kernels and of the config loader."""
import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blistercli import lattice
from blistercli.config import ensemble as config
from blistercli.workflows import ensemble
from blistercli.errors import InputError
from blistercli.physics import delamination

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@FAST
@given(v=st.floats(1e-6, 5e4), eps=st.floats(1e-12, 1e-7))
def test_master_pressure_is_continuous(curve, v, eps):
    p = curve.pressure_and_slope(np.array([v * (1 - eps), v, v * (1 + eps)]))[0]
    assert np.all(np.isfinite(p)) and np.all(p > 0)
    assert abs(p[2] - p[0]) <= 1e-5 * p[1] + 1e-300


@FAST
@given(g0=st.floats(1e-4, 2.3), frac=st.floats(1e-9, 1e-6))
def test_loading_pressure_is_continuous_at_onset(curve, g0, frac):
    v_d = delamination.onset_volume(curve, g0)
    p, _ = delamination.loading_curve(curve, v_d * np.array([1 - frac, 1 + frac]), g0)
    assert p[1] == pytest.approx(p[0], rel=20 * frac + 1e-9)


@FAST
@given(n=st.integers(2, 12), w=st.sampled_from([1.0, 1 / math.sqrt(2)]),
       seed=st.integers(0, 2**32 - 1))
def test_network_fluxes_are_antisymmetric_and_conservative(n, w, seed):
    K = lattice.neighbour_matrix(n, w)
    p = np.random.default_rng(seed).normal(size=n * n)
    flux = K @ p
    assert abs(flux.sum()) < 1e-11 * (1 + np.abs(p).sum())
    dense = K.toarray()
    off = dense - np.diag(np.diag(dense))
    # q_IJ = w_IJ (p_J - p_I): what J gives to I, I gives back to J
    q = off * (p[None, :] - p[:, None])
    np.testing.assert_allclose(q, -q.T, atol=1e-12)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(2, 6), alpha=st.floats(0.05, 20.0), spread=st.floats(0.0, 0.3),
       seed=st.integers(0, 2**32 - 1))
def test_lattice_conserves_water_and_stays_non_negative(curve, n, alpha, spread, seed):
    r = lattice.draw_radii(np.random.default_rng(seed), n * n, spread)
    model = lattice.SiteModel(curve, curve.v_at_max, curve.p_max, np.inf, r)
    res = lattice.integrate(model, lattice.neighbour_matrix(n), lattice.Feed(alpha=alpha),
                            t_end=5.0 / alpha, method="tr-bdf2", rtol=1e-3)
    assert np.all(np.isfinite(res.v)) and np.all(res.v >= 0)
    assert res.v.sum() == pytest.approx(5.0 * n * n, rel=1e-10)


# --- config fuzzing -------------------------------------------------------------

KEYS = list(config.SCHEMA) + ["replicate", "sites", "cases ", "alpha_ref", "seeds"]
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8))
values = st.recursive(scalars, lambda c: st.one_of(st.lists(c, max_size=3),
                                                   st.dictionaries(st.sampled_from(KEYS + ["sites", "rho_rel", "T_K"]), c, max_size=3)),
                      max_leaves=8)
documents = st.dictionaries(st.sampled_from(KEYS), values, max_size=6)
FUZZED = {"count": 0}


@settings(max_examples=400, deadline=None)
@given(doc=documents)
def test_fuzzed_configs_are_accepted_or_rejected_with_a_named_field(doc):
    FUZZED["count"] += 1
    try:
        cfg = config.resolve(doc)
    except InputError as exc:
        assert exc.field and "\n" not in str(exc)
        return
    # accepted: it must be a complete, self-consistent config that resolves to itself
    assert cfg.cases or cfg.alphas
    assert config.resolve(yaml.safe_load(yaml.safe_dump(cfg.resolved))).hash == cfg.hash


@settings(max_examples=150, deadline=None)
@given(raw=st.binary(max_size=200))
def test_fuzzed_bytes_as_yaml(tmp_path_factory, raw):
    from blistercli.config.schema import load_yaml
    path = tmp_path_factory.mktemp("fz") / "c.yaml"
    path.write_bytes(raw)
    try:
        data = load_yaml(path)
        config.resolve(data)
    except InputError as exc:
        assert "\n" not in str(exc)
