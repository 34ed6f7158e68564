"""Checks of a gain schedule along the flight (section 4.4): frozen-time margins, sampled robustness,
the plant's interpolation error, a linear time-varying simulation and the smoothness of K(t).

* :func:`frozen_margins`: the nominal loop of the plant frozen at each time with the controller at
  that time (:func:`lvlib.control.margins.loop_margins`); a fixed controller (one ``StateSpace``)
  gives the "single controller" comparison.
* :func:`sampled_stability`: Table 4.1 samples around the plant at given times (10^3 or more),
  closed-loop eigenvalues (:func:`lvlib.control.uncertainty.closed_loop_eigvals`).
* :func:`plant_interpolation_error`: how far the plant interpolated linearly between vertex times is
  from the plant itself (``mu(t)`` is not affine in ``t``), against the +-10 % of section 4.1.1.
* :func:`simulate_ltv`: ``x' = A_cl(t) x + B_cl(t) [r; d]`` with the plant and ``K(t)`` at every
  instant, classical RK4 with a fixed step.
* :func:`smoothness`: ``sigma_max`` of ``K(t)`` over frequency (Fig. 4.26) and its largest change
  between neighbouring flight times.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.checks import check_lti
from lvlib.control.lti import abcd
from lvlib.control.margins import LoopMargins, loop_gain, loop_margins
from lvlib.control.plant import P_K, P_MU_ALPHA, P_MU_C
from lvlib.control.uncertainty import closed_loop_eigvals, sample_uniform
from lvlib.scheduling.plant import ScheduledPlant, check_times
from lvlib.scheduling.polytopic import PolytopicController
from lvlib.scheduling.vertices import check_plant
from lvlib.util.checks import check_frequencies, check_int, check_real, check_seed

__all__ = ["FrozenMargins", "frozen_margins", "SampledStability", "sampled_stability", "InterpolationError",
           "plant_interpolation_error", "LTVResult", "simulate_ltv", "Smoothness", "smoothness",
           "controller_at", "check_controller"]

Controller = PolytopicController | control.StateSpace


def _check_record(obj: object, arrays: tuple[str, ...], lead: str = "t") -> None:
    """Validate a result record: the named fields are arrays of the length of ``lead``."""
    n = np.shape(getattr(obj, lead))[0] if np.ndim(getattr(obj, lead)) else -1
    for name in arrays:
        a = np.asarray(getattr(obj, name))
        if a.ndim < 1 or a.shape[0] != n:
            raise ValueError(f"{type(obj).__name__}: {name} must have {n} entries along its first axis (one per "
                             f"{lead}), got shape {a.shape}")


def check_controller(controller: object) -> Controller:
    """Return ``controller`` if it is a :class:`PolytopicController` or a 1x2 ``StateSpace``.

    Parameters
    ----------
    controller : object
        Candidate: a schedule, or one fixed controller with inputs ``[r, y]``.

    Returns
    -------
    PolytopicController or control.StateSpace
        ``controller`` itself.

    Raises
    ------
    TypeError
        If it is neither.
    ValueError
        A ``StateSpace`` that is not 1x2.
    """
    if isinstance(controller, PolytopicController):
        return controller
    if isinstance(controller, control.StateSpace):
        if controller.ninputs != 2 or controller.noutputs != 1:
            raise ValueError(f"controller must be 1x2 (inputs r, y), got {controller.noutputs}x{controller.ninputs}")
        return controller
    raise TypeError(f"controller must be a PolytopicController or a control.StateSpace, got "
                    f"{type(controller).__name__}")


def controller_at(controller: Controller, t: float) -> control.StateSpace:
    """The controller at one flight time (a fixed ``StateSpace`` is returned as is).

    Parameters
    ----------
    controller : PolytopicController or control.StateSpace
        Schedule or fixed controller.
    t : float
        Flight time [s], finite.  Outside the vertex times a schedule holds its nearest vertex
        (eq. 4.38 with clamped coordinates, :meth:`PolytopicController.weights`): the schedule of
        Chapter 4c holds its 120 s vertex to burnout at 125 s.  It has no end of validity of its own:
        a time after the flight (``t = 500``) returns the last vertex controller.

    Returns
    -------
    control.StateSpace
        Inputs ``[r, y]``, output ``u``.

    Raises
    ------
    TypeError
        If ``controller`` has the wrong type or ``t`` is not a real number.
    ValueError
        If ``t`` is not finite.
    """
    t = check_real(t, "t")
    c = check_controller(controller)
    return c.at(t) if isinstance(c, PolytopicController) else c


@dataclass(frozen=True)
class FrozenMargins:
    """Nominal margins at frozen flight times.

    Attributes
    ----------
    t : numpy.ndarray
        Times [s], shape (N,).
    stable : numpy.ndarray
        Closed loop stable at unit gain, bool (N,).
    grm_db, gm_db, pm_deg : numpy.ndarray
        GRM, GM [dB] and PM [deg] (:mod:`lvlib.control.margins`; for an unstable loop the stable
        window nearest to unit gain), shape (N,).
    pm_freq : numpy.ndarray
        Frequency of the smallest phase margin [rad/s].
    margins : tuple of LoopMargins
        Everything, per time.
    """

    t: np.ndarray
    stable: np.ndarray
    grm_db: np.ndarray
    gm_db: np.ndarray
    pm_deg: np.ndarray
    pm_freq: np.ndarray
    margins: tuple[LoopMargins, ...]

    def __post_init__(self) -> None:
        _check_record(self, ("stable", "grm_db", "gm_db", "pm_deg", "pm_freq", "margins"))

    def meets(self, spec: cp.Specification = cp.SPEC) -> np.ndarray:
        """Where the loop is stable and meets the specification of section 4.1.3.

        Parameters
        ----------
        spec : lvlib.control.params.Specification
            GRM and PM bounds.

        Returns
        -------
        numpy.ndarray
            Bool (N,).
        """
        return self.stable & (self.grm_db <= spec.grm_max_db) & (self.pm_deg >= spec.pm_min_deg)


def frozen_margins(plant: ScheduledPlant, controller: Controller, times: Sequence[float]) -> FrozenMargins:
    """Margins of the nominal loop ``L = -G(t) K_y(t)`` at each time (plant and controller frozen).

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight (no floor on ``mu_alpha``: the true plant).
    controller : PolytopicController or control.StateSpace
        The schedule, or one fixed controller.
    times : sequence of float
        Flight times [s].

    Returns
    -------
    FrozenMargins
        Per time.

    Raises
    ------
    TypeError
        Wrong argument types.
    ValueError
        Times outside the flight.
    """
    check_plant(plant)
    check_controller(controller)
    tt = check_times(times, *plant.t_range, name="times")
    ms = [loop_margins(loop_gain(plant.system(float(t)), controller_at(controller, float(t)))) for t in tt]
    return FrozenMargins(tt, np.array([m.stable for m in ms], bool), np.array([m.grm_db for m in ms]),
                         np.array([m.gm_db for m in ms]), np.array([m.pm_deg for m in ms]),
                         np.array([m.pm_freq for m in ms]), tuple(ms))


@dataclass(frozen=True)
class SampledStability:
    """Closed-loop stability of Table 4.1 samples at flight times.

    Attributes
    ----------
    t : numpy.ndarray
        Times [s], shape (N,).
    n_samples : int
        Samples per time.
    n_unstable : numpy.ndarray
        Unstable samples per time, int (N,).
    worst_abscissa : numpy.ndarray
        Largest closed-loop real part over the samples per time [1/s].
    worst_freq : numpy.ndarray
        ``|Im|`` of that pole [rad/s].
    """

    t: np.ndarray
    n_samples: int
    n_unstable: np.ndarray
    worst_abscissa: np.ndarray
    worst_freq: np.ndarray

    def __post_init__(self) -> None:
        _check_record(self, ("n_unstable", "worst_abscissa", "worst_freq"))

    @property
    def total_unstable(self) -> int:
        """Unstable samples over all times."""
        return int(np.sum(self.n_unstable))


def sampled_stability(plant: ScheduledPlant, controller: Controller, times: Sequence[float], n: int = 1000,
                      seed: int = 44, ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> SampledStability:
    """Uniform Table 4.1 samples around the plant at each time, closed with the controller at that time.

    The same ``n`` normalized samples (one seeded draw) are used at every time.

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight (``mu_alpha > 0`` at the times).
    controller : PolytopicController or control.StateSpace
        Schedule or fixed controller.
    times : sequence of float
        Flight times [s].
    n : int
        Samples per time, >= 1.
    seed : int
        Seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths (Table 4.1, +-10 % on mu_alpha and mu_c).

    Returns
    -------
    SampledStability
        Counts and the worst pole per time.

    Raises
    ------
    TypeError
        Wrong argument types (``seed=None`` refused).
    ValueError
        Times outside the flight, ``n < 1``, or ``mu_alpha <= 0`` at a time.
    """
    check_plant(plant)
    check_controller(controller)
    tt = check_times(times, *plant.t_range, name="times")
    n = check_int(n, "n", lo=1)
    delta = sample_uniform(n, check_seed(seed))
    cnt, ab, fr = [], [], []
    for t in tt:
        ev = closed_loop_eigvals(plant.params(float(t)), delta, controller_at(controller, float(t)), ranges)
        k = np.argmax(ev.real, axis=1)
        top = ev[np.arange(n), k]
        j = int(np.argmax(top.real))
        cnt.append(int(np.sum(top.real >= 0)))
        ab.append(float(top.real[j]))
        fr.append(float(abs(top.imag[j])))
    return SampledStability(tt, n, np.array(cnt), np.array(ab), np.array(fr))


@dataclass(frozen=True)
class InterpolationError:
    """The plant interpolated linearly between vertex times against the plant itself.

    Attributes
    ----------
    t : numpy.ndarray
        Evaluation times [s].
    mu_alpha_rel, mu_c_rel, k1_rel : numpy.ndarray
        ``|p_interp - p| / |p|`` at each time for mu_alpha, mu_c and K_1 [-] (``nan`` where
        ``p = 0``).
    """

    t: np.ndarray
    mu_alpha_rel: np.ndarray
    mu_c_rel: np.ndarray
    k1_rel: np.ndarray

    def __post_init__(self) -> None:
        _check_record(self, ("mu_alpha_rel", "mu_c_rel", "k1_rel"))


def plant_interpolation_error(plant: ScheduledPlant, vertex_times: Sequence[float],
                              times: Sequence[float]) -> InterpolationError:
    """Relative error of the polytopic plant (vertex plants interpolated linearly in time).

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight.
    vertex_times : sequence of float
        Vertex times [s], strictly increasing.
    times : sequence of float
        Where to compare [s].

    Returns
    -------
    InterpolationError
        Relative errors per time.

    Raises
    ------
    TypeError
        If ``plant`` is not a ``ScheduledPlant``.
    ValueError
        Times outside the flight or vertex times not increasing.
    """
    check_plant(plant)
    tv = check_times(vertex_times, *plant.t_range, name="vertex_times")
    if tv.size < 2 or np.any(np.diff(tv) <= 0):
        raise ValueError("vertex_times must hold at least two strictly increasing times")
    tt = check_times(times, *plant.t_range, name="times")
    true, vert = plant.values(tt), plant.values(tv)

    def rel(j: int) -> np.ndarray:
        p = np.interp(tt, tv, vert[:, j])
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(true[:, j] != 0, np.abs(p - true[:, j]) / np.abs(true[:, j]), np.nan)

    return InterpolationError(tt, rel(P_MU_ALPHA), rel(P_MU_C), rel(P_K[0]))


@dataclass(frozen=True)
class LTVResult:
    """A linear time-varying closed-loop simulation.

    Attributes
    ----------
    t : numpy.ndarray
        Output times [s], shape (N,).
    r, d : numpy.ndarray
        Reference and output disturbance [rad].
    y : numpy.ndarray
        Measured pitch ``theta_m`` [rad].
    u : numpy.ndarray
        TVC command ``delta_c`` [rad].
    y_ref : numpy.ndarray
        Model-reference response ``M r`` [rad] (``nan`` without a model reference).
    state_norm : numpy.ndarray
        Euclidean norm of the closed-loop state.
    dt : float
        Integration step [s].
    """

    t: np.ndarray
    r: np.ndarray
    d: np.ndarray
    y: np.ndarray
    u: np.ndarray
    y_ref: np.ndarray
    state_norm: np.ndarray
    dt: float

    def __post_init__(self) -> None:
        _check_record(self, ("r", "d", "y", "u", "y_ref", "state_norm"))

    @property
    def diverged(self) -> bool:
        """Whether the state became non-finite or grew beyond 1e6 times its largest input."""
        scale = max(float(np.max(np.abs(self.r))), float(np.max(np.abs(self.d))), 1e-12)
        return bool(not np.all(np.isfinite(self.state_norm)) or np.max(self.state_norm) > 1e6 * scale)


def _closed_loop_batch(Ap, Bp, Cp, Ak, Bk, Ck, Dk):
    """Stacked closed loop of ``y = C x + d``, ``u = C_k x_k + D_r r + D_y y`` (plant D = 0)."""
    N, n = Ap.shape[0], Ap.shape[1]
    nk = Ak.shape[1]
    Dr, Dy = Dk[:, 0, 0], Dk[:, 0, 1]
    Br, By = Bk[:, :, 0:1], Bk[:, :, 1:2]
    A = np.zeros((N, n + nk, n + nk))
    A[:, :n, :n] = Ap + Dy[:, None, None] * (Bp @ Cp[None])
    A[:, :n, n:] = Bp @ Ck
    A[:, n:, :n] = By @ Cp[None]
    A[:, n:, n:] = Ak
    B = np.zeros((N, n + nk, 2))
    B[:, :n, 0] = Bp[:, :, 0] * Dr[:, None]
    B[:, :n, 1] = Bp[:, :, 0] * Dy[:, None]
    B[:, n:, 0] = Br[:, :, 0]
    B[:, n:, 1] = By[:, :, 0]
    Cu = np.concatenate([Dy[:, None, None] * Cp[None], Ck], axis=2)[:, 0, :]
    return A, B, Cu, Dr, Dy


def simulate_ltv(plant: ScheduledPlant, controller: Controller, reference: Callable[[np.ndarray], np.ndarray],
                 disturbance: Callable[[np.ndarray], np.ndarray] | None = None, t_start: float | None = None,
                 t_end: float | None = None, dt: float = 1e-3, model_reference: control.LTI | None = None,
                 chunk_s: float = 1.0) -> LTVResult:
    """Closed loop with the plant and the controller at every instant (linear time-varying), RK4.

    ``x = [x_plant (10), x_K (n)]``, zero initial state, ``x' = A_cl(t) x + B_cl(t) [r(t); d(t)]``
    (plant eq. 4.8 at ``t``, controller eq. 4.38 at ``t``, ``y = theta_m + d``); matrices are
    evaluated at every Runge-Kutta stage time.

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight.
    controller : PolytopicController or control.StateSpace
        Schedule or fixed controller.
    reference : callable
        ``r(t)`` [rad], vectorized over an array of times.
    disturbance : callable, optional
        Output disturbance ``d(t)`` [rad], vectorized; default zero.
    t_start, t_end : float, optional
        Simulated interval [s]; default the whole flight.
    dt : float
        RK4 step [s], > 0 (1 ms resolves the fastest closed-loop poles, |lambda| ~ 250 1/s).
    model_reference : control.LTI, optional
        SISO model reference M(s) simulated alongside (``y_ref = M r``).
    chunk_s : float
        Length of the blocks over which the matrices are precomputed [s].

    Returns
    -------
    LTVResult
        Time histories at every step.

    Raises
    ------
    TypeError
        Wrong argument types or non-callable signals.
    ValueError
        Bad interval or step, or signals of the wrong shape.
    """
    check_plant(plant)
    ctrl = check_controller(controller)
    if not callable(reference) or (disturbance is not None and not callable(disturbance)):
        raise TypeError("reference and disturbance must be callables of an array of times")
    lo, hi = plant.t_range
    t0 = lo if t_start is None else float(check_times(t_start, lo, hi, "t_start")[0])
    t1 = hi if t_end is None else float(check_times(t_end, lo, hi, "t_end")[0])
    if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0) or t1 - t0 < dt:
        raise ValueError(f"need dt > 0 and t_end - t_start >= dt, got dt={dt!r}, [{t0}, {t1}]")
    if not (isinstance(chunk_s, (int, float)) and np.isfinite(chunk_s) and chunk_s >= dt):
        raise ValueError(f"chunk_s must be >= dt, got {chunk_s!r}")
    if model_reference is not None:
        check_lti(model_reference, "model_reference", siso=True)
        Am, Bm, Cm, Dm = abcd(model_reference)
    else:
        Am, Bm, Cm, Dm = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.zeros((1, 1))
    nsteps = int(round((t1 - t0) / dt))
    tg = t0 + dt * np.arange(nsteps + 1)
    tg[-1] = min(tg[-1], hi)
    dfun = (lambda t: np.zeros_like(t)) if disturbance is None else disturbance
    r_all = np.asarray(reference(tg), dtype=float)
    d_all = np.asarray(dfun(tg), dtype=float)
    if r_all.shape != tg.shape or d_all.shape != tg.shape:
        raise ValueError("reference and disturbance must return one value per time")
    fixed = None if isinstance(ctrl, PolytopicController) else tuple(M[None] for M in abcd(ctrl))
    nk = (ctrl.n_states if fixed is None else fixed[0].shape[1])
    n = 10 + nk
    nm = Am.shape[0]
    x = np.zeros(n)
    xm = np.zeros(nm)
    Y, U, YR, NRM = (np.empty(nsteps + 1) for _ in range(4))
    per = max(int(round(chunk_s / dt)), 1)

    def block(k0: int, k1: int):
        """Closed-loop matrices at the step and half-step times of steps k0..k1."""
        th = np.minimum(t0 + 0.5 * dt * np.arange(2 * k0, 2 * k1 + 1), hi)
        Ap, Bp, Cp, _ = plant.matrices(th)
        Ak, Bk, Ck, Dk = (ctrl.matrices(th) if fixed is None else
                          tuple(np.broadcast_to(M, (th.size,) + M.shape[1:]) for M in fixed))
        A, B, Cu, Dr, Dy = _closed_loop_batch(Ap, Bp, Cp, Ak, Bk, Ck, Dk)
        return A, B, Cu, Dr, Dy, Cp, np.asarray(reference(th), float), np.asarray(dfun(th), float)

    def record(k: int, j: int, Cu, Dr, Dy, Cp) -> None:
        Y[k] = Cp[0] @ x[:10] + d_all[k]
        U[k] = Cu[j] @ x + Dr[j] * r_all[k] + Dy[j] * d_all[k]
        YR[k] = (Cm[0] @ xm + Dm[0, 0] * r_all[k]) if nm else np.nan
        NRM[k] = np.linalg.norm(x)

    for s0 in range(0, nsteps, per):
        s1 = min(s0 + per, nsteps)
        A, B, Cu, Dr, Dy, Cp, rh, dh = block(s0, s1)
        W = np.stack([rh, dh], axis=-1)
        for k in range(s0, s1):
            j = 2 * (k - s0)
            record(k, j, Cu, Dr, Dy, Cp)
            k1 = A[j] @ x + B[j] @ W[j]
            k2 = A[j + 1] @ (x + 0.5 * dt * k1) + B[j + 1] @ W[j + 1]
            k3 = A[j + 1] @ (x + 0.5 * dt * k2) + B[j + 1] @ W[j + 1]
            k4 = A[j + 2] @ (x + dt * k3) + B[j + 2] @ W[j + 2]
            x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            if nm:
                m1 = Am @ xm + Bm[:, 0] * rh[j]
                m2 = Am @ (xm + 0.5 * dt * m1) + Bm[:, 0] * rh[j + 1]
                m3 = Am @ (xm + 0.5 * dt * m2) + Bm[:, 0] * rh[j + 1]
                m4 = Am @ (xm + dt * m3) + Bm[:, 0] * rh[j + 2]
                xm = xm + dt / 6.0 * (m1 + 2 * m2 + 2 * m3 + m4)
            if not np.all(np.isfinite(x)) or np.linalg.norm(x) > 1e12:
                Y[k + 1:], U[k + 1:], YR[k + 1:], NRM[k + 1:] = np.nan, np.nan, np.nan, np.inf
                return LTVResult(tg, r_all, d_all, Y, U, YR, NRM, float(dt))
    _, _, Cu, Dr, Dy, Cp, _, _ = block(nsteps, nsteps)
    record(nsteps, 0, Cu, Dr, Dy, Cp)
    return LTVResult(tg, r_all, d_all, Y, U, YR, NRM, float(dt))


@dataclass(frozen=True)
class Smoothness:
    """``sigma_max(K(t)(j omega))`` over a time grid and frequency grid, and its largest jump.

    Attributes
    ----------
    t : numpy.ndarray
        Times [s], shape (N,).
    omega : numpy.ndarray
        Frequencies [rad/s], shape (F,).
    sigma_db : numpy.ndarray
        ``20 log10 sigma_max`` [dB], shape (N, F).
    max_step_db : float
        Largest ``|sigma_db(t_k+1, w) - sigma_db(t_k, w)|`` over neighbouring times and all
        frequencies [dB].
    max_step_time, max_step_freq : float
        Where it occurs (the earlier time [s], the frequency [rad/s]).
    max_rate_db_per_s : float
        ``max_step_db`` divided by the time spacing there [dB/s].
    """

    t: np.ndarray
    omega: np.ndarray
    sigma_db: np.ndarray
    max_step_db: float
    max_step_time: float
    max_step_freq: float
    max_rate_db_per_s: float

    def __post_init__(self) -> None:
        _check_record(self, ("sigma_db",))


def smoothness(controller: PolytopicController, times: Sequence[float], omega: Sequence[float]) -> Smoothness:
    """Fig. 4.26 quantified: singular values of ``K(t)`` and their largest change between neighbouring times.

    Parameters
    ----------
    controller : PolytopicController
        The schedule.
    times : sequence of float
        Increasing flight times [s], at least two.
    omega : sequence of float
        Frequencies [rad/s], > 0.

    Returns
    -------
    Smoothness
        Singular values [dB] and the largest step.

    Raises
    ------
    TypeError
        If ``controller`` is not a ``PolytopicController``.
    ValueError
        Fewer than two or non-increasing times, bad frequencies.
    """
    if not isinstance(controller, PolytopicController):
        raise TypeError(f"controller must be a PolytopicController, got {type(controller).__name__}")
    tt = np.asarray(times, dtype=float).ravel()
    if tt.size < 2 or not np.all(np.isfinite(tt)) or np.any(np.diff(tt) <= 0):
        raise ValueError("times must hold at least two finite, strictly increasing times")
    w = check_frequencies(omega, positive=True)
    sdb = 20.0 * np.log10(controller.singular_values(tt, w))
    step = np.abs(np.diff(sdb, axis=0))
    k, j = np.unravel_index(int(np.argmax(step)), step.shape)
    return Smoothness(tt, w, sdb, float(step[k, j]), float(tt[k]), float(w[j]),
                      float(step[k, j] / (tt[k + 1] - tt[k])))
