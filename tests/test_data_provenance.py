"""Data files cannot go stale silently: each records its provenance, the hash of its sources, of its script and
of the data files it read, and a test fails for any of them changed since (or for a file written from
uncommitted sources)."""
from __future__ import annotations

import json
import math
import sys
import warnings

import pytest

from lvlib.experiments import provenance as prov
from lvlib.experiments.provenance import (
    ROOT,
    code_hash,
    content_hash,
    import_closure,
    provenance,
    read_json,
    staleness,
    version_drift,
    write_json,
)

DATA = sorted((ROOT / "data").glob("*.json"))
KEYS = {"script", "script_hash", "commit", "lvlib_dirty", "seeds", "versions", "machine", "closure", "inputs"}


def test_hash_ignores_prose_but_not_code():
    a = 'def f(x):\n    """Double x."""\n    return 2 * x  # twice\n'
    b = 'def f(x):\n    """Return x doubled, the docstring changed."""\n    return 2*x\n'
    c = 'def f(x):\n    """Double x."""\n    return 3 * x\n'
    assert code_hash(a) == code_hash(b)
    assert code_hash(a) != code_hash(c)


def test_closure_follows_imports_not_the_whole_package():
    clo = import_closure("lvlib/trajectory/lgl.py")
    assert "lvlib.control.hinf" not in clo
    assert "lvlib.trajectory.lgl" not in clo  # a module's closure is what it imports
    deep = import_closure("lvlib/trajectory/vmc.py")
    assert "lvlib.models.atmosphere" in deep  # followed through lvlib.models.dynamics


@pytest.mark.parametrize("path", DATA, ids=[p.name for p in DATA])
def test_data_file_records_its_provenance_and_is_fresh(path):
    rec = json.loads(path.read_text()).get("provenance")
    assert rec is not None, f"{path.name} records no provenance"
    missing = KEYS - set(rec)
    assert not missing, f"{path.name}: provenance lacks {sorted(missing)}; regenerate with `make data`"
    assert rec["commit"] not in ("", "unknown")
    stale = staleness(rec)
    assert not stale, (f"{path.name} is stale: {sorted(stale)} changed since it was computed "
                       f"(recorded, current): {stale}; regenerate with `make data`")
    drift = version_drift(rec)
    if drift:
        warnings.warn(f"{path.name} was computed with other versions of the numerical stack (recorded, installed): "
                      f"{drift}; its last digits may differ from a recomputation here", UserWarning, stacklevel=1)


@pytest.mark.parametrize("path", DATA, ids=[p.name for p in DATA])
def test_data_file_is_strict_json(path):
    """Readable by any JSON reader: no bare NaN or Infinity (they are written as strings, see write_json)."""
    def bare(token):
        raise AssertionError(f"{path.name} holds a bare {token}, which is not JSON; regenerate it with `make data`")

    json.loads(path.read_text(), parse_constant=bare)


def test_nonfinite_floats_round_trip_as_strings(tmp_path):
    payload = {"t": [1.5, math.inf, -math.inf], "cost": {"never": math.nan}, "label": "Infinity or not"}
    f = write_json(tmp_path / "x.json", payload, provenance(ROOT / "scripts" / "make_data.py"))
    raw = json.loads(f.read_text(), parse_constant=lambda t: pytest.fail(f"bare {t}"))
    assert raw["t"] == [1.5, "Infinity", "-Infinity"] and raw["cost"]["never"] == "NaN"
    back = read_json(f)
    assert back["t"][0] == 1.5 and back["t"][1] == math.inf and back["t"][2] == -math.inf
    assert math.isnan(back["cost"]["never"]) and back["label"] == "Infinity or not"


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A project of its own: a script importing an lvlib module, an upstream data file, an empty read log."""
    monkeypatch.setattr(prov, "ROOT", tmp_path)
    monkeypatch.setattr(prov, "_READ", {})
    (tmp_path / "scripts").mkdir()
    (tmp_path / "data").mkdir()
    script = tmp_path / "scripts" / "make_b.py"
    script.write_text("from lvlib.trajectory import lgl\n\nSCALE = 2\n")
    up = write_json(tmp_path / "data" / "a.json", {"x": [1.0, 2.0]}, provenance(script))
    prov._READ.clear()
    return tmp_path, script, up


def _write_b(project):
    root, script, up = project
    a = read_json(up)
    return read_json(write_json(root / "data" / "b.json", {"y": 2 * a["x"][1]}, provenance(script)))["provenance"]


def test_record_names_the_script_hash_and_the_inputs_read(project):
    root, script, up = project
    rec = _write_b(project)
    assert rec["script_hash"] == code_hash(script.read_text())
    assert rec["inputs"] == {"data/a.json": content_hash(read_json(up))}
    assert "data/b.json" not in rec["inputs"]          # the file written is not its own input
    assert "lvlib.trajectory.lgl" in rec["closure"]
    # outside a git repository the commit is unknown, and that is the only reason given
    assert set(staleness(rec)) <= {"commit"}


def test_changed_script_makes_the_data_stale_but_prose_does_not(project):
    root, script, up = project
    rec = _write_b(project)
    script.write_text('"""A docstring."""\nfrom lvlib.trajectory import lgl  # the same code\n\nSCALE = 2\n')
    assert "script" not in staleness(rec)
    script.write_text("from lvlib.trajectory import lgl\n\nSCALE = 3\n")
    assert staleness(rec)["script"] == (rec["script_hash"], code_hash(script.read_text()))
    script.unlink()
    assert staleness(rec)["script"][1] is None


def test_changed_or_missing_input_makes_the_data_stale(project):
    root, script, up = project
    rec = _write_b(project)
    # the upstream recomputed with the same numbers (another time, another provenance): still fresh
    write_json(up, {"x": [1.0, 2.0]}, {**provenance(script), "seeds": {"other": 1}})
    assert "inputs" not in staleness(rec)
    write_json(up, {"x": [1.0, 2.5]}, provenance(script))
    old, new = staleness(rec)["inputs"]["data/a.json"]
    assert old == rec["inputs"]["data/a.json"] and new != old
    up.unlink()
    assert staleness(rec)["inputs"]["data/a.json"][1] is None


def test_data_from_uncommitted_sources_is_stale(project):
    rec = _write_b(project)
    assert staleness({**rec, "lvlib_dirty": ["lvlib/trajectory/lgl.py"]})["dirty"] == ["lvlib/trajectory/lgl.py"]


def test_changed_module_of_the_closure_makes_the_data_stale(project):
    rec = _write_b(project)
    closure = dict(rec["closure"])
    closure["lvlib.trajectory.lgl"] = "0" * 16
    assert "lvlib.trajectory.lgl" in staleness({**rec, "closure": closure})["modules"]


def test_commit_not_in_the_repository_is_stale():
    rec = read_json(DATA[0])["provenance"]
    if prov._git_commit_known(rec["commit"]) is None:
        pytest.skip("no full git history here")
    assert "commit" in staleness({**rec, "commit": "0123456789ab"})


def test_version_drift_compares_major_and_minor_only():
    from importlib import metadata

    here = {p: metadata.version(p) for p in prov.NUMERICAL_STACK}
    rec = {"versions": dict(here)}
    assert version_drift(rec) == {}
    major, minor, *_ = here["numpy"].split(".")
    rec["versions"]["numpy"] = f"{major}.{minor}.999"            # another patch release: no drift
    assert version_drift(rec) == {}
    rec["versions"]["numpy"] = f"{major}.{int(minor) + 1}.0"
    rec["versions"]["scipy"] = None
    assert set(version_drift(rec)) == {"numpy", "scipy"}
    assert version_drift(rec)["numpy"] == (f"{major}.{int(minor) + 1}.0", here["numpy"])


def _make_data():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import make_data
    finally:
        sys.path.pop(0)
    return make_data


def test_make_data_declares_every_data_file_and_orders_producers_first():
    md = _make_data()
    made_by = md.producers()
    assert sorted(made_by) == sorted(p.name for p in DATA), "a data file no job writes, or a job's file is missing"
    order = [j.script for j in md.JOBS]
    for j in md.JOBS:
        for f in j.reads:
            assert f in made_by, f"{j.script} reads {f}, which no job writes"
            assert order.index(made_by[f]) < order.index(j.script), f"{j.script} runs before {made_by[f]}"


@pytest.mark.parametrize("path", DATA, ids=[p.name for p in DATA])
def test_recorded_inputs_are_declared_to_make_data(path):
    """What a script was seen to read is what make data orders it after (else a regeneration could miss it)."""
    md = _make_data()
    rec = read_json(path)["provenance"]
    job = next(j for j in md.JOBS if path.name in j.writes)
    assert rec["script"] == f"scripts/{job.script}.py"
    read = {name.removeprefix("data/") for name in rec.get("inputs", {})}
    assert read <= set(job.reads), f"{path.name} was computed from {sorted(read - set(job.reads))}, undeclared"
