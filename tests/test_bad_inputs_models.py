"""Bad inputs to every public callable of lvlib.models.

Each case names the argument the error message must mention (see ``tests/badinput.py``).
"""
from __future__ import annotations

import warnings
from types import SimpleNamespace

import numpy as np
import pytest
from badinput import Bad, run

from lvlib.models import aerodynamics, backend, dynamics, frames, mass_properties, propulsion, rigid6, scenario, wind
from lvlib.models.atmosphere import atmosphere  # (lvlib.models.atmosphere is also the function's name)

SC = scenario.default_scenario(1)
VEH = SC.vehicle
TB = VEH.throttle
NAN3 = np.array([np.nan, 0.0, 0.0])
X6 = [1_000.0, 0.0, 0.0, 100.0, 0.0, 0.0]      # a valid 3-DOF state (1 km up, 100 m/s)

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
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data((100.0, 0.0, 0.0), 1.2, 0.0),
        r"^a: the speed of sound must be finite and > 0 \[m/s\], got 0\.0", label="a 0"),
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data((100.0, 0.0, 0.0), 1.2, np.inf),
        r"^a: the speed of sound must be finite", label="a inf"),
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data((100.0, 0.0, 0.0), -0.1, 340.0),
        r"rho: the density must be finite and >= 0 \[kg/m\^3\], got -0\.1", label="rho negative"),
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data((100.0, 0.0, 0.0), "1.2", 340.0),
        r"rho must be real numbers, got str", TypeError, label="rho type"),
    Bad(M + "aerodynamics.air_data", lambda: aerodynamics.air_data(NAN3, 1.2, 340.0),
        r"v_rel_vec: the air-relative velocity must be finite", label="v_rel nan"),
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
    Bad(M + "propulsion.ThrottleBucket", lambda: propulsion.ThrottleBucket(level="0.9"),
        r"ThrottleBucket: level must be a real number, got str", TypeError, label="level type"),
    Bad(M + "propulsion.ThrottleBucket", lambda: propulsion.ThrottleBucket(t_down=30.0, ramp=5.0, t_up=32.0),
        r"ThrottleBucket: need t_down \+ ramp <= t_up, got t_down = 30\.0, ramp = 5\.0, t_up = 32\.0",
        label="order"),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(2000.0, VEH.m0, VEH.t_vac, VEH.isp, TB),
        r"t must be in \[0, 191\.\d+\) s: the mass of the model reaches 0 then, got t up to 2000\.0",
        label="t burn-out"),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(np.array([10.0, np.inf]), VEH.m0, VEH.t_vac, VEH.isp, TB),
        r"t must be finite and >= 0", label="t inf"),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(-10.0, VEH.m0, VEH.t_vac, VEH.isp, TB),
        r"t must be finite and >= 0 \(time since lift-off \[s\]\), got -10\.0", label="t negative"),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(np.array([1.0, np.nan]), VEH.m0, VEH.t_vac, VEH.isp, TB),
        r"t must be finite and >= 0", label="t nan"),
    Bad(M + "propulsion.mass", lambda: propulsion.mass(10.0, -2e5, VEH.t_vac, VEH.isp, TB),
        r"m0 must be in \(0, inf\), got -200000\.0", label="m0"),
    Bad(M + "propulsion.mass_flow", lambda: propulsion.mass_flow(20.0, VEH.t_vac, 0.0, TB),
        r"isp must be in \(0, inf\), got 0\.0", label="isp 0"),
    Bad(M + "propulsion.mass_flow", lambda: propulsion.mass_flow(20.0, "3 MN", VEH.isp, TB),
        r"t_vac must be a real number, got str", TypeError, label="t_vac type"),
    Bad(M + "propulsion.mass_flow", lambda: propulsion.mass_flow(np.nan, VEH.t_vac, VEH.isp, TB),
        r"t must be finite and >= 0", label="t nan"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(20.0, np.nan, VEH.t_vac, VEH.exit_area, TB),
        r"p_ambient must be finite and >= 0 \(ambient pressure \[Pa\]\), got nan", label="p nan"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(20.0, np.array([1e5, -1.0]), VEH.t_vac, VEH.exit_area, TB),
        r"p_ambient must be finite and >= 0", label="p negative"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(20.0, 1e5, VEH.t_vac, -3.0, TB),
        r"exit_area must be in \[0, inf\), got -3\.0", label="exit_area"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(20.0, 1e5, np.inf, VEH.exit_area, TB),
        r"t_vac must be finite, got inf", label="t_vac inf"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust(-1.0, 1e5, VEH.t_vac, VEH.exit_area, TB),
        r"t must be finite and >= 0", label="t negative"),
    Bad(M + "propulsion.thrust", lambda: propulsion.thrust("20 s", 1e5, VEH.t_vac, VEH.exit_area, TB),
        r"t must be a number or an array of numbers, got str", TypeError, label="t type"),
    # wind
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(width=0.0), "width"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(5), "case"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(2, peak=np.inf), "peak", label="peak"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(2, peak=1e6), r"peak must be in \[-200, 200\], got 1000000\.0",
        label="peak 1e6"),
    Bad(M + "wind.wind_case", lambda: wind.wind_case(4, peak="30"), r"peak must be a real number, got str", TypeError,
        label="peak type"),
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(h_peak=-1.0),
        r"WindProfile: h_peak must be in \[0, inf\), got -1\.0", label="h_peak"),
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(peak_y=-250.0),
        r"WindProfile: peak_y must be in \[-200, 200\], got -250\.0", label="peak_y"),
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(peak_z=np.nan), r"WindProfile: peak_z must be finite",
        label="peak_z nan"),
    Bad(M + "wind.WindProfile", lambda: wind.WindProfile(width="4 km"),
        r"WindProfile: width must be a real number, got str", TypeError, label="width type"),
    Bad(M + "wind.jet_shape", lambda: wind.jet_shape(1e3, 11e3, 0.0),
        r"width must be finite and > 0 \[m\].*got 0\.0", label="width 0"),
    Bad(M + "wind.jet_shape", lambda: wind.jet_shape(1e3, 11e3, np.array([4e3, -1.0])),
        r"width must be finite and > 0", label="width array"),
    # scenario
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(m0=-1.0), "m0"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(t_vac=1.0e6), "thrust", label="weight"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(m0="200t"), r"Vehicle: m0 must be a real number, got str",
        TypeError, label="m0 type"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(isp=np.nan), r"Vehicle: isp must be finite, got nan",
        label="isp"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(s_ref=0.0), r"Vehicle: s_ref must be in \(0, inf\), got 0\.0",
        label="s_ref"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(exit_area=-1.0),
        r"Vehicle: exit_area must be in \[0, inf\), got -1\.0", label="exit_area"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(t_vac=True), r"Vehicle: t_vac must be a real number, got bool",
        TypeError, label="t_vac bool"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(throttle=0.955),
        r"Vehicle: throttle must be a ThrottleBucket, got float", TypeError, label="throttle"),
    Bad(M + "scenario.Vehicle", lambda: scenario.Vehicle(aero={"cd": 0.3}),
        r"Vehicle: aero must be an AeroTable, got dict", TypeError, label="aero"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(t_vertical=130.0), "t_vertical"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(theta0_max=np.nan),
        r"Mission: theta0_max must be finite, got nan", label="theta0_max nan"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(theta0_max=2.0),
        r"Mission: theta0_max must be in \(0, 1\.5708\), got 2\.0", label="theta0_max"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(qalpha_max=-5),
        r"Mission: qalpha_max must be in \(0, inf\), got -5", label="qalpha_max"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(qalpha_max="2600"),
        r"Mission: qalpha_max must be a real number, got str", TypeError, label="qalpha_max type"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(g=0), r"Mission: g must be in \(0, inf\), got 0", label="g"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(r_f=(57_000.0, 35_000.0)),
        r"Mission: r_f must have 3 components \(final position \(X, Y, Z\) \[m\]\), got 2", label="r_f"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(v_f=(1200.0, 1200.0)),
        r"Mission: v_f must have 3 components .*, got 2", label="v_f"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(r_f=(57_000.0, np.nan, 35_000.0)),
        r"Mission: r_f\[1\] must be finite, got nan", label="r_f nan"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(r_f="57 km up"),
        r"Mission: r_f must be a sequence of 3 real numbers .*, got str", TypeError, label="r_f type"),
    Bad(M + "scenario.Mission", lambda: scenario.Mission(v_f=(1200.0, "0", 1200.0)),
        r"Mission: v_f\[1\] must be a real number, got str", TypeError, label="v_f entry type"),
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
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, 20.0, X6, np.nan, 0.0), r"theta must be finite, got nan",
        label="theta nan"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, 20.0, X6, 0.0, np.inf), r"psi must be finite, got inf",
        label="psi inf"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, 130.0, X6, 0.0, 0.0),
        r"t must be in the flight \[0, t_f\] = \[0, 125\] s, got 130\.0", label="t after t_f"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, -1.0, X6, 0.0, 0.0), r"t must be in the flight \[0, t_f\]",
        label="t negative"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, np.nan, X6, 0.0, 0.0), r"t must be finite, got nan",
        label="t nan"),
    Bad(M + "dynamics.rhs3", lambda: dynamics.rhs3(SC, "20 s", X6, 0.0, 0.0), r"t must be a real number, got str",
        TypeError, label="t type"),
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
    Bad(M + "dynamics.guidance_from_acceleration",
        lambda: dynamics.guidance_from_acceleration(np.array([[1.0, 0.0, -1.0]]), [1e6], [0.0], 9.8),
        r"m: the mass must be finite and > 0 \[kg\], got min 0\.0", label="m 0"),
    Bad(M + "dynamics.guidance_from_acceleration",
        lambda: dynamics.guidance_from_acceleration(np.array([[1.0, 0.0, -1.0]]), [1e6], [np.nan], 9.8),
        r"m: the mass must be finite and > 0", label="m nan"),
    Bad(M + "dynamics.guidance_from_acceleration",
        lambda: dynamics.guidance_from_acceleration(np.array([[1.0, 0.0, -1.0]]), [1e6], [1e5], 0.0),
        r"g must be in \(0, inf\), got 0\.0", label="g 0"),
    # rigid6 and mass_properties checks refactored onto lvlib.util.checks
    Bad(M + "rigid6.State6", lambda: rigid6.State6(3.0), r"n_modes must be an integer, got float", TypeError,
        label="n_modes type"),
    Bad(M + "rigid6.Perturbation6", lambda: rigid6.Perturbation6(isp_scale=0.0),
        r"Perturbation6: isp_scale must be in \(0, inf\), got 0\.0", label="isp_scale"),
    Bad(M + "rigid6.Perturbation6", lambda: rigid6.Perturbation6(wind=(0.0, 1e3, 11e3, 4e3)),
        r"Perturbation6: wind_peak_z must be in \[-200, 200\], got 1000\.0", label="wind peak"),
    Bad(M + "rigid6.Perturbation6", lambda: rigid6.Perturbation6(wind=(0.0, 30.0, -5.0, 4e3)),
        r"Perturbation6: wind_h_peak must be in \[0, inf\), got -5\.0", label="wind h_peak"),
    Bad(M + "mass_properties.Body", lambda: mass_properties.Body("engine", -1.0, 0.0, 2.0, 1.0),
        r"Body 'engine': mass must be in \(0, inf\), got -1\.0"),
    Bad(M + "dynamics.qalpha_squared_symbolic", lambda: dynamics.qalpha_squared_symbolic(1.0, (1.0, 0.0)), "v_body"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)


# ---------------------------------------------------------------- documented behaviours
def test_aero_angles_are_zero_at_zero_airspeed():
    """Zero airspeed (lift-off from rest in calm air): alpha = beta = alpha_T = 0, no NaN, no warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert aerodynamics.aero_angles((0.0, 0.0, 0.0)) == (0.0, 0.0, 0.0)
        u, v, w = np.array([0.0, 100.0]), np.array([0.0, 10.0]), np.array([0.0, -5.0])
        a, b, at = aerodynamics.aero_angles((u, v, w))
    # the moving sample is exactly the formulas of the docstring
    a1, b1, at1 = aerodynamics.aero_angles((100.0, 10.0, -5.0))
    assert (a[0], b[0], at[0]) == (0.0, 0.0, 0.0)
    assert (a[1], b[1], at[1]) == (a1, b1, at1)
    assert a1 == np.arctan2(-5.0, 100.0) and b1 == np.arcsin(10.0 / np.sqrt(100.0**2 + 10.0**2 + 5.0**2))


def test_flight_quantities_at_rest_are_finite():
    """evaluate3 at lift-off from rest in calm air (as ascent_flight samples it): no NaN, zero load."""
    fl = dynamics.evaluate3(SC, [0.0, 1.0], np.zeros((2, 3)), [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]], 0.0, 0.0)
    assert (fl.alpha[0], fl.beta[0], fl.alpha_t[0], fl.qalpha[0]) == (0.0, 0.0, 0.0, 0.0)
    assert np.all(np.isfinite(fl.beta)) and fl.alpha_t[1] < 1e-100


def test_rhs3_accepts_the_round_off_of_the_last_step():
    """t up to t_f + T_TOLERANCE is inside the flight (an integrator's last stage), beyond is not."""
    x = dynamics.rhs3(SC, SC.tf + 0.5 * dynamics.T_TOLERANCE, X6, 0.0, 0.0)
    assert np.all(np.isfinite(x))
    with pytest.raises(ValueError, match=r"t must be in the flight \[0, t_f\]"):
        dynamics.rhs3(SC, SC.tf + 2 * dynamics.T_TOLERANCE, X6, 0.0, 0.0)


def test_mass_is_positive_until_burn_out():
    """The mass model is valid up to the time its mass reaches 0, the bound named by the error."""
    with pytest.raises(ValueError, match=r"t must be in \[0, (\S+)\) s") as info:
        propulsion.mass(1e4, VEH.m0, VEH.t_vac, VEH.isp, TB)
    t_end = float(info.value.args[0].split("[0, ")[1].split(")")[0])
    assert float(propulsion.mass(t_end - 0.01, VEH.m0, VEH.t_vac, VEH.isp, TB)) > 0
    with pytest.raises(ValueError, match=r"the mass of the model reaches 0"):
        propulsion.mass(t_end + 0.01, VEH.m0, VEH.t_vac, VEH.isp, TB)
    # the flight itself is far from it
    assert float(propulsion.mass(SC.tf, VEH.m0, VEH.t_vac, VEH.isp, TB)) > 0.3 * VEH.m0


def test_symbolic_arguments_are_not_checked():
    """CasADi: symbolic time, pressure, engine constants and jet width build expressions, unchecked."""
    import casadi as ca

    t, p, k, wd = (ca.SX.sym(n) for n in ("t", "p", "k", "wd"))
    T = propulsion.thrust(t, p, VEH.t_vac * k, VEH.exit_area, TB, backend.CASADI)
    m = propulsion.mass(t, VEH.m0, VEH.t_vac * k, VEH.isp, TB, backend.CASADI)
    s = wind.jet_shape(5e3, 11e3, wd, backend.CASADI)
    f = ca.Function("f", [t, p, k, wd], [T, m, s])
    T1, m1, s1 = (float(v) for v in f(20.0, 5e4, 1.0, 4e3))
    assert T1 == float(propulsion.thrust(20.0, 5e4, VEH.t_vac, VEH.exit_area, TB))
    assert m1 == pytest.approx(float(propulsion.mass(20.0, VEH.m0, VEH.t_vac, VEH.isp, TB)), rel=1e-15)
    assert s1 == pytest.approx(float(wind.jet_shape(5e3, 11e3, 4e3)), rel=1e-15)


def test_wind_peak_bound_covers_the_project_winds():
    """MAX_PEAK (200 m/s, twice the strongest jet streams) admits every wind of the book."""
    assert wind.MAX_PEAK == 200.0
    for pk in (10.0, -10.0, -30.0, -50.0, 60.0, -60.0, wind.MAX_PEAK, -wind.MAX_PEAK):
        assert wind.wind_case(4, peak=pk).peak_y == pk


def test_mission_vectors_are_stored_as_tuples():
    """A list or array r_f / v_f is kept as a tuple of 3 floats (the scenario stays hashable)."""
    m = scenario.Mission(r_f=[57_000.0, 0.0, 35_000.0], v_f=np.array(scenario.Mission().v_f))
    assert m == scenario.Mission() and isinstance(m.r_f, tuple) and isinstance(m.v_f, tuple)
    hash(scenario.Scenario(mission=m))


def test_vehicle_has_no_unused_6dof_fields():
    """Mass properties and lever arms of the 6-DOF model live in VehicleLayout, not in Vehicle."""
    for name in ("l_cp", "l_cg", "inertia"):
        assert not hasattr(scenario.Vehicle(), name)
    assert not any("l_cp" in a.name or "I_xx" in a.name for a in scenario.assumptions())
