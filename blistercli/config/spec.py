"""Resolved configs as frozen objects: the only thing below the config layer sees.

A command validates its YAML once (:mod:`blistercli.config.schema`), fills in every
default and derived value, and turns the result into the objects of this module and
the model objects of the physics and the lattice (:class:`BlisterModel`,
:class:`Lattice`, :class:`Integrator`). The resolved dict travels with them only as
``resolved`` and ``hash``: what the outputs record, never read for parameters.
"""
from dataclasses import dataclass, field

from blistercli.lattice.integrate import Integrator
from blistercli.lattice.network import Lattice
from blistercli.physics.gel import CHI_MODELS, ELASTIC_PREFACTORS, Gel
from blistercli.physics.single_blister import BlisterModel
from blistercli.physics.skin import SkinParams


@dataclass(frozen=True)
class Condition:
    """One bath condition: crosslink density rho/rho0 [-] and temperature T [K], and the
    skin keys in which this case differs from the run's skin ((key, value) pairs)."""

    rho_rel: float
    T_K: float
    skin: tuple = ()


@dataclass(frozen=True)
class ReadPoints:
    """When a count is read (docs/model.md, "Reading the count").

    Parameters
    ----------
    stall_fraction : float       rho-T: the stall read, the gel's influx below this fraction of its peak [-]
    late_stall_fraction : float  rho-T: the drive is over; the run then settles [-]
    water_fraction : float       alpha: read, and stop, once this multiple of each site's water is in [-]
    at : str                     rho-T: "end" (the settled end state) or "stall": what the density columns give
    settle_tolerance : float     settled: over a doubling of time, the count unchanged, the volumes
                                 moved by less than this fraction of the water, no site falling [-]
    settle_max_tau : float       settling stops at this time [tau]
    """

    stall_fraction: float
    late_stall_fraction: float
    water_fraction: float
    at: str = "end"
    settle_tolerance: float = 1e-3
    settle_max_tau: float = 1e5


@dataclass(frozen=True)
class RunSpec:
    """A resolved ensemble run (``blister ensemble``, and each evaluation of ``calibrate``).

    Parameters
    ----------
    name, seed, replicates, n_jobs
        The run's name, its root seed, the seeds per case, joblib's workers.
    model : BlisterModel
        The gel, the skin and V_g, the swollen gel per site [m^3].
    l_over_lc : float
        l/l_c of eq. 9, site-to-site over gel-to-site Darcy path [-].
    lattice : Lattice
    integrator : Integrator
    read : ReadPoints
    cases : tuple of Condition
        rho-T cases (Darcy influx from the gel, eq. 9).
    alphas : tuple of float
        Prescribed-influx cases (eq. 8) [-].
    alpha_reference : Condition
        The skin state that sets P_c and g0 for the alpha cases.
    specimen_m : tuple
        The specimen's (diameter, length) [m]: figures draw the patch on it.
    resolved : dict
        The resolved config, as config.yaml and the outputs record it.
    hash : str
        Its hash (store.stamps.config_hash), stamped on every output.
    """

    name: str
    seed: int
    replicates: int
    n_jobs: int
    model: BlisterModel
    l_over_lc: float
    lattice: Lattice
    integrator: Integrator
    read: ReadPoints
    cases: tuple
    alphas: tuple
    alpha_reference: Condition
    specimen_m: tuple
    resolved: dict = field(repr=False, compare=False)
    hash: str = ""

    @property
    def full_density_per_mm2(self):
        """The density with every site inflated, 1 / spacing^2 [1/mm^2]."""
        return 1.0 / (self.lattice.spacing_m * 1e3) ** 2


def skin_params(section, gel=None):
    """A validated ``skin`` section as a :class:`SkinParams` made of ``gel`` (a :class:`Gel`,
    which the collapse law reads)."""
    return SkinParams(**section, gel=gel)


def gel_model(section):
    """A validated ``gel`` section as a :class:`Gel`."""
    return Gel(CHI_MODELS[section["chi_model"]], ELASTIC_PREFACTORS[section["elastic_prefactor"]],
               section["T_ref_K"], section["reference_swelling"])


def blister_model(resolved):
    """The :class:`BlisterModel` of a resolved config with ``skin``, ``gel`` and ``site``."""
    gel = gel_model(resolved["gel"])
    return BlisterModel(gel, skin_params(resolved["skin"], gel), resolved["site"]["gel_volume_m3"])


def lattice(section):
    """A validated ``lattice`` section as a :class:`Lattice`."""
    return Lattice(**section)


def integrator(section):
    """A resolved ``integrator`` section as an :class:`Integrator`."""
    return Integrator(**section)


def read_points(section):
    return ReadPoints(**section)


def condition(section):
    return Condition(float(section["rho_rel"]), float(section["T_K"]), tuple(sorted(section.get("skin", {}).items())))


def run_spec(resolved, hash_):
    """The :class:`RunSpec` of a resolved ensemble config."""
    return RunSpec(
        name=resolved["name"], seed=resolved["seed"], replicates=resolved["replicates"],
        n_jobs=resolved["n_jobs"], model=blister_model(resolved),
        l_over_lc=resolved["site"]["l_over_lc"],
        lattice=lattice(resolved["lattice"]), integrator=integrator(resolved["integrator"]),
        read=read_points(resolved["read"]), cases=tuple(condition(c) for c in resolved["cases"]),
        alphas=tuple(float(a) for a in resolved["alpha"]),
        alpha_reference=condition(resolved["alpha_reference"]),
        specimen_m=(resolved["specimen"]["diameter_m"], resolved["specimen"]["length_m"]), resolved=resolved,
        hash=hash_)
