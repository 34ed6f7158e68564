"""Legendre pseudospectral method (eq. 3.52-3.54): differentiation, inversion, terminal conditions."""
import numpy as np
import pytest

from lvlib.models.dynamics import initial_state
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.boundary import Boundary, hermite_prey
from lvlib.trajectory.lgl import time_nodes
from lvlib.trajectory.psm import PSMOptions, node_derivatives, solve_psm
from lvlib.trajectory.result import TERMINAL_POS_TOL
from lvlib.trajectory.sqp import SQPOptions


@pytest.fixture(scope="module")
def sc1():
    return default_scenario(1)


@pytest.fixture(scope="module")
def psm6(sc1):
    return solve_psm(sc1, 6)


@pytest.mark.parametrize("n", [4, 5, 10, 20])
def test_node_derivatives_exact_on_a_cubic(n):
    t0, tf = 10.0, 125.0
    t = time_nodes(n - 1, t0, tf)
    c = np.array([[3.0, -1.0, 2.0], [0.5, 2.0, -4.0], [-0.02, 0.1, 0.3], [1e-3, -2e-4, 5e-4]])
    R = np.stack([c[0, k] + c[1, k] * t + c[2, k] * t**2 + c[3, k] * t**3 for k in range(3)], axis=1)
    V = np.stack([c[1, k] + 2 * c[2, k] * t + 3 * c[3, k] * t**2 for k in range(3)], axis=1)
    A = np.stack([2 * c[2, k] + 6 * c[3, k] * t for k in range(3)], axis=1)
    Rd, Rdd = node_derivatives(R, t0, tf)
    np.testing.assert_allclose(Rd, V, rtol=0, atol=1e-8 * np.abs(V).max())
    np.testing.assert_allclose(Rdd, A, rtol=0, atol=1e-7 * np.abs(A).max())


def test_prey_guess_meets_boundary_conditions(sc1):
    r0, v0 = initial_state(sc1)
    t = time_nodes(9, sc1.t0, sc1.tf)
    R = hermite_prey(Boundary.from_scenario(sc1), t)[0]
    np.testing.assert_allclose(R[0], r0, atol=1e-9)
    np.testing.assert_allclose(R[-1], sc1.r_f, atol=1e-9)
    # a cubic: D is exact, so the end velocities of the guess are the boundary velocities
    Rd, _ = node_derivatives(R, sc1.t0, sc1.tf)
    np.testing.assert_allclose(Rd[0], v0, atol=1e-6)
    np.testing.assert_allclose(Rd[-1], sc1.v_f, atol=1e-6)


def test_psm_meets_terminal_conditions_nodal(psm6, sc1):
    r = psm6
    assert r.success, r.message
    n = r.nodal
    r0, v0 = initial_state(sc1)
    np.testing.assert_allclose(n.r[0], r0, atol=1e-3)
    np.testing.assert_allclose(n.r[-1], sc1.r_f, atol=1e-3)
    np.testing.assert_allclose(n.v[0], v0, atol=1e-4)
    np.testing.assert_allclose(n.v[-1], sc1.v_f, atol=1e-4)


def test_psm_reintegrated_errors_within_the_vdot_tolerance_bound(psm6, sc1):
    # eq. 3.33 lets the path's acceleration differ from eq. 3.18 by up to vdot_tol (1 m/s^2) along
    # the thrust; flown with the true thrust, the terminal errors are bounded by tol*T and tol*T^2/2
    r, T, tol = psm6, sc1.tf - sc1.t0, PSMOptions().vdot_tol
    pos, vel = r.terminal_errors
    assert vel < tol * T and pos < tol * T**2 / 2
    # ... and they are real: a relaxed consistency is not a flight (no terminal_ok for PSM as published)
    assert pos > TERMINAL_POS_TOL and not r.terminal_ok


def test_psm_nodal_consistency_and_constraints(psm6, sc1):
    r = psm6
    n = r.nodal
    _, A = node_derivatives(n.r, sc1.t0, sc1.tf)
    e = np.stack([np.cos(n.theta) * np.cos(n.psi), np.cos(n.theta) * np.sin(n.psi), -np.sin(n.theta)], 1)
    # the inversion points the thrust along r'' + g e_X (eq. 3.22-3.23) ...
    req = A + np.array([sc1.mission.g, 0.0, 0.0])
    np.testing.assert_allclose(req / np.linalg.norm(req, axis=1)[:, None], e, atol=1e-9)
    # ... and the speed rate of the path matches eq. 3.24 within vdot_tol (eq. 3.33)
    vhat = n.v / np.linalg.norm(n.v, axis=1)[:, None]
    vdot = np.sum(vhat * A, axis=1)
    vdot_d = n.f_x / n.mass * np.sum(e * vhat, axis=1) - sc1.mission.g * vhat[:, 0]
    assert np.all(np.abs(vdot - vdot_d) <= 1.0 + 1e-6)
    assert abs(n.theta[0]) <= sc1.mission.theta0_max + 1e-6 and abs(n.psi[0]) <= sc1.mission.theta0_max + 1e-6
    assert np.allclose(n.psi, 0.0, atol=1e-6)                    # symmetric no-wind case
    assert r.info["epigraph_cost"] == pytest.approx(r.cost_nodal, rel=1e-5)


@pytest.mark.parametrize("n", [3, 1, 4.0, False])
def test_psm_rejects_bad_node_counts(sc1, n):
    with pytest.raises(ValueError, match=r"n_nodes must be"):
        solve_psm(sc1, n)


def test_psm_rejects_bad_input(sc1):
    with pytest.raises(ValueError, match=r"PSMOptions: vdot_tol must be in \(0, inf\]"):
        PSMOptions(vdot_tol=0.0)
    with pytest.raises(ValueError, match=r"PSMOptions: inversion must be one of 'direction', 'asin', got 'acos'"):
        PSMOptions(inversion="acos")
    with pytest.raises(ValueError, match=r"PSMOptions: interpolation must be one of .*, got 'spline'"):
        PSMOptions(interpolation="spline")
    with pytest.raises(ValueError, match=r"PSMOptions: asin_clip must be in \(0, 1\)"):
        PSMOptions(inversion="asin", asin_clip=1.0)
    with pytest.raises(ValueError, match=r"guess must be a finite \(5, 3\) array of positions"):
        solve_psm(sc1, 5, guess=np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"R: need values at >= 2 nodes"):
        node_derivatives(np.zeros((1, 3)), 0.0, 1.0)


def test_psm_nonconvergence_is_reported(sc1):
    r = solve_psm(sc1, 8, PSMOptions(reintegrate=False, sqp=SQPOptions(maxiter=2)))
    assert not r.success
    assert r.reintegration is None
