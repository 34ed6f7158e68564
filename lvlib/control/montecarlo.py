"""Monte Carlo robustness checks over the Table 4.1 uncertainty box (section 4.2, Table 4.2).

* :func:`sample_margins` -- the dissertation's "50 samples": exact margins
  (:func:`lvlib.control.margins.loop_margins`) of each perturbed loop, worst case per column.
* :func:`stability_map` -- 10^4 (or more) samples: closed-loop eigenvalues, vectorized;
  fraction unstable and the frequencies of the unstable poles.
* :func:`grid_margins` -- vectorized margins of many loops from a dense common grid
  (no refinement, no interval classification; valid for loops that are stable at
  unit gain, where the stable gain window is bounded by the nearest critical gains
  below and above 1).  Crossings by linear interpolation
  (:func:`lvlib.control.lti.interpolated_crossings`).
* :func:`step_responses` -- closed-loop step responses of perturbed plants.

All random draws come from ``numpy.random.default_rng(seed)`` via
:func:`lvlib.control.uncertainty.sample_uniform`.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.lti import closed_loop_2dof, controller_matrices, interpolated_crossings, ss_freqresp
from lvlib.control.margins import LoopMargins, loop_gain, loop_margins
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.uncertainty import (
    batch_freqresp,
    check_delta,
    closed_loop_eigvals,
    perturbed_params,
    sample_uniform,
)
from lvlib.util.checks import check_frequencies, check_int

__all__ = ["SampleMargins", "sample_margins", "StabilityMap", "stability_map",
           "GridMargins", "grid_margins", "step_responses"]


@dataclass(frozen=True)
class SampleMargins:
    """Exact margins of perturbed loops.

    Attributes
    ----------
    delta : numpy.ndarray
        Normalized samples (N, 11).
    margins : tuple of LoopMargins
        One per sample.
    stable : numpy.ndarray
        Boolean (N,): closed loop stable at unit gain.
    worst_grm_db, worst_gm_db, worst_pm_deg : float
        Largest GRM (closest to 0 dB), smallest GM, smallest PM over the *stable*
        samples [dB, dB, deg] (``nan`` if none is stable), with the book's one margin
        definition (all crossings, :mod:`lvlib.control.margins`).
    """

    delta: np.ndarray
    margins: tuple[LoopMargins, ...]
    stable: np.ndarray
    worst_grm_db: float
    worst_gm_db: float
    worst_pm_deg: float

    @property
    def n_unstable(self) -> int:
        """Number of unstable closed loops."""
        return int(np.sum(~self.stable))


def _check_nominal(nominal: object) -> PlantParams:
    if not isinstance(nominal, PlantParams):
        raise TypeError(f"nominal must be a PlantParams, got {type(nominal).__name__}")
    return nominal


def _check_controller(controller: object) -> control.StateSpace:
    if not isinstance(controller, control.StateSpace):
        raise TypeError(f"controller must be a control.StateSpace, got {type(controller).__name__}")
    controller_matrices(controller)  # one output, inputs [r, y] or [y]
    return controller


def sample_margins(nominal: PlantParams, controller: control.StateSpace, n: int = 50,
                   seed: int = 2018, delta: np.ndarray | None = None,
                   ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> SampleMargins:
    """Exact margins of ``n`` seeded uniform samples (or of the given ``delta``), Table 4.2.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF controller (inputs ``[r, y]``), positive convention.
    n : int
        Number of samples (ignored if ``delta`` is given).
    seed : int
        Seed of :func:`~lvlib.control.uncertainty.sample_uniform` (ignored if ``delta`` is given).
    delta : numpy.ndarray, optional
        Normalized samples (N, 11) to use instead.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    SampleMargins
        Margins per sample and the worst of each column.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams``, ``controller`` not a ``StateSpace``, or ``n`` or
        ``seed`` not an integer (``seed=None``, an unseeded draw, is refused).
    ValueError
        Bad samples (shape, box, none) or ``n < 1``.
    """
    _check_nominal(nominal)
    _check_controller(controller)
    d = sample_uniform(check_int(n, "n", lo=1), seed) if delta is None else check_delta(delta)
    if d.shape[0] == 0:
        raise ValueError("delta: at least one sample is needed (the worst of no sample does not exist)")
    ms = []
    for row in d:
        G = pitch_plant(perturbed_params(nominal, row, ranges))
        ms.append(loop_margins(loop_gain(G, controller)))
    st = np.array([m.stable for m in ms], dtype=bool)
    grm = np.array([m.grm_db for m in ms])
    gm = np.array([m.gm_db for m in ms])
    pm = np.array([m.pm_deg for m in ms])

    def worst(x: np.ndarray, fn: Callable[[np.ndarray], float]) -> float:
        x = x[~np.isnan(x)]
        return float(fn(x)) if x.size else float("nan")

    return SampleMargins(d, tuple(ms), st, worst(grm[st], np.max), worst(gm[st], np.min),
                         worst(pm[st], np.min))


@dataclass(frozen=True)
class StabilityMap:
    """Closed-loop stability over many samples.

    Attributes
    ----------
    delta : numpy.ndarray
        Normalized samples (N, 11).
    abscissa : numpy.ndarray
        Largest closed-loop real part [1/s], (N,).
    freq : numpy.ndarray
        ``|Im|`` of the rightmost closed-loop pole [rad/s], (N,).
    """

    delta: np.ndarray
    abscissa: np.ndarray
    freq: np.ndarray

    @property
    def unstable(self) -> np.ndarray:
        """Boolean mask of unstable samples."""
        return self.abscissa >= 0

    @property
    def fraction_unstable(self) -> float:
        """Fraction of unstable closed loops."""
        return float(np.mean(self.unstable)) if self.abscissa.size else 0.0

    def binned_fraction(self, i: int, j: int, bins: int = 10) -> np.ndarray:
        """Fraction unstable on a ``bins x bins`` grid of two normalized parameters.

        Parameters
        ----------
        i, j : int
            Parameter indices (rows, columns), order :data:`~lvlib.control.plant.PARAM_NAMES`.
        bins : int
            Bins per axis over ``[-1, 1]``.

        Returns
        -------
        numpy.ndarray
            (bins, bins); ``nan`` for empty bins.
        """
        edges = np.linspace(-1, 1, bins + 1)
        bi = np.clip(np.digitize(self.delta[:, i], edges) - 1, 0, bins - 1)
        bj = np.clip(np.digitize(self.delta[:, j], edges) - 1, 0, bins - 1)
        tot = np.zeros((bins, bins))
        bad = np.zeros((bins, bins))
        np.add.at(tot, (bi, bj), 1.0)
        np.add.at(bad, (bi, bj), self.unstable.astype(float))
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(tot > 0, bad / tot, np.nan)


def stability_map(nominal: PlantParams, controller: control.StateSpace, n: int = 10_000,
                  seed: int = 4, ranges: cp.UncertaintyRanges = cp.UNCERTAINTY,
                  delta: np.ndarray | None = None) -> StabilityMap:
    """Closed-loop eigenvalues of ``n`` seeded uniform samples (vectorized).

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF (or feedback-only) controller, positive convention.
    n : int
        Number of samples (ignored if ``delta`` is given).
    seed : int
        Seed of :func:`~lvlib.control.uncertainty.sample_uniform`.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    delta : numpy.ndarray, optional
        Normalized samples (N, 11) to use instead.

    Returns
    -------
    StabilityMap
        Spectral abscissa [1/s] and frequency [rad/s] of the rightmost pole per sample.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams``, ``controller`` not a ``StateSpace``, or ``n`` or
        ``seed`` not an integer (``seed=None``, an unseeded draw, is refused).
    ValueError
        Bad samples (shape, box) or ``n < 0``.
    """
    _check_nominal(nominal)
    _check_controller(controller)
    d = sample_uniform(n, seed) if delta is None else check_delta(delta)
    ev = closed_loop_eigvals(nominal, d, controller, ranges)
    k = np.argmax(ev.real, axis=1)
    top = ev[np.arange(ev.shape[0]), k]
    return StabilityMap(d, top.real.copy(), np.abs(top.imag))


@dataclass(frozen=True)
class GridMargins:
    """Vectorized grid margins of many loops (stable ones only; others ``nan``).

    Attributes
    ----------
    grm_db, gm_db, pm_deg : numpy.ndarray
        Per sample [dB, dB, deg], (N,); ``nan`` for unstable samples.
    """

    grm_db: np.ndarray
    gm_db: np.ndarray
    pm_deg: np.ndarray


def grid_margins(nominal: PlantParams, controller: control.StateSpace, delta: np.ndarray,
                 stable: np.ndarray, omega: np.ndarray | None = None, chunk: int = 500,
                 ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> GridMargins:
    """GRM/GM/PM of many *stable* loops ``L = -G K_y`` from one dense grid.

    For a loop stable at unit gain the stable window is ``(k_lo, k_hi)`` with
    ``k_lo`` the largest critical gain below 1 and ``k_hi`` the smallest above, so no
    eigenvalue classification is needed.  Crossings are located by linear
    interpolation on the grid (:func:`lvlib.control.lti.interpolated_crossings`) plus the
    exact ``omega = 0`` point; accuracy is about 0.01 dB / 0.1 deg on this plant.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF (or feedback-only) controller.
    delta : numpy.ndarray
        Normalized samples (N, 11).
    stable : numpy.ndarray
        Boolean (N,): which samples are stable (only those are evaluated).
    omega : numpy.ndarray, optional
        Grid [rad/s]; default 4000 log points on 1e-2..1e3 rad/s.
    chunk : int
        Samples per vectorized block.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    GridMargins
        Margins of the stable samples.

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams`` or ``controller`` not a ``StateSpace``.
    ValueError
        Bad samples, ``stable`` not of shape (N,), ``chunk < 1``, or ``omega`` not strictly
        increasing positive frequencies.
    """
    _check_nominal(nominal)
    _check_controller(controller)
    d = check_delta(delta)
    stable = np.asarray(stable, bool)
    if stable.shape != (d.shape[0],):
        raise ValueError(f"stable must have shape ({d.shape[0]},) like delta, got {stable.shape}")
    chunk = check_int(chunk, "chunk", lo=1)
    w = np.logspace(-2, 3, 4000) if omega is None else check_frequencies(omega, positive=True)
    if w.size < 2 or np.any(np.diff(w) <= 0):
        raise ValueError("omega must be strictly increasing with at least two frequencies")
    km = controller_matrices(controller)
    Dky = np.array([[km.D_y]])
    ky = ss_freqresp(km.A, km.B_y, km.C, Dky, w)[:, 0, 0]
    lamk = np.linalg.eigvals(km.A) if km.A.size else np.zeros(0)
    has_int = bool(lamk.size and np.min(np.abs(lamk)) < 1e-9)
    ky0 = np.nan if has_int else ss_freqresp(km.A, km.B_y, km.C, Dky, np.array([0.0]))[0, 0, 0]
    N = d.shape[0]
    grm = np.full(N, np.nan)
    gm = np.full(N, np.nan)
    pm = np.full(N, np.nan)
    idx_all = np.nonzero(stable)[0]
    for i0 in range(0, idx_all.size, chunk):
        idx = idx_all[i0:i0 + chunk]
        L = -batch_freqresp(nominal, d[idx], w, ranges) * ky[None, :]
        L0 = (-batch_freqresp(nominal, d[idx], np.array([0.0]), ranges)[:, 0] * ky0).real
        L0 = np.where(np.isfinite(L0), L0, 0.0)  # integrator: no crossing at omega = 0
        im, re = L.imag, L.real
        sc, t = interpolated_crossings(im)       # real-axis crossings
        rx = re[:, :-1] + t * (re[:, 1:] - re[:, :-1])
        kx = np.where(sc & (rx < 0), -1.0 / np.where(rx < 0, rx, -1.0), np.nan)
        k0 = np.where(L0 < 0, -1.0 / np.where(L0 < 0, L0, -1.0), np.nan)
        kall = np.concatenate([kx, k0[:, None]], axis=1)
        below = np.where(kall < 1, kall, -np.inf).max(1)
        above = np.where(kall > 1, kall, np.inf).min(1)
        grm[idx] = np.where(below > 0, 20 * np.log10(np.where(below > 0, below, 1.0)), -np.inf)
        gm[idx] = np.where(np.isfinite(above), 20 * np.log10(np.where(np.isfinite(above), above, 1.0)),
                           np.inf)
        lm = np.log(np.abs(L))
        cc, tt = interpolated_crossings(lm)      # unit-circle crossings
        ph = np.angle(L)
        dph = np.angle(L[:, 1:] / L[:, :-1])
        phx = ph[:, :-1] + tt * dph
        pmx = np.abs((np.degrees(phx) + 360.0) % 360.0 - 180.0)
        pm[idx] = np.where(cc, pmx, np.inf).min(1)
    return GridMargins(grm, gm, pm)


def step_responses(nominal: PlantParams, controller: control.StateSpace, delta: np.ndarray,
                   t: np.ndarray, ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> np.ndarray:
    """Unit step responses ``theta_m(t)`` [rad per rad of command] of perturbed closed loops.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    controller : control.StateSpace
        2-DOF controller (inputs ``[r, y]``).
    delta : numpy.ndarray
        Samples (N, 11); pass ``np.zeros((1, 11))`` for the nominal plant.
    t : numpy.ndarray
        Time grid [s], uniformly spaced from 0.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    numpy.ndarray
        (N, len(t)).

    Raises
    ------
    TypeError
        If ``nominal`` is not a ``PlantParams`` or ``controller`` not a ``StateSpace``.
    ValueError
        Bad samples or a time grid that is not uniform, increasing and starting at 0.
    """
    _check_nominal(nominal)
    _check_controller(controller)
    d = check_delta(delta)
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size < 2 or t[0] != 0 or not np.allclose(np.diff(t), t[1] - t[0]) or t[1] <= 0:
        raise ValueError("t must be a uniform increasing time grid starting at 0")
    out = np.empty((d.shape[0], t.size))
    for k, row in enumerate(d):
        cl = closed_loop_2dof(pitch_plant(perturbed_params(nominal, row, ranges)), controller)
        out[k] = control.step_response(cl[0, 0], T=t).outputs
    return out
