"""Stability margins of open-loop-unstable SISO loops (section 4.1.3, Table 4.2).

Convention
----------
``L`` is the loop gain of a *negative* feedback loop: the closed loop is stable iff
all roots of ``1 + L`` are in the open left half plane.  For the Chapter-4 2-DOF
controllers in the positive convention ``u = K_r r + K_y y`` this is
``L = -G K_y`` (:func:`loop_gain`).

Why not :func:`control.stability_margins`
-----------------------------------------
For an open-loop-unstable plant the closed loop is stable only for loop gains in a
window ``k in (k_lo, k_hi)``.  ``control.stability_margins(returnall=True)``
lists every real-axis crossing but does not say which gain interval is stable,
and its default returns the crossing with the smallest ``|gm|``.  Here every gain
interval between consecutive critical gains is classified by the closed-loop
eigenvalues of ``1 + k L``, so

* GRM (gain reduction margin) ``= 20 log10 k_lo`` [dB, negative],
* GM (gain margin) ``= 20 log10 k_hi`` [dB, positive],
* PM (phase margin) = smallest ``|180 deg + arg L|`` over all unit-circle crossings.

The one definition used in the book
-----------------------------------
All crossings, every frequency: ``k_lo`` and ``k_hi`` are the critical gains that bound the stable
window containing unit gain, wherever their real-axis crossing lies (rigid-body or bending-mode
frequencies), and PM is the minimum over every gain crossover, rigid-body or bending.  No frequency
band is singled out.  Worst cases over samples (Table 4.2) are taken over the samples whose closed
loop is stable; the unstable ones are counted, not given margins.

Crossings come from a dense Nyquist evaluation (log grid plus points packed around
every lightly damped pole of ``L``), refined with Brent's method
(:func:`lvlib.control.lti.find_crossings`).

If the closed loop at ``k = 1`` is unstable, :func:`loop_margins` still reports the stable gain
window nearest to ``k = 1`` (then GM < 0 dB or GRM > 0 dB: the gain must change by that much to
restore stability), with ``stable`` False; these are not margins of a stable loop and enter no
worst case.
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from lvlib.control.checks import check_lti
from lvlib.control.lti import controller_matrices, find_crossings, ss_freqresp
from lvlib.util.checks import check_frequencies, check_matrix

__all__ = ["LoopMargins", "loop_margins", "loop_gain", "CrossCheck", "cross_check", "DiskMargin",
           "disk_margin", "nyquist_grid", "gain_sweep_poles"]


@dataclass(frozen=True)
class LoopMargins:
    """Margins of one loop.

    Attributes
    ----------
    stable : bool
        Closed loop ``1/(1 + L)`` stable at unit gain.
    grm_db, grm_freq : float
        Gain reduction margin [dB] (``-inf`` if any gain reduction keeps it stable)
        and the frequency of the corresponding real-axis crossing [rad/s].
    gm_db, gm_freq : float
        Gain margin [dB] (``+inf`` if no upper limit) and its crossing frequency [rad/s].
    pm_deg, pm_freq : float
        Smallest phase margin over all gain crossovers [deg] (``inf`` if ``|L| != 1``
        everywhere) and its crossover frequency [rad/s].
    critical_gains : tuple of float
        Sorted gains ``k > 0`` at which a closed-loop pole crosses the imaginary axis.
    critical_freqs : tuple of float
        Frequency of each critical gain's real-axis crossing [rad/s] (0 or ``inf`` possible).
    interval_stable : tuple of bool
        Stability of the ``len(critical_gains) + 1`` gain intervals.
    crossover_freqs : tuple of float
        All gain-crossover frequencies [rad/s].
    crossover_pm_deg : tuple of float
        Signed phase margin at each gain crossover [deg].

    Notes
    -----
    The margins are read off the Nyquist plot of ``L`` at unit gain whatever ``stable`` says.  When
    ``stable`` is False there is no margin to instability: ``grm_db``, ``gm_db`` and ``pm_deg`` are then
    the gain and phase changes that move the nearest crossing onto -1 (where a closed-loop pole crosses
    the imaginary axis), not robustness margins; a table of margins reads them together with
    ``stable``.
    """

    stable: bool
    grm_db: float
    grm_freq: float
    gm_db: float
    gm_freq: float
    pm_deg: float
    pm_freq: float
    critical_gains: tuple[float, ...]
    critical_freqs: tuple[float, ...]
    interval_stable: tuple[bool, ...]
    crossover_freqs: tuple[float, ...]
    crossover_pm_deg: tuple[float, ...]


def loop_gain(plant: control.LTI, controller: control.LTI) -> control.StateSpace:
    """Loop gain ``L = -G K_y`` of a 2-DOF controller in the positive convention (eq. 4.25).

    Parameters
    ----------
    plant : control.LTI
        SISO plant ``G`` (input ``delta_c`` [rad], output ``theta_m`` [rad]).
    controller : control.LTI
        Inputs ``[r, y]`` or ``[y]``, output ``u``; ``u = K_r r + K_y y``.

    Returns
    -------
    control.StateSpace
        ``L`` of the negative-feedback loop, for :func:`loop_margins`.

    Raises
    ------
    TypeError
        If ``plant`` or ``controller`` is not an LTI system.
    ValueError
        If ``plant`` is not SISO or the controller does not have one output and one or two inputs.
    """
    check_lti(plant, "plant", siso=True)
    km = controller_matrices(controller)
    Ky = control.ss(km.A, km.B_y, km.C, [[km.D_y]])
    return -(control.ss(plant) * Ky)


def nyquist_grid(A: np.ndarray, w_min: float = 1e-3, w_max: float = 1e4, n: int = 4000,
                 n_pole: int = 61) -> np.ndarray:
    """Frequency grid [rad/s]: log-spaced plus points packed around lightly damped poles.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix of the loop (its poles set the packed points).
    w_min, w_max : float
        Grid range [rad/s].
    n : int
        Number of log-spaced points.
    n_pole : int
        Points per lightly damped pole ``p`` (``|Re p| < 0.5 |Im p|``), spread over
        ``|Im p| +- 8 max(|Re p|, 1e-6 |Im p|)``.

    Returns
    -------
    numpy.ndarray
        Sorted unique frequencies in ``[w_min, w_max]``.

    Raises
    ------
    ValueError
        If ``0 < w_min < w_max < inf``, ``n >= 2`` or ``n_pole >= 1`` fails, or ``A`` is not a
        finite square matrix.
    """
    if not (0 < w_min < w_max < np.inf) or n < 2:
        raise ValueError(f"need 0 < w_min < w_max < inf and n >= 2, got w_min={w_min}, w_max={w_max}, n={n}")
    if n_pole < 1:
        raise ValueError(f"n_pole must be >= 1, got {n_pole}")
    A = check_matrix(A, "A", square=True) if np.size(A) else np.zeros((0, 0))
    parts = [np.logspace(np.log10(w_min), np.log10(w_max), n)]
    lam = np.linalg.eigvals(A) if np.size(A) else np.zeros(0)
    for p in lam:
        wp, sig = abs(p.imag), abs(p.real)
        if wp > w_min and sig < 0.5 * wp:
            width = max(sig, 1e-6 * wp)
            parts.append(wp + width * np.linspace(-8.0, 8.0, n_pole))
    w = np.concatenate(parts)
    return np.unique(w[(w >= w_min) & (w <= w_max)])


def _siso_loop(L: control.LTI) -> control.StateSpace:
    if not isinstance(L, control.LTI):
        raise TypeError(f"L must be a python-control LTI system, got {type(L).__name__}")
    L = control.ss(L)
    if L.ninputs != 1 or L.noutputs != 1:
        raise ValueError(f"L must be a SISO loop gain, got {L.noutputs}x{L.ninputs}")
    if not all(np.all(np.isfinite(np.asarray(M, dtype=float))) for M in (L.A, L.B, L.C, L.D)):
        raise ValueError("L has non-finite state-space entries")
    return L


def _imaginary_axis_poles(A: np.ndarray) -> np.ndarray:
    """Poles ``j w``, ``w > 0``, of a loop (relative tolerance 1e-10): no margin is defined there."""
    lam = np.linalg.eigvals(A) if A.size else np.zeros(0)
    on = (np.abs(lam.real) <= 1e-10 * np.maximum(1.0, np.abs(lam))) & (np.abs(lam.imag) > 1e-9)
    return lam[on]


def _wrap_deg(x: np.ndarray) -> np.ndarray:
    return (np.asarray(x) + 180.0) % 360.0 - 180.0


def loop_margins(L: control.LTI, omega: np.ndarray | None = None) -> LoopMargins:
    """GRM, GM, PM of a SISO negative-feedback loop, valid for open-loop-unstable ``L``.

    Parameters
    ----------
    L : control.LTI
        SISO loop gain of the negative-feedback loop (state space or anything
        :func:`control.ss` accepts), e.g. :func:`loop_gain`.
    omega : numpy.ndarray, optional
        Frequency grid [rad/s]; default :func:`nyquist_grid`.

    Returns
    -------
    LoopMargins
        GRM, GM [dB] and PM [deg] of the stable gain window nearest to unit gain, and every
        critical gain and crossover.

    Raises
    ------
    TypeError
        If ``L`` is not a python-control LTI system.
    ValueError
        If ``L`` is not SISO, has non-finite entries or a pole on the imaginary axis other than
        at 0, or ``omega`` holds a frequency that is not finite and positive.
    """
    L = _siso_loop(L)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (L.A, L.B, L.C, L.D))
    n = A.shape[0]
    d = float(D[0, 0]) if D.size else 0.0
    lam = np.linalg.eigvals(A) if n else np.zeros(0)
    jw = _imaginary_axis_poles(A)
    if jw.size:
        raise ValueError(f"L has a pole on the imaginary axis at {jw[0]:.6g}: the Nyquist plot passes "
                         "through infinity and no margin is defined")
    if omega is None:
        w = nyquist_grid(A)
    else:
        w = np.unique(check_frequencies(omega, positive=True))
        if w.size < 2:
            raise ValueError("omega must hold at least two distinct frequencies")

    def Lf(x: np.ndarray) -> np.ndarray:
        return ss_freqresp(A, B, C, D, np.atleast_1d(x))[:, 0, 0]

    g = Lf(w)
    crit: list[tuple[float, float]] = []  # (k, omega)
    # omega = 0: real root crossing at s = 0 (if L(0) finite)
    if n == 0 or np.min(np.abs(lam)) > 1e-9:
        g0 = float(np.real(Lf(np.array([0.0]))[0]))
        if g0 < 0:
            crit.append((-1.0 / g0, 0.0))
    if d < 0:  # omega -> infinity
        crit.append((-1.0 / d, np.inf))
    im = g.imag
    for wc in find_crossings(lambda x: float(Lf(np.array([x]))[0].imag), w, im):
        re = float(Lf(np.array([wc]))[0].real)
        if re < 0:
            crit.append((-1.0 / re, wc))
    for i in np.nonzero(im == 0)[0]:
        if g[i].real < 0:
            crit.append((-1.0 / g[i].real, w[i]))
    crit.sort()
    # merge duplicates
    merged: list[tuple[float, float]] = []
    for k, wc in crit:
        if merged and abs(np.log(k / merged[-1][0])) < 1e-9:
            continue
        merged.append((k, wc))
    ks = np.array([k for k, _ in merged])
    wks = np.array([wc for _, wc in merged])

    def is_stable(k: float) -> bool:
        den = 1.0 + k * d
        if abs(den) < 1e-14:
            return False
        Acl = A - (k / den) * (B @ C)
        return bool(n == 0 or np.max(np.linalg.eigvals(Acl).real) < 0)

    edges = np.concatenate([[0.0], ks, [np.inf]])
    tests = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        if lo == 0.0:
            tests.append(hi / 2.0 if np.isfinite(hi) else 1.0)
        elif not np.isfinite(hi):
            tests.append(2.0 * lo)
        else:
            tests.append(np.sqrt(lo * hi))
    stab = [is_stable(k) for k in tests]
    j1 = int(np.searchsorted(edges, 1.0, side="right") - 1)
    j1 = min(max(j1, 0), len(stab) - 1)
    stable_now = stab[j1] and is_stable(1.0)
    # stable window nearest to k = 1 (in log gain)
    cand = [j for j, s in enumerate(stab) if s]
    grm = gm = np.nan
    grm_f = gm_f = np.nan
    if cand:
        def dist(j: int) -> float:
            lo, hi = edges[j], edges[j + 1]
            if lo < 1.0 < hi:
                return 0.0
            return min(abs(np.log(lo)) if lo > 0 else np.inf, abs(np.log(hi)) if np.isfinite(hi) else np.inf)
        j = j1 if stab[j1] else min(cand, key=dist)
        lo, hi = edges[j], edges[j + 1]
        grm = 20 * np.log10(lo) if lo > 0 else -np.inf
        grm_f = float(wks[j - 1]) if lo > 0 else np.nan
        gm = 20 * np.log10(hi) if np.isfinite(hi) else np.inf
        gm_f = float(wks[j]) if np.isfinite(hi) else np.nan
    # phase margin: all unit-circle crossings
    lm = np.log(np.abs(g))
    wcs, pms = [], []
    for wc in find_crossings(lambda x: float(np.log(np.abs(Lf(np.array([x]))[0]))), w, lm):
        wcs.append(float(wc))
        pms.append(float(_wrap_deg(np.degrees(np.angle(Lf(np.array([wc]))[0])) + 180.0)))
    if pms:
        jm = int(np.argmin(np.abs(pms)))
        pm, pm_f = abs(pms[jm]), wcs[jm]
    else:
        pm, pm_f = np.inf, np.nan
    return LoopMargins(stable=bool(stable_now), grm_db=float(grm), grm_freq=float(grm_f),
                       gm_db=float(gm), gm_freq=float(gm_f), pm_deg=float(pm),
                       pm_freq=float(pm_f), critical_gains=tuple(float(k) for k in ks),
                       critical_freqs=tuple(float(x) for x in wks),
                       interval_stable=tuple(bool(s) for s in stab),
                       crossover_freqs=tuple(float(x) for x in wcs),
                       crossover_pm_deg=tuple(float(x) for x in pms))


@dataclass(frozen=True)
class CrossCheck:
    """Comparison of :func:`loop_margins` with ``control.stability_margins``.

    Attributes
    ----------
    max_gain_mismatch_db : float
        Largest distance [dB] from each of our critical gains to the nearest gain
        listed by ``control.stability_margins(returnall=True)``.
    max_pm_mismatch_deg : float
        Same for the phase margins at our crossovers.
    control_default_gm_db, control_default_pm_deg : float
        What ``control.stability_margins`` returns without ``returnall``.
    """

    max_gain_mismatch_db: float
    max_pm_mismatch_deg: float
    control_default_gm_db: float
    control_default_pm_deg: float


def cross_check(L: control.LTI, m: LoopMargins | None = None) -> CrossCheck:
    """Cross-check the crossings of :func:`loop_margins` against ``control.stability_margins``.

    Parameters
    ----------
    L : control.LTI
        SISO loop gain (negative feedback).
    m : LoopMargins, optional
        Margins of ``L`` already computed by :func:`loop_margins`.

    Returns
    -------
    CrossCheck
        Largest mismatches [dB, deg] and python-control's default answer; a crossing found here that
        python-control does not report counts as an infinite mismatch (stable loop or not).

    Raises
    ------
    TypeError
        If ``L`` is not an LTI system or ``m`` not a :class:`LoopMargins`.
    ValueError
        As :func:`loop_margins`.
    """
    L = _siso_loop(L)
    if m is not None and not isinstance(m, LoopMargins):
        raise TypeError(f"m must be a LoopMargins (from loop_margins) or None, got {type(m).__name__}")
    m = loop_margins(L) if m is None else m
    # python-control finds the crossings as polynomial roots and evaluates the polynomials there: at the
    # spurious far-off roots of these 17-20th order loops Horner's scheme overflows, on some BLAS kernels
    # only (the roots come from an eigenvalue problem); those roots are no crossings and do not reach the
    # answer, so the warning is not shown
    with np.errstate(over="ignore", invalid="ignore"):
        gm_all, pm_all, *_ = control.stability_margins(L, returnall=True)
        gm0, pm0, *_ = control.stability_margins(L)
    gm_all = np.atleast_1d(np.asarray(gm_all, dtype=float))
    pm_all = np.atleast_1d(np.asarray(pm_all, dtype=float))
    # a crossing of loop_margins that python-control does not report has no counterpart: an infinite mismatch
    gm_pos = gm_all[np.isfinite(gm_all) & (gm_all > 0)]
    pm_fin = pm_all[np.isfinite(pm_all)]
    gmis = 0.0
    for k, wk in zip(m.critical_gains, m.critical_freqs):
        if 0 < wk < np.inf:
            gmis = max(gmis, float(np.min(np.abs(20 * np.log10(gm_pos) - 20 * np.log10(k))))
                       if gm_pos.size else np.inf)
    pmis = 0.0
    for p in m.crossover_pm_deg:
        pmis = max(pmis, float(np.min(np.abs(np.abs(_wrap_deg(pm_fin)) - abs(p)))) if pm_fin.size else np.inf)
    return CrossCheck(max_gain_mismatch_db=gmis, max_pm_mismatch_deg=pmis,
                      control_default_gm_db=float(20 * np.log10(gm0)) if gm0 > 0 else np.nan,
                      control_default_pm_deg=float(pm0))


@dataclass(frozen=True)
class DiskMargin:
    """Symmetric disk margin (skew 0) of a loop, see :func:`control.disk_margins`.

    Attributes
    ----------
    alpha : float
        Disk margin [-] (minimum over frequency).
    freq : float
        Frequency of the minimum [rad/s].
    gm_db : float
        Disk-based gain margin [dB] (increase; the decrease is ``-gm_db`` in log
        symmetric sense for skew 0, i.e. gains in ``[(1-a/2)/(1+a/2), (1+a/2)/(1-a/2)]``).
    pm_deg : float
        Disk-based phase margin [deg].
    """

    alpha: float
    freq: float
    gm_db: float
    pm_deg: float


def disk_margin(L: control.LTI, omega: np.ndarray | None = None) -> DiskMargin:
    """Symmetric disk margin of the negative-feedback loop ``L`` (``skew = 0``).

    Only meaningful if the closed loop is stable: ``alpha = 1 / max_w |S - 1/2|`` with
    ``S = 1/(1 + L)``, evaluated by :func:`control.disk_margins` on a grid.

    Parameters
    ----------
    L : control.LTI
        SISO loop gain (negative feedback).
    omega : numpy.ndarray, optional
        Frequency grid [rad/s]; default :func:`nyquist_grid`.

    Returns
    -------
    DiskMargin
        Smallest disk margin over the grid and the disk-based GM [dB] and PM [deg].

    Raises
    ------
    TypeError
        If ``L`` is not an LTI system.
    ValueError
        If ``L`` is not SISO, the closed loop is unstable, or a frequency is not finite and >= 0.
    """
    L = _siso_loop(L)
    w = nyquist_grid(np.asarray(L.A)) if omega is None else check_frequencies(omega)
    Acl = np.asarray(control.feedback(L, 1, sign=-1).A, dtype=float)
    if Acl.size and np.max(np.linalg.eigvals(Acl).real) >= 0:
        raise ValueError("L: the closed loop 1/(1 + L) is unstable, so no disk margin is defined")
    dm, dgm, dpm = control.disk_margins(L, w, skew=0.0, returnall=True)
    dm = np.asarray(dm, dtype=float).ravel()
    j = int(np.argmin(dm))
    dgm = np.asarray(dgm, dtype=float).ravel()
    dpm = np.asarray(dpm, dtype=float).ravel()
    return DiskMargin(alpha=float(dm[j]), freq=float(w[j]), gm_db=float(dgm[j]),
                      pm_deg=float(dpm[j]))


def gain_sweep_poles(L: control.LTI, gains: np.ndarray) -> np.ndarray:
    """Root locus: closed-loop poles of ``1 + k L = 0`` for each gain ``k``.

    Parameters
    ----------
    L : control.LTI
        SISO loop gain (negative feedback).
    gains : numpy.ndarray
        Loop gains ``k`` [-], shape (K,).

    Returns
    -------
    numpy.ndarray
        Shape ``(len(gains), n)`` complex [1/s].

    Raises
    ------
    TypeError
        If ``L`` is not an LTI system.
    ValueError
        If ``L`` is not SISO or a gain is not finite.
    """
    L = _siso_loop(L)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (L.A, L.B, L.C, L.D))
    d = float(D[0, 0]) if D.size else 0.0
    k = np.asarray(gains, float).ravel()
    if not np.all(np.isfinite(k)):
        raise ValueError("gains must be finite")
    Acl = A[None] - (k / (1.0 + k * d))[:, None, None] * (B @ C)[None]
    return np.linalg.eigvals(Acl)
