"""Shared vocabulary of the bad-input test modules (``tests/test_bad_inputs_*.py``).

Each module defines ``CASES``: a list of :class:`Bad` entries.  A case names the public callable it
probes (its ``module.qualname``), how to call it badly, the exception type expected, and a regular
expression the message must match: the name of the offending argument, so that the user learns
which input was wrong.  ``tests/test_bad_inputs_meta.py`` walks the facade and every subpackage's
``__all__`` and fails when a public callable has no case (or a listed reason why it takes no input
that could be bad).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Bad:
    """One bad-input probe.

    Attributes
    ----------
    target : str
        ``module.qualname`` of the public callable probed, e.g. ``"lvlib.models.atmosphere.atmosphere"``.
    call : callable
        A function of no arguments that makes the bad call.
    match : str
        Regular expression the exception message must match (the argument's name, and where useful
        the allowed range or shape).
    exc : type or tuple of types
        Expected exception type(s); ``ValueError`` by default (``TypeError`` for wrong types).
    label : str
        Short description for the test id.
    """

    target: str
    call: Callable[[], object]
    match: str
    exc: type | tuple[type, ...] = ValueError
    label: str = ""

    @property
    def id(self) -> str:
        return f"{self.target.rsplit('.', 1)[-1]}:{self.label or self.match}"


def run(case: Bad) -> None:
    """Make the bad call and check the exception type and that its message names the argument."""
    import re

    import pytest

    with pytest.raises(case.exc, match=case.match) as info:
        case.call()
    msg = str(info.value)
    assert re.search(case.match, msg), f"{case.target}: message {msg!r} does not match {case.match!r}"
