"""Every public callable has at least one bad-input case, so no function arrives without one.

The public callables are those of the facade (``lvlib.__all__``), of each subpackage's ``__all__``
(for :mod:`lvlib.experiments`, of each module it lists), and every lvlib callable the book's chapters and
the generating scripts import by module path (``from lvlib.models.rigid6 import Rigid6Model``): what a
reader of the book is shown how to call is public, whether or not a package re-exports it.  A case may also
target a helper a package does not re-export, if its module lists it in ``__all__`` (imported by module
path).  Cases live in ``tests/test_bad_inputs_*.py`` (lists named ``CASES`` or ``*_CASES`` of
:class:`badinput.Bad`).  A callable that takes no input a user could get wrong is listed in ``NO_INPUT``
(here or in the case module) with the reason.
"""
from __future__ import annotations

import importlib
import importlib.util
import inspect
from pathlib import Path

import lvlib

HERE = Path(__file__).resolve().parent
LAYERS = ("util", "models", "trajectory", "control", "scheduling", "flight", "campaign", "experiments")

#: public callables without an input that could be bad, with the reason
NO_INPUT: dict[str, str] = {
    "lvlib.models.aerodynamics.default_aero_table": "takes no arguments",
    "lvlib.models.scenario.assumptions": "takes no arguments",
    "lvlib.util.threads.single_thread_blas": "takes no arguments",
    "lvlib.experiments.provenance.arithmetic": "takes no arguments",
    "lvlib.experiments.provenance.inputs_read": "takes no arguments",
    "lvlib.util.jitter.active": "takes no arguments",
    "lvlib.models.rigid6.default_modes": "takes no arguments",
    "lvlib.experiments.ensemble.Landings": "result record built by landings(), not user input",
    **{f"lvlib.experiments.provenance.{n}": "any object is valid input: what is not a non-finite float (or its "
       "string) passes through unchanged" for n in ("encode_nonfinite", "decode_nonfinite")},
    **{f"lvlib.models.{n}": "result record built by the library, not user input" for n in (
        "aerodynamics.AirData", "atmosphere.AtmosphereState", "dynamics.Attitude", "dynamics.FlightState3",
        "dynamics.Forces3", "scenario.Assumption")},
    **{f"lvlib.trajectory.{n}": "result record built by the library, not user input" for n in (
        "result.Reintegration", "result.TrajectoryResult", "sqp.SQPResult", "vmc.VMCSolution")},
    **{f"lvlib.control.{n}": "result record built by the library, not user input" for n in (
        "hinf.HinfResult", "hinf.TwoDofDesign", "lqg.Design", "margins.CrossCheck", "margins.DiskMargin",
        "margins.LoopMargins", "montecarlo.GridMargins", "montecarlo.SampleMargins", "montecarlo.StabilityMap",
        "mu.analysis.MuResult", "mu.lft.LFT", "mu.lower.WorstCase", "twoloop.TwoLoopDesign")},
    "lvlib.campaign.runner.CampaignResult": "result record built by the library, not user input",
    **{f"lvlib.experiments.{n}": "result record built by the harness, not user input" for n in (
        "calibration.Calibration", "table42.ComparisonDesign", "table42.MuSummary", "table42.SampledWorst",
        "table42.WorstOfSamples", "table42.SweepPoint", "table42.VariantResult")},
}


def public_callables() -> dict[str, object]:
    out: dict[str, object] = {}
    pkgs = ["lvlib"] + [f"lvlib.{p}" for p in LAYERS if (Path(lvlib.__file__).parent / p).is_dir()]
    for pkg in pkgs:
        mod = importlib.import_module(pkg)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            objs = [obj]
            if obj is None or inspect.ismodule(obj):
                sub = importlib.import_module(f"{pkg}.{name}")
                objs = [getattr(sub, n) for n in getattr(sub, "__all__", ())]
            for o in objs:
                if callable(o) and getattr(o, "__module__", "").startswith("lvlib") and not isinstance(o, type(lvlib)):
                    if inspect.isclass(o) and issubclass(o, BaseException):
                        continue
                    out.setdefault(f"{o.__module__}.{o.__qualname__}", o)
    return out


ROOT = HERE.parent


def _sources():
    """(name, code) of every generating script and of the code cells of every chapter."""
    import json

    for p in sorted((ROOT / "scripts").glob("*.py")):
        yield p.name, p.read_text()
    for p in sorted((ROOT / "book").glob("*.ipynb")):
        cells = json.loads(p.read_text())["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        yield p.name, "\n".join(ln for ln in code.splitlines() if not ln.lstrip().startswith(("%", "!")))


def direct_imports() -> dict[str, object]:
    """lvlib callables the chapters and scripts import by module path (``from lvlib.a.b import f``)."""
    import ast

    out: dict[str, object] = {}
    for _, code in _sources():
        for node in ast.walk(ast.parse(code)):
            if not (isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("lvlib")):
                continue
            mod = importlib.import_module(node.module)
            for a in node.names:
                o = getattr(mod, a.name, None)
                if o is None or inspect.ismodule(o) or not callable(o) or isinstance(o, type(lvlib)):
                    continue
                if not getattr(o, "__module__", "").startswith("lvlib"):
                    continue
                if inspect.isclass(o) and issubclass(o, BaseException):
                    continue
                out.setdefault(f"{o.__module__}.{o.__qualname__}", o)
    return out


def test_book_and_scripts_import_what_the_meta_test_covers():
    """The chapters and scripts do import around the packages' ``__all__`` (so the extension matters)."""
    extra = set(direct_imports()) - set(public_callables())
    assert "lvlib.models.rigid6.Rigid6Model" in extra and "lvlib.models.mass_properties.mass_properties" in extra


def _case_modules():
    for path in sorted(HERE.glob("test_bad_inputs_*.py")):
        if path.name == Path(__file__).name:
            continue
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        yield mod


def all_cases():
    """Every case of the case modules: their lists named ``CASES`` or ``<something>_CASES``."""
    cases = []
    for mod in _case_modules():
        for name, value in vars(mod).items():
            if (name == "CASES" or name.endswith("_CASES")) and isinstance(value, (list, tuple)):
                cases += list(value)
    return cases


def no_input() -> dict[str, str]:
    """``NO_INPUT`` above and the ``NO_INPUT`` dicts of the case modules."""
    out = dict(NO_INPUT)
    for mod in _case_modules():
        out.update(getattr(mod, "NO_INPUT", {}))
    return out


def test_every_public_callable_has_a_bad_input_case():
    covered = {c.target for c in all_cases()}
    missing = sorted((set(public_callables()) | set(direct_imports())) - covered - set(no_input()))
    assert not missing, f"{len(missing)} public callables without a bad-input case:\n" + "\n".join(missing)


def module_api(target: str) -> bool:
    """Whether ``target`` (``lvlib.<module>.<name>``) is in its module's ``__all__``: the module-level API a
    package does not re-export (helpers imported by module path, e.g. ``lvlib.control.lti.abcd``)."""
    mod, _, name = target.rpartition(".")
    while mod:
        try:
            m = importlib.import_module(mod)
        except ImportError:
            mod, _, outer = mod.rpartition(".")
            name = f"{outer}.{name}"
            continue
        head = name.split(".")[0]
        return head in getattr(m, "__all__", ()) and callable(getattr(m, head, None))
    return False


def test_cases_name_existing_public_callables():
    public = {**public_callables(), **direct_imports()}
    stray = sorted(t for t in {c.target for c in all_cases()} - set(public) if not module_api(t))
    assert not stray, f"cases for names that are neither public callables nor in their module's __all__: {stray}"
