"""Numbers in the chapters' prose come from code: no hand-typed results in the markdown.

A number a cell computed belongs in the text through myst-nb's ``glue`` (``{glue:text}`name:.1f```),
so that nbval checks it with the cell that made it.  This test scans the markdown cells of every
chapter in ``_toc.yml`` and counts numbers typed by hand: decimals (``3.22``), numbers in scientific
notation (``1e-6``) and integers of two or more digits (``2600``), outside glue roles, citations,
cross-references (``eq. 3.30``, ``Table 4.2``, ``Fig. 3.9(b)``, ``section 4.3.3``), URLs, link targets and code
spans naming code.  Single digits are not counted (counts, orders, "step 3").

A chapter may state genuine constants, listed in its notebook metadata under
``lvlib.prose_constants`` as ``{"number": "why it is a constant, not a result"}``: the
dissertation's given data (Table 3.1's load limit, the specification of section 4.1.3), the number
of nodes of its tables, dates.  Any other typed number fails the test.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOC = (ROOT / "_toc.yml").read_text()
CHAPTERS = [ROOT / f"{m}.ipynb" for m in re.findall(r"(?:file|root):\s*(book/\w+)", TOC)
            if (ROOT / f"{m}.ipynb").exists()]

_REF_WORDS = (r"eqs?\.|equations?|Tables?|Figs?\.|Figures?|sections?|Sections?|Chapters?|chapters?|"
              r"Remarks?|Lemmas?|Assumptions?|Appendix|Algorithm|cases?|Cases?|steps?|Steps?|modes?")
_NUMREF = r"\(?\d+(?:\.\d+)*(?:\([a-z]\))?\)?"
REF = re.compile(rf"\b(?:{_REF_WORDS})\s*{_NUMREF}(?:\s*(?:-|–|,|/|and|or|to|&)\s*{_NUMREF})*")
GLUE = re.compile(r"\{glue(?::[a-z]+)?\}`[^`]*`")
ROLE = re.compile(r"\{(?:cite(?::\w+)?|numref|ref|term|eq|doc)\}`[^`]*`")
LABEL = re.compile(r"^\(\w[\w-]*\)=\s*$", re.M)
URL = re.compile(r"https?://\S+|file://\S+|\]\([^)]*\)")
CODE_NAME = re.compile(r"`[A-Za-z_][\w.]*(?:\(\))?`")
NUMBER = re.compile(r"(?<![\w.])[-+−]?(?:\d+\.\d+(?:e[-+]?\d+)?|\d+e[-+]?\d+|\d{2,})(?![\w.]*\d)")


def typed_numbers(markdown: str) -> list[str]:
    """Hand-typed numbers of a markdown text (see the module docstring)."""
    s = markdown
    for rx in (GLUE, ROLE, LABEL, URL, CODE_NAME, REF):
        s = rx.sub(" ", s)
    return NUMBER.findall(s)


def test_counter_sees_what_it_should():
    md = ("The cost is 673.1 Pa rad at 2600 (Table 3.1), see eq. 3.30 and Fig. 3.9(b); "
          "{glue:text}`cost:.1f` here, `lvlib.trajectory.vmc`, 3 modes, 1e-6 tolerance.")
    assert typed_numbers(md) == ["673.1", "2600", "1e-6"]


@pytest.mark.parametrize("path", CHAPTERS, ids=[p.stem for p in CHAPTERS])
def test_no_hand_typed_results_in_the_prose(path):
    nb = json.loads(path.read_text())
    allowed = nb.get("metadata", {}).get("lvlib", {}).get("prose_constants", {})
    found = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] == "markdown":
            found += [(i, n) for n in typed_numbers("".join(cell["source"])) if n.lstrip("+-−") not in allowed]
    assert not found, (f"{path.name}: {len(found)} hand-typed numbers in the prose (glue them, or list a "
                       f"genuine constant in metadata lvlib.prose_constants): {found}")
