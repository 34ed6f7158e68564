"""Bad inputs to every public callable of lvlib.models.

Each case names the argument the error message must mention (see ``tests/badinput.py``).
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from badinput import Bad, run

from lvlib.models import aerodynamics, backend, dynamics, frames, mass_properties, propulsion, rigid6, scenario, wind
from lvlib.models.atmosphere import atmosphere  # (lvlib.models.atmosphere is also the function's name)

SC = scenario.default_scenario(1)
TB = SC.vehicle.throttle
NAN3 = np.array([np.nan, 0.0, 0.0])

M = "lvlib.models."
CASES = [
    # mass layout and the 6-DOF model (imported by module path in the chapters)
    Bad(M + "mass_properties.default_layout", lambda: mass_properties.default_layout(calibrated="yes"), "calibrated",
        TypeError),
    Bad(M + "mass_properties.mass_properties", lambda: mass_properties.mass_properties("x", SC.vehicle, 0.0),
        "layout must be a VehicleLayout", TypeError),
    Bad(M + "mass_properties.mass_properties",
        lambda: mass_properties.mass_properties(mass_properties.default_layout(), SC.vehicle, np.nan),
        "t must be finite", label="t nan"),
    Bad(M + "mass_properties.calibrate_layout", lambda: mass_properties.calibrate_layout("x", SC, None),
        "layout must be a VehicleLayout", TypeError),
    Bad(M + "rigid6.Rigid6Model", lambda: rigid6.Rigid6Model("sc"), "scenario: expected a", TypeError),
    Bad(M + "rigid6.Rigid6Model", lambda: rigid6.Rigid6Model(SC, modes="m"), "modes must be a ModalData", TypeError,
        label="modes"),
    # aerodynamics
    Bad(M + "aerodynamics.AeroTable", lambda: aerodynamics.AeroTable(mach=(0.0, 2.0, 1.0), cd=(0.3,) * 3,
                                                                     cn_alpha=(2.0,) * 3), "mach"),
    Bad(M + "aerodynamics.AeroTable", lambda: aerodynamics.AeroTable(mach=(0.0, 1.0, 2.0), cd=(0.3, -0.1, 0.3),
                                                                     cn_alpha=(2.0,) * 3), "cd", label="cd"),
    Bad(M + "aerodynamics.AeroTable", lambda: SC.vehicle.aero.drag_coefficient(11.0), r"\bM\b", label="M"),
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data(np.ones((4, 2)), 1.2, 340.0), "v_rel_vec"),
    Bad(M + "aerodynamics.aero_angles", lambda: aerodynamics.aero_angles((1.0, 0.0)), "v_rel_body"),
    Bad(M + "aerodynamics.aero_angles", lambda: aerodynamics.aero_angles((1.0, 0.0, 0.0), xp=np), r"\bxp\b",
        TypeError, label="xp"),
    # atmosphere
    Bad(M + "atmosphere.atmosphere", lambda: atmosphere(-1.0), r"\bh\b.*altitude"),
    Bad(M + "atmosphere.atmosphere", lambda: atmosphere("high"), r"\bh\b", TypeError, label="type"),
    # backend
    Bad(M + "backend.Backend", lambda: backend.Backend("torch", SimpleNamespace()), "name"),
    Bad(M + "backend.Backend", lambda: backend.Backend("numpy", {"sin": np.sin}), r"\bns\b", TypeError,
        label="ns"),
    # frames
    Bad(M + "frames.body_axis", lambda: frames.body_axis(0.1, 0.0, xp="numpy"), r"\bxp\b", TypeError),
    Bad(M + "frames.dcm_body_from_inertial", lambda: frames.dcm_body_from_inertial(0.0, np.nan, 0.0), "theta"),
    Bad(M + "frames.euler_rates", lambda: frames.euler_rates(0.0, np.pi / 2, 0.0, 0.1, 0.1, 0.1), "theta"),
    # propulsion
    Bad(M + "propulsion.ThrottleBucket", lambda: propulsion.ThrottleBucket(level=0.0), "level"),
    Bad(M + "propulsion.ThrottleBucket", lambda: propulsion.ThrottleBucket(ramp=np.nan), "ramp", label="ramp"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(20.0, 1e5, 3e6, 3.0, 0.955), "schedule", TypeError),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(20.0, 2e5, 3e6, 290.0, None), "schedule", TypeError),
    Bad(M + "propulsion.mass_flow", lambda: propulsion.mass_flow(20.0, 3e6, 290.0, "bucket"), "schedule", TypeError),
    # wind
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(width=0.0), "width"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(5), "case"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(2, peak=np.inf), "peak", label="peak"),
    # scenario
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(m0=-1.0), "m0"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(t_vac=1.0e6), "thrust", label="weight"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(t_vertical=130.0), "t_vertical"),
    Bad(M + "scenario.Scenario", lambda: scenario.Scenario(wind=None), "wind", TypeError),
    Bad(M + "scenario.Scenario", lambda: SC.with_wind({"peak_y": 3.0}), "wind", TypeError, label="with_wind"),
    Bad(M + "scenario.default_scenario", lambda: scenario.default_scenario(0), "case"),
    # dynamics
    Bad(M + "dynamics.forces3", lambda: dynamics.forces3(SC.vehicle, 20.0, 1e3, (1.0, 0.0, 0.0), 0.0, 0.0),
        r"\bsc\b", TypeError),
    Bad(M + "dynamics.forces3", lambda: dynamics.forces3(SC, 20.0, 1e3, (1.0, 0.0), 0.0, 0.0), r"\bv\b",
        label="v"),
    Bad(M + "dynamics.body_air_velocity", lambda: dynamics.body_air_velocity(0.0, 0.0, (1.0, 2.0)), "v_rel"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, 20.0, np.zeros(5), 0.0, 0.0), r"\bx\b"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, 20.0, [-5.0, 0, 0, 100, 0, 0], 0.0, 0.0), "altitude",
        label="altitude"),
    Bad(M + "dynamics.rhs3_function", lambda: dynamics.rhs3_function(SC.vehicle), r"\bsc\b", TypeError),
    Bad(M + "dynamics.forces3", lambda: dynamics.forces3(SC, 20.0, 1e3, (1.0, 0.0, 0.0), 0.0, 0.0, wind=3.0), "wind",
        TypeError, label="wind"),
    Bad(M + "wind.jet_shape", lambda: wind.jet_shape(1e3, 11e3, 4e3, xp="numpy"), r"\bxp\b", TypeError),
    Bad(M + "dynamics.rhs3_symbolic", lambda: dynamics.rhs3_symbolic(SC, 20.0, np.zeros((5, 1)), 0.0, 0.0),
        r"\bx\b"),
    Bad(M + "dynamics.evaluate3", lambda: dynamics.evaluate3(SC, [20.0, 30.0], np.ones((3, 3)), np.ones((2, 3)),
                                                             0.0, 0.0), r"\br\b"),
    Bad(M + "dynamics.evaluate3", lambda: dynamics.evaluate3(SC, [20.0, 30.0], np.ones((2, 3)), np.ones((2, 3)),
                                                             np.zeros(3), 0.0), "theta", label="theta"),
    Bad(M + "dynamics.initial_state", lambda: dynamics.initial_state({"t0": 10.0}), r"\bsc\b", TypeError),
    Bad(M + "dynamics.attitude_from_acceleration",
        lambda: dynamics.attitude_from_acceleration((0.0, 0.0, -1.0), 1e6, 1e5, 9.8, clip=1.5), "clip"),
    Bad(M + "dynamics.attitude_from_acceleration",
        lambda: dynamics.attitude_from_acceleration((0.0, 0.0), 1e6, 1e5, 9.8), "accel", label="accel"),
    Bad(M + "dynamics.attitude_from_acceleration",
        lambda: dynamics.attitude_from_acceleration((0.0, 0.0, -1.0), 1e6, 1e5, 9.8, form="atan"), "form",
        label="form"),
    Bad(M + "dynamics.guidance_from_acceleration",
        lambda: dynamics.guidance_from_acceleration(np.array([[-20.0, 0.0, 0.0]]), [1e6], [1e5], 9.8), "accel"),
    Bad(M + "dynamics.guidance_from_acceleration",
        lambda: dynamics.guidance_from_acceleration(np.ones((2, 2)), [1e6] * 2, [1e5] * 2, 9.8), "accel",
        label="shape"),
    Bad(M + "dynamics.qalpha_squared_symbolic", lambda: dynamics.qalpha_squared_symbolic(1.0, (1.0, 0.0)), "v_body"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
