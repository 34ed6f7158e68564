"""Discrete-time implementation of the scheduled controller: sampling, hold, delay, margins, fast stepping.

Implementation model (what the 6-DOF flight steps): at each sample ``t_k = k dt`` the attitude is
measured, the controller computes ``u_k`` and the command is applied from ``t_k+1`` to ``t_k+2``
(zero-order hold and one sample of computation delay).  The controller is **interpolated, then
discretized**: ``K(t_k)`` of eq. 4.38 is discretized by the bilinear (Tustin) transform at every
sample (stable continuous poles map inside the unit circle, the 220-260 rad/s poles of the
H-infinity controllers included); the reverse order (vertex controllers discretized, then their
discrete matrices interpolated) is available as ``order="discretize-then-interpolate"`` and differs
by terms of order ``dt |Delta A|`` (measured in the book).

Discrete-loop margins (:func:`discrete_margins`): the loop ``L(z) = -G_zoh(z) z^-d K_y,d(z)`` is
mapped to the w-plane by the inverse bilinear transform ``z = (1 + s dt/2) / (1 - s dt/2)``, which
maps the unit circle onto the imaginary axis and the unit disc onto the left half-plane, so GRM,
GM and PM of the w-plane loop (:func:`lvlib.control.margins.loop_margins`) *are* the discrete loop's;
frequencies are mapped back, ``omega = (2/dt) atan(nu dt/2)``.

Fast stepping (:class:`DiscreteSchedule`): the per-step matrices ``[[Phi_k, Gam_k], [H_k, J_k]]`` are
precomputed for the whole flight, so a step is one small matrix-vector product
(:meth:`DiscreteSchedule.step`, or :meth:`DiscreteSchedule.step_batch` for many flights at once).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import control
import numpy as np
from scipy.linalg import expm

from lvlib.control import params as cp
from lvlib.control.checks import check_lti
from lvlib.control.lti import abcd, controller_matrices
from lvlib.control.margins import LoopMargins, loop_margins
from lvlib.control.uncertainty import batch_plant_matrices, sample_uniform
from lvlib.scheduling.analysis import Controller, check_controller, controller_at
from lvlib.scheduling.plant import ScheduledPlant, check_times
from lvlib.scheduling.polytopic import PolytopicController
from lvlib.scheduling.vertices import check_plant
from lvlib.util.checks import check_int, check_seed

__all__ = ["tustin", "zoh", "w_plane", "discrete_loop", "discrete_margins", "DiscreteFrozenMargins",
           "discrete_frozen_margins", "discrete_sampled_stability", "DiscreteSchedule", "discretize_schedule",
           "check_dt"]


def check_dt(dt: object, name: str = "dt") -> float:
    """Return a sample period [s] after checking that it is finite and > 0.

    Parameters
    ----------
    dt : object
        Candidate.
    name : str
        Argument name for the message.

    Returns
    -------
    float
        ``dt``.

    Raises
    ------
    TypeError
        If ``dt`` is not a real number.
    ValueError
        If it is not finite and > 0.
    """
    if isinstance(dt, bool) or not isinstance(dt, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number of seconds, got {type(dt).__name__}")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"{name} must be finite and > 0, got {dt!r}")
    return float(dt)


def tustin(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt: float
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Bilinear (Tustin) discretization of one or many state-space systems (as ``scipy`` 'bilinear').

    ``Phi = (I - A dt/2)^-1 (I + A dt/2)``, ``Gam = (I - A dt/2)^-1 B dt``,
    ``H = C (I - A dt/2)^-1``, ``J = D + H B dt/2``.

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Matrices, shapes ``(..., n, n)``, ``(..., n, m)``, ``(..., p, n)``, ``(..., p, m)``.
    dt : float
        Sample period [s].

    Returns
    -------
    Phi, Gam, H, J : numpy.ndarray
        Discrete matrices of the same shapes.

    Raises
    ------
    ValueError
        Bad ``dt``, inconsistent shapes, or ``I - A dt/2`` singular (a pole at ``2/dt``).
    """
    dt = check_dt(dt)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (A, B, C, D))
    n = A.shape[-1]
    if A.shape[-2:] != (n, n) or B.shape[-2] != n or C.shape[-1] != n:
        raise ValueError(f"A, B, C, D have inconsistent shapes {A.shape}, {B.shape}, {C.shape}, {D.shape}")
    ima = np.eye(n) - 0.5 * dt * A
    try:
        Phi = np.linalg.solve(ima, np.eye(n) + 0.5 * dt * A)
        Gam = np.linalg.solve(ima, dt * B)
        H = np.swapaxes(np.linalg.solve(np.swapaxes(ima, -1, -2), np.swapaxes(C, -1, -2)), -1, -2)
    except np.linalg.LinAlgError:
        raise ValueError("A: I - A dt/2 is singular (a pole at s = 2/dt)") from None
    return Phi, Gam, H, D + 0.5 * (C @ Gam)


def zoh(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretization of one or many systems, ``expm([[A, B], [0, 0]] dt)``.

    Parameters
    ----------
    A, B : numpy.ndarray
        Shapes ``(..., n, n)`` and ``(..., n, m)``.
    dt : float
        Sample period [s].

    Returns
    -------
    Phi, Gam : numpy.ndarray
        ``e^(A dt)`` and ``int_0^dt e^(A s) ds B``.

    Raises
    ------
    ValueError
        Bad ``dt`` or inconsistent shapes.
    """
    dt = check_dt(dt)
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n, m = A.shape[-1], B.shape[-1]
    if A.shape[-2:] != (n, n) or B.shape[-2] != n or A.shape[:-2] != B.shape[:-2]:
        raise ValueError(f"A and B have inconsistent shapes {A.shape}, {B.shape}")
    M = np.zeros(A.shape[:-2] + (n + m, n + m))
    M[..., :n, :n] = A * dt
    M[..., :n, n:] = B * dt
    E = expm(M)
    return E[..., :n, :n], E[..., :n, n:]


def w_plane(sysd: control.StateSpace) -> control.StateSpace:
    """Inverse bilinear transform of a discrete system: the continuous w-plane system with the same margins.

    Parameters
    ----------
    sysd : control.StateSpace
        Discrete-time system (``sysd.dt > 0``).

    Returns
    -------
    control.StateSpace
        Continuous system ``S`` whose Tustin discretization at ``sysd.dt`` is ``sysd``.

    Raises
    ------
    TypeError
        If ``sysd`` is not a ``StateSpace``.
    ValueError
        If ``sysd`` is not discrete with a positive sample time, or has a pole at ``z = -1``.
    """
    check_lti(sysd, "sysd", statespace=True)
    dt = sysd.dt
    if dt is None or dt is True or not dt or dt <= 0:
        raise ValueError(f"sysd must be discrete-time with a sample period > 0, got dt={dt!r}")
    Ad, Bd, Cd, Dd = abcd(sysd)
    n = Ad.shape[0]
    eye = np.eye(n)
    h = 0.5 * dt
    try:
        A = np.linalg.solve((Ad + eye).T, (Ad - eye).T).T / h
    except np.linalg.LinAlgError:
        raise ValueError("sysd has a pole at z = -1: no w-plane equivalent") from None
    ima = eye - h * A
    B = ima @ Bd / dt
    C = Cd @ ima
    return control.ss(A, B, C, Dd - 0.5 * C @ Bd)


def _delay(d: int, dt: float) -> control.StateSpace:
    A = np.eye(d, k=-1)
    B = np.zeros((d, 1))
    B[0, 0] = 1.0
    C = np.zeros((1, d))
    C[0, -1] = 1.0
    return control.ss(A, B, C, [[0.0]], dt)


def discrete_loop(G: control.StateSpace, K: control.StateSpace, dt: float, delay: int = 1) -> control.StateSpace:
    """The sampled loop ``L(z) = -G_zoh(z) z^-delay K_y,d(z)`` (negative-feedback convention).

    Parameters
    ----------
    G : control.StateSpace
        Continuous SISO plant (``delta_c`` [rad] to ``theta_m`` [rad]).
    K : control.StateSpace
        Continuous 2-DOF controller (inputs ``[r, y]``) or feedback controller (``[y]``), positive
        convention; its ``K_y`` column is discretized by Tustin.
    dt : float
        Sample period [s].
    delay : int
        Samples of computation delay (>= 0).

    Returns
    -------
    control.StateSpace
        Discrete loop gain, sample time ``dt``.

    Raises
    ------
    TypeError
        If ``G`` or ``K`` is not an LTI system.
    ValueError
        Bad ``dt`` or ``delay``, or a non-SISO plant.
    """
    check_lti(G, "G", siso=True)
    check_lti(K, "K")
    dt = check_dt(dt)
    delay = check_int(delay, "delay", lo=0)
    km = controller_matrices(K)
    Ag, Bg, Cg, Dg = abcd(G)
    Pg, Gg = zoh(Ag, Bg, dt)
    Gd = control.ss(Pg, Gg, Cg, Dg, dt)
    Kd = control.ss(*tustin(km.A, km.B_y, km.C, np.array([[km.D_y]]), dt), dt)
    return -(Gd * _delay(delay, dt) * Kd) if delay else -(Gd * Kd)


def discrete_margins(G: control.StateSpace, K: control.StateSpace, dt: float, delay: int = 1) -> LoopMargins:
    """GRM, GM, PM of the sampled loop with zero-order hold and ``delay`` samples of delay.

    Parameters
    ----------
    G : control.StateSpace
        Continuous SISO plant.
    K : control.StateSpace
        Continuous controller (its Tustin discretization is used).
    dt : float
        Sample period [s].
    delay : int
        Samples of computation delay.

    Returns
    -------
    LoopMargins
        Margins of the discrete loop; frequencies are discrete-time frequencies [rad/s]
        (``<= pi/dt``).

    Raises
    ------
    TypeError
        If ``G`` or ``K`` is not an LTI system.
    ValueError
        As :func:`discrete_loop`.
    """
    L = discrete_loop(G, K, dt, delay)
    m = loop_margins(w_plane(L))
    dt = float(L.dt)

    def back(nu: float) -> float:
        if not np.isfinite(nu):
            return float(np.pi / dt) if nu == np.inf else float(nu)
        return float(2.0 / dt * np.arctan(nu * dt / 2.0))

    return replace(m, grm_freq=back(m.grm_freq), gm_freq=back(m.gm_freq), pm_freq=back(m.pm_freq),
                   critical_freqs=tuple(back(w) for w in m.critical_freqs),
                   crossover_freqs=tuple(back(w) for w in m.crossover_freqs))


@dataclass(frozen=True)
class DiscreteFrozenMargins:
    """Discrete-loop margins at frozen flight times.

    Attributes
    ----------
    t : numpy.ndarray
        Times [s].
    dt : float
        Sample period [s].
    delay : int
        Samples of delay.
    stable : numpy.ndarray
        Bool per time.
    grm_db, gm_db, pm_deg : numpy.ndarray
        Margins per time [dB, dB, deg].
    """

    t: np.ndarray
    dt: float
    delay: int
    stable: np.ndarray
    grm_db: np.ndarray
    gm_db: np.ndarray
    pm_deg: np.ndarray

    def __post_init__(self) -> None:
        n = np.shape(self.t)[0] if np.ndim(self.t) == 1 else -1
        for name in ("stable", "grm_db", "gm_db", "pm_deg"):
            if np.shape(getattr(self, name)) != (n,):
                raise ValueError(f"DiscreteFrozenMargins: {name} must have one entry per time ({n}), got "
                                 f"shape {np.shape(getattr(self, name))}")
        check_dt(self.dt)

    def meets(self, spec: cp.Specification = cp.SPEC) -> np.ndarray:
        """Where the sampled loop is stable and meets the specification of section 4.1.3.

        Parameters
        ----------
        spec : lvlib.control.params.Specification
            GRM and PM bounds.

        Returns
        -------
        numpy.ndarray
            Bool per time.
        """
        return self.stable & (self.grm_db <= spec.grm_max_db) & (self.pm_deg >= spec.pm_min_deg)


def discrete_frozen_margins(plant: ScheduledPlant, controller: Controller, times: Sequence[float], dt: float,
                            delay: int = 1) -> DiscreteFrozenMargins:
    """:func:`discrete_margins` of the plant and controller frozen at each time.

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight.
    controller : PolytopicController or control.StateSpace
        Schedule or fixed controller (continuous; discretized by Tustin at each time).
    times : sequence of float
        Flight times [s].
    dt : float
        Sample period [s].
    delay : int
        Samples of delay.

    Returns
    -------
    DiscreteFrozenMargins
        Per time.

    Raises
    ------
    TypeError
        Wrong argument types.
    ValueError
        Times outside the flight, bad ``dt`` or ``delay``.
    """
    check_plant(plant)
    check_controller(controller)
    tt = check_times(times, *plant.t_range, name="times")
    dt = check_dt(dt)
    delay = check_int(delay, "delay", lo=0)
    ms = [discrete_margins(plant.system(float(t)), controller_at(controller, float(t)), dt, delay) for t in tt]
    return DiscreteFrozenMargins(tt, dt, delay, np.array([m.stable for m in ms], bool),
                                 np.array([m.grm_db for m in ms]), np.array([m.gm_db for m in ms]),
                                 np.array([m.pm_deg for m in ms]))


def discrete_sampled_stability(plant: ScheduledPlant, controller: Controller, times: Sequence[float], dt: float,
                               n: int = 1000, seed: int = 44, delay: int = 1,
                               ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> np.ndarray:
    """Unstable Table 4.1 samples of the sampled loop (ZOH plant, Tustin controller, delay) at each time.

    The same ``n`` normalized samples (one seeded draw) at every time; closed-loop state
    ``[x_plant, x_K, held commands]``, unstable if an eigenvalue has ``|z| >= 1``.

    Parameters
    ----------
    plant : ScheduledPlant
        The plant along the flight.
    controller : PolytopicController or control.StateSpace
        Schedule or fixed controller.
    times : sequence of float
        Flight times [s].
    dt : float
        Sample period [s].
    n : int
        Samples per time.
    seed : int
        Seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    delay : int
        Samples of delay (>= 1).
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    numpy.ndarray
        Unstable count per time, int (N,).

    Raises
    ------
    TypeError
        Wrong argument types.
    ValueError
        Times outside the flight, bad ``dt``, ``n < 1`` or ``delay < 1``.
    """
    check_plant(plant)
    check_controller(controller)
    tt = check_times(times, *plant.t_range, name="times")
    dt = check_dt(dt)
    n = check_int(n, "n", lo=1)
    delay = check_int(delay, "delay", lo=1)
    delta = sample_uniform(n, check_seed(seed))
    out = []
    for t in tt:
        km = controller_matrices(controller_at(controller, float(t)))
        Ak = km.A
        Bk = np.hstack([km.B_r, km.B_y])
        Phi_k, Gam_k, H_k, J_k = tustin(Ak, Bk, km.C, np.array([[km.D_r, km.D_y]]), dt)
        A, B, C = batch_plant_matrices(plant.params(float(t)), delta, ranges)
        Pp, Gp = zoh(A, B, dt)
        N, npl = A.shape[0], A.shape[1]
        nk = Ak.shape[0]
        m = npl + nk + delay
        M = np.zeros((N, m, m))
        M[:, :npl, :npl] = Pp
        M[:, :npl, npl + nk + delay - 1] = Gp[:, :, 0]          # plant driven by the oldest held command
        M[:, npl:npl + nk, :npl] = Gam_k[:, 1:2] @ C
        M[:, npl:npl + nk, npl:npl + nk] = Phi_k
        M[:, npl + nk, :npl] = (J_k[0, 1] * C)[0]              # newest command u_k
        M[:, npl + nk, npl:npl + nk] = H_k[0]
        for j in range(1, delay):                             # shift register of older commands
            M[:, npl + nk + j, npl + nk + j - 1] = 1.0
        rad = np.max(np.abs(np.linalg.eigvals(M)), axis=1)
        out.append(int(np.sum(rad >= 1.0)))
    return np.array(out)


@dataclass(frozen=True)
class DiscreteSchedule:
    """Precomputed per-step matrices of the sampled scheduled controller, for fast stepping.

    At step ``k`` (time ``t_start + k dt``): ``x_k+1 = Phi_k x_k + Gam_k [r_k; y_k]``,
    ``u_k = H_k x_k + J_k [r_k; y_k]``, stored together as ``M_k = [[Phi_k, Gam_k], [H_k, J_k]]``.
    ``u_k`` is the command to apply at the next sample (one sample of computation delay, held).

    Attributes
    ----------
    t_start : float
        Time of step 0 [s].
    dt : float
        Sample period [s].
    M : numpy.ndarray
        Shape (n_steps, n + 1, n + 2), read-only.
    hold : int
        Steps between matrix updates (1: a new matrix every step).
    order : str
        ``"interpolate-then-discretize"`` or ``"discretize-then-interpolate"``.
    """

    t_start: float
    dt: float
    M: np.ndarray
    hold: int
    order: str

    def __post_init__(self) -> None:
        check_dt(self.dt)
        check_int(self.hold, "hold", lo=1)
        M = np.asarray(self.M)
        if M.ndim != 3 or M.shape[0] < 1 or M.shape[2] != M.shape[1] + 1 or not np.all(np.isfinite(M)):
            raise ValueError(f"M must be finite with shape (n_steps, n + 1, n + 2), got {M.shape}")
        if self.order not in ("interpolate-then-discretize", "discretize-then-interpolate"):
            raise ValueError(f"order must be 'interpolate-then-discretize' or 'discretize-then-interpolate', got "
                             f"{self.order!r}")

    @property
    def n_states(self) -> int:
        """Controller order n."""
        return int(self.M.shape[1] - 1)

    @property
    def n_steps(self) -> int:
        """Number of precomputed steps."""
        return int(self.M.shape[0] * self.hold)

    def index(self, t: float) -> int:
        """Step index of a flight time (rounded to the nearest sample).

        Parameters
        ----------
        t : float
            Flight time [s], within the precomputed span.

        Returns
        -------
        int
            ``k`` with ``t ~ t_start + k dt``.

        Raises
        ------
        ValueError
            Outside the precomputed span.
        """
        k = int(round((float(t) - self.t_start) / self.dt))
        if not 0 <= k < self.n_steps:
            raise ValueError(f"t = {t!r} s is outside the precomputed span [{self.t_start}, "
                             f"{self.t_start + (self.n_steps - 1) * self.dt}] s")
        return k

    def initial_state(self, n_flights: int | None = None) -> np.ndarray:
        """Zero controller work vector ``[x; r; y]`` for one flight, or (n_flights, n + 2) for many.

        Parameters
        ----------
        n_flights : int, optional
            Number of flights stepped together.

        Returns
        -------
        numpy.ndarray
            Zeros, shape (n + 2,) or (n_flights, n + 2).
        """
        n = self.n_states + 2
        return np.zeros(n) if n_flights is None else np.zeros((check_int(n_flights, "n_flights", lo=1), n))

    def step(self, k: int, w: np.ndarray, r: float, y: float) -> float:
        """One controller step in place: ``w = [x; r; y]`` becomes ``[x_k+1; r; y]``; returns ``u_k``.

        No argument checks (inner loop): ``k`` must be a valid step index and ``w`` a float array
        of length n + 2 (:meth:`initial_state`).

        Parameters
        ----------
        k : int
            Step index.
        w : numpy.ndarray
            Work vector, modified in place.
        r : float
            Reference [rad].
        y : float
            Measurement [rad].

        Returns
        -------
        float
            ``u_k`` [rad].
        """
        n = self.M.shape[1] - 1
        w[n] = r
        w[n + 1] = y
        z = self.M[k // self.hold] @ w
        w[:n] = z[:n]
        return z[n]

    def step_batch(self, k: int, W: np.ndarray, r: np.ndarray, y: np.ndarray) -> np.ndarray:
        """One step of many flights at once (in place on ``W``, shape (N, n + 2)); returns ``u_k`` (N,).

        Parameters
        ----------
        k : int
            Step index.
        W : numpy.ndarray
            Work vectors, shape (N, n + 2), modified in place.
        r, y : numpy.ndarray
            References and measurements [rad], shape (N,).

        Returns
        -------
        numpy.ndarray
            Commands [rad], shape (N,).
        """
        n = self.M.shape[1] - 1
        W[:, n] = r
        W[:, n + 1] = y
        Z = W @ self.M[k // self.hold].T
        W[:, :n] = Z[:, :n]
        return Z[:, n]


def discretize_schedule(controller: PolytopicController, dt: float, t_start: float, t_end: float,
                        order: Literal["interpolate-then-discretize", "discretize-then-interpolate"]
                        = "interpolate-then-discretize", hold: int = 1) -> DiscreteSchedule:
    """Precompute the sampled controller's matrices at every step of ``[t_start, t_end]``.

    Parameters
    ----------
    controller : PolytopicController
        The continuous schedule (eq. 4.38).
    dt : float
        Sample period [s].
    t_start, t_end : float
        Span [s], ``t_end > t_start``.
    order : {"interpolate-then-discretize", "discretize-then-interpolate"}
        Tustin of ``K(t_k)``, or the hat-function interpolation of the Tustin-discretized vertices.
    hold : int
        Steps between matrix updates (>= 1): the matrices of step ``k`` are those of step
        ``hold * (k // hold)``.

    Returns
    -------
    DiscreteSchedule
        Per-step matrices (``ceil(n_steps / hold)`` of them; memory ``8 (n+1)(n+2)`` bytes each).

    Raises
    ------
    TypeError
        If ``controller`` is not a ``PolytopicController``.
    ValueError
        Bad ``dt``, span, ``order`` or ``hold``.
    """
    if not isinstance(controller, PolytopicController):
        raise TypeError(f"controller must be a PolytopicController, got {type(controller).__name__}")
    dt = check_dt(dt)
    hold = check_int(hold, "hold", lo=1)
    if order not in ("interpolate-then-discretize", "discretize-then-interpolate"):
        raise ValueError(f"order must be 'interpolate-then-discretize' or 'discretize-then-interpolate', got "
                         f"{order!r}")
    if not (np.isfinite(t_start) and np.isfinite(t_end) and t_end > t_start):
        raise ValueError(f"need finite t_start < t_end, got {t_start!r}, {t_end!r}")
    n_steps = int(np.floor((t_end - t_start) / dt + 1e-9)) + 1
    tk = t_start + dt * hold * np.arange(int(np.ceil(n_steps / hold)))
    if order == "interpolate-then-discretize":
        Phi, Gam, H, J = tustin(*controller.matrices(tk), dt)
    else:
        verts = PolytopicController(controller.times, *tustin(controller.A, controller.B, controller.C,
                                                              controller.D, dt))
        Phi, Gam, H, J = verts.matrices(tk)
    n = Phi.shape[-1]
    M = np.zeros((tk.size, n + 1, n + 2))
    M[:, :n, :n], M[:, :n, n:], M[:, n:, :n], M[:, n:, n:] = Phi, Gam, H, J
    M.setflags(write=False)
    return DiscreteSchedule(float(t_start), dt, M, hold, order)
