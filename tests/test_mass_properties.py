"""Mass properties along the burn (lvlib.models.mass_properties) against closed-form references.

Also the bad-input cases of the module (kept here, not in ``tests/test_bad_inputs_*.py``: the module is
not yet listed in ``lvlib.models.__all__``, which the bad-input meta-test walks).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from badinput import Bad, run

from lvlib.experiments.provenance import read_json
from lvlib.models import mass_properties as mp
from lvlib.models.backend import CASADI
from lvlib.models.dynamics import FlightState3
from lvlib.models.propulsion import mass
from lvlib.models.scenario import Vehicle, default_scenario

VEH = Vehicle()


def _one_body_layout(shell: bool = False, prop: float = 1_000.0) -> mp.VehicleLayout:
    """A cylinder of the vehicle's dry mass and a tank holding the rest (lift-off mass = m0)."""
    dry = VEH.m0 - prop
    return mp.VehicleLayout(bodies=(mp.Body("body", dry, 0.0, 20.0, 1.0, shell),),
                            tanks=(mp.Tank("tank", 30.0, 40.0, 1.0, prop / (np.pi * 10.0) * 1.0001, 1.0),),
                            propellant=prop, gimbal_station=0.0, cp_station=25.0)


def test_solid_and_shell_cylinder_inertia_and_parallel_axis():
    # with the tank nearly full at t = 0 and a 1 t propellant load the tank is a 10 m solid column
    for shell, k in ((False, 0.25), (True, 0.5)):
        lay = _one_body_layout(shell)
        p = mp.mass_properties(lay, VEH, 0.0)
        m1, x1 = VEH.m0 - 1_000.0, 10.0
        m2 = 1_000.0
        h = 10.0 / 1.0001
        x2 = 30.0 + 0.5 * h
        xcg = (m1 * x1 + m2 * x2) / (m1 + m2)
        I = m1 * (20.0 ** 2 / 12 + k) + m2 * (h ** 2 / 12 + 0.25) + m1 * (x1 - xcg) ** 2 + m2 * (x2 - xcg) ** 2
        assert p.x_cg == pytest.approx(xcg, rel=1e-12)
        assert p.i_yy == pytest.approx(I, rel=1e-12)
        assert p.i_xx == pytest.approx(m1 * (1.0 if shell else 0.5) + 0.5 * m2, rel=1e-12)
        assert p.l_alpha == pytest.approx(25.0 - xcg) and p.l_c == pytest.approx(xcg)


def test_two_point_masses_reduced_mass_inertia():
    # two point masses 10 m apart, the propellant a thin disc (0.01 m column) sitting on the second one
    R = 10.0
    h = 0.01
    rho = 1_000.0 / (np.pi * R ** 2 * h)
    lay = mp.VehicleLayout(bodies=(mp.Body("a", 100_000.0, 0.0, 0.0, 0.0), mp.Body("b", 99_000.0, 10.0, 10.0, 0.0)),
                           tanks=(mp.Tank("t", 10.0 - h / 2, 10.5, R, rho, 1.0),), propellant=1_000.0,
                           gimbal_station=0.0, cp_station=5.0)
    p = mp.mass_properties(lay, VEH, 0.0)
    # I = m_a m_b / (m_a + m_b) d^2 with m_b = 10^5 kg at x = 10 m, plus the disc's own m (h^2/12 + R^2/4)
    ma = mb = 100_000.0
    own = 1_000.0 * (h ** 2 / 12 + R ** 2 / 4)
    assert p.x_cg == pytest.approx(5.0, rel=1e-12)
    assert p.i_yy == pytest.approx(ma * mb / (ma + mb) * 10.0 ** 2 + own, rel=1e-12)


def test_mass_is_the_propulsion_mass_and_the_tanks_drain_from_the_bottom():
    lay = mp.default_layout()
    t = np.linspace(0.0, 125.0, 126)
    p = mp.mass_properties(lay, VEH, t)
    np.testing.assert_allclose(p.mass, mass(t, VEH.m0, VEH.t_vac, VEH.isp, VEH.throttle), rtol=1e-13)
    assert np.all(np.diff(p.propellant) < 0) and p.propellant[-1] > 0
    # draining from the bottom: the liquid's centre moves aft, so the whole cg first moves little, then forward
    assert p.x_cg[-1] > p.x_cg[0] + 5.0
    # the inertia scale multiplies I_yy only
    own = mp.mass_properties(mp.default_layout(calibrated=False), VEH, t)
    np.testing.assert_allclose(p.i_yy / own.i_yy, lay.inertia_scale, rtol=1e-13)
    np.testing.assert_allclose(p.i_xx, own.i_xx, rtol=1e-13)
    np.testing.assert_allclose(p.x_cg, own.x_cg, rtol=1e-13)


def test_default_layout_sums_to_the_vehicle_and_fits_its_tanks():
    lay = mp.default_layout()
    assert lay.liftoff_mass == pytest.approx(VEH.m0, abs=1e-6)
    burned = VEH.m0 - float(mass(125.0, VEH.m0, VEH.t_vac, VEH.isp, VEH.throttle))
    assert 0 < lay.propellant - burned < 5_000.0          # a residual at t_f, no more
    with pytest.raises(ValueError, match="empty"):
        mp.mass_properties(lay, VEH, 140.0)


def test_numpy_and_casadi_agree():
    import casadi as ca

    lay = mp.default_layout()
    t = ca.SX.sym("t")
    p = mp.mass_properties(lay, VEH, t, CASADI)
    f = ca.Function("f", [t], [p.x_cg, p.i_yy, p.l_alpha, p.l_c, p.mass])
    for tt in (0.0, 37.0, 61.3, 124.0):
        ref = mp.mass_properties(lay, VEH, tt)
        got = [float(v) for v in f(tt)]
        np.testing.assert_allclose(got, [ref.x_cg, ref.i_yy, ref.l_alpha, ref.l_c, ref.mass], rtol=1e-12)


def _flight_from_data() -> FlightState3:
    d = read_json("data/scheduling_vehicle.json")["flight"]
    return FlightState3(**{f.name: np.asarray(d[f.name], float) for f in dataclasses.fields(FlightState3)})


def test_calibration_meets_both_targets_and_the_family_is_one_parameter():
    sc = default_scenario(4)
    fl = _flight_from_data()
    lay = mp.default_layout()
    L_a = np.asarray(fl.q) * sc.vehicle.s_ref * sc.vehicle.aero.normal_force_slope(np.asarray(fl.mach))
    for l_alpha in (None, 14.0, 26.0):
        cal = mp.calibrate_layout(lay, sc, fl, l_alpha=l_alpha)
        p = mp.mass_properties(cal.layout, sc.vehicle, fl.t)
        mu_a = L_a * p.l_alpha / p.i_yy                  # eq. 4.1 evaluated here, independently
        mu_c = np.asarray(fl.thrust) * p.l_c / p.i_yy
        i = int(np.argmax(mu_a))
        assert fl.t[i] == pytest.approx(cal.t_star)
        assert mu_a[i] == pytest.approx(3.22, rel=1e-10) and mu_c[i] == pytest.approx(7.07, rel=1e-10)
        if l_alpha is None:
            assert cal.layout.gimbal_station == lay.gimbal_station
        else:
            assert p.l_alpha[i] == pytest.approx(l_alpha, rel=1e-10)
        # the compact inertia of the note: radius of gyration 5-7.5 m against ~11 m for the layout
        assert 4.5 < cal.radius_of_gyration < 8.0 < 10.0 < cal.radius_of_gyration_layout


def test_frozen_calibration_still_reproduces_the_dissertation_plant_on_the_recorded_flight():
    sc = default_scenario(4)
    fl = _flight_from_data()
    p = mp.mass_properties(mp.default_layout(), sc.vehicle, fl.t)
    L_a = np.asarray(fl.q) * sc.vehicle.s_ref * sc.vehicle.aero.normal_force_slope(np.asarray(fl.mach))
    mu_a = L_a * p.l_alpha / p.i_yy
    i = int(np.argmax(mu_a))
    assert mu_a[i] == pytest.approx(3.22, rel=0.01)
    assert np.asarray(fl.thrust)[i] * p.l_c[i] / p.i_yy[i] == pytest.approx(7.07, rel=0.01)


M = "lvlib.models.mass_properties."
LAY = mp.default_layout()
CASES = [
    Bad(M + "Body", lambda: mp.Body("b", -1.0, 0.0, 1.0, 1.0), "mass"),
    Bad(M + "Body", lambda: mp.Body("b", 1.0, 2.0, 1.0, 1.0), "x_fwd", label="order"),
    Bad(M + "Tank", lambda: mp.Tank("t", 0.0, 1.0, 1.0, 800.0, 1.5), "share"),
    Bad(M + "Tank", lambda: mp.Tank("t", 0.0, 1.0, 0.0, 800.0, 1.0), "radius", label="radius"),
    Bad(M + "VehicleLayout", lambda: LAY.replace(tanks=(LAY.tanks[0],)), "shares"),
    Bad(M + "VehicleLayout", lambda: LAY.replace(propellant=1e7), "does not fit", label="fit"),
    Bad(M + "VehicleLayout", lambda: LAY.replace(bodies=("engine",)), "bodies", TypeError, label="type"),
    Bad(M + "default_layout", lambda: mp.default_layout(calibrated="yes"), "calibrated", TypeError),
    Bad(M + "check_layout", lambda: mp.check_layout(LAY, Vehicle(m0=190_000.0)), "m0"),
    Bad(M + "check_layout", lambda: mp.check_layout("layout", VEH), "layout", TypeError, label="type"),
    Bad(M + "mass_properties", lambda: mp.mass_properties(LAY, VEH, -1.0), "t"),
    Bad(M + "mass_properties", lambda: mp.mass_properties(LAY, VEH, np.nan), "t", label="nan"),
    Bad(M + "mass_properties", lambda: mp.mass_properties(LAY, "veh", 0.0), "vehicle", TypeError, label="vehicle"),
    Bad(M + "calibrate_layout", lambda: mp.calibrate_layout(LAY, default_scenario(4), "flight"), "flight", TypeError),
    Bad(M + "calibrate_layout", lambda: mp.calibrate_layout(LAY, default_scenario(4), _flight_from_data(),
                                                            mu_alpha=-1.0), "mu_alpha", label="target"),
    Bad(M + "calibrate_layout", lambda: mp.calibrate_layout(LAY, default_scenario(4), _flight_from_data(),
                                                            l_alpha=0.0), "l_alpha", label="l_alpha"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)


@pytest.mark.parametrize("change, what", [
    (dict(length=39.0), "tank 'tank' at station 40.0"),
    (dict(bodies=(mp.Body("body", VEH.m0 - 1_000.0, -1.0, 20.0, 1.0),)), "body 'body' at station -1.0"),
])
def test_layout_refuses_a_station_off_the_vehicle(change, what):
    """Stations run from the nozzle exit plane (0) to the nose tip (length): a part off the vehicle is an error."""
    with pytest.raises(ValueError, match=what.replace("(", r"\(") + " m lies off the vehicle"):
        _one_body_layout().replace(**change)
