"""Section 4.4 part 2 revisited: the 6-DOF loop flown as a control designer would fly it (this book's study).

The choices, stated before any flight (Chapter 4d prints them beside the results):

* **The guidance**: the flown guidance of Chapter 3b (:func:`lvlib.experiments.smooth_study.flown_guidance`:
  twice differentiable, continuous in attitude and rate with the vertical flight, so the hand-over at
  ``t_0`` needs no blend); for comparison the dissertation's own guidance, the sequential VMC as published
  (20 nodes, not polished), flown as section 4.4 flies it (the raw guidance as the command).
* **The command path** (:data:`COMMAND_PATHS`): ``'shaped'``, the inverse reference model on the flown
  guidance (:func:`lvlib.flight.shaping.shaped_plan`), for the H-infinity controllers, whose response to ``r``
  is designed to be ``M r``; ``'raw'``, the guidance itself as the command (the LQI, which has no reference
  model and whose integral action tracks ``r`` directly, and the rejected alternative for H-infinity);
  ``'advanced'``, the raw guidance advanced by ``M``'s ramp lag ``2 zeta / w`` (a rejected alternative).
* **The criteria** (:func:`criteria`): the pointing error against the guidance (not against ``M r``), from
  ``t_0`` plus ``M``'s 2 % step-response settling time (computed, not chosen), bounded by 2 deg; gimbal
  deflection and rate within 80 % of the actuator's limits; ``Q alpha_T`` within Table 3.1's 2600 Pa rad;
  the bending rotation at the sensor within 0.2 deg.  The bounds are those of
  :data:`lvlib.flight.CRITERIA` with their reasons (:mod:`lvlib.flight.params`); only the window's start is
  new, because the command no longer steps at ``t_0``.

Book code: ``scripts/flight_shaped.py`` and ``book/04d_flight.ipynb`` call these.
"""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

from lvlib.experiments import flight_study as fs
from lvlib.experiments.provenance import ROOT, read_json
from lvlib.experiments.scheduling_study import controller_from_payload
from lvlib.experiments.smooth_study import flown_guidance
from lvlib.experiments.vmc_study import TABLE_3_3_CASES, guidance_from_record
from lvlib.flight.controller import FlightController, flight_controller
from lvlib.flight.params import CRITERIA, Criteria
from lvlib.flight.plan import CommandPlan, command_plan
from lvlib.flight.shaping import reference_model_parameters, settling_time, shaped_plan
from lvlib.flight.simulator import FlightOptions, FlightSimulator
from lvlib.models.mass_properties import default_layout
from lvlib.models.rigid6 import Rigid6Model, default_modes
from lvlib.models.scenario import default_scenario
from lvlib.scheduling.polytopic import polytopic_controller
from lvlib.trajectory.result import Guidance

__all__ = ["COMMAND_PATHS", "GUIDANCES", "CONTROLLERS", "CONTROLLER_LABELS", "criteria", "published_guidance", "plan",
           "controller_for", "simulator", "settle_window"]

#: the command paths compared
COMMAND_PATHS: tuple[str, ...] = ("shaped", "raw", "advanced")
#: the guidances flown
GUIDANCES: tuple[str, ...] = ("flown", "published")
#: the controllers flown: those of the first flights and the scheduled H-infinity with weight set 2 (the comparison
#: of part 1's choice of set 1)
CONTROLLERS: tuple[str, ...] = (*fs.CONTROLLERS, "hinf2")
CONTROLLER_LABELS: dict[str, str] = {**fs.CONTROLLER_LABELS, "hinf2": "scheduled H-inf, weight set 2"}
VMC_CASES_FILE = "data/vmc_cases.json"
SET2_FILE = "data/scheduling_set2.json"


def settle_window() -> float:
    """Start of the attitude criterion's window after ``t_0`` [s]: ``M``'s 2 % step-response settling time.

    Returns
    -------
    float
        Seconds.
    """
    return settling_time(fs.reference_model())


def criteria() -> Criteria:
    """The criteria of the flights (module docstring): :data:`lvlib.flight.CRITERIA` with the window from ``M``.

    Returns
    -------
    Criteria
        ``settle_after_turn`` = :func:`settle_window`.
    """
    return replace(CRITERIA, settle_after_turn=settle_window(),
                   provenance="lvlib.flight.CRITERIA; the window's start from M's step response "
                              "(lvlib.experiments.shaped_flight)")


def published_guidance(case: int) -> Guidance:
    """The dissertation's guidance of a wind case: sequential VMC as published, 20 nodes, not polished.

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case.

    Returns
    -------
    Guidance
        Its Lagrange interpolant (``data/vmc_cases.json``, Chapter 3a).
    """
    if isinstance(case, bool) or case not in TABLE_3_3_CASES:
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    return guidance_from_record(read_json(ROOT / VMC_CASES_FILE)["runs"][f"published/{case}"]["guidance"])


@lru_cache(maxsize=32)
def plan(case: int, guidance: str = "flown", path: str = "shaped", dt: float | None = None) -> CommandPlan:
    """The command plan of a wind case, guidance and command path (cached).

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case.
    guidance : {'flown', 'published'}
        The flown guidance of Chapter 3b, or the sequential VMC as published.
    path : {'shaped', 'raw', 'advanced'}
        The command path (:data:`COMMAND_PATHS`; ``'shaped'`` needs the flown guidance).
    dt : float, optional
        Sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    CommandPlan
        Its ``theta_guid, psi_guid`` are the guidance (what the flight is judged against).
    """
    if isinstance(case, bool) or case not in TABLE_3_3_CASES:
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    if guidance not in GUIDANCES:
        raise ValueError(f"guidance: expected one of {GUIDANCES}, got {guidance!r}")
    if path not in COMMAND_PATHS:
        raise ValueError(f"path: expected one of {COMMAND_PATHS}, got {path!r}")
    dt = 1.0 / fs.flight_rate() if dt is None else dt
    sc = default_scenario(case)
    g = flown_guidance(case) if guidance == "flown" else published_guidance(case)
    M = fs.reference_model()
    if path == "shaped":
        if guidance != "flown":
            raise ValueError("path='shaped' needs the flown guidance (two derivatives)")
        return shaped_plan(sc, g, dt, M)
    raw = command_plan(sc, g, dt)
    if path == "raw":
        return raw
    w, zeta = reference_model_parameters(M)
    lead = 2.0 * zeta / w
    t = raw.t
    th, ps = g(t + lead)
    turn = t >= raw.t0 - 1e-12
    return replace(raw, theta_cmd=th * turn, psi_cmd=ps * turn, theta_guid=raw.theta_cmd, psi_guid=raw.psi_cmd)


def controller_for(name: str = "hinf", dt: float | None = None) -> FlightController:
    """One of :data:`CONTROLLERS`, sampled at ``dt`` from lift-off to ``t_f``.

    Parameters
    ----------
    name : str
        ``'hinf2'`` (the nine weight-set-2 vertex designs of part 1, ``data/scheduling_set2.json``,
        interpolated by eq. 4.38) or one of :data:`lvlib.experiments.flight_study.CONTROLLERS`.
    dt : float, optional
        Sample period [s]; default ``1 / flight_rate()``.

    Returns
    -------
    FlightController
        Per-step matrices.
    """
    if name not in CONTROLLERS:
        raise ValueError(f"name: controller must be one of {CONTROLLERS}, got {name!r}")
    if name != "hinf2":
        return fs.case4_controller(name, dt)
    dt = 1.0 / fs.flight_rate() if dt is None else dt
    s2 = read_json(ROOT / SET2_FILE)
    K = polytopic_controller([controller_from_payload(v["K"]) for v in s2["set2"]], s2["vertex_times"],
                             name=CONTROLLER_LABELS[name])
    return flight_controller(K, dt, float(default_scenario(4).tf), name=CONTROLLER_LABELS[name])


def simulator(case: int, controller: str = "hinf", guidance: str = "flown", path: str = "shaped",
              options: FlightOptions | None = None) -> FlightSimulator:
    """The compiled nominal flight of a wind case, controller, guidance and command path, on :func:`criteria`.

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case.
    controller : str
        One of :data:`CONTROLLERS`.
    guidance : {'flown', 'published'}
        Which guidance.
    path : {'shaped', 'raw', 'advanced'}
        Which command path.
    options : FlightOptions, optional
        Step and backend.

    Returns
    -------
    FlightSimulator
        ``.fly()`` flies it.
    """
    K = controller_for(controller)
    model = Rigid6Model(default_scenario(case), default_layout(), default_modes())
    return FlightSimulator(model, plan(case, guidance, path, K.dt), K, FlightOptions() if options is None else options,
                           criteria())
