"""Aerodynamic tables, propulsion and wind: physical properties and input checks."""
import casadi as ca
import numpy as np
import pytest
from scipy.integrate import quad

from lvlib.models.aerodynamics import AeroTable, aero_angles, default_aero_table
from lvlib.models.propulsion import ThrottleBucket, mass, mass_flow
from lvlib.models.scenario import Mission, Vehicle, assumptions, default_scenario
from lvlib.models.wind import WindProfile, wind_case


def test_aero_table_interpolates_breakpoints_and_is_bounded():
    t = default_aero_table()
    np.testing.assert_allclose(t.drag_coefficient(np.array(t.mach)), t.cd, atol=1e-12)
    M = np.linspace(0, t.mach_max, 2001)
    cd = t.drag_coefficient(M)
    assert cd.min() >= min(t.cd) - 1e-12 and cd.max() <= max(t.cd) + 1e-12  # PCHIP: no overshoot


def test_aero_symbolic_matches_numeric():
    t = default_aero_table()
    x = ca.SX.sym("M")
    f = ca.Function("f", [x], [t.symbolic(x, "cd")])
    M = np.linspace(0, 10, 257)
    np.testing.assert_allclose([float(f(m)) for m in M], t.drag_coefficient(M), atol=1e-13)


@pytest.mark.parametrize("bad", [-0.1, 10.5, np.nan])
def test_mach_outside_table_raises(bad):
    with pytest.raises(ValueError, match="Mach"):
        default_aero_table().drag_coefficient(bad)


def test_aero_table_validation():
    with pytest.raises(ValueError, match=r"AeroTable: mach must start at 0 and increase strictly"):
        AeroTable(mach=(0.0, 2.0, 1.0), cd=(0.3, 0.3, 0.3), cn_alpha=(2, 2, 2))


def test_aero_angles_definitions():
    a, b, at = aero_angles((100.0, 0.0, 10.0))
    assert a == pytest.approx(np.arctan2(10, 100)) and b == pytest.approx(0.0)
    assert at == pytest.approx(a)
    a, b, at = aero_angles((100.0, 10.0, 0.0))
    assert b == pytest.approx(np.arcsin(10 / np.sqrt(10100))) and at == pytest.approx(np.arctan(0.1))


def test_throttle_integral_matches_quadrature():
    tb = ThrottleBucket(level=0.6, t_down=30, t_up=70, ramp=8)
    for t in (10.0, 33.0, 50.0, 74.0, 125.0):
        ref, _ = quad(lambda s: float(tb.throttle(s)), 0, t, points=[30, 38, 70, 78], limit=200)
        assert float(tb.integral(t)) == pytest.approx(ref, abs=1e-9)


def test_mass_is_integral_of_mass_flow():
    v = Vehicle()
    t = 100.0
    dm, _ = quad(lambda s: float(mass_flow(s, v.t_vac, v.isp, v.throttle)), 0, t, limit=200,
                 points=[v.throttle.t_down, v.throttle.t_up])
    assert float(mass(t, v.m0, v.t_vac, v.isp, v.throttle)) == pytest.approx(v.m0 + dm, rel=1e-10)


def test_bad_vehicle_and_mission_raise():
    with pytest.raises(ValueError, match=r"Vehicle: m0 must be in \(0, inf\), got -1\.0"):
        Vehicle(m0=-1.0)
    with pytest.raises(ValueError, match=r"Vehicle: sea-level thrust 6.* N does not exceed the lift-off weight"):
        Vehicle(t_vac=1.0e6)  # cannot lift off
    with pytest.raises(ValueError, match=r"Mission: need 0 < t_vertical < t_f"):
        Mission(t_vertical=130.0)
    with pytest.raises(ValueError, match=r"ThrottleBucket: level must be in \(0, 1\]"):
        ThrottleBucket(level=0.0)
    with pytest.raises(ValueError, match=r"WindProfile: peak_y must be finite, got nan"):
        WindProfile(peak_y=np.nan)


def test_wind_cases_axes():
    h = np.array([11_000.0])
    assert np.allclose(wind_case(1).velocity(h), 0.0)
    v2, v3, v4 = (wind_case(c).velocity(h)[0] for c in (2, 3, 4))
    assert v2[1] == 0 and v2[2] != 0          # in-plane: Z
    assert v3[1] != 0 and v3[2] == 0          # cross: Y
    assert v4[1] != 0 and v4[2] != 0
    assert np.all(v2[0] == 0) and v4[0] == 0  # never vertical
    with pytest.raises(ValueError, match=r"case: wind case must be 1, 2, 3 or 4"):
        wind_case(5)


def test_assumptions_listed_once_with_provenance():
    rows = assumptions()
    names = [a.name for a in rows]
    assert len(names) == len(set(names))
    assert all(a.provenance for a in rows)
    sc = default_scenario(1)
    for a in rows:  # every path points at a real scalar of the scenario
        if a.path:
            obj = sc
            for part in a.path.split("."):
                obj = getattr(obj, part)
            assert np.isscalar(obj)
