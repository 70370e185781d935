"""The ensemble config: what ``blister ensemble CONFIG.yaml`` reads, resolved once.

Shared sections (``skin``, ``gel``, ``site``, ``lattice``, ``specimen``) come from
:mod:`blistercli.config.sections`; the rest is the ensemble's own: the cases, the
seeds, the integrator and the read points. :func:`resolve` fills in every default
and returns a :class:`~blistercli.config.spec.RunSpec`; its ``resolved`` dict is what
``config.yaml`` of a run records and its hash what every output is stamped with.
"""
import copy

from blistercli.config import sections
from blistercli.config.schema import Field, load_yaml, validate
from blistercli.config.spec import run_spec
from blistercli.errors import InputError
from blistercli.lattice.integrate import METHODS
from blistercli.lattice.network import ITERATIVE_MIN_SITES, LINEAR_SOLVERS, linear_solver_for

STALL_FRACTION, LATE_STALL_FRACTION = 1e-2, 1e-4
BDF_MAX_RTOL = 1e-4
# The default: BDF at rtol 1e-4. On the shipped sweeps it costs what TR-BDF2 at 1e-3
# costs and lands closer to a tight reference (docs/benchmarks.md, "Choosing the default
# integrator"). A method named without an rtol keeps the rtol it had before that choice.
DEFAULT_RTOL = {"auto": 1e-4, "bdf": 1e-4, "tr-bdf2": 1e-3, "backward-euler": 1e-3}
INTEGRATOR = {
    "method": Field(str, default="auto", choices=("auto",) + METHODS,
                    help="auto (bdf at rtol <= 1e-4, tr-bdf2 above), tr-bdf2 (2nd order, "
                         "L-stable), backward-euler (the paper's) or bdf (orders 1-5; rtol <= 1e-4)"),
    "rtol": Field(float, optional=True, low=1e-8, high=0.1, unit="1",
                  help="local error tolerance; default 1e-4 for auto and bdf, 1e-3 for the others"),
    "linear_solver": Field(str, default="auto", choices=LINEAR_SOLVERS,
                           help=f"auto (iterative from {ITERATIVE_MIN_SITES} sites, direct below), "
                                "direct (factorised) or iterative (MINRES, memory O(sites))"),
}
# When a count is read (docs/model.md, "Reading the count")
READ_AT = ("end", "stall")
SETTLE_TOLERANCE, SETTLE_MAX_TAU = 1e-3, 1e5
READ = {
    "stall_fraction": Field(float, default=STALL_FRACTION, low=1e-8, high=0.5, unit="1",
                            help="rho-T: the count is read when the gel's influx has fallen below this "
                                 "fraction of its peak: the shrinking of the gel stalls (Sec. 2.1, time 4)"),
    "late_stall_fraction": Field(float, default=LATE_STALL_FRACTION, low=1e-10, high=0.5, unit="1",
                                 help="rho-T: where the gel's drive is over (default 100x tighter); the "
                                      "run then goes on until the count settles (the end state)"),
    "at": Field(str, default="end", choices=READ_AT,
                help="rho-T: which count the density columns give: end (the settled end state: the "
                     "count no longer changes) or stall (when the gel stalls, as the experiments photographed)"),
    "settle_tolerance": Field(float, default=SETTLE_TOLERANCE, low=1e-8, high=0.5, unit="1",
                              help="rho-T: settled when, over a doubling of the time, the count did not "
                                   "change, the volumes moved by less than this fraction of the water, and "
                                   "no site is on a falling branch of its P-V curve"),
    "settle_max_tau": Field(float, default=SETTLE_MAX_TAU, low=1e-3, high=1e9, unit="tau",
                            help="rho-T: settling stops at this time, in units of the site-to-site "
                                 "exchange time tau = l V_c/(kappa P_c) (a run not settled by then says so)"),
    "water_fraction": Field(float, default=1.0, low=1e-3, high=1e3, unit="1",
                            help="alpha: read, and stop, once this multiple of the water each site's "
                                 "gel holds, V_g (1 - 1/J_s), has been injected per site"),
}
SCHEMA = {
    "name": Field(str, default="default", help="outputs go to runs/<name>/ unless --out is given"),
    "seed": Field(int, default=12345, low=0, high=2**63 - 1,
                  help="replicate k of case c draws from SeedSequence(seed, spawn_key=(c, k))"),
    "replicates": Field(int, default=20, low=1, high=100000, help="seeds per case"),
    "n_jobs": Field(int, default=1, low=-1, high=1024, help="joblib workers (-1: all cores)"),
    "lattice": sections.section_fields("lattice"),
    "cases": Field(list, default=[], items=dict(sections.CASE, skin=sections.CASE_SKIN),
                   help="rho-T cases: Darcy influx from the gel (eq. 9); each may carry its own skin keys"),
    "grid": Field(dict, items={"rho_rel": Field(list, default=[], items=sections.RHO_REL),
                               "T_K": Field(list, default=[], items=sections.T_K)},
                  help="more rho-T cases: every rho_rel with every T_K (after cases:)"),
    "alpha": Field(list, default=[], items=Field(float, low=1e-4, high=1e4),
                   help="prescribed-influx cases (eq. 8)"),
    "alpha_reference": Field(dict, items=sections.case_fields(rho_rel=1.0, T_K=320.0),
                             help="the skin state that sets P_c and g0 for the alpha cases"),
    "skin": sections.section_fields("skin"),
    "gel": sections.section_fields("gel"),
    "site": sections.section_fields("site"),
    "specimen": sections.section_fields("specimen"),
    "integrator": Field(dict, items=INTEGRATOR),
    "read": Field(dict, items=READ),
}
# keys of earlier layouts, with where they are now
MOVED = {**sections.MOVED,
         "integrator.stall_fraction": "read.stall_fraction",
         "integrator.stop_injected_per_site_Vc": "read.water_fraction (a multiple of the water each site's gel holds)"}


def resolve(raw):
    """The :class:`RunSpec` of a raw config: validated, every default and derived value
    filled in (its ``resolved`` dict is what ``config.yaml`` records)."""
    from blistercli.store.stamps import config_hash
    cfg = resolve_dict(raw)
    return run_spec(cfg, config_hash(cfg))


def resolve_dict(raw):
    """The resolved config dict of a raw config (what :func:`resolve` wraps)."""
    cfg = validate(raw, SCHEMA, moved=MOVED)
    given_factor = cfg["skin"]["modulus_factor"] is not None
    sections.refuse_both_moduli(cfg["skin"], "skin")
    sections.warn_unused_extensibility(raw, cfg["skin"])
    cfg = sections.resolve_calibrated(sections.resolve_geometry(cfg))
    check_run_name(cfg["name"])
    grid = cfg.pop("grid")           # recorded as the cases it stands for
    if bool(grid["rho_rel"]) != bool(grid["T_K"]):
        empty = "rho_rel" if not grid["rho_rel"] else "T_K"
        raise InputError(f"grid.{empty}", "is empty while the other list is not", "give both lists, or neither")
    n_cases = len(cfg["cases"]) + len(grid["rho_rel"]) * len(grid["T_K"]) + len(cfg["alpha"])
    if n_cases > MAX_CASES:
        raise InputError("grid" if grid["rho_rel"] else "cases", f"{n_cases} cases (x {cfg['replicates']} "
                         f"replicates) is more than one run holds ({MAX_CASES})",
                         "split it into several configs, or take a coarser grid")
    cfg["cases"] += [{"rho_rel": r, "T_K": t, "skin": {}} for r in grid["rho_rel"] for t in grid["T_K"]]
    _refuse_repeated(cfg["cases"], len(cfg["cases"]) - len(grid["rho_rel"]) * len(grid["T_K"]))
    _refuse_repeated([{"alpha": a} for a in cfg["alpha"]], len(cfg["alpha"]), "alpha")
    for i, case in enumerate(cfg["cases"]):
        # only the keys a case gives are recorded: a case without its own skin reads as before
        own = sections.case_skin(case, cfg["skin"], f"cases[{i}].skin", given_factor)
        case.pop("skin", None)
        if own:
            case["skin"] = own
    rd = cfg["read"]
    if rd["late_stall_fraction"] > rd["stall_fraction"]:
        raise InputError("read.late_stall_fraction", f"{rd['late_stall_fraction']:g} is above "
                         f"read.stall_fraction = {rd['stall_fraction']:g}",
                         "give a later (smaller) fraction than the read point's")
    check_n_jobs(cfg["n_jobs"], "n_jobs")
    it = cfg["integrator"]
    if it["rtol"] is None:
        it["rtol"] = DEFAULT_RTOL[it["method"]]
    if it["method"] == "auto":                       # the resolved config names the method run
        it["method"] = "bdf" if it["rtol"] <= BDF_MAX_RTOL else "tr-bdf2"
    # the resolved config names the solver run (as it names the method)
    it["linear_solver"] = linear_solver_for(cfg["lattice"]["sites"] ** 2, it["linear_solver"])
    if it["method"] == "bdf" and it["rtol"] > BDF_MAX_RTOL:
        # its low orders let the count drift at loose tolerances (tests/lattice/test_lattice.py)
        raise InputError("integrator.rtol", f"{it['rtol']:g} is too loose for method bdf",
                         f"give rtol <= {BDF_MAX_RTOL:g}, or use method tr-bdf2")
    if not cfg["cases"] and not cfg["alpha"]:
        raise InputError("cases", "no cases and no alpha values", "add cases: [...] or alpha: [...]")
    return cfg


# A run is one folder of parts and one results.h5; 10^4 cases at the default 20 replicates
# are 2 x 10^5 replicates, hours on a workstation: past that, a run is a sweep to split.
MAX_CASES = 10_000


def _refuse_repeated(cases, listed, field="cases"):
    """A condition given twice would run twice under different seeds, as if two cases."""
    seen = {}
    for i, case in enumerate(cases):
        key = repr(sorted((k, v if not isinstance(v, dict) else sorted((a, b) for a, b in v.items() if b is not None))
                          for k, v in case.items()))
        if key in seen:
            where = lambda j: f"{field}[{j}]" if j < listed else "grid:"
            what = ", ".join(f"{k} {v:g}" for k, v in case.items() if isinstance(v, (int, float)))
            raise InputError(field, f"{what} is given twice ({where(seen[key])} and {where(i)})",
                             "give each condition once (more replicates: raise replicates)")
        seen[key] = i


def check_run_name(name, field="name"):
    """A run's name names a folder under runs/; it may not be a path (a shared config
    could otherwise write anywhere the user can)."""
    if not name or name in (".", "..") or any(c in name for c in "/\\\0") or name.startswith("."):
        raise InputError(field, f"{name!r} is not a plain name", "give a name without / or a leading "
                         "dot, or choose the folder with --out DIR")
    if len(name.encode()) > 200:
        raise InputError(field, f"is {len(name.encode())} bytes long", "give a name under 200 bytes")
    return name


def check_n_jobs(n_jobs, field):
    if n_jobs == 0 or n_jobs < -1:
        raise InputError(field, f"{n_jobs} workers is not a number joblib can use",
                         "give 1 or more, or -1 for all cores")
    return n_jobs


def load(path, changes=None, field="config"):
    """The :class:`RunSpec` of an ensemble config file (its ``base:`` chain merged in,
    then ``changes``, dotted keys, applied: --set and --calibration)."""
    return resolve(with_changes(load_raw(path, field), changes or {}))


# a chain of configs deeper than this is a mistake, not a design (and would exhaust the stack)
MAX_BASE_DEPTH = 32


def load_raw(path, field="config", _seen=()):
    """An ensemble config as written, with the config its ``base:`` names (a path relative
    to it) merged underneath: what the file says replaces what the base says, section by
    section and key by key. A base is validated on its own first, so an error in it names
    its file; a section left empty over a base's is refused (it would drop the base's)."""
    from pathlib import Path
    path = Path(path).resolve()
    if path in _seen:
        raise InputError("base", f"{path.name} is its own base (through {' -> '.join(p.name for p in _seen)})",
                         "remove the loop of base: keys")
    if len(_seen) >= MAX_BASE_DEPTH:
        raise InputError("base", f"{_seen[0].name} has a chain of more than {MAX_BASE_DEPTH} bases",
                         "merge some of them into one file")
    raw = load_yaml(path, field)
    base = raw.pop("base", None)
    if base is None:
        return raw
    if not isinstance(base, str):
        raise InputError("base", f"must be the path of an ensemble config, got {base!r}",
                         "write base: other.yaml (relative to this file)")
    below = path.parent / base
    if below.is_dir():
        raise InputError("base", f"{below} is a folder", "give the path of an ensemble config (a YAML file), "
                         "relative to the file that names it")
    if not below.is_file():
        raise InputError("base", f"{below} does not exist", "give the path of an ensemble config, "
                         "relative to the file that names it")
    under = load_raw(below, "base", _seen + (path,))
    try:
        validate(copy.deepcopy(under), SCHEMA, moved=MOVED)
    except InputError as exc:
        raise InputError(f"base ({below.name}): {exc.field}", exc.problem, exc.fix) from None
    for key, value in raw.items():
        if (value is None or value == {}) and isinstance(under.get(key), dict):
            raise InputError(key, f"is empty in {path.name}, which would drop the {key} section of its "
                             f"base {below.name}", f"remove '{key}:' to keep the base's, or give the keys it changes")
    return merge_under(under, raw)


def merge_under(under, over):
    """``over`` merged over ``under``, section by section and key by key (as a base)."""
    out = dict(under)
    for key, value in over.items():
        out[key] = merge_under(under[key], value) if isinstance(value, dict) and isinstance(under.get(key), dict) else value
    return out


def parse_set(items, field="--set"):
    """{dotted key: value} of ``--set key=value`` items (the value read as YAML: 1e-3, true,
    [1, 2] and text all work; ``null`` asks for a key's default). A whole section, a key
    without a value, ``base`` and a key given twice are refused."""
    from blistercli.config.schema import parse_yaml
    out = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise InputError(field, f"{item!r} is not key=value", "write e.g. --set skin.modulus_factor=150")
        if not text.strip():
            raise InputError(field, f"{key}= gives no value (an unset shell variable?)",
                             f"write --set {key}=VALUE, or {key}=null for its default")
        if key == "base":
            raise InputError(field, "base is named in a config file, not set", "write base: other.yaml in the config")
        if "." not in key and key in SCHEMA and SCHEMA[key].kind is dict:
            raise InputError(field, f"{key} is a section, and setting it whole would reset its other keys",
                             f"set its keys one by one, e.g. --set {key}.{next(iter(SCHEMA[key].items))}=...")
        if key in out:
            raise InputError(field, f"{key} is set twice", "give each key once")
        out[key] = parse_yaml(text, field)
    return out


def as_written(resolved, raw, fixed=()):
    """``resolved`` to write as a config: V_g left null where ``raw`` did not give it and it
    is not among the ``fixed`` keys, so the specimen and spacing that derive it still count."""
    out = copy.deepcopy(resolved)
    if (raw.get("site") or {}).get("gel_volume_m3") is None and "site.gel_volume_m3" not in fixed:
        out["site"]["gel_volume_m3"] = None
    return out


def with_changes(raw, changes):
    """A copy of the raw config ``raw`` with dotted keys set ({"lattice.sites": 8,
    "name": "quick"}): variants of a config, made before it is resolved."""
    out = copy.deepcopy(raw)
    for key, value in changes.items():
        *sections, name = key.split(".")
        where = out
        for section in sections:
            if not isinstance(where.get(section), dict):
                where[section] = {}
            where = where[section]
        where[name] = value
    return out
