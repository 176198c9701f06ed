"""The API reference (book/api/*.md) documents every public name of clarinet_core.

Public names: every name of ``clarinet_core.__all__``, and for each module of
each layer its ``__all__`` and the functions and classes it defines whose names
do not start with ``_``.  Each is documented once, in the module that defines it
(a re-exported name is linked there by ``book/_ext/api_reference.py``), by an
``automodule`` with ``:members:`` of that module or by an explicit
``autofunction`` / ``autoclass`` / ``autodata`` / ``autoexception``.  An
``automodule`` shows only documented members (a docstring, or a ``#:`` comment
for a constant), so a name without documentation counts as missing.
"""
from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import clarinet_core

ROOT = Path(__file__).resolve().parent.parent
API_DIR = ROOT / "book" / "api"
LAYERS = ("numerics", "model", "theory", "experiments", "book")
AUTO = ("autofunction", "autoclass", "autodata", "autoexception", "autodecorator")


def layer_modules():
    out = []
    for layer in LAYERS:
        pkg = importlib.import_module(f"clarinet_core.{layer}")
        out.append(pkg.__name__)
        out += [m.name for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".")]
    return out


def _assigned(modname):
    """Names bound at the top level of a module's source (inside ``if`` and ``try`` too)."""
    out = set()

    def visit(stmts):
        for node in stmts:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                continue
            targets = (node.targets if isinstance(node, ast.Assign)
                       else [node.target] if isinstance(node, ast.AnnAssign) else [])
            for t in targets:
                out.update(n.id for n in ast.walk(t) if isinstance(n, ast.Name))
            for field in ("body", "orelse", "finalbody", "handlers"):
                visit(getattr(node, field, []))

    visit(ast.parse(inspect.getsource(importlib.import_module(modname))).body)
    return out


def _routine(obj):
    """The function or class behind ``obj`` (a ``@cached`` wrapper unwrapped)."""
    target = inspect.unwrap(obj) if callable(obj) else obj
    return target if inspect.isfunction(target) or inspect.isclass(target) else None


def _attr_docs(modname):
    from sphinx.pycode import ModuleAnalyzer
    return {name for (ns, name) in ModuleAnalyzer.for_module(modname).find_attr_docs()
            if ns == ""}


def home(modname, name):
    """(module, name) under which the object ``modname.name`` is documented."""
    obj = getattr(importlib.import_module(modname), name)
    target = _routine(obj)
    if target is not None:
        if target.__name__ == name:
            return target.__module__, name
        # an alias: documented where it is bound, which a package that
        # re-exports it (``from .article import *``) is not
        for m in [modname] + layer_modules():
            if name in _assigned(m) and getattr(importlib.import_module(m), name, None) is obj:
                return m, name
        return modname, name
    for m in [modname] + layer_modules():
        if name in _assigned(m) and getattr(importlib.import_module(m), name, None) is obj:
            return m, name
    raise AssertionError(f"{modname}.{name}: no module of the package assigns it")


def public_names():
    """{(module, name)} of every public name, each at its documented home."""
    names = {home("clarinet_core", n) for n in clarinet_core.__all__}
    for modname in layer_modules():
        mod = importlib.import_module(modname)
        listed = set(getattr(mod, "__all__", ()))
        for n, obj in vars(mod).items():
            target = _routine(obj)
            if (not n.startswith("_") and target is not None
                    and target.__module__ == modname and target.__name__ == n):
                listed.add(n)
        names |= {home(modname, n) for n in listed}
    return names


# ---------------------------------------------------------------------------
# what the pages document
# ---------------------------------------------------------------------------
_DIRECTIVE = re.compile(r"^\s*\.\. ([\w:-]+)::\s*(.*?)\s*$")
_OPTION = re.compile(r"^\s+:([\w-]+):\s*(.*?)\s*$")


def directives(text):
    """[(directive, argument, {option: value})] of the reST blocks of a page."""
    out = []
    for line in text.splitlines():
        m = _DIRECTIVE.match(line)
        if m:
            out.append((m.group(1), m.group(2), {}))
            continue
        m = _OPTION.match(line)
        if m and out:
            out[-1][2][m.group(1)] = m.group(2)
    return out


def _split(value):
    return {v.strip() for v in value.split(",") if v.strip()}


def _has_doc(modname, name):
    obj = getattr(importlib.import_module(modname), name)
    if _routine(obj) is not None:
        return bool(inspect.getdoc(obj))
    return name in _attr_docs(modname)


def automodule_members(modname, options):
    """The names an ``automodule`` with ``:members:`` shows (as autodoc selects them)."""
    mod = importlib.import_module(modname)
    if options["members"]:
        names = _split(options["members"])
    elif hasattr(mod, "__all__"):
        names = set(mod.__all__)
    else:
        names = set()
        for n, obj in vars(mod).items():
            target = _routine(obj)
            if n.startswith("_"):
                continue
            if target is not None and getattr(obj, "__module__", None) == modname:
                names.add(n)
            elif target is None and n in _attr_docs(modname):
                names.add(n)
    names -= _split(options.get("exclude-members", ""))
    if "undoc-members" not in options:
        names = {n for n in names if _has_doc(modname, n)}
    return names


def documented(pages=None):
    """{(module, name): page} of every object described by the pages."""
    out = {}
    for page in pages or sorted(API_DIR.glob("*.md")):
        current = None
        for directive, arg, options in directives(page.read_text(encoding="utf-8")):
            if directive in ("currentmodule", "py:currentmodule", "module", "py:module"):
                current = arg
            elif directive == "automodule":
                current = arg
                if "members" in options:
                    for n in automodule_members(arg, options):
                        out.setdefault((arg, n), []).append(page.name)
            elif directive in AUTO:
                full = arg.split("(")[0].strip()
                if current and not full.startswith("clarinet_core"):
                    full = f"{current}.{full}"
                modname, _, n = full.rpartition(".")
                out.setdefault((modname, n), []).append(page.name)
    return out


def autosummary_names(pages=None):
    """Names listed in the ``autosummary`` tables, with their current module."""
    out = set()
    for page in pages or sorted(API_DIR.glob("*.md")):
        current, inside = None, False
        for line in page.read_text(encoding="utf-8").splitlines():
            m = _DIRECTIVE.match(line)
            if m:
                inside = m.group(1) == "autosummary"
                if m.group(1) in ("currentmodule", "py:currentmodule"):
                    current = m.group(2)
                continue
            if inside and line.strip() and not _OPTION.match(line):
                if not line.startswith((" ", "\t")):
                    inside = False
                    continue
                name = line.strip().lstrip("~")
                out.add(name if name.startswith("clarinet_core") or not current
                        else f"{current}.{name}")
    return out


# ---------------------------------------------------------------------------
# the tests
# ---------------------------------------------------------------------------
def test_pages_exist():
    names = {p.name for p in API_DIR.glob("*.md")}
    assert {"index.md", "numerics.md", "model.md", "theory.md", "experiments.md",
            "book_support.md"} <= names


def missing_names(pages=None):
    doc = documented(pages)
    return sorted(f"{m}.{n}" for m, n in public_names() if (m, n) not in doc)


def test_every_public_name_is_documented():
    missing = missing_names()
    assert not missing, (f"{len(missing)} public names are not in book/api/*.md "
                         f"(or have no docstring): {missing}")


def test_each_object_is_documented_once():
    twice = {f"{m}.{n}": pages for (m, n), pages in documented().items() if len(pages) > 1}
    assert not twice, f"documented more than once: {twice}"
    by_object = {}
    for m, n in documented():
        obj = _routine(getattr(importlib.import_module(m), n))
        if obj is not None and obj.__name__ == n:
            by_object.setdefault(id(obj), []).append(f"{m}.{n}")
    again = [names for names in by_object.values() if len(names) > 1]
    assert not again, f"one object documented under several names: {again}"


def _listed_object(full):
    modname, _, name = full.rpartition(".")
    return getattr(importlib.import_module(modname), name)


def test_top_level_names_are_listed_on_the_index():
    """Each name of ``clarinet_core.__all__`` is in a table of the index page, as
    ``clarinet_core.name`` or by its home (a constant, whose ``#:`` comment the table
    reads there)."""
    listed = autosummary_names([API_DIR / "index.md"])
    objects = [_listed_object(full) for full in listed]
    missing = [n for n in clarinet_core.__all__
               if f"clarinet_core.{n}" not in listed
               and not any(o is getattr(clarinet_core, n) for o in objects)]
    assert not missing, f"clarinet_core.__all__ names not in book/api/index.md: {missing}"


def test_a_missing_name_is_reported(tmp_path):
    """The check can fail: a page without one automodule loses that module's names."""
    page = API_DIR / "theory.md"
    text = page.read_text(encoding="utf-8")
    block = re.search(r"\.\. automodule:: clarinet_core\.theory\.threshold\n(   :.*\n)*",
                      text)
    assert block, "theory.md documents clarinet_core.theory.threshold with automodule"
    (tmp_path / "theory.md").write_text(text.replace(block.group(0), ""), encoding="utf-8")
    pages = [p for p in sorted(API_DIR.glob("*.md")) if p.name != "theory.md"]
    missing = missing_names(pages + [tmp_path / "theory.md"])
    assert "clarinet_core.theory.threshold.dynamic_threshold" in missing


@pytest.mark.parametrize("page", sorted(p.name for p in API_DIR.glob("*.md")))
def test_pages_name_only_importable_objects(page):
    for directive, arg, _ in directives((API_DIR / page).read_text(encoding="utf-8")):
        if directive == "automodule":
            importlib.import_module(arg)
