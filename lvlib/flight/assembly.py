"""One call from a scenario, a guidance and a controller to a compiled 6-DOF flight.

:func:`flight_simulator` joins the pieces a user otherwise assembles by hand: the vehicle
(:class:`lvlib.models.rigid6.Rigid6Model` with the calibrated layout and three bending modes per plane), the
command on the controller's samples (:func:`lvlib.flight.command_plan`), the controller sampled from lift-off
(:func:`lvlib.flight.flight_controller`) and the compiled step (:class:`lvlib.flight.FlightSimulator`).
"""
from __future__ import annotations

from lvlib.flight.controller import flight_controller
from lvlib.flight.params import CRITERIA, Criteria
from lvlib.flight.plan import command_plan
from lvlib.flight.simulator import FlightOptions, FlightSimulator
from lvlib.models.mass_properties import default_layout
from lvlib.models.rigid6 import Rigid6Model, default_modes
from lvlib.models.scenario import Scenario
from lvlib.trajectory.result import Guidance

__all__ = ["flight_simulator"]


def flight_simulator(scenario: Scenario, guidance: Guidance, controller: object, dt: float = 1 / 200,
                     options: FlightOptions | None = None, criteria: Criteria = CRITERIA,
                     name: str = "") -> FlightSimulator:
    """The compiled closed-loop 6-DOF flight of a guidance under a controller (section 4.4, Fig. 4.27).

    Parameters
    ----------
    scenario : Scenario
        Vehicle, mission and wind the guidance was made for (e.g. :func:`lvlib.default_scenario`).
    guidance : Guidance
        The pitch/yaw program of the turn, covering ``[t_0, t_f]`` (e.g. ``solve_svmc(...).guidance``).
    controller : PolytopicController or control.StateSpace
        The gain-scheduled controller (eq. 4.38, :func:`lvlib.scheduling.polytopic_controller`) or one
        continuous 2-DOF controller (inputs ``[r, y]``, one output) held over the flight.
    dt : float
        Controller sample period [s]; ``t_f / dt`` must be a whole number (default 200 Hz).
    options : FlightOptions, optional
        Integration steps and CasADi back-end (default :class:`lvlib.flight.FlightOptions`).
    criteria : Criteria
        The pass/fail bounds each flight is judged by (:data:`lvlib.flight.CRITERIA`).
    name : str
        Label of the controller.

    Returns
    -------
    FlightSimulator
        ``.fly()`` flies the nominal flight, ``.fly_batch(P)`` many with per-flight parameters; building it
        compiles the step (about 15 s the first time on a machine, seconds from :func:`lvlib.flight.cache_dir`).

    Raises
    ------
    TypeError, ValueError
        From the pieces, naming the argument: a guidance that is not a :class:`Guidance` or does not cover
        the flight, a controller of another type or size, a bad ``dt``.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a lvlib Scenario, got {type(scenario).__name__}")
    plan = command_plan(scenario, guidance, dt)
    K = flight_controller(controller, dt, plan.t_end, name=name)
    model = Rigid6Model(scenario, default_layout(), default_modes())
    return FlightSimulator(model, plan, K, FlightOptions() if options is None else options, criteria)
