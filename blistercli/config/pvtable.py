"""The pv-table config: what ``blister pv-table`` reads, resolved once.

A case is a crosslink density and temperature with the shared ``skin`` section
(docs/glossary.md) and, per case, the skin keys that differ from it, so the same
case here, in ``phase-diagram`` and in ``ensemble`` is the same skin with the same
critical point. Repeated command-line options form the cartesian product of cases
(:func:`cases_from_options`).
"""
import copy
from dataclasses import dataclass, field
from itertools import product

from blistercli.config import sections
from blistercli.config.schema import Field, validate
from blistercli.config.spec import gel_model, skin_params
from blistercli.physics import fixed_neck, master
from blistercli.physics.skin import SkinParams
from blistercli.store.stamps import config_hash

CASE_DEFAULTS = {"rho_rel": 1.0, "T_K": 320.0}
CASE_SCHEMA = dict(sections.case_fields(**CASE_DEFAULTS), skin=sections.CASE_SKIN)
SCHEMA = {
    "nodes": Field(int, default=fixed_neck.DEFAULT_NODES, low=8, high=200, help="collocation nodes"),
    "v_min": Field(float, default=master.V_MIN, low=1e-6, high=0.05, help="first table volume V/R^3"),
    "v_max": Field(float, default=master.V_MAX, low=8.0, high=1e4, help="last table volume V/R^3"),
    "points_per_decade": Field(int, default=master.POINTS_PER_DECADE[0], low=5, high=2000),
    "skin": sections.section_fields("skin"),
    "gel": sections.section_fields("gel"),
    "cases": Field(list, default=[], items=CASE_SCHEMA),
}
MOVED = {f"cases[].{k}": f"cases[].skin.{k}" for k in sections.SKIN}


@dataclass(frozen=True)
class PVCase:
    """One dimensional case: rho/rho0 [-], T [K] and its whole skin."""

    rho_rel: float
    T_K: float
    skin: SkinParams


@dataclass(frozen=True)
class PVTableSpec:
    """A resolved pv-table config: the master curve's inputs and the cases."""

    master_inputs: dict
    cases: tuple
    resolved: dict = field(repr=False, compare=False)
    hash: str = ""


def cases_from_options(rho_rel=(), T_K=(), **skin_values):
    """The cartesian product of repeated options as case dicts: every crosslink density
    and temperature with every combination of the skin values given (lists per skin key,
    e.g. ``R0_m=[1e-3, 2e-3]``)."""
    keys = [k for k, v in skin_values.items() if v]
    combos = product(*(skin_values[k] for k in keys)) if keys else [()]
    return [{"rho_rel": r, "T_K": t, "skin": dict(zip(keys, combo))}
            for combo in combos for r in (rho_rel or [CASE_DEFAULTS["rho_rel"]])
            for t in (T_K or [CASE_DEFAULTS["T_K"]])]


def resolve(raw):
    """The :class:`PVTableSpec` of a raw config; every case records its whole skin."""
    inputs = validate(raw, SCHEMA, moved=MOVED)
    for i, case in enumerate(inputs["cases"]):
        merged = copy.deepcopy(inputs["skin"])
        merged.update({k: v for k, v in case["skin"].items() if v is not None})
        sections.refuse_both_moduli(merged, f"cases[{i}].skin")
        case["skin"] = sections.resolve_calibrated({"skin": validate(merged, sections.SKIN, f"cases[{i}].skin")})["skin"]
    inputs = sections.resolve_calibrated(inputs)
    sections.warn_unused_extensibility(raw, inputs["skin"])
    gent = inputs["skin"]["material"] == "gent"
    master_inputs = master.master_inputs(**{k: inputs[k] for k in ("nodes", "v_min", "v_max", "points_per_decade")},
                                         extensibility=inputs["skin"]["extensibility"] if gent else float("inf"))
    gel = gel_model(inputs["gel"])        # what a collapse law's skin is made of
    cases = tuple(PVCase(c["rho_rel"], c["T_K"], skin_params(c["skin"], gel)) for c in inputs["cases"])
    return PVTableSpec(master_inputs, cases, inputs, config_hash(inputs))
