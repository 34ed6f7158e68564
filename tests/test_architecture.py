"""The package's shape: layers and import direction, no private cross-module imports, documented API.

Layers, lowest first (a module may import only from its own layer's package or from lower layers):

    util                      fixed-format tables, BLAS thread limits (no other lvlib import)
    models                    atmosphere, aerodynamics, propulsion, wind, frames, dynamics, scenario
    trajectory | control      the two halves; built on models, never on each other
    scheduling, flight        the joining layer: the first code allowed to import both halves
    campaign                  dispersion campaigns of the closed-loop flight (Dask)
    experiments               the book's harnesses and the dissertation's numbers

``lvlib/__init__.py`` (the facade) may import anything; nothing inside the package imports the facade.
"""
from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest
from numpydoc import validate as numpydoc_validate

import lvlib

ROOT = Path(lvlib.__file__).resolve().parent
LAYER = {"util": 0, "models": 1, "trajectory": 2, "control": 2, "scheduling": 3, "flight": 4, "campaign": 5,
         "experiments": 6}
#: pairs of packages on the same layer that must not import each other
SIBLINGS_APART = {("trajectory", "control"), ("control", "trajectory")}


def _modules() -> list[tuple[str, Path]]:
    out = []
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.append((".".join(parts), path))
    return out


MODULES = _modules()


def _imports(path: Path) -> list[tuple[int, str, tuple[str, ...], int]]:
    """(line, module, names, level) of every import statement, including those inside functions."""
    tree = ast.parse(path.read_text(), filename=str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name, (), 0) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            out.append((node.lineno, node.module or "", tuple(a.name for a in node.names), node.level))
    return out


def _package(modname: str) -> str | None:
    parts = modname.split(".")
    return parts[1] if len(parts) > 1 else None


def test_every_module_belongs_to_a_layer():
    stray = [m for m, p in MODULES if m != "lvlib" and _package(m) not in LAYER]
    assert not stray, f"modules outside the layered subpackages: {stray}"


@pytest.mark.parametrize("modname,path", MODULES, ids=[m for m, _ in MODULES])
def test_imports_run_one_way(modname, path):
    if modname == "lvlib":
        return  # the facade
    mine = _package(modname)
    bad = []
    for line, mod, names, level in _imports(path):
        if level:
            bad.append(f"line {line}: relative import (use absolute lvlib.* imports)")
            continue
        if mod != "lvlib" and not mod.startswith("lvlib."):
            continue
        targets = [mod + "." + n for n in names] if mod == "lvlib" else [mod]
        for t in targets:
            theirs = _package(t)
            if theirs is None or theirs not in LAYER:
                bad.append(f"line {line}: imports the facade or an unknown module ({t})")
            elif theirs == mine:
                continue
            elif LAYER[theirs] > LAYER[mine] or (mine, theirs) in SIBLINGS_APART or LAYER[theirs] == LAYER[mine]:
                bad.append(f"line {line}: {mine} -> {theirs} ({t}) runs against the layer order")
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("modname,path", MODULES, ids=[m for m, _ in MODULES])
def test_no_private_names_of_other_modules(modname, path):
    bad = []
    tree = ast.parse(path.read_text())
    module_aliases = {}
    for line, mod, names, _level in _imports(path):
        if mod.startswith("lvlib") and any(n.startswith("_") and not n.startswith("__") for n in names):
            bad.append(f"line {line}: from {mod} import {', '.join(names)}")
        if mod.startswith("lvlib") and any(part.startswith("_") for part in mod.split(".")):
            bad.append(f"line {line}: imports the private module {mod}")
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("lvlib"):
            for a in node.names:
                module_aliases[a.asname or a.name] = f"{node.module}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("lvlib"):
                    module_aliases[a.asname or a.name.split(".")[0]] = a.name
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and node.value.id in module_aliases and node.attr.startswith("_")
                and not node.attr.startswith("__")):
            bad.append(f"line {node.lineno}: {node.value.id}.{node.attr}")
    assert not bad, "\n".join(bad)


def test_no_import_cycles():
    graph: dict[str, set[str]] = {}
    names = {m for m, _ in MODULES}
    for m, p in MODULES:
        deps = set()
        for _, mod, imported, _ in _imports(p):
            for t in ([mod + "." + n for n in imported] if imported else []) + [mod]:
                if t in names and t != m and t != "lvlib":
                    deps.add(t)
        graph[m] = deps
    graph.pop("lvlib", None)
    state: dict[str, int] = {}

    def visit(n, stack):
        state[n] = 1
        for d in graph.get(n, ()):
            if d == "lvlib" or d not in graph:
                continue
            # a package's __init__ re-exporting its own modules is not a cycle
            if d.startswith(n + ".") or n.startswith(d + "."):
                continue
            if state.get(d) == 1:
                raise AssertionError("import cycle: " + " -> ".join(stack + [d]))
            if state.get(d) is None:
                visit(d, stack + [d])
        state[n] = 2

    for n in graph:
        if n not in state:
            visit(n, [n])


def _public_api():
    seen = {}
    for pkg in ("lvlib",) + tuple(f"lvlib.{p}" for p in LAYER if (ROOT / p).is_dir()):
        mod = importlib.import_module(pkg)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if obj is None or inspect.ismodule(obj):  # a package that lists its modules (lvlib.experiments)
                sub = importlib.import_module(f"{pkg}.{name}")
                objs = [getattr(sub, n) for n in getattr(sub, "__all__", ())]
            else:
                objs = [obj]
            for o in objs:
                if callable(o) and getattr(o, "__module__", "").startswith("lvlib"):
                    seen.setdefault(f"{o.__module__}.{o.__qualname__}", o)
    return seen


def test_facade_offers_the_verbs():
    assert len(lvlib.__all__) >= 15
    for name in lvlib.__all__:
        assert hasattr(lvlib, name), name
    doc = lvlib.__doc__ or ""
    for name in lvlib.__all__:
        assert name in doc, f"help(lvlib) does not list {name}"


def test_subpackages_declare_their_api():
    for p in LAYER:
        if (ROOT / p).is_dir():
            mod = importlib.import_module(f"lvlib.{p}")
            assert getattr(mod, "__all__", None), f"lvlib.{p} has no __all__"
            for name in mod.__all__:
                assert hasattr(mod, name) or (ROOT / p / f"{name}.py").is_file(), f"lvlib.{p}.{name}"


PUBLIC = _public_api()


@pytest.mark.parametrize("qualname", sorted(PUBLIC))
def test_public_callables_document_their_parameters(qualname):
    obj = PUBLIC[qualname]
    res = numpydoc_validate.validate(qualname)
    codes = {c for c, _ in res["errors"]}
    wanted = {"GL08", "PR01", "PR02", "SS01"}
    if inspect.isclass(obj):
        wanted = {"GL08", "SS01"}
    found = [(c, m) for c, m in res["errors"] if c in wanted & codes]
    assert not found, f"{qualname}: {found}"


def test_all_modules_import():
    for info in pkgutil.walk_packages(lvlib.__path__, "lvlib."):
        importlib.import_module(info.name)


def test_import_lvlib_is_light():
    """``import lvlib`` loads neither Dask nor pyarrow (nor the flight layer): the campaign's and the
    flight's verbs are offered by the facade and imported on first use."""
    import subprocess
    import sys

    code = ("import sys, lvlib; print(sorted(m for m in ('dask', 'distributed', 'pyarrow', 'lvlib.flight', "
            "'lvlib.campaign', 'lvlib.experiments') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]", f"import lvlib imported {out}"


def test_facade_lists_every_layer_and_offers_the_flight_and_campaign_verbs():
    import lvlib.campaign
    import lvlib.flight

    doc = lvlib.__doc__
    missing = [p for p in LAYER if f":mod:`lvlib.{p}`" not in doc]
    assert not missing, f"help(lvlib) does not list {missing}"
    assert lvlib.flight_simulator is lvlib.flight.flight_simulator
    assert lvlib.run_campaign is lvlib.campaign.run_campaign
    assert {"flight_simulator", "nominal_flight", "run_campaign", "default_spec"} <= set(dir(lvlib))
    undocumented = [n for n in lvlib.__all__ if f"``{n}``" not in doc]
    assert not undocumented, f"facade names not in help(lvlib): {undocumented}"


def test_pyproject_declares_every_runtime_import_and_one_version():
    """``pip install .`` gives a library that imports: every third-party package lvlib imports (function-level
    imports included) is a dependency of ``pyproject.toml``; the version is ``lvlib.__version__`` alone."""
    import re
    import sys
    import tomllib

    meta = tomllib.loads((ROOT.parent / "pyproject.toml").read_text())["project"]
    declared = {re.split(r"[<>=!~\[ ;]", d, maxsplit=1)[0].lower().replace("-", "_") for d in meta["dependencies"]}
    imported = set()
    for _, path in MODULES:
        for _, mod, _, level in _imports(path):
            top = mod.split(".")[0]
            if not level and top and top != "lvlib" and top not in sys.stdlib_module_names:
                imported.add(top.lower())
    assert not imported - declared, f"imported by lvlib, not declared in pyproject.toml: {sorted(imported - declared)}"
    assert "version" not in meta and meta.get("dynamic") == ["version"]
    from importlib import metadata

    assert metadata.version("lvlib") == lvlib.__version__
