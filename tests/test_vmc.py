"""VMC subspace problem, guidance inversion, sequential VMC and the shared SQP solver."""
import dataclasses

import numpy as np
import pytest

from lvlib.models.dynamics import evaluate3, guidance_from_acceleration, initial_state
from lvlib.models.scenario import default_scenario
from lvlib.models.wind import WindProfile
from lvlib.trajectory.boundary import Boundary, hermite_prey
from lvlib.trajectory.lgl import lgl
from lvlib.trajectory.sqp import NLP, STATUS_NONFINITE, SQPOptions
from lvlib.trajectory.svmc import CorrectionOptions, solve_svmc
from lvlib.trajectory.vmc import Subspace, VMCOptions, VMCProblem, end_elimination, solve_vmc


@pytest.fixture(scope="module")
def sc1():
    return default_scenario(1)


@pytest.fixture(scope="module")
def prob4(sc1):
    return VMCProblem(default_scenario(4), 9)


def test_end_elimination_zero_end_slopes():
    for N in (4, 7, 20):
        _, _, D = lgl(N)
        P, q = end_elimination(D, 1.0, 1.0)
        rng = np.random.default_rng(N)
        y = P @ rng.normal(size=N - 3) + q
        assert y[0] == 1.0 and y[-1] == 1.0
        dy = D @ y
        assert abs(dy[0]) < 1e-10 and abs(dy[-1]) < 1e-10


def test_prey_cubic_meets_the_twelve_boundary_conditions(sc1):
    bc = Boundary.from_scenario(sc1)
    r, v, a = hermite_prey(bc, [bc.t0, bc.tf])
    np.testing.assert_allclose(r[0], bc.r0, atol=1e-9)
    np.testing.assert_allclose(v[0], bc.v0, atol=1e-9)
    np.testing.assert_allclose(r[1], bc.rf, atol=1e-8)
    np.testing.assert_allclose(v[1], bc.vf, atol=1e-9)


@pytest.mark.parametrize("prey", ["smooth", "nodes"])
def test_boundary_conditions_exact_for_any_pcp_and_subspace(prey):
    sc = default_scenario(4)
    prob = VMCProblem(sc, 10, VMCOptions(prey=prey, reintegrate=False))
    rng = np.random.default_rng(3)
    for _ in range(3):
        u = 1.0 + 0.05 * rng.normal(size=prob.nu)
        sub = Subspace(prob.bc.r0 + rng.normal(size=3) * 5e3, rng.normal(size=(prob.n_c, 3)) * 2e3)
        P = prob.path(u, sub)
        np.testing.assert_allclose(P["r"][0], prob.bc.r0, atol=1e-6)
        np.testing.assert_allclose(P["v"][0], prob.bc.v0, atol=1e-6)
        np.testing.assert_allclose(P["r"][-1], prob.bc.rf, atol=1e-5)
        np.testing.assert_allclose(P["v"][-1], prob.bc.vf, atol=1e-6)
        assert P["pcp"][0] == 1.0 and P["pcp"][-1] == 1.0


def test_guidance_inversion_matches_numpy_and_dynamics(prob4):
    P = prob4.path(np.ones(prob4.nu), prob4.initial_subspace())
    fl = evaluate3(prob4.sc, P["t"], P["r"], P["v"], 0.0, 0.0)
    th, ps = guidance_from_acceleration(P["a"], fl.f_x, fl.mass, prob4.sc.mission.g)
    np.testing.assert_allclose(P["theta"], th, atol=1e-9)
    np.testing.assert_allclose(P["psi"], ps, atol=1e-9)
    # the Z row of eq. 3.18 with these commands reproduces the path's Z'' exactly (eq. 3.22)
    fl2 = evaluate3(prob4.sc, P["t"], P["r"], P["v"], P["theta"], P["psi"])
    np.testing.assert_allclose(fl2.accel[:, 2], P["a"][:, 2], rtol=1e-9, atol=1e-9)
    # the load in the compiled problem is the model's Q alpha_T
    np.testing.assert_allclose(P["qalpha"], fl2.qalpha, rtol=1e-6, atol=1e-3)


def test_node_count_is_the_number_of_nodes(sc1):
    prob = VMCProblem(sc1, 5, VMCOptions(reintegrate=False))
    assert prob.n_nodes == 5 and prob.order == 4 and prob.nu == 1 and len(prob.t) == 5
    res = prob.result(prob.solve())
    assert res.n_nodes == 5 and len(res.nodal.t) == 5 and len(res.guidance.t_nodes) == 5


def test_bad_input_raises(sc1):
    with pytest.raises(ValueError, match="n_nodes must be >= 5"):
        VMCProblem(sc1, 4)
    with pytest.raises(ValueError, match=r"n_nodes must be an integer"):
        VMCProblem(sc1, 4.5)
    with pytest.raises(ValueError, match=r"n_nodes must be an integer"):
        solve_vmc(sc1, True)
    r0, v0 = initial_state(sc1)
    with pytest.raises(ValueError, match="tf > t0"):
        Boundary(20.0, 20.0, r0, v0, sc1.r_f, sc1.v_f)
    with pytest.raises(ValueError, match="tf > t0"):
        Boundary(30.0, 10.0, r0, v0, sc1.r_f, sc1.v_f)
    with pytest.raises(ValueError, match="finite"):
        Boundary(10.0, 125.0, r0, v0, np.array([np.nan, 0.0, 0.0]), sc1.v_f)
    with pytest.raises(ValueError, match="finite"):
        Boundary(10.0, 125.0, r0, np.array([np.inf, 0, 0]), sc1.r_f, sc1.v_f)
    bad = WindProfile(peak_y=-30.0)
    object.__setattr__(bad, "peak_y", float("nan"))
    with pytest.raises(ValueError, match="wind"):
        VMCProblem(sc1.with_wind(bad), 6)
    with pytest.raises(ValueError, match=r"VMCOptions: vdot_tol must be in \(0, inf\]"):
        VMCOptions(vdot_tol=0.0)
    with pytest.raises(ValueError, match=r"VMCOptions: need finite v_bounds with lo < 1 < hi"):
        VMCOptions(v_bounds=(1.2, 3.0))
    with pytest.raises(ValueError, match=r"VMCOptions: asin_clip must be in \(0, 1\)"):
        VMCOptions(asin_clip=1.0)


def test_initial_subspace_is_infeasible_and_reported(sc1):
    # theta(t_0) is set by the cubic prey alone (the prey fixes it): no PCP can meet |theta_0| <= 5 deg
    res = solve_vmc(sc1, 9, VMCOptions(reintegrate=False))
    assert not res.success
    assert res.constraint_violation > 0.1
    assert res.info["violations"]["theta0"] > 0
    # the message says so (SLSQP itself reports "terminated successfully" on the elastic problem)
    assert "infeasible subspace" in res.message and "solve_svmc" in res.message
    assert f"{res.constraint_violation:.3g}" in res.message
    assert res.reintegration is None and res.reintegration_error == "not requested"


def test_svmc_reaches_a_feasible_subspace_and_constraints_hold(sc1):
    res = solve_svmc(sc1, 9, VMCOptions())
    assert res.success, res.message
    assert res.info["corrections"] >= 1
    assert res.constraint_violation <= 1e-6
    nod = res.nodal
    b0 = sc1.mission.theta0_max + 1e-9
    assert abs(nod.theta[0]) <= b0 and abs(nod.psi[0]) <= b0
    assert np.all(np.abs(nod.theta) < np.pi / 2) and np.all(np.abs(nod.psi) < np.pi / 2)
    assert np.max(np.abs(res.info["consistency"])) <= 1.0 + 1e-6
    assert res.cost_nodal <= sc1.mission.qalpha_max + 1e-6
    # history: starts infeasible, ends feasible
    h = res.info["history"]
    assert h[0]["violation"] > 0 and h[-1]["violation"] <= 1e-6
    assert res.reintegration is not None and np.isfinite(res.cost_reintegrated)


def test_infeasible_problem_returns_failure_with_violation(sc1):
    sc = dataclasses.replace(sc1, mission=dataclasses.replace(sc1.mission, qalpha_max=5.0))
    res = solve_svmc(sc, 7, VMCOptions(reintegrate=False), CorrectionOptions(max_iter=3))
    assert not res.success
    assert res.constraint_violation > 0
    assert "no feasible subspace" in res.message


def test_sqp_solver_equality_inequality_and_infeasible():
    import casadi as ca

    z = ca.SX.sym("z", 2)
    nlp = NLP(z, (z[0] - 2) ** 2 + (z[1] - 1) ** 2, c_ineq=[z[0] - 0.5 * z[1] ** 2], c_eq=[z[0] + z[1] - 2])
    r = nlp.solve([0.5, 0.5], lbz=[-5, -5], ubz=[5, 5])
    assert r.success and r.violation < 1e-8
    assert r.iterations > 0 and r.n_fev > 0 and r.wall_time >= 0
    # x + y = 2, x >= y^2/2: minimum at x + y = 2 projected: (1.5, 0.5)
    np.testing.assert_allclose(r.z, [1.5, 0.5], atol=1e-6)
    bad = NLP(z, z[0] ** 2 + z[1] ** 2, c_ineq=[z[0] - 2.0, -z[0] - 2.0])   # x >= 2 and x <= -2
    rb = bad.solve([0.0, 0.0], options=SQPOptions(maxiter=50))
    assert not rb.success and rb.violation > 1.0
    with pytest.raises(ValueError, match=r"NLP\.solve: z0 has 1 entries, expected 2"):
        nlp.solve([0.0])


def test_sqp_nonfinite_iterate_is_a_failure_not_the_start_point():
    import casadi as ca

    z = ca.SX.sym("z", 1)
    # min log(z) from z = 1: SLSQP steps to z < 0, where log is NaN
    r = NLP(z, ca.log(z[0])).solve([1.0])
    assert not r.success
    assert r.status == STATUS_NONFINITE
    assert "non-finite" in r.message and "not a solution" in r.message
    # what is returned is a point where the model is finite (the last such iterate), flagged as a failure
    assert 0.0 < float(r.z[0]) <= 1.0 and np.isfinite(r.f) and r.f == pytest.approx(np.log(r.z[0]))
    with pytest.raises(ValueError, match=r"SQPOptions: maxiter must be an integer in \[1, inf\]"):
        SQPOptions(maxiter=0)
