"""What the flight is commanded: the guidance on the controller's samples, and the frame its errors are taken in.

The command (section 4.4's "guidance commands are generated before the flight"): from lift-off the
vertical phase with ``theta_cmd = psi_cmd = 0`` (section 3.2.3), from ``t_0`` on the guidance's
``theta(t), psi(t)`` evaluated with the guidance's own interpolant (:class:`lvlib.trajectory.Guidance`,
the one Chapter 3 flies) at every controller sample; roll is not commanded (there is no roll
actuator).  What is commanded is the **body axis**: the direction ``(cos theta cos psi,
cos theta sin psi, -sin theta)`` along which eq. 3.18 points its thrust.  In the 6-DOF model the thrust
leaves the body axis by the gimbal angle, and holding an angle of attack needs a trim deflection
(``delta ~ mu_alpha alpha / mu_c``, eq. 4.1): the thrust direction therefore differs from the 3-DOF
plan's by the trim deflection, part of the model mismatch of the terminal miss.  The guidance is open
loop: it is computed before the flight and never re-planned.

The reference frame of the attitude loop: the plant of eq. 4.2 assumes ``alpha ~ theta``, i.e. it
measures the attitude from the air-relative velocity.  The controller's two inputs are therefore taken
relative to a frame ``F(t)`` along the **planned** air-relative velocity (the 3-DOF plan flown through
eq. 3.18 from lift-off, in the wind the plan was made for): ``r`` is the commanded body axis relative
to ``F``, ``y`` the measured body axis relative to ``F``, both as body-axis rotations, so that
``r - y`` is the body-axis pointing error and the controller's common-mode response supplies the
trim deflection of the planned angle of attack.  At lift-off the air-relative velocity is the wind's
and has no useful direction; the wind enters ``F`` with the weight ``V^2 / (V^2 + V_b^2)`` of the
planned inertial speed ``V`` (:data:`BLEND_SPEED` ``V_b = 30 m/s``), so ``F`` is vertical at rest and
continuous (within a degree of the inertial velocity direction until the blend is complete, where the
dynamic pressure is still below 1 kPa).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from lvlib.models.dynamics import FlightState3
from lvlib.models.scenario import Scenario, check_scenario
from lvlib.scheduling.discrete import check_dt
from lvlib.scheduling.plant import ascent_flight
from lvlib.trajectory.result import Guidance, check_guidance, package_result, reintegrate

__all__ = ["BLEND_SPEED", "CommandPlan", "command_plan", "planned_flight", "check_guidance", "body_axis_attitude"]

#: Planned inertial speed [m/s] at which the wind has half its weight in the frame of the attitude loop.
BLEND_SPEED: float = 30.0

# check_guidance (in __all__) is lvlib.trajectory.check_guidance: one rule for the guidance flown in 3-DOF
# (lvlib.trajectory.reintegrate) and in the closed loop (command_plan, planned_flight)


def body_axis_attitude(r: np.ndarray, v: np.ndarray, wind: np.ndarray, blend_speed: float = BLEND_SPEED
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Pitch and yaw of the loop's frame: along ``v - w V^2 / (V^2 + V_b^2)``, vertical at rest.

    Parameters
    ----------
    r : numpy.ndarray
        Positions, shape (N, 3) [m] (only for the shape check).
    v : numpy.ndarray
        Inertial velocities, shape (N, 3) [m/s].
    wind : numpy.ndarray
        Wind velocities at the positions, shape (N, 3) [m/s].
    blend_speed : float
        ``V_b`` [m/s], > 0.

    Returns
    -------
    theta, psi : numpy.ndarray
        Euler pitch and yaw (roll 0) of the frame's x-axis [rad], shape (N,).

    Raises
    ------
    ValueError
        Shapes that differ or a non-positive blend speed.
    """
    r, v, wind = (np.asarray(a, dtype=float) for a in (r, v, wind))
    if r.shape != v.shape or v.shape != wind.shape or v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"r, v and wind must have the same shape (N, 3), got {r.shape}, {v.shape}, {wind.shape}")
    if not (np.isfinite(blend_speed) and blend_speed > 0):
        raise ValueError(f"blend_speed must be finite and > 0, got {blend_speed!r}")
    V2 = np.sum(v * v, axis=1)
    lam = V2 / (V2 + blend_speed ** 2)
    d = v - lam[:, None] * wind
    n = np.linalg.norm(d, axis=1)
    e = np.where(n[:, None] > 0, d / np.where(n > 0, n, 1.0)[:, None], np.array([1.0, 0.0, 0.0]))
    return -np.arcsin(np.clip(e[:, 2], -1.0, 1.0)), np.arctan2(e[:, 1], e[:, 0])


def planned_flight(sc: Scenario, guidance: Guidance) -> FlightState3:
    """The plan: the guidance flown through eq. 3.18 from lift-off (vertical phase, then the turn).

    Parameters
    ----------
    sc : Scenario
        The scenario the guidance was made for (its wind).
    guidance : Guidance
        The commands of the turn.

    Returns
    -------
    FlightState3
        From ``t = 0`` to ``t_f`` (vertical phase every 0.05 s, then the adaptive re-integration of
        :func:`lvlib.trajectory.reintegrate` on its 0.05 s grid).

    Raises
    ------
    TypeError
        Wrong argument types.
    ValueError
        A guidance that is not finite or does not cover the turn, or whose flight leaves the model's
        range.
    """
    check_scenario(sc)
    check_guidance(guidance, sc.t0, sc.tf)
    rei = reintegrate(sc, guidance)
    f = rei.flight
    res = package_result(sc, "plan", len(guidance.t_nodes), f.t, f.r, f.v, f.theta, f.psi, guidance, success=True,
                         message="guidance flown through eq. 3.18", constraint_violation=0.0, iterations=0, n_fev=0,
                         wall_time=0.0, reintegrate_flight=False)
    return ascent_flight(sc, replace(res, reintegration=rei))


@dataclass(frozen=True)
class CommandPlan:
    """The guidance on the controller's samples and the frame of the attitude loop (module docstring).

    Attributes
    ----------
    t : numpy.ndarray
        Sample times ``k dt`` from lift-off to ``t_end`` [s], shape (n + 1,).
    theta_cmd, psi_cmd : numpy.ndarray
        Commanded body axis (Euler pitch and yaw, roll 0) [rad], shape (n + 1,): 0 before ``t0``.
    theta_frame, psi_frame : numpy.ndarray
        The loop's frame ``F`` [rad], shape (n + 1,).
    dt : float
        Controller sample period [s].
    t0 : float
        Start of the turn [s].
    guidance : Guidance
        The guidance of the turn.
    flight : FlightState3
        The 3-DOF plan from lift-off (:func:`planned_flight`).
    blend_speed : float
        ``V_b`` of the frame [m/s].
    theta_guid, psi_guid : numpy.ndarray or None
        The attitude the flight is judged against [rad], shape (n + 1,): the guidance (0 before ``t0``).  The
        pointing error of the flight's monitors is the body axis against this attitude.  None (default): the
        command itself (a plan whose command is the guidance; a shaped command, :mod:`lvlib.flight.shaping`,
        differs from the guidance it makes the loop follow).
    """

    t: np.ndarray
    theta_cmd: np.ndarray
    psi_cmd: np.ndarray
    theta_frame: np.ndarray
    psi_frame: np.ndarray
    dt: float
    t0: float
    guidance: Guidance
    flight: FlightState3
    blend_speed: float = BLEND_SPEED
    theta_guid: np.ndarray | None = None
    psi_guid: np.ndarray | None = None

    def __post_init__(self) -> None:
        if (self.theta_guid is None) != (self.psi_guid is None):
            raise ValueError("theta_guid, psi_guid: give both or neither")
        if self.theta_guid is None:
            object.__setattr__(self, "theta_guid", np.asarray(self.theta_cmd, dtype=float))
            object.__setattr__(self, "psi_guid", np.asarray(self.psi_cmd, dtype=float))
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
            raise ValueError("t must be a finite 1-D array of at least two sample times")
        for f in ("theta_cmd", "psi_cmd", "theta_frame", "psi_frame", "theta_guid", "psi_guid"):
            a = np.asarray(getattr(self, f), dtype=float)
            if a.shape != t.shape or not np.all(np.isfinite(a)):
                raise ValueError(f"{f} must be finite with one value per sample time, shape {t.shape}, got {a.shape}")
        check_dt(self.dt)
        for f in fields(self):
            a = getattr(self, f.name)
            if isinstance(a, np.ndarray):
                a = a.copy()
                a.setflags(write=False)
                object.__setattr__(self, f.name, a)

    @property
    def n_steps(self) -> int:
        """Number of controller steps ``n`` (samples minus one)."""
        return int(self.t.size - 1)

    @property
    def t_end(self) -> float:
        """End of the flight [s]."""
        return float(self.t[-1])


def command_plan(sc: Scenario, guidance: Guidance, dt: float, t_end: float | None = None,
                 blend_speed: float = BLEND_SPEED) -> CommandPlan:
    """The command and the loop's frame at every controller sample from lift-off to ``t_end``.

    Parameters
    ----------
    sc : Scenario
        The scenario the guidance was made for (its wind shapes the frame).
    guidance : Guidance
        The commands of the turn; must cover ``[t_0, t_end]``.
    dt : float
        Controller sample period [s]; ``t_end / dt`` must be a whole number of samples.
    t_end : float, optional
        End of the flight [s], in ``(t_0, t_f]``; default ``t_f`` (Table 3.2).
    blend_speed : float
        ``V_b`` of the frame [m/s] (:data:`BLEND_SPEED`).

    Returns
    -------
    CommandPlan
        The plan.

    Raises
    ------
    TypeError
        A missing guidance or wrong types.
    ValueError
        A non-finite guidance, a guidance that does not cover the flight, ``t_end`` outside
        ``(t_0, t_f]`` or not a whole number of samples, a bad ``dt``.
    """
    check_scenario(sc)
    dt = check_dt(dt)
    t0, tf = float(sc.t0), float(sc.tf)
    if t_end is None:
        t_end = tf
    if isinstance(t_end, bool) or not isinstance(t_end, (int, float, np.integer, np.floating)):
        raise TypeError(f"t_end must be a real number of seconds, got {type(t_end).__name__}")
    t_end = float(t_end)
    if not (np.isfinite(t_end) and t0 < t_end <= tf + 1e-9):
        raise ValueError(f"t_end must lie in the turn (t_0, t_f] = ({t0:g}, {tf:g}] s, got {t_end!r}")
    n = int(round(t_end / dt))
    if abs(n * dt - t_end) > 1e-9 * max(1.0, t_end):
        raise ValueError(f"t_end = {t_end!r} s is not a whole number of samples of dt = {dt!r} s")
    check_guidance(guidance, t0, t_end)
    flight = planned_flight(sc, guidance)
    t = dt * np.arange(n + 1)
    th, ps = guidance(t)
    turn = t >= t0 - 1e-12
    th = np.where(turn, th, 0.0)
    ps = np.where(turn, ps, 0.0)
    ft = np.asarray(flight.t, dtype=float)
    r = np.stack([np.interp(t, ft, flight.r[:, j]) for j in range(3)], axis=1)
    v = np.stack([np.interp(t, ft, flight.v[:, j]) for j in range(3)], axis=1)
    w = sc.wind.velocity(r[:, 0])
    thf, psf = body_axis_attitude(r, v, w, blend_speed)
    return CommandPlan(t=t, theta_cmd=np.asarray(th, float), psi_cmd=np.asarray(ps, float), theta_frame=thf,
                       psi_frame=psf, dt=dt, t0=t0, guidance=guidance, flight=flight, blend_speed=float(blend_speed))
