"""The house rules, checked on the source: no import cycle, each layer imports only what
is below it, and no config section is read as a dict below the config layer."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1] / "blistercli"
# what each subpackage may import from the package (besides itself, constants, errors and
# the top-level __init__); commands may import anything
ALLOWED = {
    "physics": set(),
    "lattice": {"physics", "store.cache", "store.stamps", "store.atomic"},
    "config": {"physics", "lattice", "store.stamps", "calibration.objective"},
    "store": {"physics", "lattice"},
    "calibration": {"physics"},
    "workflows": {"physics", "lattice", "config", "store", "calibration", "reports"},
    "viz": {"physics", "lattice", "store"},
    # rendering from result records: never a workflow (whose computing it would run)
    "reports": {"physics", "calibration"},
}
RENDERING = ("viz", "reports")
# config sections, as a dict read below the config layer would name them
SECTIONS = {"skin", "gel", "site", "lattice", "specimen", "integrator", "read", "grid", "alpha_reference"}


def _modules():
    out = {}
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name, path):
    """Every blistercli module ``name`` imports, anywhere in the file (function bodies too),
    with the packages whose __init__ that import runs."""
    found = set()
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(path.read_text())):
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        for t in targets:
            if not t.startswith("blistercli"):
                continue
            parts = t.split(".")
            for k in range(2, len(parts) + 1):          # the packages on the way run their __init__
                m = ".".join(parts[:k])
                # a module's own ancestors are being initialised already: no edge
                if m in MODULES and m != name and not name.startswith(m + "."):
                    found.add(m)
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}
# package __init__s that import nothing: passing through them is no dependency
EMPTY = {name for name, path in MODULES.items() if path.name == "__init__.py" and not GRAPH[name]}


def _layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and (ROOT / parts[1]).is_dir()) else None


def test_no_import_cycle():
    """Tarjan's strongly connected components of the import graph: none larger than one."""
    index, low, stack, on, cycles, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))
    for v in GRAPH:
        if v not in index:
            visit(v)
    assert cycles == []


@pytest.mark.parametrize("layer", sorted(ALLOWED))
def test_each_layer_imports_only_what_is_below_it(layer):
    wrong = []
    for name, deps in GRAPH.items():
        if _layer(name) != layer:
            continue
        for d in deps:
            other = _layer(d)
            sub = ".".join(d.split(".")[1:3])
            if other in (None, layer) or d in EMPTY:
                continue
            if other not in ALLOWED[layer] and sub not in ALLOWED[layer]:
                wrong.append(f"{name} -> {d}")
    assert wrong == []


@pytest.mark.parametrize("layer", RENDERING)
def test_the_rendering_modules_import_no_workflow_however_indirectly(layer):
    """A report or a figure renders records: following every import from it, no workflow
    is reached (so rendering never runs a computation)."""
    reached = set()
    todo = [m for m in GRAPH if _layer(m) == layer]
    while todo:
        m = todo.pop()
        for d in GRAPH[m]:
            if d not in reached:
                reached.add(d)
                todo.append(d)
    assert todo == [] and sorted(d for d in reached if _layer(d) == "workflows") == []


@pytest.mark.parametrize("layer", ["physics", "lattice", "store", "workflows", "viz", "reports"])
def test_no_config_section_is_read_as_a_dict_below_the_config_layer(layer):
    """x["skin"], cfg["lattice"][...]: the physics, the lattice, the store, the workflows
    and the figures take resolved objects, never the dict."""
    found = []
    for name, path in MODULES.items():
        if _layer(name) != layer:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant)
                    and node.slice.value in SECTIONS):
                found.append(f"{name}:{node.lineno} [{node.slice.value!r}]")
    assert found == []


def test_the_rules_see_the_imports_they_judge():
    """The checker itself: a function-level import is an edge, and a known edge is there."""
    assert "blistercli.store.curves" in GRAPH["blistercli.workflows.ensemble.runner"]
    assert "blistercli.physics.master" in GRAPH["blistercli.store.curves"]


def test_every_test_file_the_sources_and_docs_name_exists():
    """A comment or a doc pointing at a test (tests/physics/test_gel.py::test_eq1_by_hand)
    names a file and a test that are there."""
    import re
    top = ROOT.parent
    named = []
    for path in [*ROOT.rglob("*.py"), *(top / "docs").glob("*.md"), top / "README.md", *(top / "benchmarks").glob("*.py")]:
        for m in re.finditer(r"\btests/[\w/]+\.py(?:::(\w+))?", path.read_text()):
            named.append((path.relative_to(top), m.group(0)))
    missing = []
    for where, ref in named:
        file, _, test = ref.partition("::")
        if not (top / file).is_file() or (test and f"def {test}(" not in (top / file).read_text()):
            missing.append(f"{where}: {ref}")
    assert len(named) > 5 and missing == []


# where a flat tuple or a dict of named fields is the format, not a record: the compiled
# kernels' arguments and returns (numba types them), a summary.csv row and its columns,
# a file's stamp, and a record's own list of its arrays
FLAT_ALLOWED = {"blistercli.lattice.kernels", "blistercli.physics.gel:kernel_terms",
                "blistercli.workflows.ensemble.summary:summarise", "blistercli.workflows.ensemble.summary:pooled",
                "blistercli.store.stamps:stamp", "blistercli.store.stamps:provenance",
                "blistercli.store.ensemble:identity", "blistercli.lattice.network:arrays",
                "blistercli.lattice.integrate:kernel_args", "blistercli.lattice.network:factor_workspace"}


def _flat_results():
    found = []
    for name, path in MODULES.items():
        for fn in ast.walk(ast.parse(path.read_text())):
            if not isinstance(fn, ast.FunctionDef):
                continue
            where = f"{name}:{fn.name}"
            if where in FLAT_ALLOWED or any(name.startswith(a + ".") or name == a for a in FLAT_ALLOWED):
                continue
            for node in ast.walk(fn):
                v = node.value if isinstance(node, ast.Return) else None
                if isinstance(v, ast.Tuple) and len(v.elts) > 4:
                    found.append(f"{where}:{node.lineno} returns a {len(v.elts)}-tuple")
                if (isinstance(v, ast.Dict) and len(v.keys) > 4
                        and all(isinstance(k, ast.Constant) and isinstance(k.value, str) for k in v.keys)):
                    found.append(f"{where}:{node.lineno} returns a dict of {len(v.keys)} named fields")
                if (isinstance(node, ast.Call) and isinstance(node.func, (ast.Name, ast.Attribute))
                        and (node.func.id if isinstance(node.func, ast.Name) else node.func.attr)[:1].isupper()
                        and len(node.args) > 6):
                    found.append(f"{where}:{node.lineno} builds a record from {len(node.args)} positional values")
    return found


def test_no_result_crosses_a_module_as_a_long_tuple_or_a_dict_of_named_fields():
    """Results are records (frozen dataclasses, built by keyword where they have many
    fields): no function returns a tuple of more than 4 or a dict of more than 4 named
    fields, and no record is built from more than 6 positional values, but where the
    format is flat by nature (FLAT_ALLOWED)."""
    assert _flat_results() == []
