"""The import graph of clarinet_core: no import cycle, none hidden in a function.

``lint-imports`` (``make import-contract``) checks the layers and the cycles
between sibling modules; these tests read the graph themselves, with
:mod:`ast`, so that they also see what a function-local import would hide: an
import inside a function runs only when the function is called, so a cycle
that needs it is invisible at import time and breaks later, and a module-level
import would show it.  Every import of a package module is at module level,
and the whole graph (function-local imports included) has no cycle.
"""
from __future__ import annotations

import ast
import textwrap
from pathlib import Path

import clarinet_core

PACKAGE = Path(clarinet_core.__file__).resolve().parent
#: the layers that the top-level ``clarinet_core`` re-exports from or lies above
#: (its ``__init__`` imports the model and the theory)
BELOW_THE_TOP = ("numerics", "model", "theory", "experiments")
#: function-local imports of package modules that are kept, with the reason
#: (none: each import is at module level, where a cycle would show)
ALLOWED_LOCAL = {}


def _modules(root):
    """{dotted name: (path, is_package)} of every module below ``root``."""
    out = {}
    for p in sorted(root.rglob("*.py")):
        parts = list(p.relative_to(root.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (p, is_pkg)
    return out


def _targets(modname, is_pkg, node, modules, top):
    """The package modules that one import statement imports."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            parts = modname.split(".") if is_pkg else modname.split(".")[:-1]
            parts = parts[:len(parts) - (node.level - 1)]
            base = ".".join(parts + ([base] if base else []))
        # `from a import b` imports the module a.b if there is one, else a name of a
        names = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base
                 for a in node.names]
    out = []
    for name in names:
        if name.split(".")[0] != top:
            continue
        while name not in modules:                 # `import a.b.name` of a non-module
            name = name.rsplit(".", 1)[0]
        out.append(name)
    return out


def import_graph(root):
    """The import graph of the package at ``root``.

    Returns
    -------
    (edges, local)
        ``edges``: {module: set of package modules it imports}, imports at
        module level and inside functions alike; ``local``: [(module, line,
        imported module)] of the imports inside a function (or a lambda).
    """
    modules = _modules(root)
    edges, local = {m: set() for m in modules}, []
    for modname, (path, is_pkg) in modules.items():
        def visit(node, in_function):
            for child in ast.iter_child_nodes(node):
                inside = in_function or isinstance(
                    child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
                if isinstance(child, (ast.Import, ast.ImportFrom)):
                    for t in _targets(modname, is_pkg, child, modules, root.name):
                        edges[modname].add(t)
                        if in_function:
                            local.append((modname, child.lineno, t))
                visit(child, inside)
        visit(ast.parse(path.read_text(encoding="utf-8")), False)
    return edges, local


def cycles(edges):
    """The import cycles of a graph: its strongly connected components of two
    modules or more, and the modules that import themselves (sorted lists)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def connect(v):                                 # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in edges.get(v, ()):
                out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            connect(v)
    return sorted(out)


def _write_package(root, files):
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text), encoding="utf-8")
    return root


# --------------------------------------------------------------------------
# the scanner, on small packages written for the test
# --------------------------------------------------------------------------
def test_scanner_finds_a_cycle_hidden_in_a_function(tmp_path):
    # a imports b at module level; b imports a inside a function: one cycle,
    # one function-local import
    pkg = _write_package(tmp_path / "pkg", {
        "__init__.py": "",
        "a.py": "from pkg import b\n",
        "b.py": "def f():\n    from pkg.a import x\n    return x\n",
    })
    edges, local = import_graph(pkg)
    assert local == [("pkg.b", 2, "pkg.a")]
    assert cycles(edges) == [["pkg.a", "pkg.b"]]


def test_scanner_resolves_relative_imports_and_ignores_other_packages(tmp_path):
    pkg = _write_package(tmp_path / "pkg", {
        "__init__.py": "from .sub import c\n",
        "sub/__init__.py": "",
        "sub/c.py": "import numpy\nfrom .. import d\nfrom ..d import NAME\n",
        "d.py": "NAME = 1\n",
    })
    edges, local = import_graph(pkg)
    assert edges["pkg"] == {"pkg.sub.c"}
    assert edges["pkg.sub.c"] == {"pkg.d"}
    assert local == [] and cycles(edges) == []


# --------------------------------------------------------------------------
# clarinet_core
# --------------------------------------------------------------------------
def test_the_scan_reads_every_layer():
    edges, _ = import_graph(PACKAGE)
    for layer in ("numerics", "model", "theory", "experiments", "book"):
        assert f"clarinet_core.{layer}" in edges
    assert "clarinet_core.experiments.cases.article" in edges


def test_no_function_local_import_of_a_package_module():
    _, local = import_graph(PACKAGE)
    left = [(m, line, t) for m, line, t in local if (m, t) not in ALLOWED_LOCAL]
    assert left == [], ("import package modules at module level (a cycle that needs a "
                        f"function-local import is a cycle): {left}")


def test_no_import_cycle_in_the_package():
    edges, _ = import_graph(PACKAGE)
    assert cycles(edges) == []


def test_the_layers_below_the_top_level_do_not_import_it():
    # clarinet_core/__init__ re-exports the model and the theory: a module of
    # these layers (or of the experiments, which read them) that imports the
    # top level depends on the whole core, and is in a cycle as soon as the
    # top level re-exports it
    edges, _ = import_graph(PACKAGE)
    offenders = sorted(m for m, ts in edges.items()
                       if m.split(".")[1:2] and m.split(".")[1] in BELOW_THE_TOP
                       and "clarinet_core" in ts)
    assert offenders == []
