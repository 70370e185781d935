"""A run's cases, resolved once: what every replicate of a case shares.

A case is one (rho, T) pair (Darcy influx from the gel, eq. 9) or one alpha value
(prescribed influx, eq. 8); :func:`case_setups` computes each case's shared numbers
from a :class:`~blistercli.config.spec.RunSpec`.
"""
from dataclasses import dataclass

import numpy as np

from blistercli.constants import RHO0
from blistercli.lattice.integrate import Feed, SiteModel
from blistercli.physics.gel import Gel


@dataclass(frozen=True)
class Critical:
    """A case's pressure maximum for its mean defect, and its skin's modulus."""

    v_c: float              # critical V/R0^3
    p_c: float              # critical P R0/(mu H)
    v_d: float              # delamination onset V/R^3 (inf: none)
    V_c_m3: float
    P_c_Pa: float
    E_Pa: float


@dataclass(frozen=True, kw_only=True)
class CaseSetup:
    """Everything one case's replicates share (computed once per case)."""

    label: str
    kind: str               # "rho-T" or "alpha"
    rho_rel: float
    T_K: float
    alpha: float
    v_c: float              # critical V/R0^3 of the mean defect
    p_c: float              # critical P R0/(mu H)
    v_d: float              # delamination onset V/R^3 (inf: none)
    V_c_m3: float
    P_c_Pa: float
    l_over_lc: float        # l / l_c of eq. 9
    vc_over_vs: float       # V_c / V_s, V_s = N^2 V_g: the sites share one gel
    J_s: float
    t_end: float            # alpha cases: when the water is in (rho-T cases run until they stall)
    gel: Gel = None         # rho-T cases: the gel that feeds the sites
    R0_m: float = np.nan    # the case's mean defect radius [m]
    injected_per_site: float = np.nan   # alpha cases: the water injected per site by t_end [V_c]
    E_Pa: float = np.nan    # the case's skin Young's modulus [Pa]

    def feed(self):
        """How the gel feeds the sites (lattice.integrate.Feed)."""
        if self.kind == "alpha":
            return Feed(alpha=self.alpha)
        terms = self.gel.kernel_terms(self.rho_rel * RHO0, self.T_K, self.J_s, self.P_c_Pa)
        return Feed(l_over_lc=self.l_over_lc, vc_over_vs=self.vc_over_vs, gel=terms)

    def site_model(self, curve, radii):
        return SiteModel(curve, self.v_c, self.p_c, self.v_d, radii)


def case_setups(spec, curve):
    """One :class:`CaseSetup` per rho-T case and per alpha value of ``spec`` (a
    :class:`~blistercli.config.spec.RunSpec`).

    An alpha case injects ``spec.read.water_fraction`` times the water each site's gel
    holds, V_g (1 - 1/J_s) with the J_s of ``spec.alpha_reference``: what a gel of that
    size can give at most (all of its water)."""
    model, lattice = spec.model, spec.lattice
    model.skin.check_curve(curve)
    labels = case_labels(spec)
    out = []

    def critical(model, rho_rel, T):
        V_c, P_c, v_d, mu = model.skin.critical(curve, rho_rel * RHO0, T)
        V_c, P_c, v_d, mu = (float(np.ravel(x)[0]) for x in (V_c, P_c, v_d, mu))
        R0, H = model.skin.R0_m, model.skin.H_m
        return Critical(V_c / R0**3, P_c * R0 / (mu * H), v_d, V_c, P_c, 3.0 * mu)

    def shared(c):
        return dict(v_c=c.v_c, p_c=c.p_c, v_d=c.v_d, V_c_m3=c.V_c_m3, P_c_Pa=c.P_c_Pa, E_Pa=c.E_Pa)

    for i, case in enumerate(spec.cases):
        own = case_model(model, case)
        c = critical(own, case.rho_rel, case.T_K)
        out.append(CaseSetup(label=labels[i], kind="rho-T", rho_rel=case.rho_rel, T_K=case.T_K, alpha=np.nan,
                             l_over_lc=spec.l_over_lc, vc_over_vs=c.V_c_m3 / (model.gel_volume_m3 * lattice.n_sites),
                             J_s=float(model.gel.swollen_ratio(case.rho_rel * RHO0)[0]), t_end=np.inf,
                             gel=model.gel, R0_m=own.skin.R0_m, **shared(c)))
    ref = spec.alpha_reference
    c = critical(model, ref.rho_rel, ref.T_K)
    J_s = float(model.gel.swollen_ratio(ref.rho_rel * RHO0)[0])
    water = spec.read.water_fraction * model.gel_volume_m3 * (1.0 - 1.0 / J_s) / c.V_c_m3       # [V_c] per site
    for i, a in enumerate(spec.alphas):
        out.append(CaseSetup(label=labels[len(spec.cases) + i], kind="alpha", rho_rel=np.nan, T_K=np.nan, alpha=a,
                             l_over_lc=1.0, vc_over_vs=0.0, J_s=J_s, t_end=water / a, R0_m=model.skin.R0_m,
                             injected_per_site=water, **shared(c)))
    return out


def _number(x):
    """Two decimals where they are exact, all the digits that matter where not."""
    return f"{x:.2f}" if abs(float(f"{x:.2f}") - x) < 1e-12 else f"{x:g}"


def case_labels(spec):
    """The name of each case, rho-T cases then alpha values: what it is (``rho0.80_T312K``,
    ``alpha1.00``), with ``_2``, ``_3`` ... on repeats (cases that differ only in their skin)."""
    names = [f"rho{_number(c.rho_rel)}_T{c.T_K:g}K" for c in spec.cases] + [f"alpha{_number(a)}" for a in spec.alphas]
    seen, out = {}, []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name}_{seen[name]}")
    return out


def case_model(model, case):
    """The :class:`BlisterModel` of one rho-T case: the run's, with the case's own skin keys."""
    return model.with_values({f"skin.{k}": v for k, v in case.skin}) if case.skin else model
