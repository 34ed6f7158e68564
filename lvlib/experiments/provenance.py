"""Provenance of the data files under ``data/``: what computed them, so that stale data cannot pass.

Every generating script (``scripts/*.py``) writes, beside its results, a ``provenance`` record
(:func:`provenance`): the git commit, whether the lvlib sources had uncommitted changes, the seeds,
the package versions, the machine, and a hash of every lvlib source file in the script's **import
closure**: the modules the script imports, the modules those import, and so on, followed through
the import statements themselves (function-level imports included), the hash of the script itself,
and the content hash of every data file the script read (:func:`read_json` notes each read).  A
package ``__init__`` counts only where it is imported by name (``from lvlib.control import lqg``
reads ``lvlib/control/lqg.py``, not the package's re-exports).  Each file is hashed after removing
its docstrings, comments and formatting (the hash of ``ast.unparse`` of the docstring-free syntax
tree), so editing prose does not make data stale, and editing code does.

:func:`staleness` says why a file is stale: a module of the closure changed, the script changed, a
data file it read changed (or is gone), or it was written from uncommitted sources; a test runs it over
every data file.  :func:`version_drift` lists the numerical packages whose major/minor version differs
from the one recorded (a reason to expect other last digits, not staleness).
"""
from __future__ import annotations

import ast
import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = ["ROOT", "NONFINITE", "NUMERICAL_STACK", "encode_nonfinite", "decode_nonfinite", "arithmetic",
           "import_closure", "code_hash", "source_hash", "closure_hashes", "content_hash", "inputs_read",
           "provenance", "stale_modules", "staleness", "version_drift", "write_json", "read_json"]

#: the folder that holds the ``lvlib`` package's sources
_PACKAGE_PARENT = Path(__file__).resolve().parents[2]
#: environment variable naming the book's repository when lvlib is installed outside it
ROOT_ENV = "LVLIB_ROOT"


def _repository_root() -> Path:
    """The repository: the package's own checkout, else ``$LVLIB_ROOT``, else the current directory."""
    if (_PACKAGE_PARENT / "data").is_dir() and (_PACKAGE_PARENT / "scripts").is_dir():
        return _PACKAGE_PARENT
    env = os.environ.get(ROOT_ENV, "").strip()
    return Path(env).resolve() if env else Path.cwd().resolve()


#: the repository root (the folder that holds ``lvlib/``, ``scripts/`` and ``data/``): the checkout lvlib is
#: imported from; for an lvlib installed elsewhere (``pip install .``), ``$LVLIB_ROOT`` or the current directory
ROOT = _repository_root()
_PACKAGES = ("numpy", "scipy", "casadi", "control", "slycot", "cvxpy", "clarabel", "threadpoolctl")
#: the packages whose major/minor version :func:`version_drift` compares: the ones that compute the results
NUMERICAL_STACK = ("numpy", "scipy", "casadi", "control", "slycot", "cvxpy")


def _module_file(name: str) -> Path | None:
    """File of the lvlib module ``name`` (``lvlib.a.b``), or None if there is none."""
    rel = Path(*name.split("."))
    for cand in (_PACKAGE_PARENT / rel.with_suffix(".py"), _PACKAGE_PARENT / rel / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _module_name(path: Path) -> str:
    rel = path.resolve().relative_to(_PACKAGE_PARENT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imported_modules(path: Path) -> set[str]:
    """lvlib modules named by the import statements of ``path`` (resolved to files that exist)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    here = _module_name(path) if path.resolve().is_relative_to(_PACKAGE_PARENT / "lvlib") else ""
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative import inside lvlib
                pkg = here.split(".")
                if not path.name == "__init__.py":
                    pkg = pkg[:-1]
                pkg = pkg[:len(pkg) - (node.level - 1)]
                base = ".".join(pkg + ([base] if base else []))
            names = []
            for a in node.names:
                sub = f"{base}.{a.name}"
                names.append(sub if _module_file(sub) is not None and base.startswith("lvlib") else base)
        else:
            continue
        out.update(n for n in names if (n == "lvlib" or n.startswith("lvlib.")) and _module_file(n))
    return out


def import_closure(script: str | os.PathLike) -> list[str]:
    """Sorted names of the lvlib modules in the import closure of ``script``.

    This module itself (the recorder) is left out: it computes nothing the data depends on.

    Parameters
    ----------
    script : str or path-like
        A Python file (a script under ``scripts/``, or an lvlib module).

    Returns
    -------
    list of str
        Module names such as ``"lvlib.trajectory.vmc"``.
    """
    start = Path(script)
    if not start.is_absolute():
        start = ROOT / start
    if not start.is_file():
        raise ValueError(f"script: no such file {script!r}")
    todo, seen = list(_imported_modules(start)), set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo.extend(_imported_modules(_module_file(m)) - seen)
    seen.discard(__name__)
    return sorted(seen)


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def code_hash(source: str) -> str:
    """SHA-256 of Python source with docstrings, comments and formatting removed.

    Parameters
    ----------
    source : str
        Python source code.

    Returns
    -------
    str
        Hex digest (first 16 characters).
    """
    if not isinstance(source, str):
        raise TypeError(f"code_hash: source must be Python source text (str), got {type(source).__name__}")
    code = ast.unparse(_strip_docstrings(ast.parse(source)))
    return hashlib.sha256(code.encode()).hexdigest()[:16]


def source_hash(module: str) -> str:
    """SHA-256 of a module's code with docstrings, comments and formatting removed.

    Parameters
    ----------
    module : str
        An lvlib module name, e.g. ``"lvlib.models.atmosphere"``.

    Returns
    -------
    str
        Hex digest (first 16 characters).
    """
    path = _module_file(module) if isinstance(module, str) and module.startswith("lvlib") else None
    if path is None:
        raise ValueError(f"module: {module!r} is not an lvlib module with a source file")
    return code_hash(path.read_text())


def closure_hashes(script: str | os.PathLike) -> dict[str, str]:
    """``{module: source_hash(module)}`` over the import closure of ``script``.

    Parameters
    ----------
    script : str or path-like
        The generating script.

    Returns
    -------
    dict
        Module name to hash.
    """
    return {m: source_hash(m) for m in import_closure(script)}


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=20,
                              check=True).stdout.rstrip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def arithmetic() -> dict[str, Any]:
    """What decides the last bits of the arithmetic here: BLAS libraries and kernels, NumPy's SIMD dispatch.

    Returns
    -------
    dict
        ``blas``: one entry per BLAS library loaded in the process (:func:`threadpoolctl.threadpool_info`:
        library, version, kernel ``architecture``, threading layer, threads); ``numpy_dispatch``: NumPy's
        dispatch levels active on this CPU (``__cpu_dispatch__`` entries on in ``__cpu_features__``);
        ``numpy_baseline``; ``environment``: the variables that change them (``OPENBLAS_CORETYPE``,
        ``NPY_DISABLE_CPU_FEATURES``, ``OPENBLAS_NUM_THREADS``) and ``LVLIB_JITTER`` (perturbed starts),
        None where unset.
    """
    import numpy  # noqa: F401  (its BLAS is the one every computation here uses)
    import threadpoolctl
    from numpy._core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__

    for mod in ("scipy.linalg", "slycot"):     # load their BLAS copies so that they are listed
        try:
            __import__(mod)
        except ImportError:
            pass
    blas = [{k: info.get(k) for k in ("internal_api", "prefix", "version", "architecture", "threading_layer",
                                       "num_threads")}
            for info in threadpoolctl.threadpool_info() if info.get("user_api") == "blas"]
    env = {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "OPENBLAS_NUM_THREADS",
                                          "LVLIB_JITTER")}
    return {"blas": blas, "numpy_dispatch": [d for d in __cpu_dispatch__ if __cpu_features__.get(d)],
            "numpy_baseline": list(__cpu_baseline__), "environment": env}


#: when this module was first imported: a generating script's start, near enough (``elapsed_s``)
_T0 = time.time()


def provenance(script: str | os.PathLike, seeds: Mapping[str, Any] | None = None,
               settings: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The provenance record a generating script stores beside its results.

    Parameters
    ----------
    script : str or path-like
        The generating script (its path is recorded relative to the repository root).
    seeds : mapping, optional
        Random seeds used, by name.
    settings : mapping, optional
        Other run settings worth recording (repetitions, sizes ...), JSON-serializable.

    Returns
    -------
    dict
        ``script, script_hash (:func:`code_hash` of the script), argv, commit, lvlib_dirty (uncommitted
        lvlib files, and the script if it is uncommitted), seeds, settings, versions, machine (with the
        BLAS kernels and NumPy dispatch of :func:`arithmetic`), closure (module -> hash)``;
        :func:`write_json` adds ``inputs`` (data file -> :func:`content_hash`, every file read through
        :func:`read_json` in this process so far, the written file itself left out), ``written`` (UTC) and
        ``elapsed_s`` (seconds since the generating script imported this module: its run time).
    """
    path = Path(script)
    path = (path if path.is_absolute() else ROOT / path).resolve()
    if not path.is_file():
        raise ValueError(f"script: no such file {script!r}")
    rel = path.relative_to(ROOT)
    dirty = [ln[3:] for ln in _git("status", "--porcelain", "--", "lvlib", str(rel)).splitlines() if ln.strip()]
    versions = {"python": platform.python_version()}
    for pkg in _PACKAGES:
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "script": str(rel),
        "script_hash": code_hash(path.read_text()),
        "argv": sys.argv[1:],
        "commit": _git("rev-parse", "--short=12", "HEAD").strip() or "unknown",
        "lvlib_dirty": dirty,
        "seeds": dict(seeds or {}),
        "settings": dict(settings or {}),
        "versions": versions,
        "machine": {"system": platform.system(), "machine": platform.machine(), "cpu": _cpu_model(),
                    "cores": os.cpu_count(),
                    "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "unset"), **arithmetic()},
        "closure": closure_hashes(path),
    }


def stale_modules(record: Mapping[str, Any]) -> dict[str, tuple[str | None, str | None]]:
    """Modules whose source changed since ``record`` was written.

    Parameters
    ----------
    record : mapping
        A provenance record (:func:`provenance`), e.g. ``json.load(f)["provenance"]``.

    Returns
    -------
    dict
        ``{module: (recorded hash, current hash)}`` for every module added to, removed from or changed
        in the closure of the recorded script; empty when the data is fresh.
    """
    if not isinstance(record, Mapping) or "closure" not in record or "script" not in record:
        raise ValueError("record: not a provenance record (needs 'script' and 'closure')")
    old = {m: h for m, h in dict(record["closure"]).items() if m != __name__}  # the recorder is not recorded
    script = ROOT / record["script"]
    new = closure_hashes(script) if script.is_file() else {}
    return {m: (old.get(m), new.get(m)) for m in sorted(set(old) | set(new)) if old.get(m) != new.get(m)}


def _git_commit_known(commit: str) -> bool | None:
    """Whether ``commit`` is in this repository (None when git or a full history is not available)."""
    if not commit or commit == "unknown":
        return False
    if _git("rev-parse", "--is-shallow-repository") != "false":
        return None
    return bool(_git("rev-parse", "--quiet", "--verify", f"{commit}^{{commit}}"))


def staleness(record: Mapping[str, Any]) -> dict[str, Any]:
    """Every reason the data written with ``record`` no longer follows from today's files.

    Parameters
    ----------
    record : mapping
        A provenance record (:func:`provenance`), e.g. ``read_json(f)["provenance"]``.

    Returns
    -------
    dict
        Empty when the data is fresh; else some of: ``"modules"`` (:func:`stale_modules`), ``"script"``
        (``(recorded, current)`` script hash; current None if the script is gone), ``"inputs"`` (``{file:
        (recorded, current)}`` content hashes of the data files it read, current None if the file is gone),
        ``"dirty"`` (the uncommitted sources it was written from), ``"commit"`` (a recorded commit this
        repository does not hold).
    """
    out: dict[str, Any] = {}
    mods = stale_modules(record)
    if mods:
        out["modules"] = mods
    script = ROOT / record["script"]
    now = code_hash(script.read_text()) if script.is_file() else None
    if record.get("script_hash") != now:
        out["script"] = (record.get("script_hash"), now)
    changed = {}
    for name, h in dict(record.get("inputs", {})).items():
        f = ROOT / name
        cur = content_hash(_load(f)) if f.is_file() else None
        if cur != h:
            changed[name] = (h, cur)
    if changed:
        out["inputs"] = changed
    if record.get("lvlib_dirty"):
        out["dirty"] = list(record["lvlib_dirty"])
    if _git_commit_known(str(record.get("commit", ""))) is False:
        out["commit"] = record.get("commit")
    return out


def _major_minor(v: str | None) -> tuple[str, ...] | None:
    return None if v is None else tuple(str(v).split(".")[:2])


def version_drift(record: Mapping[str, Any]) -> dict[str, tuple[str | None, str | None]]:
    """Packages of :data:`NUMERICAL_STACK` whose major.minor version differs from the recorded one.

    Parameters
    ----------
    record : mapping
        A provenance record (:func:`provenance`).

    Returns
    -------
    dict
        ``{package: (recorded version, installed version)}``; empty when the stack matches.  Other
        versions are not staleness (the sources are the same), but a reason for last digits to differ.
    """
    if not isinstance(record, Mapping):
        raise TypeError(f"record: must be a provenance record (a mapping), got {type(record).__name__}")
    rec = dict(record.get("versions", {}))
    out = {}
    for pkg in NUMERICAL_STACK:
        try:
            cur = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            cur = None
        if _major_minor(rec.get(pkg)) != _major_minor(cur):
            out[pkg] = (rec.get(pkg), cur)
    return out


def content_hash(data: Mapping[str, Any]) -> str:
    """SHA-256 of a data file's results, its provenance left out (first 16 hex characters).

    Two runs that computed the same numbers have the same content hash, whenever and wherever they ran.

    Parameters
    ----------
    data : mapping
        A data file as :func:`read_json` returns it (or as parsed JSON).

    Returns
    -------
    str
        Hex digest of the canonical JSON (sorted keys, strict) of every key but ``"provenance"``.
    """
    if not isinstance(data, Mapping):
        raise TypeError(f"data: must be a data file's content (a mapping), got {type(data).__name__}")
    body = encode_nonfinite({k: v for k, v in data.items() if k != "provenance"})
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


#: data files read through :func:`read_json` in this process: repository-relative name -> content hash
_READ: dict[str, str] = {}


def inputs_read() -> dict[str, str]:
    """The data files this process has read through :func:`read_json`, with their content hashes.

    Returns
    -------
    dict
        Repository-relative path (``"data/x.json"``) to :func:`content_hash`; files outside the
        repository are named by their absolute path.
    """
    return dict(_READ)


def _relative(p: Path) -> str:
    p = p.resolve()
    return str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(p)


def write_json(path: str | os.PathLike, payload: Mapping[str, Any], record: Mapping[str, Any]) -> Path:
    """Write ``payload`` with its provenance ``record`` as compact, strict JSON.

    Non-finite floats are written as the strings of :data:`NONFINITE` (JSON has no literal for them);
    :func:`read_json` reads them back as floats.

    Parameters
    ----------
    path : str or path-like
        Output file (relative paths are taken from the repository root).
    payload : mapping
        The results (JSON-serializable); must not contain the key ``"provenance"``.
    record : mapping
        From :func:`provenance`.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    if not isinstance(payload, Mapping):
        raise TypeError("payload: must be a mapping of JSON-serializable results")
    if "provenance" in payload:
        raise ValueError("payload: the key 'provenance' is reserved")
    out = Path(path)
    if not out.is_absolute():
        out = ROOT / out
    out.parent.mkdir(parents=True, exist_ok=True)
    inputs = {k: v for k, v in sorted(_READ.items()) if k != _relative(out)}
    record = {**dict(record), "inputs": inputs, "written": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
              "elapsed_s": round(time.time() - _T0, 1)}
    out.write_text(json.dumps(encode_nonfinite({"provenance": record, **payload}), separators=(",", ":"),
                              allow_nan=False) + "\n")
    return out


#: how a data file writes the floats JSON has no literal for (strict JSON, RFC 8259): as these strings,
#: in any field; :func:`read_json` turns them back into floats.  ``"Infinity"`` is what a field whose
#: meaning is a time or a cost reached "never" holds; ``"NaN"`` a figure that does not exist for that row
#: (a flight that ended early, a design without a margin); each file's readers say which fields can hold them.
NONFINITE: dict[str, float] = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}


def encode_nonfinite(obj: Any) -> Any:
    """``obj`` with every non-finite float replaced by its :data:`NONFINITE` string (nested containers too).

    Parameters
    ----------
    obj : object
        JSON-serializable data (dicts, lists, tuples, numbers, strings).

    Returns
    -------
    object
        The same structure, serializable with ``json.dumps(..., allow_nan=False)``.
    """
    if isinstance(obj, float):
        if math.isnan(obj):
            return "NaN"
        if math.isinf(obj):
            return "Infinity" if obj > 0 else "-Infinity"
        return obj
    if isinstance(obj, Mapping):
        return {k: encode_nonfinite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [encode_nonfinite(v) for v in obj]
    return obj


def decode_nonfinite(obj: Any) -> Any:
    """The inverse of :func:`encode_nonfinite`: :data:`NONFINITE` strings back to floats.

    Parameters
    ----------
    obj : object
        Data as parsed by :func:`json.loads`.

    Returns
    -------
    object
        The same structure with ``"NaN"``, ``"Infinity"`` and ``"-Infinity"`` as floats.
    """
    if isinstance(obj, str):
        return NONFINITE.get(obj, obj)
    if isinstance(obj, dict):
        return {k: decode_nonfinite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [decode_nonfinite(v) for v in obj]
    return obj


def read_json(path: str | os.PathLike, require_fresh: bool = False) -> dict[str, Any]:
    """Read a data file written by :func:`write_json`.

    Parameters
    ----------
    path : str or path-like
        The data file.
    require_fresh : bool
        Raise if the file's provenance shows changed sources (see :func:`stale_modules`).

    Returns
    -------
    dict
        The whole file (``"provenance"`` included), the :data:`NONFINITE` strings as floats.
    """
    p = Path(path)
    if not p.is_absolute():
        p = ROOT / p
    if not p.is_file():
        raise ValueError(f"path: no data file {p}")
    data = _load(p)
    _READ[_relative(p)] = content_hash(data)
    if require_fresh:
        stale = staleness(data.get("provenance", {}))
        if stale:
            raise RuntimeError(f"{p.name} is stale: {sorted(stale)} changed since it was computed: {stale}")
    return data


def _load(p: Path) -> dict[str, Any]:
    try:
        data = json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"path: {p} is not a readable data file ({e}); regenerate it with `make data`") from None
    if not isinstance(data, dict):
        raise ValueError(f"path: {p} holds a JSON {type(data).__name__}, not a data file (an object)")
    return decode_nonfinite(data)


def _iter_records(paths: Iterable[Path]):  # pragma: no cover - helper for the command line
    for p in paths:
        yield p, json.loads(p.read_text()).get("provenance")


if __name__ == "__main__":  # pragma: no cover
    for p, rec in _iter_records(sorted((ROOT / "data").glob("*.json"))):
        status = "no provenance" if rec is None else (staleness(rec) or "fresh")
        print(f"{p.name}: {status}")
