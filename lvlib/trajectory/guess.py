"""Initial guesses of the trajectory methods, in one place.

* :func:`gravity_turn` / :func:`downrange_gravity_turn`: a pitch kick then a zero-incidence
  (no-wind) gravity turn flown through eq. 3.18 -- the reference optimizer's cold start and Chapter
  2's energy check;
* :func:`linear_guidance`: pitch and yaw linear in time from 0 to the final flight-path direction --
  direct input programming's start;
* the cubic prey meeting the 12 boundary conditions (VMC's initial prey, PSM's start) is
  :func:`lvlib.trajectory.boundary.hermite_prey`.
"""
from __future__ import annotations

import numpy as np

from lvlib.models.dynamics import evaluate3, initial_state, rhs3_function
from lvlib.models.scenario import Scenario, check_scenario
from lvlib.trajectory.boundary import check_time_grid
from lvlib.trajectory.result import rk4_step
from lvlib.util.checks import check_real

__all__ = ["gravity_turn", "downrange_gravity_turn", "linear_guidance"]


def gravity_turn(sc: Scenario, tk, kick: float, kick_duration: float = 10.0, substeps: int = 4,
                 yaw_amplitude: float = 0.0):
    """Fly a pitch kick then a zero-incidence (no-wind) gravity turn through eq. 3.18 with RK4.

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    tk : array_like, shape (n,)
        Output grid [s] from t_0 to t_f.
    kick : float
        Pitch-over angle [rad] (positive = towards down-range), reached linearly in
        ``kick_duration`` seconds after t_0; afterwards theta follows the inertial velocity.
    kick_duration : float
        Duration of the pitch-over [s].
    substeps : int
        RK4 steps per output interval.
    yaw_amplitude : float
        Peak of a yaw program ``psi(t) = yaw_amplitude sin(pi (t - t_0) / (t_f - t_0))`` flown with the
        turn [rad] (default 0: no yaw); a start that breaks the mirror symmetry of a calm-air problem.

    Returns
    -------
    r : numpy.ndarray, shape (n, 3)
        Position [m].
    v : numpy.ndarray, shape (n, 3)
        Velocity [m/s].
    theta, psi : numpy.ndarray, shape (n,)
        Commands [rad].

    Raises
    ------
    TypeError
        If ``sc`` is not a Scenario, or ``kick``, ``kick_duration`` or ``yaw_amplitude`` is not a real number.
    ValueError
        If ``tk`` is not a finite increasing grid, ``kick`` is not finite, ``kick_duration`` not finite and
        > 0, ``substeps`` not an integer >= 1, ``|yaw_amplitude|`` not below 90 deg, or the flight leaves
        the model's range.
    """
    check_scenario(sc)
    tk = check_time_grid(tk, "tk")
    check_real(kick, "kick")
    check_real(kick_duration, "kick_duration", lo=0.0, lo_open=True)
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise ValueError(f"substeps: must be a positive integer, got {substeps!r}")
    check_real(yaw_amplitude, "yaw_amplitude", lo=-np.pi / 2, hi=np.pi / 2, lo_open=True, hi_open=True)
    t0, span = tk[0], tk[-1] - tk[0]

    def yaw(t):
        return yaw_amplitude * float(np.sin(np.pi * (t - t0) / span))

    def pitch(t, x):
        if t < t0 + kick_duration:
            return -kick * (t - t0) / kick_duration
        return -float(np.arctan2(x[5], x[3]))

    F = rhs3_function(sc)          # eq. 3.18 compiled once per scenario (no range check inside)

    def f(t, x):
        return np.asarray(F(t, x, pitch(t, x), yaw(t))).ravel()

    x = np.concatenate(initial_state(sc))
    X, TH = [x], [pitch(t0, x)]
    for k in range(len(tk) - 1):
        h = (tk[k + 1] - tk[k]) / substeps
        t = tk[k]
        for _ in range(substeps):
            x = rk4_step(f, t, x, h)
            t += h
        if not np.all(np.isfinite(x)):
            raise ValueError("gravity_turn: the flight left the model's range (non-finite state)")
        X.append(x)
        TH.append(pitch(tk[k + 1], x))
    X = np.array(X)
    TH = np.array(TH)
    PS = np.array([yaw(t) for t in tk])
    evaluate3(sc, tk, X[:, :3], X[:, 3:], TH, PS)    # raises if the flight left the model's range
    return X[:, :3], X[:, 3:], TH, PS


def downrange_gravity_turn(sc: Scenario, tk):
    """The kick + zero-incidence gravity turn whose kick meets the down-range target Z(t_f).

    Parameters
    ----------
    sc : Scenario
        Vehicle, mission and wind.
    tk : array_like, shape (n,)
        Output grid [s] from t_0 to t_f.

    Returns
    -------
    r, v, theta, psi
        As :func:`gravity_turn`, for the kick found by bisection (20 halvings of 0.2-10 deg on a
        41-point grid).
    """
    check_scenario(sc)
    tk = check_time_grid(tk, "tk")
    lo, hi = np.deg2rad(0.2), np.deg2rad(10.0)
    coarse = np.linspace(tk[0], tk[-1], 41)
    for _ in range(20):   # bisection on the final down-range distance
        mid = 0.5 * (lo + hi)
        try:
            r = gravity_turn(sc, coarse, mid)[0]
            long = r[-1, 2] > sc.r_f[2]
        except ValueError:  # left the model's range (e.g. fell back): kick too large
            long = True
        lo, hi = (lo, mid) if long else (mid, hi)
    return gravity_turn(sc, tk, 0.5 * (lo + hi))


def linear_guidance(sc: Scenario, t_nodes) -> tuple[np.ndarray, np.ndarray]:
    """Pitch and yaw linear in time from 0 (end of the vertical flight) to the final flight-path direction.

    Parameters
    ----------
    sc : Scenario
        The mission (its final velocity sets the final direction).
    t_nodes : array_like, shape (n,)
        Node times [s], strictly increasing, within the turn ``[t_0, t_f]`` (to 1e-9 of
        ``max(|t_0|, |t_f|)``); the ramp runs from the first node to the last (DIP's nodes span the turn).

    Returns
    -------
    theta, psi : numpy.ndarray, shape (n,)
        Commands [rad]; at the last node the body axis points along v_f.

    Raises
    ------
    TypeError
        If ``sc`` is not a Scenario.
    ValueError
        If ``t_nodes`` is not a finite, strictly increasing grid of >= 2 times within ``[t_0, t_f]``.
    """
    t = check_time_grid(t_nodes, "t_nodes")
    vf = check_scenario(sc).v_f
    t0, tf = float(sc.t0), float(sc.tf)
    tol = 1e-9 * max(abs(t0), abs(tf))
    if t[0] < t0 - tol or t[-1] > tf + tol:
        raise ValueError(f"t_nodes: nodes span [{t[0]:g}, {t[-1]:g}] s, outside the turn [{t0:g}, {tf:g}] s")
    th_f = float(np.arcsin(np.clip(-vf[2] / np.linalg.norm(vf), -1, 1)))
    ps_f = float(np.arctan2(vf[1], vf[0]))
    a = (t - t[0]) / (t[-1] - t[0])
    return a * th_f, a * ps_f
