"""The shared config sections: one schema for the skin, the gel, the site, the lattice
and the specimen, read by every command.

Each parameter has one name, one range, one default and one unit wherever it
appears (``blister pv-table``, ``phase-diagram``, ``ensemble``, ``calibrate``;
docs/glossary.md). Choice lists come from the registries that implement them, so a
new chi model or integrator is offered as soon as it exists.

The defects' spacing is a property of the gel's surface (``lattice.spacing_m``), not
of the specimen: the N x N lattice is a representative periodic patch of that surface,
and ``lattice.sites`` only sets how large the patch is. The specimen (Sec. 2.1: a
cylinder 10 mm across and 50 mm long) sets the gel each site draws on: its volume per
unit surface times l^2, V_g = (V_specimen / A_specimen) l^2 (:func:`resolve_geometry`).
"""
import logging
import math
from dataclasses import replace

from blistercli.config.schema import Field, validate
from blistercli.errors import InputError
from blistercli.constants import DEFECT_RADIUS, RHO_REL_RANGE, SKIN_THICKNESS, T_PREPARATION, T_RANGE_K
from blistercli.lattice.network import DIAGONALS
from blistercli.physics.gel import CHI_MODELS, ELASTIC_PREFACTORS, REFERENCE_SWELLINGS
from blistercli.physics.skin import (DEFAULT_MATERIAL, DEFAULT_MODULUS_LAW, MATERIALS, MODULUS_LAWS,
                                     RUBBER_EXTENSIBILITY, SEMIDILUTE_EXPONENT)

# The null modulus_factor and l_over_lc, per (material, modulus law). The neo-Hookean
# skin's are calibrations (docs/model.md, "Calibration"): fitted by `blister calibrate
# observations/paper-experiment.yaml` with that law and rounded, at moduli of 37-308 MPa,
# outside a polymer skin's range. The Gent skin takes the paper's own numbers, none fitted:
# E = 3 rho R T (Sec. 2.1, modulus_factor 1: 0.4-1.9 MPa over the experiments) and
# l/l_c = 0.79 (Sec. 4). docs/paper-comparison.md has both.
CALIBRATED = {("neo-hookean", "constant"): {"modulus_factor": 121.0, "l_over_lc": 0.15},
              ("neo-hookean", "collapse"): {"modulus_factor": 87.0, "l_over_lc": 0.1},
              ("gent", "constant"): {"modulus_factor": 1.0, "l_over_lc": 0.79},
              ("gent", "collapse"): {"modulus_factor": 1.0, "l_over_lc": 0.79}}


def calibration_of(skin):
    """{modulus_factor, l_over_lc} that null keys take for a skin section (or case skin keys
    merged over it): its material's and modulus law's."""
    return CALIBRATED[skin.get("material", DEFAULT_MATERIAL), skin.get("modulus_law", DEFAULT_MODULUS_LAW)]


SKIN = {
    "R0_m": Field(float, default=DEFECT_RADIUS, low=1e-7, high=0.1, unit="m",
                  help="mean defect (initial neck) radius"),
    "H_m": Field(float, default=SKIN_THICKNESS, low=1e-9, high=0.01, unit="m", help="skin thickness"),
    "G0_J_per_m2": Field(float, default=math.inf, low=0.0, high=math.inf, unit="J/m^2",
                         help="adhesion energy; .inf: never delaminates (the paper's Fig. 4: 0.05)"),
    "modulus_factor": Field(float, optional=True, low=1e-3, high=1e6, unit="1",
                            help="skin E = modulus_factor x 3 rho R T of the case (x the law's factor; "
                                 "the paper's E: 1); null: the calibration of the modulus law"),
    "E_Pa": Field(float, optional=True, low=1e-3, high=1e12, unit="Pa",
                  help="skin Young's modulus; overrides modulus_factor and modulus_law when given"),
    "modulus_law": Field(str, default=DEFAULT_MODULUS_LAW, choices=MODULUS_LAWS,
                         help="constant: E = modulus_factor 3 rho R T (the paper's); collapse: that "
                              "x (phi_eq(T)/phi_eq(310 K))^collapse_exponent, a skin stiffening as its gel collapses"),
    "collapse_exponent": Field(float, default=SEMIDILUTE_EXPONENT, low=0.0, high=10.0, unit="1",
                               help="nu of the collapse law (9/4: semidilute scaling)"),
    "material": Field(str, default=DEFAULT_MATERIAL, choices=MATERIALS,
                      help="the skin's strain energy: neo-hookean (the paper's) or gent (stiffens as "
                           "its chains reach the extensibility J_m)"),
    "extensibility": Field(float, default=RUBBER_EXTENSIBILITY, low=1e-2, high=1e5, unit="1",
                           help="Gent's J_m, the largest I1 - 3 the skin's network admits (gent only; "
                                "97.2: rubber, Gent 1996; a pressure maximum needs J_m > 70.7)"),
}
# keys that choose the master curve: one curve per run, so a case cannot change them
RUN_SKIN_KEYS = ("material", "extensibility")
GEL = {
    "chi_model": Field(str, default="paper", choices=tuple(CHI_MODELS),
                       help="paper: chi0 + chi1 T (Sec. 2.1); cai-suo: chi(T, phi)"),
    "elastic_prefactor": Field(str, default="paper", choices=tuple(ELASTIC_PREFACTORS),
                               help="paper: P_e = 3 rho R T (...) as eq. 1 prints it; flory: rho R T"),
    "T_ref_K": Field(float, default=T_PREPARATION, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K",
                     help="temperature of the swollen reference state J_s"),
    "reference_swelling": Field(str, default="rho0", choices=REFERENCE_SWELLINGS,
                                help="J_s: rho0's for every rho (one as-prepared gel), or each rho's own"),
}
# What one defect draws on: its share of the gel and the Darcy path to it.
SITE = {
    "gel_volume_m3": Field(float, optional=True, low=1e-20, high=1.0, unit="m^3",
                           help="swollen gel V_g feeding one site; null: the specimen's "
                                "volume per unit surface x spacing^2"),
    "l_over_lc": Field(float, optional=True, low=1e-3, high=1e3, unit="1",
                       help="l/l_c of eq. 9, site-to-site over gel-to-site Darcy path; null: the "
                            "calibration of the modulus law (eq. 9's own l_c = V_c^(1/3) gives spacing / V_c^(1/3))"),
}
SPECIMEN = {
    "diameter_m": Field(float, default=0.01, low=1e-4, high=1.0, unit="m",
                        help="diameter of the cylindrical specimen (Sec. 2.1: 1 cm)"),
    "length_m": Field(float, default=0.05, low=1e-4, high=10.0, unit="m",
                      help="length of the specimen (Sec. 2.1: 5 cm)"),
}
# The defect spacing l [m]: 400 defects over the paper's specimen's surface (its square
# root / 20, 2.078 mm, as 3 figures), the lattice the model was calibrated on. The paper's
# Sec. 4 lays 20 x 20 defects over a 5 cm square: l = 2.5 mm (configs/paper/fig8.yaml).
DEFECT_SPACING_M = 2.08e-3
LATTICE = {
    "sites": Field(int, default=20, low=2, high=400, unit="1", help="N, for an N x N periodic lattice"),
    "spacing_m": Field(float, default=DEFECT_SPACING_M, low=1e-7, high=1.0, unit="m",
                       help="defect spacing l, a property of the gel's surface (sites sets the patch size)"),
    "diagonal": Field(str, default="paper", choices=tuple(DIAGONALS),
                      help="paper: all 8 neighbours at l; geometric: diagonals at sqrt(2) l"),
    "defect_spread": Field(float, default=0.1, low=0.0, high=0.3, unit="1",
                           help="standard deviation of R/R0 (Normal, redrawn below 0.05)"),
}
# One condition: every schema that names a crosslink density and a temperature uses these.
RHO_REL = Field(float, low=RHO_REL_RANGE[0], high=RHO_REL_RANGE[1], unit="1",
                help="crosslink density rho / rho0, rho0 = 103.02 mol/m^3")
T_K = Field(float, low=T_RANGE_K[0], high=T_RANGE_K[1], unit="K", help="bath temperature")
CASE = {"rho_rel": RHO_REL, "T_K": T_K}
# a case's own skin keys, which replace those of the top-level skin section for that case
SKIN_OVERRIDES = {k: replace(f, default=None, optional=True) for k, f in SKIN.items() if k not in RUN_SKIN_KEYS}
CASE_SKIN = Field(dict, items=SKIN_OVERRIDES, help="skin keys in which this case differs from the top-level skin")
SECTIONS = {"skin": SKIN, "gel": GEL, "site": SITE, "lattice": LATTICE, "specimen": SPECIMEN}
# keys of earlier layouts that moved between the shared sections, with where they are now
MOVED = {"gel.volume_per_site_m3": "site.gel_volume_m3", "gel.gel_volume_per_site_m3": "site.gel_volume_m3",
         "gel.l_over_lc": "site.l_over_lc",
         "lattice.domain": "lattice.spacing_m (the defects' spacing, a property of the gel's surface: "
                           "default 2.08e-3; the paper's Sec. 4, 5 cm / 20 sites: 2.5e-3)",
         # not moved, but the run's alone: one master curve per run
         **{f"cases[].skin.{k}": f"the run's skin.{k} (one master curve per run: a case cannot change it)"
            for k in RUN_SKIN_KEYS}}


def case_fields(**defaults):
    """CASE, with defaults where a schema gives them (e.g. the pv-table's rho_rel 1, 320 K)."""
    return {k: replace(f, default=defaults[k]) if k in defaults else f for k, f in CASE.items()}


def resolve_calibrated(cfg):
    """Fill in a null ``skin.modulus_factor`` (and ``site.l_over_lc``, where the config has
    a site section) with the calibration of the config's modulus law, in place; returns
    ``cfg``. Idempotent."""
    skin = cfg["skin"]
    for section, key in (("skin", "modulus_factor"), ("site", "l_over_lc")):
        if section in cfg and cfg[section][key] is None:
            cfg[section][key] = calibration_of(skin)[key]
    return cfg


def warn_unused_extensibility(raw, skin):
    """A J_m given for a neo-Hookean skin, which has none, is said (it changes nothing)."""
    given = (raw.get("skin") or {}) if isinstance(raw, dict) else {}
    if isinstance(given, dict) and given.get("extensibility") is not None and skin["material"] != "gent" \
            and given["extensibility"] != SKIN["extensibility"].default:
        logging.getLogger("blistercli").warning(
            "skin.extensibility = %s is not used: the %s skin has no extensibility (skin.material: gent has)",
            given["extensibility"], skin["material"])


def fixes_modulus(resolved):
    """Where a resolved config of any command fixes the skin's modulus outright (skin.E_Pa,
    or a case's): "skin.E_Pa", "a case's skin.E_Pa", or None."""
    if (resolved.get("skin") or {}).get("E_Pa") is not None:
        return "skin.E_Pa"
    cases = resolved.get("cases") or []
    return "a case's skin.E_Pa" if any((c.get("skin") or {}).get("E_Pa") is not None for c in cases) else None


def refuse_both_moduli(skin, where):
    """E_Pa fixes the modulus: a modulus_factor beside it would be ignored without a word."""
    if skin.get("E_Pa") is not None and skin.get("modulus_factor") is not None:
        raise InputError(where, "gives both E_Pa and modulus_factor, and E_Pa fixes the modulus (the factor "
                         "would be ignored)", "give one of them")


def case_skin(case, skin, where, given_factor=True):
    """The overrides a case gives (its non-null skin keys), checked merged with the run's
    ``skin`` section; returns them (in place of the case's full list of keys). A case that
    names another modulus law and no factor, in a run whose factor was not given, takes
    that law's calibrated factor."""
    given = {k: v for k, v in (case.get("skin") or {}).items() if v is not None}
    refuse_both_moduli(given, where)
    if not given_factor and given.get("modulus_law", skin["modulus_law"]) != skin["modulus_law"]:
        given.setdefault("modulus_factor", calibration_of(dict(skin, **given))["modulus_factor"])
    validate(dict(skin, **given), SKIN, where)
    return given


def section_fields(name):
    """``name: Field(dict, ...)`` for a config schema that holds a shared section."""
    return Field(dict, items=SECTIONS[name], help=f"the shared {name} parameters (docs/glossary.md)")


def shared_schema(*names):
    """{name: section_fields(name)} for the shared sections a command reads."""
    return {name: section_fields(name) for name in names}


def specimen_volume_and_area(specimen):
    """(V [m^3], A [m^2]) of the cylindrical specimen, ends included."""
    r, L = 0.5 * specimen["diameter_m"], specimen["length_m"]
    return math.pi * r * r * L, 2.0 * math.pi * r * L + 2.0 * math.pi * r * r


def resolve_geometry(cfg):
    """Fill in ``site.gel_volume_m3`` where it is null, in place, from the ``specimen`` and
    the spacing; returns ``cfg``. Idempotent: resolving a resolved config changes nothing."""
    lat, site, spec = cfg["lattice"], cfg["site"], cfg["specimen"]
    volume, area = specimen_volume_and_area(spec)
    if site["gel_volume_m3"] is None:
        site["gel_volume_m3"] = volume / area * lat["spacing_m"] ** 2
    return cfg
