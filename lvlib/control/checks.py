"""The argument check of python-control systems at the API boundary of :mod:`lvlib.control`.

The generic checks (real numbers, integers, seeds, flags, frequency grids, matrices) live in
:mod:`lvlib.util.checks`; this module adds the one that needs python-control.
"""
from __future__ import annotations

import control

__all__ = ["check_lti"]


def check_lti(sys: object, name: str, siso: bool = False, statespace: bool = False) -> control.LTI:
    """Return ``sys`` if it is a python-control LTI system (SISO if asked), else raise.

    Parameters
    ----------
    sys : object
        The argument.
    name : str
        Its name, for the message.
    siso : bool
        Require one input and one output.
    statespace : bool
        Require a :class:`control.StateSpace`.

    Returns
    -------
    control.LTI
        ``sys`` itself.

    Raises
    ------
    TypeError
        If ``sys`` is not an LTI system (or not a ``StateSpace`` when required).
    ValueError
        If ``siso`` and ``sys`` is not SISO.
    """
    kind = control.StateSpace if statespace else control.LTI
    if not isinstance(sys, kind):
        what = "control.StateSpace" if statespace else "python-control LTI system (StateSpace or TransferFunction)"
        raise TypeError(f"{name} must be a {what}, got {type(sys).__name__}")
    if siso and (sys.ninputs != 1 or sys.noutputs != 1):
        raise ValueError(f"{name} must be SISO, got {sys.noutputs}x{sys.ninputs}")
    return sys
