"""The import rules of docs/architecture.md, checked on the source: no import cycles, and
imports go down the layers only.

The graph is read from every module of ``predyn/`` with ``ast`` (nothing is imported):
an edge A -> B for ``import B`` or ``from B import x`` in A (and A -> B.x when x is a
module; then the package B itself is only its parent, which Python initializes first anyway
and which is not counted, or every package would be in a cycle with its modules). Two kinds
of edges:

- module-level imports (anywhere outside a function, including ``try``/``if`` blocks, but
  not inside ``if TYPE_CHECKING:``, which never runs): these run when A is imported, so a
  cycle among them is an import-order bug waiting for the right entry point. They must
  form no cycle.
- function-local imports (inside a ``def``): deferred, so they cannot break the import of
  A, but they still make A depend on B. A cycle through one is still a circle of
  dependencies (issue 14's ``config.loader -> config.schemas -> config.trajectory ->
  config.loader`` was one, hidden by a deferred import), so cycles and the layer order are
  checked over both kinds as well.

Not seen: modules imported by name at run time (``importlib``). The one place that does
that is the task table ``predyn.tasks``, whose schema and runner strings point up from the
loader by design; it is checked to stay a leaf instead.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "predyn"

#: The layers of docs/architecture.md, lowest first: a module may import modules of its own
#: layer and of the layers before it. Each entry: layer name -> module prefixes
#: (``predyn.task`` covers ``predyn.task`` and ``predyn.task.*``; an exact name wins over a
#: prefix).
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    # what every layer may use: errors, atomic writes, the built-once store, fd capture,
    # metrics, the task table
    # and facts without dependencies: JSON values, OS error wording, the GRF contact
    # threshold, the anthropometric tables (the config's subject ranges come from them)
    ("base", ("predyn.errors", "predyn.atomic", "predyn.built_once", "predyn.cstreams",
              "predyn.metrics", "predyn.tasks", "predyn.jsonable", "predyn.oserrors", "predyn.grf",
              "predyn.skeleton.anthropometry")),
    ("config", ("predyn.config",)),
    ("skeleton", ("predyn.skeleton", "predyn.models")),
    ("dynamics", ("predyn.dynamics", "predyn.simulation")),
    ("task", ("predyn.task",)),
    ("transcription", ("predyn.transcription",)),
    ("solve", ("predyn.solve",)),
    ("solution", ("predyn.solution",)),
    # problem + transcription + solver -> Solution
    ("study", ("predyn.study",)),
    ("viz/export", ("predyn.viz", "predyn.export")),
    ("validation", ("predyn.validation",)),
    # the assemblies: the tasks' packages, the studies, the Dask client they run on
    ("studies/tasks", ("predyn.studies", "predyn.tasks.", "predyn.cluster")),
    ("identification", ("predyn.identification",)),
    ("cli", ("predyn.cli", "predyn.__main__", "predyn")),
]

#: Stronger rules than the order: layers that must not know of others at all.
#: (the solution knows nothing of the solver; the viewer and the exports nothing of the task;
#: the validation reads result folders, never the task or the solver)
INDEPENDENT: dict[str, tuple[str, ...]] = {
    "solution": ("task", "solve", "study"),
    "viz/export": ("task", "solve", "study"),
    "validation": ("task", "solve", "study"),
}


# -- the checker -----------------------------------------------------------------------------
def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _targets(node: ast.Import | ast.ImportFrom, module: str,
             is_package: bool) -> list[tuple[str, str]]:
    """(module, its attribute as a module) per imported name: ``from B import x`` is B.x if
    that is a module, else B (decided by :func:`import_graph`, which knows the modules)."""
    if isinstance(node, ast.Import):
        return [(a.name, a.name) for a in node.names]
    base = node.module or ""
    if node.level:  # relative: from the module's package, one level up per extra dot
        package = module.split(".") if is_package else module.split(".")[:-1]
        package = package[:len(package) - (node.level - 1)]
        base = ".".join([*package, base] if base else package)
    return [(base, f"{base}.{a.name}") for a in node.names]


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def imports_of(source: str, module: str, is_package: bool,
               modules: Iterable[str] = ()) -> tuple[set[str], set[str]]:
    """(module-level, function-local) import targets of one module's source; ``from B
    import x`` names B.x when it is one of ``modules``, else B."""
    known = set(modules)
    top: set[str] = set()
    local: set[str] = set()

    def resolved(pairs: list[tuple[str, str]]) -> set[str]:
        return {full if full in known else base for base, full in pairs}

    def visit(statements: Iterable[ast.stmt], in_function: bool) -> None:
        for node in statements:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                (local if in_function else top).update(
                    resolved(_targets(node, module, is_package)))
            elif isinstance(node, ast.If) and _is_type_checking(node):
                visit(node.orelse, in_function)  # the body never runs
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                visit(node.body, True)
            else:
                for child in ast.iter_child_nodes(node):
                    if isinstance(child, ast.stmt):
                        visit([child], in_function)
                    elif isinstance(child, ast.excepthandler):
                        visit(child.body, in_function)

    visit(ast.parse(source).body, False)
    return top, local


def import_graph(package: Path = PACKAGE) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(module-level, function-local) edges between the modules of ``package``."""
    files = {module_name(p, package.parent): p for p in sorted(package.rglob("*.py"))}
    top: dict[str, set[str]] = {}
    local: dict[str, set[str]] = {}
    for name, path in files.items():
        t, f = imports_of(path.read_text(), name, path.name == "__init__.py", files)
        top[name] = {m for m in t if m in files and m != name}
        local[name] = {m for m in f if m in files and m != name} - top[name]
    return top, local


def find_cycle(graph: Mapping[str, Iterable[str]]) -> list[str] | None:
    """One cycle of ``graph`` as [a, b, ..., a], or None (iterative DFS, deterministic)."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for start in sorted(graph):
        if state.get(start):
            continue
        path, stack = [start], [iter(sorted(graph.get(start, ())))]
        state[start] = 1
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                state[path.pop()] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            elif not state.get(nxt):
                state[nxt] = 1
                path.append(nxt)
                stack.append(iter(sorted(graph.get(nxt, ()))))
    return None


def layer_of(module: str, layers: list[tuple[str, tuple[str, ...]]] = LAYERS) -> int | None:
    """Index of the module's layer: an exact name first, else the longest matching prefix."""
    best: tuple[int, int] | None = None  # (length of the match, layer)
    for i, (_, prefixes) in enumerate(layers):
        for p in prefixes:
            if module == p.rstrip("."):
                return i
            if module.startswith(p if p.endswith(".") else p + "."):
                if best is None or len(p) > best[0]:
                    best = (len(p), i)
    return None if best is None else best[1]


def upward_imports(graph: Mapping[str, Iterable[str]],
                   layers: list[tuple[str, tuple[str, ...]]] = LAYERS) -> list[str]:
    """Every edge from a module to one of a later layer, as 'a (layer) -> b (layer)'."""
    bad = []
    for a in sorted(graph):
        for b in sorted(graph[a]):
            la, lb = layer_of(a, layers), layer_of(b, layers)
            if la is not None and lb is not None and lb > la:
                bad.append(f"{a} ({layers[la][0]}) -> {b} ({layers[lb][0]})")
    return bad


def forbidden_imports(graph: Mapping[str, Iterable[str]]) -> list[str]:
    """Every edge that breaks a rule of :data:`INDEPENDENT`."""
    names = [name for name, _ in LAYERS]
    bad = []
    for a in sorted(graph):
        la = layer_of(a)
        for b in sorted(graph[a]):
            lb = layer_of(b)
            if la is not None and lb is not None and names[lb] in INDEPENDENT.get(names[la], ()):
                bad.append(f"{a} -> {b}")
    return bad


# -- the rules, on predyn ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    return import_graph()


def test_the_graph_is_read(graph):
    top, local = graph
    assert len(top) > 100
    # a known module-level edge, a known function-local one, a TYPE_CHECKING one left out
    assert "predyn.task.problem" in top["predyn.transcription.hermite_simpson"]
    assert "predyn.dynamics" in local["predyn.task.problem"]
    assert "predyn.transcription.base" not in top["predyn.task.measures.base"]


def test_no_import_cycles(graph):
    top, _ = graph
    assert find_cycle(top) is None, " -> ".join(find_cycle(top) or [])


def test_no_cycles_through_deferred_imports(graph):
    top, local = graph
    both = {m: top[m] | local[m] for m in top}
    assert find_cycle(both) is None, " -> ".join(find_cycle(both) or [])


def test_every_module_has_a_layer(graph):
    top, _ = graph
    assert [m for m in top if layer_of(m) is None] == []


def test_imports_go_down_the_layers(graph):
    top, local = graph
    both = {m: top[m] | local[m] for m in top}
    assert upward_imports(both) == []


def test_independent_layers(graph):
    top, local = graph
    assert forbidden_imports({m: top[m] | local[m] for m in top}) == []


def test_the_task_table_is_a_leaf(graph):
    """``predyn.tasks`` names the tasks' modules as strings and imports none of them, so the
    loader (config, the lowest layer) may read it."""
    top, local = graph
    assert top["predyn.tasks"] | local["predyn.tasks"] <= {"predyn.errors"}
    assert "predyn.tasks" in top["predyn.config.loader"]


# -- the checker can fail ----------------------------------------------------------------------
def test_a_cycle_is_found():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set()}
    assert find_cycle(graph) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None
    assert find_cycle({"a": {"a"}}) == ["a", "a"]


def test_an_upward_import_and_a_forbidden_one_are_found():
    """The graph before this test existed: task.guess imported GuessProvider from
    transcription.base (up a layer; a cycle once transcription.base imports task.guess)."""
    graph = {"predyn.task.guess": {"predyn.transcription.base"},
             "predyn.solution.cycle": {"predyn.solve.ipopt"},
             "predyn.transcription.base": {"predyn.task.guess"}}
    assert upward_imports(graph) == [
        "predyn.task.guess (task) -> predyn.transcription.base (transcription)"]
    assert forbidden_imports(graph) == ["predyn.solution.cycle -> predyn.solve.ipopt"]
    assert find_cycle(graph) == ["predyn.task.guess", "predyn.transcription.base",
                                 "predyn.task.guess"]


def test_imports_are_read_as_python_runs_them():
    source = (
        "from __future__ import annotations\n"
        "import predyn.a\n"
        "from . import b\n"
        "from .c import thing\n"
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    import predyn.hidden\n"
        "else:\n"
        "    import predyn.shown\n"
        "try:\n"
        "    import predyn.tried\n"
        "except ImportError:\n"
        "    import predyn.fallback\n"
        "class K:\n"
        "    import predyn.in_class\n"
        "def f():\n"
        "    import predyn.deferred\n")
    top, local = imports_of(source, "predyn.pkg.mod", is_package=False,
                            modules={"predyn.pkg.b", "predyn.pkg.c"})
    assert top == {"predyn.a", "predyn.pkg.b", "predyn.pkg.c", "typing", "__future__",
                   "predyn.shown", "predyn.tried", "predyn.fallback", "predyn.in_class"}
    assert "predyn.hidden" not in top | local
    assert local == {"predyn.deferred"}


def test_layers_by_name():
    assert LAYERS[layer_of("predyn.tasks")][0] == "base"
    assert LAYERS[layer_of("predyn.tasks.trajectory.build")][0] == "studies/tasks"
    assert LAYERS[layer_of("predyn.task.measures.base")][0] == "task"
    assert LAYERS[layer_of("predyn")][0] == "cli"
    assert layer_of("somewhere.else") is None
