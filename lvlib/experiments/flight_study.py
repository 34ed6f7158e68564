"""The section 4.4 study (part 2): the 6-DOF closed-loop flight of the Fig. 4.27 chapter, one choice per place.

* :data:`CONTROLLERS` -- the controllers flown: the scheduled H-infinity controller (eq. 4.38, the
  nine vertex designs of part 1), the scheduled LQI, and the single H-infinity controller designed
  at the vertex of the largest unstable pole (unscheduled), all read from
  ``data/scheduling_vertices.json`` (the data the part-1 chapter shows).
* :func:`flight_rate` -- the controller rate chosen in part 1 (``data/scheduling_discrete.json``).
* :func:`case4_guidance`, :func:`case4_plan`, :func:`case4_model` -- the flyable guidance of Chapter
  3 for wind case 4, the command on the controller's samples, and the vehicle (calibrated layout,
  three bending modes per plane).
* :func:`case4_simulator` -- the compiled simulator of one controller (the cheap way to build the
  nominal case-4 flight; a dispersion campaign builds it once and calls ``fly_batch``).
* :func:`case_simulator` -- the same in another wind case of section 3.3, with that case's flyable
  guidance and the same controllers (scheduled along the case-4 ascent).
* :func:`history` -- a flight's histories decimated to plain lists, for the data files.
* This book's analysis of why the flights miss the attitude bound: :func:`reference_model` (the
  reference model ``M(s)`` of the H-infinity design the controllers were synthesized with, against
  which :func:`lvlib.experiments.tracking.reference_tracking` splits the error) and :func:`ramped_simulator` (the
  **ramped hand-over** variant: at ``t_0`` the command ramps to the guidance at
  :data:`HANDOVER_RATE`, the command-rate bound of Chapter 3, instead of stepping; a variant of this
  book, not the dissertation's setup).

Book code, not library: ``scripts/flight_study.py``, ``scripts/bench_flight.py`` and
``book/04d_flight.ipynb`` call these.
"""
from __future__ import annotations

from functools import lru_cache

import control
import numpy as np

from lvlib.experiments.provenance import ROOT, read_json
from lvlib.experiments.scheduling_study import WIND_CASE, controller_from_payload, design_weights, scenario
from lvlib.experiments.vmc_study import flyable_guidance
from lvlib.flight.controller import FlightController, flight_controller
from lvlib.flight.handover import ramped_handover
from lvlib.flight.plan import CommandPlan, command_plan
from lvlib.flight.result import Flight6
from lvlib.flight.simulator import FlightOptions, FlightSimulator
from lvlib.models.mass_properties import default_layout
from lvlib.models.rigid6 import Rigid6Model, default_modes
from lvlib.models.scenario import default_scenario
from lvlib.scheduling.polytopic import polytopic_controller
from lvlib.trajectory.problem import RATE_MAX
from lvlib.trajectory.result import Guidance

__all__ = ["CONTROLLERS", "CONTROLLER_LABELS", "flight_rate", "case4_guidance", "case4_plan", "case4_model",
           "case4_controller", "case4_simulator", "case_plan", "case_simulator", "history", "HANDOVER_RATE",
           "reference_model", "ramped_simulator"]

#: The controllers flown, in the order of the comparison.
CONTROLLERS: tuple[str, ...] = ("hinf", "lqi", "single")
#: Their labels in tables and legends.
CONTROLLER_LABELS: dict[str, str] = {"hinf": "scheduled H-inf", "lqi": "scheduled LQI",
                                     "single": "single H-inf (max-pole vertex)"}

#: Ramp rate of the ramped hand-over [rad/s]: the command-rate bound of Chapter 3 (2 deg/s), the rate
#: the guidance itself may move at, so that the hand-over is no faster than the guidance it joins.
HANDOVER_RATE: float = RATE_MAX

VERTICES_FILE = "data/scheduling_vertices.json"
DISCRETE_FILE = "data/scheduling_discrete.json"


def flight_rate() -> float:
    """The controller rate of section 4.4 part 1 [Hz] (the rate rule's choice, ``data/scheduling_discrete.json``).

    Returns
    -------
    float
        Samples per second.
    """
    return float(read_json(ROOT / DISCRETE_FILE)["chosen_rate"])


def case4_guidance() -> Guidance:
    """The guidance flown: Chapter 3's flyable sequential-VMC guidance of wind case 4.

    Returns
    -------
    Guidance
        :func:`lvlib.experiments.vmc_study.flyable_guidance` of :data:`WIND_CASE` (linear interpolant).
    """
    return flyable_guidance(WIND_CASE)


@lru_cache(maxsize=4)
def case4_plan(dt: float | None = None) -> CommandPlan:
    """The command from lift-off at the controller's samples (cached).

    Parameters
    ----------
    dt : float, optional
        Sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    CommandPlan
        :func:`lvlib.flight.command_plan` of the case-4 guidance to ``t_f``.
    """
    return command_plan(scenario(), case4_guidance(), 1.0 / flight_rate() if dt is None else dt)


@lru_cache(maxsize=8)
def case_plan(case: int, dt: float | None = None) -> CommandPlan:
    """The command from lift-off in a wind case of section 3.3, with that case's flyable guidance (cached).

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case.
    dt : float, optional
        Sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    CommandPlan
        :func:`lvlib.flight.command_plan` of :func:`lvlib.experiments.vmc_study.flyable_guidance`.

    Raises
    ------
    ValueError
        A case that is not 1, 2, 3 or 4.
    """
    if isinstance(case, bool) or case not in (1, 2, 3, 4):
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    return command_plan(default_scenario(case), flyable_guidance(case), 1.0 / flight_rate() if dt is None else dt)


def case_simulator(case: int, controller: str = "hinf", options: FlightOptions | None = None,
                   dt: float | None = None) -> FlightSimulator:
    """The compiled nominal flight in a wind case: its flyable guidance, the case-4 controllers.

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case of section 3.3 (4: :func:`case4_simulator`).
    controller : {'hinf', 'lqi', 'single'}
        Which controller (designed along the case-4 ascent, :data:`CONTROLLERS`).
    options : FlightOptions, optional
        Step and backend.
    dt : float, optional
        Controller sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    FlightSimulator
        The simulator.

    Raises
    ------
    ValueError
        An unknown case or controller.
    """
    if isinstance(case, bool) or case not in (1, 2, 3, 4):
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    K = case4_controller(controller, dt)
    model = Rigid6Model(default_scenario(case), default_layout(), default_modes())
    return FlightSimulator(model, case_plan(case, K.dt), K, FlightOptions() if options is None else options)


def case4_model() -> Rigid6Model:
    """The vehicle flown: the calibrated layout and three bending modes per plane, in wind case 4.

    Returns
    -------
    Rigid6Model
        With :func:`lvlib.models.mass_properties.default_layout` and
        :func:`lvlib.models.rigid6.default_modes`.
    """
    return Rigid6Model(scenario(), default_layout(), default_modes())


def case4_controller(controller: str = "hinf", dt: float | None = None) -> FlightController:
    """One of :data:`CONTROLLERS`, sampled at ``dt`` from lift-off to ``t_f``.

    Parameters
    ----------
    controller : {'hinf', 'lqi', 'single'}
        Which controller.
    dt : float, optional
        Sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    FlightController
        Per-step matrices (the single controller: constant).

    Raises
    ------
    ValueError
        An unknown controller name.
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    dt = 1.0 / flight_rate() if dt is None else dt
    ver = read_json(ROOT / VERTICES_FILE)
    label = CONTROLLER_LABELS[controller]
    if controller == "single":
        K = controller_from_payload(ver["single"]["K"])
    else:
        K = polytopic_controller([controller_from_payload(v["K"]) for v in ver[controller]], ver["vertex_times"],
                                 name=label)
    return flight_controller(K, dt, float(scenario().tf), name=label)


def case4_simulator(controller: str = "hinf", options: FlightOptions | None = None, dt: float | None = None
                    ) -> FlightSimulator:
    """The compiled nominal case-4 flight of one controller (guidance, vehicle, actuator, sensor as stated).

    Parameters
    ----------
    controller : {'hinf', 'lqi', 'single'}
        Which controller (:data:`CONTROLLERS`).
    options : FlightOptions, optional
        Step and backend (default :class:`lvlib.flight.FlightOptions`).
    dt : float, optional
        Controller sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    FlightSimulator
        ``.fly()`` flies the nominal flight; ``.fly_batch(P)`` many.

    Raises
    ------
    ValueError
        An unknown controller name.
    """
    K = case4_controller(controller, dt)
    return FlightSimulator(case4_model(), case4_plan(K.dt), K, FlightOptions() if options is None else options)


def reference_model() -> control.TransferFunction:
    """The reference model ``M(s)`` of the H-infinity vertex designs (section 4.3.3, the weights of part 1).

    Returns
    -------
    control.TransferFunction
        ``M`` of :func:`lvlib.experiments.scheduling_study.design_weights`.
    """
    return design_weights().M


def ramped_simulator(controller: str = "hinf", rate: float = HANDOVER_RATE, options: FlightOptions | None = None,
                     dt: float | None = None) -> FlightSimulator:
    """The nominal case-4 flight with the ramped hand-over (this book's variant), one controller.

    Parameters
    ----------
    controller : {'hinf', 'lqi', 'single'}
        Which controller (:data:`CONTROLLERS`).
    rate : float
        Ramp rate per axis [rad/s] (:data:`HANDOVER_RATE`).
    options : FlightOptions, optional
        Step and backend.
    dt : float, optional
        Controller sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    FlightSimulator
        As :func:`case4_simulator`, the plan's hand-over ramped (:func:`lvlib.flight.ramped_handover`).

    Raises
    ------
    ValueError
        An unknown controller name, a bad rate.
    """
    K = case4_controller(controller, dt)
    return FlightSimulator(case4_model(), ramped_handover(case4_plan(K.dt), rate), K,
                           FlightOptions() if options is None else options)


def history(flight: Flight6, step: int = 20) -> dict:
    """A flight's histories every ``step`` samples, as plain lists (degrees for angles).

    Parameters
    ----------
    flight : Flight6
        The flight.
    step : int
        Decimation, >= 1 (20: every 0.1 s at 200 Hz).

    Returns
    -------
    dict
        ``t`` [s]; ``theta_cmd``, ``psi_cmd``, ``theta``, ``psi``, ``phi``, ``alpha``, ``beta``,
        ``error_pitch``, ``error_yaw``, ``delta_y``, ``delta_z``, ``delta_cmd_y``, ``delta_cmd_z``
        [deg]; ``rate_y``, ``rate_z`` [deg/s]; ``bending_pitch``, ``bending_yaw`` [deg];
        ``gimbal_bending_z``, ``gimbal_bending_y`` [mm]; ``qalpha`` [Pa rad]; ``r`` [m] and ``v``
        [m/s] as lists of triples.

    Raises
    ------
    ValueError
        A ``step`` below 1.
    """
    if isinstance(step, bool) or not isinstance(step, (int, np.integer)) or step < 1:
        raise ValueError(f"step must be an integer >= 1, got {step!r}")
    idx = np.arange(0, flight.t.size, step)
    if idx[-1] != flight.t.size - 1:
        idx = np.append(idx, flight.t.size - 1)
    o, d = flight.outputs, np.degrees

    def lst(a, digits=5):
        return [round(float(x), digits) for x in np.asarray(a)[idx]]

    out = {"t": lst(flight.t, 4), "theta_cmd": lst(d(flight.theta_cmd)), "psi_cmd": lst(d(flight.psi_cmd)),
           "phi": lst(d(flight.euler[:, 0])), "theta": lst(d(flight.euler[:, 1])), "psi": lst(d(flight.euler[:, 2])),
           "qalpha": lst(o["qalpha"], 2)}
    for k in ("alpha", "beta", "error_pitch", "error_yaw", "delta_cmd_y", "delta_cmd_z", "bending_pitch",
              "bending_yaw"):
        out[k] = lst(d(o[k]))
    out["delta_y"], out["delta_z"] = lst(d(flight.delta[:, 0])), lst(d(flight.delta[:, 1]))
    out["rate_y"], out["rate_z"] = lst(d(flight.delta_rate[:, 0]), 4), lst(d(flight.delta_rate[:, 1]), 4)
    out["gimbal_bending_z"] = lst(1e3 * o["gimbal_bending_z"], 4)
    out["gimbal_bending_y"] = lst(1e3 * o["gimbal_bending_y"], 4)
    out["r"] = [[round(float(x), 3) for x in row] for row in flight.r[idx]]
    out["v"] = [[round(float(x), 4) for x in row] for row in flight.v[idx]]
    return out
