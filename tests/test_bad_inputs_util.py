"""Bad inputs of lvlib.util and lvlib.experiments.provenance raise errors that name the argument."""
from __future__ import annotations

import pytest
from badinput import Bad, run

from lvlib.experiments import provenance as pv
from lvlib.util import report

P = "lvlib.experiments.provenance."
R = "lvlib.util.report."
REC = {"script": "scripts/bench_vmc.py", "closure": {}}

def _truncated(text: str = '{"provenance": {"script": "scripts/x.py", "clos') -> str:
    import tempfile

    f = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
    f.write(text)
    f.close()
    return f.name


CASES = [
    Bad(R + "fmt", lambda: report.fmt(1.0, 3), "spec", TypeError),
    Bad(R + "format_table", lambda: report.format_table([(1, 2)], ["a"]), "row 0"),
    Bad(R + "format_table", lambda: report.format_table([(1,)], "a"), "headers", TypeError, "headers str"),
    Bad(R + "format_table", lambda: report.format_table([(1,)], ["a"], [".1f", ".2f"]), "formats"),
    Bad(R + "print_table", lambda: report.print_table([(1, 2, 3)], ["a", "b"]), "row 0"),
    Bad(P + "import_closure", lambda: pv.import_closure("scripts/no_such_script.py"), "script"),
    Bad(P + "closure_hashes", lambda: pv.closure_hashes("no/such/file.py"), "script"),
    Bad(P + "code_hash", lambda: pv.code_hash(b"x = 1"), "source", TypeError),
    Bad(P + "source_hash", lambda: pv.source_hash("numpy.linalg"), "module"),
    Bad(P + "source_hash", lambda: pv.source_hash("lvlib.no_such_module"), "module", label="missing"),
    Bad(P + "provenance", lambda: pv.provenance("scripts/no_such_script.py"), "script"),
    Bad(P + "stale_modules", lambda: pv.stale_modules({"commit": "abc"}), "record"),
    Bad(P + "stale_modules", lambda: pv.stale_modules(["closure"]), "record", label="not a mapping"),
    Bad(P + "staleness", lambda: pv.staleness({"commit": "abc"}), "record"),
    Bad(P + "version_drift", lambda: pv.version_drift(["numpy"]), "record", TypeError),
    Bad(P + "content_hash", lambda: pv.content_hash([1.0]), "data", TypeError),
    Bad(P + "write_json", lambda: pv.write_json("/tmp/x.json", {"provenance": 1}, REC), "payload"),
    Bad(P + "write_json", lambda: pv.write_json("/tmp/x.json", [1, 2], REC), "payload", TypeError, "list"),
    Bad(P + "read_json", lambda: pv.read_json("data/no_such_file.json"), "path"),
    Bad(P + "read_json", lambda: pv.read_json(_truncated()), "path: .* is not a readable data file", label="truncated"),
    Bad(P + "read_json", lambda: pv.read_json(_truncated("[1, 2]")), "holds a JSON list", label="list"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
