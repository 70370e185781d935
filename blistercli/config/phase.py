"""The phase-diagram config: what ``blister phase-diagram`` reads, resolved once.

A ``grid`` section (the rho-T ranges, the boundary temperatures) and the shared
``skin``, ``gel``, ``site``, ``lattice`` and ``specimen`` sections (docs/glossary.md;
the lattice sets the largest-defect criterion, the site the gel per defect).
"""
from dataclasses import dataclass, field, replace

from blistercli.config import sections
from blistercli.config.schema import Field, validate
from blistercli.config.spec import blister_model, condition, lattice
from blistercli.errors import InputError
from blistercli.lattice.network import Lattice
from blistercli.physics.single_blister import BlisterModel
from blistercli.store.stamps import config_hash

GRID = {
    "rho_rel_min": replace(sections.RHO_REL, default=0.5, help="lowest rho/rho0 of the grid"),
    "rho_rel_max": replace(sections.RHO_REL, default=2.3, help="highest rho/rho0 of the grid"),
    "rho_points": Field(int, default=60, low=2, high=2000, help="grid points in rho"),
    "T_min_K": replace(sections.T_K, default=305.0, help="lowest temperature of the grid"),
    "T_max_K": replace(sections.T_K, default=335.0, help="highest temperature of the grid"),
    "T_points": Field(int, default=61, low=2, high=2000, help="grid points in T"),
    "boundary_T_K": Field(list, default=[310.0, 320.0, 330.0], items=sections.T_K,
                          help="temperatures at which rho_c of each criterion is solved for (the table, "
                               "Figs. 5a and 6b); Fig. 6a's lattice line is solved across the map"),
}
SCHEMA = dict({"grid": Field(dict, items=GRID),
               "conditions": Field(list, default=[], items=sections.CASE,
                                   help="the user's conditions, marked on the figures")},
              **sections.shared_schema("skin", "gel", "site", "lattice", "specimen"))
MOVED = dict({k: f"grid.{k}" for k in GRID},
             **{k: f"gel.{k}" for k in sections.GEL},
             **{k: f"skin.{k}" for k in ("R0_m", "H_m", "G0_J_per_m2")},
             **sections.MOVED,
             skin_modulus_factor="skin.modulus_factor", gel_volume_m3="site.gel_volume_m3")


@dataclass(frozen=True)
class Grid:
    """The rho-T grid [-, K] and the boundary temperatures [K]."""

    rho_rel_min: float
    rho_rel_max: float
    rho_points: int
    T_min_K: float
    T_max_K: float
    T_points: int
    boundary_T_K: tuple


@dataclass(frozen=True)
class PhaseSpec:
    """A resolved phase-diagram config."""

    grid: Grid
    model: BlisterModel
    lattice: Lattice
    conditions: tuple               # of Condition: marked on the figures
    resolved: dict = field(repr=False, compare=False)
    hash: str = ""


def resolve(raw):
    """The :class:`PhaseSpec` of a raw config."""
    cfg = validate(raw, SCHEMA, moved=MOVED)
    sections.refuse_both_moduli(cfg["skin"], "skin")
    sections.warn_unused_extensibility(raw, cfg["skin"])
    cfg = sections.resolve_calibrated(sections.resolve_geometry(cfg))
    g = cfg["grid"]
    for lo, hi in (("rho_rel_min", "rho_rel_max"), ("T_min_K", "T_max_K")):
        if g[lo] >= g[hi]:
            raise InputError(f"grid.{lo}", f"must be below grid.{hi} ({g[lo]:g} >= {g[hi]:g})",
                             "swap or widen the range")
    grid = Grid(**dict(g, boundary_T_K=tuple(g["boundary_T_K"])))
    return PhaseSpec(grid, blister_model(cfg), lattice(cfg["lattice"]),
                     tuple(condition(c) for c in cfg["conditions"]), cfg, config_hash(cfg))


def conditions_outside(spec):
    """[(rho_rel, T_K)] of the spec's conditions that lie outside its grid (off Fig. 6a)."""
    g = spec.grid
    return [(c.rho_rel, c.T_K) for c in spec.conditions
            if not (g.rho_rel_min <= c.rho_rel <= g.rho_rel_max and g.T_min_K <= c.T_K <= g.T_max_K)]
