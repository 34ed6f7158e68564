"""Direct input programming (eq. 3.49-3.51): terminal conditions, constraints, bad input, failure."""
import numpy as np
import pytest

from lvlib.models.scenario import default_scenario
from lvlib.trajectory.dip import DIPOptions, build_dip_nlp, solve_dip
from lvlib.trajectory.problem import RATE_MAX, TrajectoryProblem
from lvlib.trajectory.result import TERMINAL_POS_TOL, TERMINAL_VEL_TOL
from lvlib.trajectory.sqp import SQPOptions


@pytest.fixture(scope="module")
def sc1():
    return default_scenario(1)


@pytest.fixture(scope="module")
def dip6():
    return solve_dip(TrajectoryProblem.from_case(4), 6)


def test_dip_meets_terminal_conditions_nodal_and_reintegrated(dip6):
    r = dip6
    assert r.success, r.message
    # nodal: the RK4 shooting integration the optimizer saw (equality constraints, scaled 10 km, 1 km/s)
    assert r.info["nodal_pos_error"] < 0.1 and r.info["nodal_vel_error"] < 1e-3
    # re-integrated with the adaptive integrator: only the RK4 discretization error remains
    pos, vel = r.terminal_errors
    assert pos < TERMINAL_POS_TOL and vel < TERMINAL_VEL_TOL
    assert pos < 5.0 and vel < 0.05
    assert r.terminal_ok


def test_dip_constraints_and_cost(dip6, sc1):
    r = dip6
    th, ps = r.guidance.theta, r.guidance.psi
    assert abs(th[0]) <= sc1.mission.theta0_max + 1e-9           # eq. 3.34
    assert np.all(np.abs(th) < np.pi / 2)                         # eq. 3.51
    assert np.all(np.abs(ps) < np.pi / 2) and abs(ps[0]) <= sc1.mission.theta0_max + 1e-9
    # the book's rate bound is exact for linear commands
    assert np.all(np.abs(np.diff(th)) <= RATE_MAX * np.diff(r.guidance.t_nodes) * (1 + 1e-6))
    assert r.command_rate_max <= RATE_MAX * (1 + 1e-6)
    assert r.cost_nodal <= sc1.mission.qalpha_max * (1 + 1e-6)    # Table 3.1 limit (as VMC)
    # the epigraph variable is the nodal maximum, and the flown program costs the same to 1 %
    assert r.info["epigraph_cost"] == pytest.approx(r.cost_nodal, rel=1e-5)
    assert r.cost_reintegrated == pytest.approx(r.cost_nodal, rel=0.01)
    assert r.n_nodes == 6 and len(r.guidance.t_nodes) == 6


def test_dip_grid_contains_the_nodes(sc1):
    nlp = build_dip_nlp(sc1, 6, DIPOptions(step=2.0))
    tg, tn = nlp["t_grid"], nlp["t_nodes"]
    assert np.all(np.diff(tg) <= 2.0 + 1e-12)
    assert np.allclose(tg[:: nlp["substeps"]], tn)
    assert tg[0] == sc1.t0 and tg[-1] == sc1.tf


@pytest.mark.parametrize("n", [3, 0, -2, 4.5, True, "5"])
def test_dip_rejects_bad_node_counts(sc1, n):
    with pytest.raises(ValueError, match=r"n_nodes must be"):
        solve_dip(sc1, n)


def test_dip_rejects_bad_input(sc1):
    with pytest.raises(ValueError, match=r"DIPOptions: step must be in \(0, inf\]"):
        DIPOptions(step=0.0)
    with pytest.raises(ValueError, match=r"DIPOptions: step must be finite"):
        DIPOptions(step=float("nan"))
    with pytest.raises(ValueError, match=r"guess must be two arrays of length 5"):
        solve_dip(sc1, 5, guess=(np.zeros(4), np.zeros(5)))


def test_dip_nonconvergence_is_reported(sc1):
    r = solve_dip(sc1, 5, DIPOptions(reintegrate=False, sqp=SQPOptions(maxiter=2)))
    assert not r.success
    assert r.reintegration is None and np.isnan(r.cost_reintegrated)
    assert r.reintegration_error == "not requested" and not r.terminal_ok


def test_dip_shooting_step_is_the_generic_rk4_step():
    """DIP's CasADi RK4 graph against :func:`lvlib.trajectory.rk4_step` on eq. 3.18 (the compiled NumPy
    right-hand side of the re-integration), the commands linear between the nodes: on DIP's own grid the two
    give the same states to rounding (a wrong stage or command would show at metres)."""
    import casadi as ca

    from lvlib.models.dynamics import initial_state, rhs3_function
    from lvlib.trajectory import rk4_step

    sc = default_scenario(4)
    n = 6
    nlp = build_dip_nlp(sc, n, DIPOptions(step=2.0))
    tn, tg = nlp["t_nodes"], nlp["t_grid"]
    th = np.deg2rad(np.linspace(2.0, 60.0, n))
    ps = np.deg2rad(np.array([1.0, 3.0, -2.0, 0.5, 4.0, 2.0]))
    z = np.concatenate([th, ps, [0.0]])
    X = np.asarray(ca.Function("states", [nlp["z"]], [nlp["states"]])(z))
    F = rhs3_function(sc)

    def f(t, x):
        return np.asarray(F(t, x, np.interp(t, tn, th), np.interp(t, tn, ps))).ravel()

    x = np.concatenate(initial_state(sc))
    ref = [x]
    for k in range(tg.size - 1):
        x = rk4_step(f, tg[k], x, tg[k + 1] - tg[k])
        ref.append(x)
    ref = np.array(ref).T
    assert np.linalg.norm(ref[:3, -1] - ref[:3, 0]) > 1e4           # the vehicle flew
    np.testing.assert_allclose(X[:3], ref[:3], rtol=1e-10, atol=1e-6)
    np.testing.assert_allclose(X[3:], ref[3:], rtol=1e-10, atol=1e-8)
