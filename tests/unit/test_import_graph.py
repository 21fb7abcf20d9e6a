"""gearlab's modules import one another without a circle (counting imports inside functions, not those
under ``if TYPE_CHECKING:``), and the widget and plotting layers import no Jupyter server internals."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "gearlab"
SERVER_INTERNALS = ("jupyter_server", "voila", "jupyter_client", "notebook")


def _name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_name(f): f for f in sorted(PACKAGE.rglob("*.py"))}


def _imported(node: ast.AST, package: str):
    """The dotted names ``node`` imports, at any depth but not under ``if TYPE_CHECKING:``."""
    if isinstance(node, ast.If) and ast.unparse(node.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
        children = node.orelse
    else:
        children = ast.iter_child_nodes(node)
    if isinstance(node, ast.Import):
        yield from (a.name for a in node.names)
    elif isinstance(node, ast.ImportFrom):
        base = package.split(".")[:len(package.split(".")) - node.level + 1] if node.level else []
        module = ".".join(base + ([node.module] if node.module else []))
        for a in node.names:
            yield f"{module}.{a.name}" if f"{module}.{a.name}" in MODULES else module
    for child in children:
        yield from _imported(child, package)


def _imports(name: str) -> set[str]:
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    return set(_imported(ast.parse(path.read_text()), package))


IMPORTS = {name: _imports(name) for name in MODULES}
GRAPH = {name: sorted({i for i in imported if i in MODULES} - {name}) for name, imported in IMPORTS.items()}


def _circles(graph: dict[str, list[str]]) -> list[list[str]]:
    """One circle for each import that leads back to a module still being followed (a depth-first search)."""
    circles, done, path = [], set(), []

    def follow(name: str) -> None:
        path.append(name)
        for dep in graph[name]:
            if dep in path:
                circles.append(path[path.index(dep):] + [dep])
            elif dep not in done:
                follow(dep)
        path.pop()
        done.add(name)

    for name in graph:
        if name not in done:
            follow(name)
    return circles


def test_the_graph_is_read_and_a_circle_found():
    assert "gearlab.plot.views" in GRAPH["gearlab.plot"]                   # `from . import views`
    assert "gearlab.model" in GRAPH["gearlab.simulate"]                     # `from .model import (...)`
    assert "gearlab.simulate" in GRAPH["gearlab.analysis"]                  # inside a function
    assert "gearlab.ui.base" not in GRAPH["gearlab.serving.kernel"]         # only under TYPE_CHECKING
    assert _circles({"a": ["b"], "b": ["c"], "c": ["a", "d"], "d": []}) == [["a", "b", "c", "a"]]


def test_no_module_imports_itself_through_others():
    circles = _circles(GRAPH)
    assert not circles, f"{len(circles)} import circles:\n" + "\n".join(" -> ".join(c) for c in circles)


def test_the_widget_and_plot_layers_import_no_jupyter_server_internals():
    for layer in ("gearlab.ui", "gearlab.plot"):
        reached, todo = set(), [n for n in MODULES if n == layer or n.startswith(layer + ".")]
        while todo:
            name = todo.pop()
            if name not in reached:
                reached.add(name)
                todo += GRAPH[name]
        found = sorted((name, i) for name in reached for i in IMPORTS[name] if i.split(".")[0] in SERVER_INTERNALS)
        assert not found, f"{layer} imports Jupyter server internals, directly or through gearlab modules: {found}"
