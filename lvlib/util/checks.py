"""Argument checks shared by the public functions and options objects of lvlib (the API boundary).

Each check raises a :class:`TypeError` (wrong kind of object) or :class:`ValueError` (right kind,
value out of range) whose message starts with the argument's name and says what is allowed, so a
user learns which input was wrong.  They are called once per public call or once per object when it is
built (``__post_init__``), never inside inner loops.  The check of a python-control system is
:func:`lvlib.control.checks.check_lti` (it needs python-control; these need only NumPy).
"""
from __future__ import annotations

import numbers

import numpy as np

__all__ = ["check_real", "check_int", "check_seed", "check_bool", "check_choice", "check_frequencies", "check_matrix"]


def check_real(value: object, name: str, lo: float | None = None, hi: float | None = None,
               lo_open: bool = False, hi_open: bool = False, finite: bool = True) -> float:
    """Return ``value`` as a float after checking its type and range.

    Parameters
    ----------
    value : object
        The argument (a real number; bool is rejected).
    name : str
        Its name, for the message.
    lo, hi : float, optional
        Bounds of the allowed interval.
    lo_open, hi_open : bool
        Exclude the bound itself.
    finite : bool
        Require a finite value.

    Returns
    -------
    float
        The value.

    Raises
    ------
    TypeError
        If ``value`` is not a real number.
    ValueError
        If it is NaN, infinite (with ``finite``) or outside the interval.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    v = float(value)
    if np.isnan(v) or (finite and not np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    bad_lo = lo is not None and (v <= lo if lo_open else v < lo)
    bad_hi = hi is not None and (v >= hi if hi_open else v > hi)
    if bad_lo or bad_hi:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        rng = f"{left}{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}{right}"
        raise ValueError(f"{name} must be in {rng}, got {value!r}")
    return v


def check_int(value: object, name: str, lo: int | None = None, hi: int | None = None) -> int:
    """Return ``value`` as an int after checking that it is an integer in ``[lo, hi]``.

    Parameters
    ----------
    value : object
        The argument (an integer; bool and floats are rejected).
    name : str
        Its name, for the message.
    lo, hi : int, optional
        Inclusive bounds.

    Returns
    -------
    int
        The value.

    Raises
    ------
    TypeError
        If ``value`` is not an integer.
    ValueError
        If it is outside ``[lo, hi]``.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ValueError(f"{name} must be an integer in [{'-inf' if lo is None else lo}, "
                         f"{'inf' if hi is None else hi}], got {v}")
    return v


def check_seed(seed: object, name: str = "seed") -> int:
    """Return ``seed`` if it is a non-negative integer; ``None`` (an unseeded draw) is refused.

    Parameters
    ----------
    seed : object
        The argument.
    name : str
        Its name, for the message.

    Returns
    -------
    int
        The seed.

    Raises
    ------
    TypeError
        If ``seed`` is ``None`` or not an integer: every random draw of the library is seeded so
        that results can be reproduced.
    ValueError
        If ``seed < 0``.
    """
    if seed is None:
        raise TypeError(f"{name} must be an integer: None would draw unseeded, irreproducible samples")
    return check_int(seed, name, lo=0)


def check_bool(value: object, name: str) -> bool:
    """Return ``value`` if it is a bool (``numpy.bool_`` accepted).

    Parameters
    ----------
    value : object
        The argument.
    name : str
        Its name, for the message.

    Returns
    -------
    bool
        The value.

    Raises
    ------
    TypeError
        If ``value`` is not a bool.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def check_choice(value: object, name: str, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of the strings ``choices``.

    Parameters
    ----------
    value : object
        The argument (a str).
    name : str
        Its name, for the message.
    choices : tuple of str
        The allowed values.

    Returns
    -------
    str
        The value.

    Raises
    ------
    TypeError
        If ``value`` is not a str.
    ValueError
        If it is not one of ``choices``.
    """
    allowed = ", ".join(repr(c) for c in choices)
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {allowed}, got {type(value).__name__} {value!r}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def check_frequencies(omega: object, name: str = "omega", positive: bool = False) -> np.ndarray:
    """Return frequencies [rad/s] as a flat float array: finite and >= 0 (> 0 with ``positive``).

    Parameters
    ----------
    omega : object
        The argument (array-like).
    name : str
        Its name, for the message.
    positive : bool
        Require every frequency > 0.

    Returns
    -------
    numpy.ndarray
        ``omega`` flattened, float.

    Raises
    ------
    ValueError
        If an entry is not finite or is negative (zero with ``positive``).
    """
    try:
        w = np.asarray(omega, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of frequencies [rad/s]: {exc}") from exc
    if not np.all(np.isfinite(w)):
        raise ValueError(f"{name} must be finite (frequencies in rad/s)")
    if np.any(w <= 0 if positive else w < 0):
        raise ValueError(f"{name} must be {'> 0' if positive else '>= 0'} (frequencies in rad/s), "
                         f"got min {w.min():g}")
    return w


def check_matrix(M: object, name: str, shape: tuple[int | None, int | None] | None = None,
                 square: bool = False) -> np.ndarray:
    """Return ``M`` as a finite 2-D float array of the given shape (``None``: any size).

    Parameters
    ----------
    M : object
        The argument (array-like).
    name : str
        Its name, for the message.
    shape : tuple of (int or None), optional
        Required shape; ``None`` entries are free.
    square : bool
        Require a square matrix.

    Returns
    -------
    numpy.ndarray
        The matrix, float, 2-D.

    Raises
    ------
    ValueError
        If ``M`` is not 2-D, has another shape, is not square when required or is not finite.
    """
    try:
        A = np.atleast_2d(np.asarray(M, dtype=float))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real matrix: {exc}") from exc
    if A.ndim != 2:
        raise ValueError(f"{name} must be a 2-D matrix, got shape {A.shape}")
    if square and A.shape[0] != A.shape[1]:
        raise ValueError(f"{name} must be square, got shape {A.shape}")
    if shape is not None and any(s is not None and s != a for s, a in zip(shape, A.shape)):
        want = "x".join("n" if s is None else str(s) for s in shape)
        raise ValueError(f"{name} must have shape {want}, got {A.shape[0]}x{A.shape[1]}")
    if not np.all(np.isfinite(A)):
        raise ValueError(f"{name} must be finite")
    return A
