"""Ensembles of perturbed starts: which optima a solve lands in, and how often.

A local solver started from one point lands in one local optimum.  When several are within reach, which
one it lands in can depend on the last bits of the arithmetic (the CPU's BLAS kernel, NumPy's SIMD loops),
so one landing is not a property of the method.  This module runs the same solve from an ensemble of
starts perturbed by about 1e-12 relative (:func:`lvlib.util.jitter.jitter`, one seed per member), groups
the landings into distinct optima and states results over the ensemble: the optima found, the share of
members that reach each (with a 95 % Clopper-Pearson interval), the most frequent and the best.

What an ensemble of size m can say: an optimum reached with probability p is found with probability
``1 - (1 - p)^m`` (:func:`ensemble_size` inverts this); optima rarer than about 1/m are found or not by
chance, so a chapter prints the optima reached by a stated share, never the number of distinct optima.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import beta

from lvlib.util.jitter import DEFAULT_SIZE, active, jitter

#: member seeds under an enclosing jitter setting of seed k are moved to _SHIFT * (k + 1) + s
_SHIFT = 1_000_003

__all__ = ["Optimum", "Landings", "perturbed_runs", "landings", "ensemble_size", "clopper_pearson"]


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Exact (Clopper-Pearson) two-sided confidence interval of a binomial share k / n.

    Parameters
    ----------
    k, n : int
        Successes and trials (0 <= k <= n, n >= 1).
    confidence : float
        Confidence level in (0, 1).

    Returns
    -------
    (float, float)
        Lower and upper bounds of the share.

    Raises
    ------
    ValueError
        Counts out of range or a confidence outside (0, 1).
    """
    if isinstance(k, bool) or isinstance(n, bool) or not (isinstance(k, (int, np.integer))
                                                          and isinstance(n, (int, np.integer))):
        raise TypeError(f"clopper_pearson: k and n must be integers, got {k!r}, {n!r}")
    if not (n >= 1 and 0 <= k <= n):
        raise ValueError(f"clopper_pearson: need n >= 1 and 0 <= k <= n, got k={k}, n={n}")
    if not (0 < confidence < 1):
        raise ValueError(f"clopper_pearson: confidence must be in (0, 1), got {confidence!r}")
    a = 1 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


def ensemble_size(p_min: float, confidence: float = 0.99) -> int:
    """Members needed to find, with the given probability, an optimum reached with probability ``p_min``.

    Parameters
    ----------
    p_min : float
        Smallest landing probability of an optimum that must be found, in (0, 1).
    confidence : float
        Probability of finding it, in (0, 1).

    Returns
    -------
    int
        ``ceil(log(1 - confidence) / log(1 - p_min))``.
    """
    if not (0 < p_min < 1) or not (0 < confidence < 1):
        raise ValueError(f"ensemble_size: p_min and confidence must be in (0, 1), got {p_min!r}, {confidence!r}")
    return int(math.ceil(math.log(1 - confidence) / math.log(1 - p_min)))


@dataclass(frozen=True)
class Optimum:
    """One distinct optimum of an ensemble.

    Attributes
    ----------
    value : float
        Its value (the median of its members' values; they agree to the grouping tolerance).
    members : tuple of int
        Indices (into the ensemble) of the members that landed in it.
    """

    value: float
    members: tuple[int, ...]

    @property
    def count(self) -> int:
        """Number of members that landed here."""
        return len(self.members)


@dataclass(frozen=True)
class Landings:
    """The landings of an ensemble, grouped into distinct optima.

    Attributes
    ----------
    seeds : tuple
        Seed of each member (None: the unperturbed start).
    values : numpy.ndarray
        The value of each member's landing (e.g. its flown cost), NaN where it did not converge.
    tol : float
        Two landings closer than this (absolute) are the same optimum.
    optima : tuple of Optimum
        The distinct optima of the converged members, by increasing value.
    """

    seeds: tuple
    values: np.ndarray
    tol: float
    optima: tuple[Optimum, ...]

    @property
    def size(self) -> int:
        """Ensemble size m."""
        return len(self.seeds)

    @property
    def n_converged(self) -> int:
        """Members that converged (finite value)."""
        return int(np.sum(np.isfinite(self.values)))

    @property
    def best(self) -> Optimum:
        """The optimum of lowest value."""
        return self.optima[0]

    @property
    def mode(self) -> Optimum:
        """The optimum most members landed in (ties: the lower value)."""
        return max(self.optima, key=lambda o: (o.count, -o.value))

    def share(self, optimum: Optimum, confidence: float = 0.95) -> tuple[float, float, float]:
        """Share of the ensemble that landed in ``optimum``, with its Clopper-Pearson interval.

        Parameters
        ----------
        optimum : Optimum
            One of :attr:`optima`.
        confidence : float
            Confidence of the interval.

        Returns
        -------
        (float, float, float)
            Share, lower bound, upper bound.
        """
        k = optimum.count
        return (k / self.size, *clopper_pearson(k, self.size, confidence))

    def match(self, value: float) -> Optimum | None:
        """The optimum a value belongs to (within ``tol``), or None."""
        for o in self.optima:
            if abs(o.value - value) <= self.tol:
                return o
        return None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record (NaN values as None)."""
        return {"seeds": list(self.seeds), "values": [None if not np.isfinite(v) else float(v) for v in self.values],
                "tol": self.tol, "optima": [{"value": o.value, "members": list(o.members)} for o in self.optima]}

    @classmethod
    def from_dict(cls, d: dict) -> Landings:
        """Rebuild from :meth:`to_dict`'s record."""
        values = np.array([np.nan if v is None else float(v) for v in d["values"]])
        return cls(tuple(d["seeds"]), values, float(d["tol"]),
                   tuple(Optimum(float(o["value"]), tuple(int(i) for i in o["members"])) for o in d["optima"]))


def landings(values: Sequence[float], seeds: Sequence | None = None, tol: float = 0.5,
             converged: Sequence[bool] | None = None) -> Landings:
    """Group an ensemble's landings into distinct optima.

    Sorted values are split wherever two neighbours differ by more than ``tol`` (single linkage).

    Parameters
    ----------
    values : sequence of float
        Each member's value (non-finite: did not converge).
    seeds : sequence, optional
        Each member's seed (default ``0 .. m - 1``).
    tol : float
        Grouping tolerance (absolute, > 0), e.g. 0.5 Pa rad for costs printed to 1 Pa rad.
    converged : sequence of bool, optional
        Members whose solver did not converge are left out of the optima (value set to NaN).

    Returns
    -------
    Landings
        The grouped ensemble.

    Raises
    ------
    ValueError
        An empty ensemble, mismatched lengths, a non-positive tolerance, no converged member.
    """
    v = np.array(values, dtype=float).ravel()
    if v.size == 0:
        raise ValueError("landings: the ensemble is empty")
    seeds = tuple(range(v.size)) if seeds is None else tuple(seeds)
    if len(seeds) != v.size:
        raise ValueError(f"landings: {len(seeds)} seeds for {v.size} values")
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"landings: tol must be positive and finite, got {tol!r}")
    if converged is not None:
        c = np.asarray(converged, dtype=bool).ravel()
        if c.size != v.size:
            raise ValueError(f"landings: {c.size} convergence flags for {v.size} values")
        v = np.where(c, v, np.nan)
    idx = [i for i in np.argsort(v, kind="stable") if np.isfinite(v[i])]
    if not idx:
        raise ValueError("landings: no member converged")
    groups, cur = [], [idx[0]]
    for i in idx[1:]:
        if v[i] - v[cur[-1]] > tol:
            groups.append(cur)
            cur = [i]
        else:
            cur.append(i)
    groups.append(cur)
    optima = tuple(Optimum(float(np.median(v[g])), tuple(sorted(int(i) for i in g))) for g in groups)
    return Landings(seeds, v, float(tol), optima)


def perturbed_runs(fn: Callable[[], Any], seeds: Iterable[int | None], size: float = DEFAULT_SIZE,
                   progress: Callable[[int, Any], None] | None = None) -> list:
    """Run ``fn()`` once per seed, every covered solver start perturbed with that seed.

    Parameters
    ----------
    fn : callable
        The solve, no arguments (e.g. ``lambda: solve_dip(problem, 5)``).
    seeds : iterable of int or None
        One seed per member; None runs the unperturbed start.
    size : float
        Relative size of the perturbation (:data:`lvlib.util.jitter.DEFAULT_SIZE`).
    progress : callable, optional
        Called as ``progress(i, result)`` after each member.

    Notes
    -----
    Under a jitter setting already in force (``LVLIB_JITTER`` or an enclosing :func:`~lvlib.util.jitter.jitter`
    block) every member is moved to another one: the unperturbed member runs with that setting's seed and seed
    ``s`` with a seed derived from both, so that a jitter run also draws a different ensemble.

    Returns
    -------
    list
        ``fn``'s results, in seed order.
    """
    if not callable(fn):
        raise TypeError(f"perturbed_runs: fn must be callable, got {type(fn).__name__}")
    base = active()
    out = []
    for i, s in enumerate(seeds):
        if base is not None:       # under LVLIB_JITTER the whole ensemble moves to other members
            s = base.seed if s is None else _SHIFT * (base.seed + 1) + s
        with jitter(s, size):
            out.append(fn())
        if progress is not None:
            progress(i, out[-1])
    return out
