"""The README's library example prints the numbers the chapters print for the same calls.

References: the committed outputs of Chapter 3a-3b (Table 3.3, sequential VMC as published, case 4,
N = 10: converged, nodal and flown max Q alpha_T) and of Chapter 4 part 2 (the nominal margins of the
set-1 2-DOF H-infinity design with W_u in the reciprocal reading, the primary weight set 1), read from
the notebooks' JSON.
"""
from __future__ import annotations

import contextlib
import io
import json
import re

from lvlib.experiments.provenance import ROOT


def _output_lines(notebook: str, title: str) -> list[str]:
    """The lines after ``title`` of the committed output of ``book/<notebook>`` that contains it."""
    nb = json.loads((ROOT / "book" / notebook).read_text())
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            text = "".join(out.get("text", ""))
            if title in text:
                return text.split(title, 1)[1].splitlines()
    raise AssertionError(f"{notebook}: no committed output with {title!r}")


def _row(lines: list[str], *first: str) -> list[str]:
    """The first table row whose leading cells are ``first``."""
    for line in lines:
        cells = line.split()
        if cells[:len(first)] == list(first):
            return cells
    raise AssertionError(f"no row {first!r}")


def _run_readme_example() -> list[str]:
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README has no python example"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {})
    return out.getvalue().splitlines()


def _numbers(line: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", line)]


def test_readme_example_prints_the_chapters_numbers():
    lines = _run_readme_example()
    assert len(lines) == 3, lines
    # Table 3.3 (Chapter 3b): N, diss., nodal, flown, / yard., dr km, dv m/s, rate deg/s, conv., met
    svmc = _row(_output_lines("03b_comparison.ipynb", "Table 3.3, sequential VMC as published, case 4"), "10")
    assert lines[0].split(" - ")[0] == {"yes": "True", "no": "False"}[svmc[8]], (lines[0], svmc)
    nodal, flown = _numbers(lines[1].split(":", 1)[1])[:2]
    assert abs(nodal - float(svmc[2])) <= 0.55 and abs(flown - float(svmc[3])) <= 0.55, (lines[1], svmc)
    # Chapter 4b, "Their nominal margins": weights, W_u reading, GRM (dB), GM (dB), PM (deg), spec met
    hinf = _row(_output_lines("04b_hinf_control.ipynb", "Their nominal margins"), "set", "1", "reciprocal")
    grm, gm, pm = _numbers(lines[2])
    assert abs(grm - float(hinf[3])) <= 0.0051 and abs(gm - float(hinf[4])) <= 0.0051, (lines[2], hinf)
    assert abs(pm - float(hinf[5])) <= 0.051, (lines[2], hinf)
