"""Chapter cells that solve a problem with several optima within reach print an ensemble, not one landing.

DIP with 5 nodes (Table 3.4) lands in one of several local optima depending on the last bits of the
arithmetic, so a chapter cell that prints a single solve of it passes nbval on the machine that wrote it and
fails on another.  Such cells carry the tag ``ensemble``; this test checks, on the committed notebook, that
every solve of a chaotic method in them runs inside :func:`lvlib.experiments.ensemble.perturbed_runs` and that
what they print is stated over the ensemble.
"""
from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: solves whose landing depends on the arithmetic at the chapter's sizes
CHAOTIC = {"solve_dip", "solve_psm"}
#: (notebook, what an ensemble cell prints that one landing cannot)
CHAPTERS = {"book/03b_comparison.ipynb": ("live ensembles of", "landed in more than one optimum: yes")}


def _cells(nb: str, tag: str) -> list[dict]:
    cells = json.loads((ROOT / nb).read_text())["cells"]
    return [c for c in cells if c["cell_type"] == "code" and tag in c["metadata"].get("tags", [])]


def _single_landings(src: str) -> list[int]:
    """Lines where a chaotic solve is called outside a lambda passed to perturbed_runs."""
    tree = ast.parse(src)
    inside: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "perturbed_runs":
            for arg in node.args[:1]:
                if isinstance(arg, ast.Lambda):
                    inside.update(id(n) for n in ast.walk(arg.body))
    return [n.lineno for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) in CHAOTIC
            and id(n) not in inside]


def _text(cell: dict) -> str:
    return "".join("".join(o.get("text", "")) for o in cell.get("outputs", []))


@pytest.mark.parametrize("nb", sorted(CHAPTERS))
def test_ensemble_cells_solve_only_through_perturbed_runs(nb):
    cells = _cells(nb, "ensemble")
    assert cells, f"{nb}: no cell tagged 'ensemble'"
    for c in cells:
        src = "".join(c["source"])
        assert not _single_landings(src), f"{nb}: a single landing of {CHAOTIC} at lines {_single_landings(src)}"
        assert "perturbed_runs(" in src


@pytest.mark.parametrize("nb", sorted(CHAPTERS))
def test_ensemble_cells_print_the_ensemble(nb):
    text = "\n".join(_text(c) for c in _cells(nb, "ensemble"))
    for phrase in CHAPTERS[nb]:
        assert phrase in text, f"{nb}: the ensemble cell's output lacks {phrase!r}"


def test_the_check_catches_a_single_landing():
    """The AST check itself: a direct solve is caught, one inside perturbed_runs is not."""
    assert _single_landings("r = solve_dip(P4, 5)\n") == [1]
    assert _single_landings("r = perturbed_runs(lambda: solve_dip(P4, 5), seeds)\n") == []
    assert _single_landings("f = lambda: solve_dip(P4, 5)\nr = perturbed_runs(f, seeds)\n") == [1]
