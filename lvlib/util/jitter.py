"""Perturbed starts: an explicit test option that exposes solves with more than one optimum in reach.

A local solver (SLSQP, IPOPT, a BFGS iteration) started from one point lands in one optimum; which one can
depend on the last bits of the arithmetic, i.e. on the CPU's BLAS kernel and NumPy's SIMD loops.  A number
printed from one landing is then a property of the machine, not of the method.  This module lets a harness
shake every start by a tiny relative amount (default 1e-12), so that such a dependence shows up on any
machine, and lets a chapter solve the same problem from an ensemble of perturbed starts.

It is **off** unless switched on explicitly, in one of two ways:

* the environment variable ``LVLIB_JITTER`` (``"<seed>"`` or ``"<seed>:<relative size>"``), set by the
  book's portability harness (``make test-portable``) for a whole process, never by the library;
* the context manager :func:`jitter` (``with jitter(seed): ...``), which a chapter or a script uses to
  draw one member of an ensemble of perturbed starts.  Inside the block it overrides the environment.

What a perturbation covers (each call site passes its name to :func:`perturb`):

==============  ===========================================================================================
site            what is perturbed
==============  ===========================================================================================
``slsqp``       the start of every SLSQP solve (:meth:`lvlib.trajectory.sqp.NLP.solve`: VMC, sequential VMC's
                inner solves, DIP, PSM)
``slsqp-eval``  every gradient, constraint value and Jacobian SLSQP receives during such a solve (nonzero
                entries only): rounding noise at every iteration
``ipopt``       the start of every IPOPT solve of the full-space reference (:mod:`lvlib.trajectory.reference`),
                and its problem data (boundary values, wind parameters), felt at every iteration
``qp``          the data (Jacobian, constraint values) of sequential VMC's correction QPs (cvxpy / Clarabel
                take no start)
``sb10ad``      the generalized plant's matrices handed to SLICOT SB10AD (H-infinity synthesis takes no start)
``mu-upper``    the start of the D-G scaling iteration of the mu upper bound
``mu-lower``    the start of the local worst-case parameter search of the mu lower bound
``calibration`` the start of the weight calibrations of the LQG, LQI and two-loop designs
==============  ===========================================================================================

Why more than the start: a perturbed start alone is often damped out over the first iterations, while
another machine's rounding acts at every iteration (measured: DIP with 20 nodes in wind case 4 landed in
the same optimum from start perturbations of 1e-12 up to 1e-6 relative in most draws, but in several
others with noise of 1e-12 on its derivatives, and in yet another on a machine with another BLAS kernel).
Noise of the same size on what the solver receives at every iteration (``slsqp-eval``), or on problem data
that enter every evaluation (``ipopt``), reaches what the kernels reach.

Not covered: the fixed-step integrations, eigenvalue problems and linear solves (they have one answer;
their rounding differs between CPUs only in the last bits), and the bisections (deterministic brackets).

Each call draws its own perturbation from a stream keyed by (seed, site, n), where n counts the calls
of that site since the process started (environment) or since the ``with`` block was entered (context
manager), so that a run is reproducible for a given seed and call order.
"""
from __future__ import annotations

import os
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

__all__ = ["ENV_VAR", "DEFAULT_SIZE", "SITES", "JitterSetting", "jitter", "active", "perturb", "calls"]

#: the environment variable a harness sets to switch perturbed starts on for a whole process
ENV_VAR = "LVLIB_JITTER"
#: default relative size of a perturbation (a few hundred ulps of a double: far below every solver
#: tolerance, far above the rounding differences between BLAS kernels)
DEFAULT_SIZE = 1e-12
#: the call sites that perturb their start or data (see the module docstring)
SITES = ("slsqp", "slsqp-eval", "ipopt", "qp", "sb10ad", "mu-upper", "mu-lower", "calibration")


@dataclass(frozen=True)
class JitterSetting:
    """One setting of the perturbation.

    Attributes
    ----------
    seed : int
        Seed of the perturbation streams (>= 0).
    size : float
        Relative size of a perturbation (0 < size <= 1e-6).

    Raises
    ------
    TypeError, ValueError
        A seed that is not a non-negative integer, a size outside (0, 1e-6].
    """

    seed: int
    size: float = DEFAULT_SIZE

    def __post_init__(self):
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise TypeError(f"JitterSetting: seed must be a non-negative integer, got {self.seed!r}")
        if isinstance(self.size, bool) or not isinstance(self.size, (int, float, np.floating)) \
                or not (np.isfinite(self.size) and 0 < self.size <= 1e-6):
            raise ValueError(f"JitterSetting: size must be in (0, 1e-6] (a relative perturbation), got {self.size!r}")
        object.__setattr__(self, "seed", int(self.seed))
        object.__setattr__(self, "size", float(self.size))


_override: list[JitterSetting | None] = []       # stack of settings of nested `jitter` blocks
_counters: dict[str, int] = {}


def _from_env() -> JitterSetting | None:
    text = os.environ.get(ENV_VAR, "").strip()
    if not text:
        return None
    seed, _, size = text.partition(":")
    try:
        return JitterSetting(int(seed), float(size) if size else DEFAULT_SIZE)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{ENV_VAR}={text!r}: expected '<seed>' or '<seed>:<relative size>' ({exc})") from None


def active() -> JitterSetting | None:
    """The setting in force: the innermost :func:`jitter` block, else ``LVLIB_JITTER``, else None (off).

    Returns
    -------
    JitterSetting or None
        None when no perturbation is switched on.

    Raises
    ------
    ValueError
        If ``LVLIB_JITTER`` is set to something that is not ``<seed>[:<size>]``.
    """
    if _override:
        return _override[-1]
    return _from_env()


@contextmanager
def jitter(seed: int | None, size: float = DEFAULT_SIZE) -> Iterator[JitterSetting | None]:
    """Perturb every covered start inside the block with the given seed (one member of an ensemble).

    Parameters
    ----------
    seed : int or None
        Seed of this member (>= 0); None switches the perturbation off inside the block (the unperturbed
        start, even under ``LVLIB_JITTER``).
    size : float
        Relative size of the perturbation.

    Yields
    ------
    JitterSetting or None
        The setting in force inside the block.

    Examples
    --------
    >>> import numpy as np
    >>> from lvlib.util.jitter import jitter, perturb
    >>> with jitter(3):
    ...     x = perturb(np.ones(2), "slsqp")
    >>> bool(np.all(np.abs(x - 1) < 1e-11)) and bool(np.any(x != 1))
    True
    """
    setting = None if seed is None else JitterSetting(seed, size)
    saved = dict(_counters)
    _override.append(setting)
    _counters.clear()
    try:
        yield setting
    finally:
        _override.pop()
        _counters.clear()
        _counters.update(saved)


def calls() -> dict[str, int]:
    """Perturbed calls per site so far (since process start, or since the innermost ``jitter`` block began).

    Returns
    -------
    dict
        Site name -> number of perturbations drawn.
    """
    return dict(_counters)


def perturb(x, site: str, zeros: bool = True) -> np.ndarray:
    """Return ``x`` perturbed by the active setting (a copy), or ``x`` itself when perturbation is off.

    Each entry moves by ``size * u * |x_i|`` with ``u`` uniform in (-1, 1); an exact zero moves by
    ``size * u * median |x_j|`` over the nonzero entries (1 if there are none), since a relative
    perturbation of 0 would be 0 (the solvers' variables are scaled to O(1)).  With ``zeros=False`` exact
    zeros stay zero (problem data whose zeros are structure, such as the D matrices of a generalized plant).

    Parameters
    ----------
    x : array_like
        A start point or problem data (any shape, real).
    site : str
        One of :data:`SITES` (the stream is keyed by it).
    zeros : bool
        Perturb exact zeros too (starts) or keep them (structured data).

    Returns
    -------
    numpy.ndarray or the input
        The perturbed copy (float), or ``x`` unchanged when no perturbation is active.

    Raises
    ------
    ValueError
        An unknown ``site``.
    """
    if site not in SITES:
        raise ValueError(f"perturb: site must be one of {SITES}, got {site!r}")
    setting = active()
    if setting is None:
        return x
    a = np.array(x, dtype=float)
    n = _counters.get(site, 0)
    _counters[site] = n + 1
    rng = np.random.default_rng([setting.seed, zlib.crc32(site.encode()), n])
    mag = np.abs(a)
    scale = mag
    if zeros and np.any(mag == 0):
        nz = mag[(mag > 0) & np.isfinite(mag)]
        scale = np.where(mag == 0, float(np.median(nz)) if nz.size else 1.0, mag)
    return a + setting.size * rng.uniform(-1.0, 1.0, a.shape) * scale
