"""Data files cannot go stale silently: each records its provenance and the hash of its sources."""
from __future__ import annotations

import json

import pytest

from lvlib.experiments.provenance import ROOT, code_hash, import_closure, stale_modules

DATA = sorted((ROOT / "data").glob("*.json"))
KEYS = {"script", "commit", "lvlib_dirty", "seeds", "versions", "machine", "closure"}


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
    assert not missing, f"{path.name}: provenance lacks {sorted(missing)}"
    assert rec["commit"] not in ("", "unknown")
    stale = stale_modules(rec)
    assert not stale, (f"{path.name} is stale: these sources changed since it was computed "
                       f"(recorded hash, current hash): {stale}; regenerate with `make data`")


@pytest.mark.parametrize("path", DATA, ids=[p.name for p in DATA])
def test_data_file_is_strict_json(path):
    """Readable by any JSON reader: no bare NaN or Infinity (they are written as strings, see write_json)."""
    def bare(token):
        raise AssertionError(f"{path.name} holds a bare {token}, which is not JSON; regenerate it with `make data`")

    json.loads(path.read_text(), parse_constant=bare)


def test_nonfinite_floats_round_trip_as_strings(tmp_path):
    import math

    from lvlib.experiments.provenance import provenance, read_json, write_json

    payload = {"t": [1.5, math.inf, -math.inf], "cost": {"never": math.nan}, "label": "Infinity or not"}
    f = write_json(tmp_path / "x.json", payload, provenance(ROOT / "scripts" / "make_data.py"))
    raw = json.loads(f.read_text(), parse_constant=lambda t: pytest.fail(f"bare {t}"))
    assert raw["t"] == [1.5, "Infinity", "-Infinity"] and raw["cost"]["never"] == "NaN"
    back = read_json(f)
    assert back["t"][0] == 1.5 and back["t"][1] == math.inf and back["t"][2] == -math.inf
    assert math.isnan(back["cost"]["never"]) and back["label"] == "Infinity or not"
