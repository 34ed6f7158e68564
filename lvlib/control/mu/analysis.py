"""mu-analysis driver: upper bound on a refined grid, lower bound by worst-case search.

Robust stability over the whole Table 4.1 box holds iff the nominal loop is stable and
``mu < 1`` at all frequencies (eq. 4.22-4.24); real mu is discontinuous and its peaks at
lightly damped modes are very narrow, so the grid is refined around every lightly damped
closed-loop pole and around the worst-case frequency (:func:`mu_analysis`).
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.mu.lft import closed_loop_lft, plant_lft
from lvlib.control.mu.lower import WorstCase, worst_case
from lvlib.control.mu.upper import mu_upper
from lvlib.control.plant import PlantParams
from lvlib.control.uncertainty import NPARAM
from lvlib.util.checks import check_bool, check_int, check_seed

__all__ = ["MuResult", "mu_analysis"]


@dataclass(frozen=True)
class MuResult:
    """mu-analysis of one controller.

    Attributes
    ----------
    omega : ndarray
        All frequencies evaluated (grid plus refinement), sorted [rad/s].
    upper : ndarray
        Upper bound at ``omega`` [-].
    grid_peak, grid_peak_freq : float
        Largest upper bound on the base grid alone [-] and its frequency [rad/s].
    peak_upper, peak_freq : float
        Largest upper bound after refinement and its frequency [rad/s].
    lower : WorstCase
        Best lower bound (``lower.mu_lower`` at ``lower.freq``).
    lower_points : tuple of WorstCase
        All verified boundary points (each a lower bound at its frequency).
    robustly_stable : bool
        ``peak_upper < 1`` (sufficient).  If False, stability over the box is
        disproved only when ``lower.mu_lower >= 1``.
    """

    omega: np.ndarray
    upper: np.ndarray
    grid_peak: float
    grid_peak_freq: float
    peak_upper: float
    peak_freq: float
    lower: WorstCase
    lower_points: tuple
    robustly_stable: bool


def mu_analysis(nominal: PlantParams, controller: control.StateSpace, n_freq: int = 200,
                w_min: float = 0.1, w_max: float = 300.0, seed: int = 0,
                ranges: cp.UncertaintyRanges = cp.UNCERTAINTY, iters: int = 40,
                iters_refine: int = 25, iters_polish: int = 200, repeated: bool = True,
                with_lower: bool = True) -> MuResult:
    """Robust stability by real mu (eq. 4.24): refined upper bound and a worst-case lower bound.

    The upper bound (:func:`~lvlib.control.mu.mu_upper`) is evaluated on a log grid and
    refined (i) around every lightly damped closed-loop pole and (ii) around the three
    highest grid points, then zoomed (five rounds of shrinking 9-point stencils) around the
    three highest points found; finally (iii) around the frequency of the lower bound
    (:func:`~lvlib.control.mu.worst_case`).  Refinement points are warm-started from the
    nearest evaluated frequency; the highest points are re-optimized at the end, from their
    warm start and from a cold start (the smaller bound is kept), until the maximum is a
    polished value.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF (or feedback-only) controller, positive convention.
    n_freq : int
        Points of the base log grid (>= 2).
    w_min, w_max : float
        Frequency range [rad/s].
    seed : int
        Seed of the random directions of the lower-bound search.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths (Table 4.1).
    iters : int
        BFGS iterations on the base grid.
    iters_refine : int
        BFGS iterations on refinement points.
    iters_polish : int
        BFGS iterations when the highest points are re-optimized.
    repeated : bool
        Use the repeated-scalar structure of the two ``omega_i`` copies (2x2 D and G
        blocks); ``False`` treats all 14 entries as independent (larger, still valid).
    with_lower : bool
        Also compute the lower bound.

    Returns
    -------
    MuResult
        Upper bound on the refined grid, its peak, and the lower bound.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams``, an iteration count or ``seed`` not an integer
        (``seed=None`` is refused), or a flag not a bool.
    ValueError
        If the nominal closed loop is unstable (mu is then meaningless), the grid is invalid or an
        iteration count is < 1.
    """
    if not isinstance(nominal, PlantParams):
        raise TypeError(f"nominal must be a PlantParams, got {type(nominal).__name__}")
    if n_freq < 2 or not (0 < w_min < w_max < np.inf):
        raise ValueError(f"need n_freq >= 2 and 0 < w_min < w_max < inf, got n_freq={n_freq}, "
                         f"w_min={w_min}, w_max={w_max}")
    check_int(n_freq, "n_freq", lo=2)
    for name, v in (("iters", iters), ("iters_refine", iters_refine), ("iters_polish", iters_polish)):
        check_int(v, name, lo=1)
    check_seed(seed)
    check_bool(repeated, "repeated")
    check_bool(with_lower, "with_lower")
    lft = plant_lft(nominal, ranges)
    M = closed_loop_lft(lft, controller)
    pairs = lft.pairs if repeated else ()
    lam = np.linalg.eigvals(np.asarray(M.A))
    if lam.real.max() >= 0:
        raise ValueError("controller: the nominal closed loop is unstable; mu-analysis needs a stable M")
    w0 = np.logspace(np.log10(w_min), np.log10(w_max), n_freq)
    u0, th0 = mu_upper(M, w0, pairs, iters=iters, return_scalings=True)
    W, U, TH = [w0], [u0], [th0]

    def add(ws: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ws = ws[(ws >= w_min) & (ws <= w_max)]
        wa = np.concatenate(W)
        j = np.argmin(np.abs(np.log(wa)[None, :] - np.log(ws)[:, None]), axis=1)
        us, ths = mu_upper(M, ws, pairs, iters=iters_refine, theta0=np.concatenate(TH)[j],
                           return_scalings=True)
        W.append(ws); U.append(us); TH.append(ths)
        return ws, us

    extra = []
    for p in lam:
        wp, sg = abs(p.imag), abs(p.real)
        if w_min < wp < w_max and sg < 0.2 * wp:
            extra.append(wp + max(sg, 1e-3 * wp) * np.linspace(-4, 4, 9))
    for i in np.argsort(-u0)[:3]:
        extra.append(np.linspace(w0[max(i - 1, 0)], w0[min(i + 1, n_freq - 1)], 11))
    add(np.unique(np.concatenate(extra)))

    def zoom(centers: np.ndarray, rounds: int = 5) -> None:
        h = 0.003 * centers
        for _ in range(rounds):
            ws = (centers[:, None] + h[:, None] * np.linspace(-1, 1, 9)[None, :]).ravel()
            ws = np.clip(ws, w_min, w_max)
            _, us = add(ws)
            if us.size != ws.size:
                break
            k = us.reshape(-1, 9).argmax(1)
            centers = ws.reshape(-1, 9)[np.arange(centers.size), k]
            h = h * 0.3

    wa, ua = np.concatenate(W), np.concatenate(U)
    zoom(wa[np.argsort(-ua)[:3]])
    points: tuple = ()
    if with_lower:
        wa, ua = np.concatenate(W), np.concatenate(U)
        cand = []
        for k in np.argsort(-ua):
            if all(abs(np.log(wa[k] / c)) > 0.02 for c in cand):
                cand.append(float(wa[k]))
            if len(cand) == 3:
                break
        lower, points = worst_case(nominal, controller, seed=seed, candidate_freqs=tuple(cand),
                                   ranges=ranges, return_points=True)
        if np.isfinite(lower.freq):
            add(lower.freq * (1 + np.linspace(-0.002, 0.002, 9)))
            add(np.array([lower.freq]))
    else:
        lower = WorstCase(np.zeros(NPARAM), np.nan, np.nan, np.nan)
    w_all, u_all, t_all = np.concatenate(W), np.concatenate(U), np.concatenate(TH)
    # polish: re-optimize the highest points until the maximum is a converged value
    polished = np.zeros(w_all.size, bool)
    for _ in range(40):           # until the maximum is a polished point (bounded: 40 x 8 points)
        top = [i for i in np.argsort(-u_all) if not polished[i]][:8]
        if polished[int(np.argmax(u_all))] or not top:
            break
        top = np.array(top)
        # from the warm start and from a cold (Osborne-balanced) start: the warm-started refinement
        # can stop at a poor local point of the scaling optimization; both results are valid bounds
        up, tp = mu_upper(M, w_all[top], pairs, iters=iters_polish, theta0=t_all[top],
                          return_scalings=True)
        uc, tc = mu_upper(M, w_all[top], pairs, iters=iters_polish, return_scalings=True)
        cold = uc < up
        up, tp = np.where(cold, uc, up), np.where(cold[:, None], tc, tp)
        better = up < u_all[top]
        u_all[top] = np.minimum(u_all[top], up)
        t_all[top[better]] = tp[better]
        polished[top] = True
    o = np.argsort(w_all)
    w_all, u_all = w_all[o], u_all[o]
    k = int(np.argmax(u_all))
    k0 = int(np.argmax(u0))
    return MuResult(w_all, u_all, float(u0[k0]), float(w0[k0]), float(u_all[k]),
                    float(w_all[k]), lower, points, bool(u_all[k] < 1.0))
