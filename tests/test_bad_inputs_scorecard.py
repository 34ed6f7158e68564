"""Bad inputs to the public callables of lvlib.experiments.scorecard (see ``tests/badinput.py``).

The cases are active once ``scorecard`` is listed in ``lvlib.experiments.__all__`` (the meta-test
walks that list); until then the module-level tests of ``tests/test_scorecard.py`` cover the same calls.
"""
from __future__ import annotations

import pytest
from badinput import Bad, run

import lvlib.experiments
from lvlib.experiments import scorecard as sc

_S = "lvlib.experiments.scorecard"
CASES = [
    Bad(f"{_S}.load_data", lambda: sc.load_data("/nonexistent/lvlib-root", control={}), "root"),
    Bad(f"{_S}.load_data", lambda: sc.load_data(control=[1, 2]), "control", TypeError),
    Bad(f"{_S}.scorecard", lambda: sc.scorecard([1, 2]), "data", TypeError),
    Bad(f"{_S}.scorecard", lambda: sc.scorecard({}), r"data: missing \['methods_timing'", label="empty"),
    Bad(f"{_S}.sensitivity", lambda: sc.sensitivity("data"), "data", TypeError),
    Bad(f"{_S}.verdict_counts", lambda: sc.verdict_counts(["reproduced"]), "rows", TypeError),
] if "scorecard" in lvlib.experiments.__all__ else []

#: public callables without an input that could be bad
NO_INPUT: dict[str, str] = {
    f"{_S}.control_measurements": "takes no arguments",
    f"{_S}.Row": "result record built by the scorecard, not user input",
    f"{_S}.Variation": "result record built by the scorecard, not user input",
}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
