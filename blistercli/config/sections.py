"""The shared parameters: one schema for the skin, the gel and the lattice, used by
every command, and the model objects the physics takes.

Each parameter has one name, one range, one default and one unit wherever it
appears (``blister pv-table``, ``phase-diagram``, ``ensemble``, ``calibrate``). The
defaults are the calibration of docs/model.md; :func:`blister_model` and
:func:`lattice` turn validated sections into :class:`BlisterModel` and
:class:`Lattice`, so the physics never reads a config.

The geometry follows the specimen (Sec. 2.1: a cylinder 10 mm across and 50 mm
long): unless given, the lattice spacing is the one that lays ``lattice.sites``^2
defects over a domain (the specimen's surface, or the paper's 5 cm square), and the
gel each site draws on is the specimen's volume shared by the sites covering its
surface, V_g = (V_specimen / A_specimen) l^2 (:func:`resolve_geometry`).
"""
import math

from blistercli.constants import DEFECT_RADIUS, RHO_REL_RANGE, SKIN_THICKNESS, T_PREPARATION, T_RANGE_K
from blistercli.config.schema import Field

# The calibration (docs/model.md, "Calibration"): the skin modulus factor (where blisters
# appear) and l/l_c (how strongly they compete) are fitted by `blister calibrate
# observations/paper-experiment.yaml` and rounded (down, for l/l_c: the fit sits at the
# largest value that keeps the experiments' trends); docs/paper-comparison.md has the fit.
# The rest are stated choices.
CALIBRATED_MODULUS_FACTOR = 121.0
CALIBRATED_L_OVER_LC = 0.15

SKIN = {
    "R0_m": Field(float, default=DEFECT_RADIUS, low=1e-7, high=0.1, unit="m",
                  help="mean defect (initial neck) radius"),
    "H_m": Field(float, default=SKIN_THICKNESS, low=1e-9, high=0.01, unit="m", help="skin thickness"),
    "G0_J_per_m2": Field(float, default=math.inf, low=0.0, high=math.inf, unit="J/m^2",
                         help="adhesion energy; .inf: never delaminates (the paper's Fig. 4: 0.05)"),
    "modulus_factor": Field(float, default=CALIBRATED_MODULUS_FACTOR, low=1e-3, high=1e6, unit="1",
                            help="skin E = modulus_factor x 3 rho R T of the case (the paper's E: 1)"),
    "E_Pa": Field(float, optional=True, low=1e-3, high=1e12, unit="Pa",
                  help="skin Young's modulus; overrides modulus_factor when given"),
}
GEL = {
    "chi_model": Field(str, default="paper", choices=("paper", "cai-suo"),
                       help="paper: chi0 + chi1 T (Sec. 2.1); cai-suo: chi(T, phi)"),
    "elastic_prefactor": Field(str, default="paper", choices=("paper", "flory"),
                               help="paper: P_e = 3 rho R T (...) as eq. 1 prints it; flory: rho R T"),
    "T_ref_K": Field(float, default=T_PREPARATION, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K",
                     help="temperature of the swollen reference state J_s"),
    "reference_swelling": Field(str, default="rho0", choices=("rho0", "per-rho"),
                                help="J_s: rho0's for every rho (one as-prepared gel), or each rho's own"),
    "volume_per_site_m3": Field(float, optional=True, low=1e-20, high=1.0, unit="m^3",
                                help="swollen gel V_g feeding one site; null: the specimen's "
                                     "volume per unit surface x spacing^2"),
    "l_over_lc": Field(float, default=CALIBRATED_L_OVER_LC, low=1e-3, high=1e3, unit="1",
                       help="l/l_c of eq. 9, site-to-site over gel-to-site Darcy path (calibrated; "
                            "eq. 9's own l_c = V_c^(1/3) gives spacing / V_c^(1/3))"),
}
SPECIMEN = {
    "diameter_m": Field(float, default=0.01, low=1e-4, high=1.0, unit="m",
                        help="diameter of the cylindrical specimen (Sec. 2.1: 1 cm)"),
    "length_m": Field(float, default=0.05, low=1e-4, high=10.0, unit="m",
                      help="length of the specimen (Sec. 2.1: 5 cm)"),
}
# the domains an N x N lattice can cover when lattice.spacing_m is not given
DOMAINS = ("specimen", "paper")
PAPER_DOMAIN_EDGE_M = 0.05              # Sec. 4: "a square domain of edge length 5 cm"
LATTICE = {
    "sites": Field(int, default=20, low=2, high=400, unit="1", help="N, for an N x N periodic lattice"),
    "spacing_m": Field(float, optional=True, low=1e-7, high=1.0, unit="m",
                       help="defect spacing l; null: the domain's edge / sites"),
    "domain": Field(str, default="specimen", choices=DOMAINS,
                    help="what the sites cover when spacing_m is null: the specimen's surface "
                         "(a square of its area) or the paper's 5 cm square (Sec. 4)"),
    "diagonal": Field(str, default="paper", choices=("paper", "geometric"),
                      help="paper: all 8 neighbours at l; geometric: diagonals at sqrt(2) l"),
    "defect_spread": Field(float, default=0.1, low=0.0, high=0.3, unit="1",
                           help="standard deviation of R/R0 (Normal, redrawn below 0.05)"),
}
CASE = {
    "rho_rel": Field(float, low=RHO_REL_RANGE[0], high=RHO_REL_RANGE[1], unit="1",
                     help="crosslink density rho / rho0, rho0 = 103.02 mol/m^3"),
    "T_K": Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K", help="bath temperature"),
}
SECTIONS = {"skin": SKIN, "gel": GEL, "lattice": LATTICE, "specimen": SPECIMEN}


def defaults_of(name):
    """The shared section ``name`` with every default filled in."""
    from blistercli.config.schema import defaults
    return defaults(SECTIONS[name])


def section_fields(name):
    """``name: Field(dict, ...)`` for a config schema that holds a shared section."""
    return Field(dict, items=SECTIONS[name], help=f"the shared {name} parameters (docs/glossary.md)")


def specimen_volume_and_area(specimen):
    """(V [m^3], A [m^2]) of the cylindrical specimen, ends included."""
    r, L = 0.5 * specimen["diameter_m"], specimen["length_m"]
    return math.pi * r * r * L, 2.0 * math.pi * r * L + 2.0 * math.pi * r * r


def resolve_geometry(cfg):
    """Fill in ``lattice.spacing_m`` and ``gel.volume_per_site_m3`` where they are null, in
    place, from the ``specimen`` and ``lattice.domain``; returns ``cfg``. Idempotent:
    resolving a resolved config changes nothing."""
    lat, gel, spec = cfg["lattice"], cfg["gel"], cfg["specimen"]
    volume, area = specimen_volume_and_area(spec)
    if lat["spacing_m"] is None:
        edge = math.sqrt(area) if lat["domain"] == "specimen" else PAPER_DOMAIN_EDGE_M
        lat["spacing_m"] = edge / lat["sites"]
    if gel["volume_per_site_m3"] is None:
        gel["volume_per_site_m3"] = volume / area * lat["spacing_m"] ** 2
    return cfg


def skin_params(skin):
    """A validated ``skin`` section as a :class:`SkinParams`."""
    from blistercli.physics.skin import SkinParams
    return SkinParams(**skin)


def gel_model(gel):
    """A validated ``gel`` section as a :class:`Gel` (the volume per site and l/l_c
    belong to the blister and the lattice, not to the gel's equation of state)."""
    from blistercli.physics.gel import CHI_MODELS, ELASTIC_PREFACTORS, Gel
    return Gel(CHI_MODELS[gel["chi_model"]], ELASTIC_PREFACTORS[gel["elastic_prefactor"]],
               gel["T_ref_K"], gel["reference_swelling"])


def blister_model(cfg):
    """The :class:`BlisterModel` of a config holding validated ``skin`` and ``gel`` sections."""
    from blistercli.physics.single_blister import BlisterModel
    return BlisterModel(gel_model(cfg["gel"]), skin_params(cfg["skin"]), cfg["gel"]["volume_per_site_m3"])


def lattice(section):
    """A validated ``lattice`` section as a :class:`Lattice`."""
    from blistercli.lattice.network import Lattice
    return Lattice(**section)
