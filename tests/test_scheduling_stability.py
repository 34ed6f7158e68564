"""lvlib.scheduling.stability and lvlib.scheduling.coordinates: the sampled time-varying loop and shared coordinates.

References are independent of the code under test: python-control's ``sample_system`` (ZOH and Tustin)
and ``feedback`` for the frozen closed loop, matrix powers for the transition matrix of a constant
loop, a pair of matrices whose product is unstable (no common quadratic Lyapunov function can exist),
exact similarity transforms, and the book's own vertex controllers (raw and balanced realizations).
The flight of the loop tests is a zero-incidence gravity turn in wind case 4 (not the book's flight).
"""
from __future__ import annotations

import control
import numpy as np
import pytest

import lvlib.scheduling as ls
from lvlib.experiments import scheduling_study as ss
from lvlib.experiments.provenance import read_json
from lvlib.models.scenario import default_scenario
from lvlib.scheduling.coordinates import shared_coordinates, similarity
from lvlib.scheduling.stability import (
    ClosedLoopSteps,
    closed_loop_steps,
    common_lyapunov,
    lyapunov_decrease,
    transition_growth,
)
from lvlib.trajectory.guess import gravity_turn
from lvlib.trajectory.result import Guidance, package_result

SC = default_scenario(4)
OMEGA = np.logspace(-2, 3, 300)
DT = 0.01


@pytest.fixture(scope="module")
def plant():
    tk = np.linspace(SC.t0, SC.tf, 41)
    r, v, th, ps = gravity_turn(SC, tk, np.deg2rad(2.0))
    res = package_result(SC, "reference", 41, tk, r, v, th, ps, Guidance(tk, th, ps, "linear"), success=True,
                         message="gravity turn", constraint_violation=0.0, iterations=0, n_fev=0, wall_time=0.0)
    return ls.scheduled_plant(SC, ls.ascent_flight(SC, res))


@pytest.fixture(scope="module")
def schedule(plant):
    V = ls.lqi_vertices(plant, times=(40.0, 60.0))
    return ls.polytopic_controller([v.controller for v in V], [v.t for v in V])


def _steps(Phis: list[np.ndarray], dt: float = 0.1) -> ClosedLoopSteps:
    Phi = np.stack(Phis)
    m = Phi.shape[1]
    return ClosedLoopSteps(dt * np.arange(len(Phis)), dt, Phi, np.eye(m), "none", float("nan"), 1, m - 2)


# ---------------------------------------------------------------- the sampled closed loop
@pytest.mark.parametrize("t", [42.0, 55.0])
def test_closed_loop_steps_match_python_control_frozen_loop(plant, schedule, t):
    """Frozen step = ZOH plant, one sample of delay, Tustin K_y, positive feedback (python-control built)."""
    S = closed_loop_steps(plant, schedule, DT, t_start=40.0, t_end=60.0, scaling="none")
    k = int(np.argmin(np.abs(S.t - t)))
    tk = float(S.t[k])
    G = plant.system(tk)
    K = schedule.at(tk)
    Ky = control.ss(K.A, K.B[:, 1:], K.C, K.D[:, 1:])
    Gd = control.sample_system(G, DT, method="zoh")
    Kd = control.sample_system(Ky, DT, method="tustin")
    delay = control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], DT)
    cl = control.feedback(Gd * delay * Kd, 1, sign=1)
    ref = np.sort_complex(np.linalg.eigvals(cl.A))
    got = np.sort_complex(np.linalg.eigvals(S.Phi[k]))
    np.testing.assert_allclose(np.sort(np.abs(got)), np.sort(np.abs(ref)), rtol=1e-7, atol=1e-9)


def test_scaling_is_a_similarity_and_makes_the_reference_step_contract(plant, schedule):
    raw = closed_loop_steps(plant, schedule, DT, t_start=40.0, t_end=60.0, scaling="none")
    sc = closed_loop_steps(plant, schedule, DT, t_start=40.0, t_end=60.0, t_ref=50.0)
    k = int(np.argmin(np.abs(sc.t - 50.0)))
    np.testing.assert_allclose(np.sort(np.abs(np.linalg.eigvals(sc.Phi[k]))),
                               np.sort(np.abs(np.linalg.eigvals(raw.Phi[k]))), rtol=1e-8)
    np.testing.assert_allclose(sc.Phi[3], sc.T @ raw.Phi[3] @ np.linalg.inv(sc.T), rtol=1e-8, atol=1e-10)
    assert np.linalg.norm(sc.Phi[k], 2) < 1.0          # P = I is a Lyapunov function at t_ref


# ---------------------------------------------------------------- transition matrix
def test_transition_growth_of_a_constant_loop_is_its_matrix_powers():
    A = np.array([[0.9, 3.0, 0.0], [0.0, 0.9, 0.0], [0.0, 0.0, 0.5]])
    g = transition_growth(_steps([A] * 61), start_every=20, stride=1)
    powers = [np.linalg.norm(np.linalg.matrix_power(A, k), 2) for k in range(61)]
    assert g.full == pytest.approx(powers[60], rel=1e-10)
    assert g.worst == pytest.approx(max(powers), rel=1e-10)          # transient growth above 1
    assert g.worst > 5.0
    # the start at step 40 sees 20 steps
    assert g.end_norm[2] == pytest.approx(powers[20], rel=1e-10)


def test_transition_growth_of_a_varying_loop_is_the_product():
    rng = np.random.default_rng(3)
    Phis = [0.6 * np.eye(3) + 0.3 * rng.standard_normal((3, 3)) for _ in range(30)]
    prod = np.eye(3)
    for P in Phis[:-1]:
        prod = P @ prod
    g = transition_growth(_steps(Phis), start_every=100, stride=1)
    assert g.full == pytest.approx(np.linalg.norm(prod, 2), rel=1e-10)


# ---------------------------------------------------------------- common quadratic Lyapunov function
def test_lmi_feasible_for_a_stable_constant_loop_and_verified_off_grid():
    A = np.array([[0.9, 0.5, 0.0], [0.0, 0.8, 0.1], [0.0, 0.0, 0.7]])
    r = common_lyapunov(_steps([A, A]), cond_max=1e3)
    assert r.feasible, r
    assert np.all(lyapunov_decrease(_steps([A] * 5), r.P) < 0)
    assert np.linalg.eigvalsh(r.P).min() >= 1.0 - 1e-6


def test_lmi_infeasible_when_the_product_is_unstable():
    """Each matrix is stable, their product is not: no common quadratic Lyapunov function exists."""
    A1 = np.array([[0.9, 2.0], [0.0, 0.9]])
    A2 = np.array([[0.9, 0.0], [2.0, 0.9]])
    assert max(abs(np.linalg.eigvals(A1))) < 1 and max(abs(np.linalg.eigvals(A2))) < 1
    assert max(abs(np.linalg.eigvals(A1 @ A2))) > 1
    r = common_lyapunov(_steps_2x2(A1, A2), cond_max=1e6)
    assert not r.feasible


def _steps_2x2(A1: np.ndarray, A2: np.ndarray) -> ClosedLoopSteps:
    # embed in a 3-state loop (n_plant = n_controller = 1) with a decoupled stable third state
    def emb(A):
        out = np.zeros((3, 3))
        out[:2, :2] = A
        out[2, 2] = 0.5
        return out
    return _steps([emb(A1), emb(A2)])


# ---------------------------------------------------------------- shared coordinates
def _ctrl(seed: int = 0, n: int = 5) -> control.StateSpace:
    rng = np.random.default_rng(seed)
    A = -np.diag(np.linspace(1.0, 5.0, n)) + 0.2 * rng.standard_normal((n, n))
    return control.ss(A, rng.standard_normal((n, 2)), rng.standard_normal((1, n)), rng.standard_normal((1, 2)))


def test_similarity_recovers_an_exact_transform():
    K = _ctrl()
    rng = np.random.default_rng(1)
    T = np.eye(5) + 0.3 * rng.standard_normal((5, 5))
    Ti = np.linalg.inv(T)
    Kt = control.ss(T @ K.A @ Ti, T @ K.B, K.C @ Ti, K.D)
    s = similarity(K, Kt, OMEGA)
    np.testing.assert_allclose(s.T, T, rtol=1e-7, atol=1e-8)
    assert s.residual < 1e-9 and s.transfer < 1e-9
    # the same controller in the same coordinates: identity, no departure
    s0 = similarity(K, K, OMEGA)
    assert s0.departure < 1e-9 and s0.t_norm < 1e-8


def test_a_sign_flip_of_one_state_is_not_shared_coordinates():
    K = _ctrl()
    F = np.diag([1.0, -1.0, 1.0, 1.0, 1.0])
    Kf = control.ss(F @ K.A @ F, F @ K.B, K.C @ F, K.D)        # the same transfer function
    shared, (pair,) = shared_coordinates([K, Kf], OMEGA)
    assert not shared
    assert pair.transfer < 1e-9 and pair.departure > 0.1


@pytest.fixture(scope="module")
def book_vertices():
    vd = read_json("data/scheduling_vertices.json")
    return [ss.controller_from_payload(v["K"]) for v in vd["hinf"]]


def test_book_raw_realizations_share_coordinates(book_vertices):
    shared, pairs = shared_coordinates(book_vertices, OMEGA)
    assert shared, [round(p.ratio, 2) for p in pairs]


def test_book_balanced_realizations_fail_the_test(book_vertices):
    """The negative control: balanced realizations, whose interpolation is unstable at most midpoints."""
    bal = [ls.balanced_realization(k)[0] for k in book_vertices]
    shared, pairs = shared_coordinates(bal, OMEGA)
    assert not shared
    assert sum(p.ratio > 1.0 for p in pairs) >= len(pairs) // 2
