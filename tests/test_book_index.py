"""The first page of the book shows the scorecard's verdict counts as the scorecard computes them now."""
from __future__ import annotations

import json
from pathlib import Path

from lvlib.experiments import scorecard as sc

ROOT = Path(__file__).resolve().parents[1]


def _glued(path: Path) -> dict[str, str]:
    """Values glued by a notebook's committed outputs (myst-nb records), by name."""
    out = {}
    for cell in json.loads(path.read_text())["cells"]:
        for o in cell.get("outputs", []):
            name = o.get("metadata", {}).get("scrapbook", {}).get("name")
            if name is not None:
                out[name] = o["data"]["application/papermill.record/text/plain"]
    return out


def test_first_page_counts_are_the_scorecards():
    glued = _glued(ROOT / "book" / "index.ipynb")
    rows = sc.scorecard(sc.load_data())
    counts = sc.verdict_counts(rows)
    assert glued["n_rows"] == str(len(rows))
    for verdict, n in counts.items():
        assert glued["n_" + verdict.replace(" ", "_")] == str(n), verdict
