"""Perturbed starts (lvlib.util.jitter) and ensembles of landings (lvlib.experiments.ensemble)."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.stats import binomtest

from lvlib.experiments.ensemble import clopper_pearson, ensemble_size, landings, perturbed_runs
from lvlib.trajectory.sqp import NLP
from lvlib.util import jitter as jt


def test_off_unless_asked(monkeypatch):
    monkeypatch.delenv(jt.ENV_VAR, raising=False)
    x = np.arange(3.0)
    assert jt.active() is None
    assert jt.perturb(x, "slsqp") is x            # the very same object: nothing happens by default


def test_perturbation_is_tiny_relative_and_reproducible():
    x = np.array([1.0, -2e5, 3e-4, 0.0])
    with jt.jitter(7):
        a = jt.perturb(x, "slsqp")
        b = jt.perturb(x, "slsqp")                  # the next call of the same site draws anew
    with jt.jitter(7):
        a2 = jt.perturb(x, "slsqp")
    with jt.jitter(8):
        c = jt.perturb(x, "slsqp")
    rel = np.abs(a[:3] - x[:3]) / np.abs(x[:3])
    assert np.all(rel <= 1e-12) and np.all(rel > 0)
    assert 0 < abs(a[3]) <= 1e-12 * 1.0             # a zero moves relative to the median nonzero magnitude (1)
    assert np.array_equal(a, a2) and not np.array_equal(a, b) and not np.array_equal(a, c)


def test_structural_zeros_kept():
    D = np.array([[0.0, 1.0], [2.0, 0.0]])
    with jt.jitter(1):
        P = jt.perturb(D, "sb10ad", zeros=False)
    assert P[0, 0] == 0 and P[1, 1] == 0 and P[0, 1] != 1


def test_environment_and_override(monkeypatch):
    monkeypatch.setenv(jt.ENV_VAR, "5:1e-10")
    assert jt.active() == jt.JitterSetting(5, 1e-10)
    with jt.jitter(None):                            # an explicit block wins over the environment
        assert jt.active() is None
    monkeypatch.setenv(jt.ENV_VAR, "five")
    with pytest.raises(ValueError, match="LVLIB_JITTER='five'"):
        jt.active()


@pytest.mark.parametrize("seed, size, match", [(-1, 1e-12, "seed"), (1.5, 1e-12, "seed"), (1, 0.0, "size"),
                                                (1, 1e-3, "size"), (1, float("nan"), "size")])
def test_bad_settings(seed, size, match):
    with pytest.raises((TypeError, ValueError), match=match):
        jt.JitterSetting(seed, size)


def test_unknown_site():
    with pytest.raises(ValueError, match="site must be one of"):
        jt.perturb(np.ones(2), "nope")


def test_perturbed_start_reaches_slsqp_and_leaves_a_unique_optimum_alone():
    # a convex problem: min (x - 1)^2 + (y + 2)^2 subject to x + y >= 0 (optimum (1.5, -1.5), unique)
    z = ca.SX.sym("z", 2)
    nlp = NLP(z, (z[0] - 1) ** 2 + (z[1] + 2) ** 2, c_ineq=z[0] + z[1])
    plain = nlp.solve([0.3, 0.1])
    runs = perturbed_runs(lambda: nlp.solve([0.3, 0.1]), seeds=range(6))
    assert all(r.success for r in runs) and plain.success
    assert any(not np.array_equal(r.z, plain.z) for r in runs)         # the perturbation reached the solver
    assert all(np.allclose(r.z, [1.5, -1.5], atol=1e-6) for r in runs)  # and did not move the answer
    assert len(landings([r.f for r in runs], tol=1e-6).optima) == 1


def test_landings_groups_and_shares():
    v = [10.0, 10.2, 30.0, 10.1, float("nan"), 30.3, 55.0]
    land = landings(v, tol=0.5)
    assert [o.count for o in land.optima] == [3, 2, 1]
    assert land.best.value == pytest.approx(10.1) and land.mode is land.optima[0]
    assert land.n_converged == 6 and land.size == 7
    share, lo, hi = land.share(land.optima[1])
    assert share == pytest.approx(2 / 7) and lo < share < hi
    assert land.match(30.2) is land.optima[1] and land.match(40.0) is None
    again = type(land).from_dict(land.to_dict())
    assert again.optima == land.optima and np.array_equal(np.isnan(again.values), np.isnan(land.values))
    with pytest.raises(ValueError, match="no member converged"):
        landings([1.0, 2.0], converged=[False, False])
    with pytest.raises(ValueError, match="tol"):
        landings([1.0], tol=0.0)


@pytest.mark.parametrize("k, n", [(0, 10), (3, 10), (10, 10), (156, 200), (1, 1000)])
def test_clopper_pearson_against_scipy(k, n):
    ref = binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    assert clopper_pearson(k, n) == pytest.approx((ref.low, ref.high), abs=1e-12)


def test_ensemble_size_is_the_smallest_that_finds_the_optimum():
    for p, conf in ((0.37, 0.99), (0.05, 0.95), (0.5, 0.999)):
        m = ensemble_size(p, conf)
        assert (1 - p) ** m <= 1 - conf < (1 - p) ** (m - 1)



def test_correction_qp_solver_failure_is_a_runtime_error(monkeypatch):
    """A QP solver that gives up (cvxpy's SolverError) surfaces as the RuntimeError the correction loop reports
    (success=False, the reason in the message) instead of escaping from the loop."""
    import cvxpy as cp

    from lvlib.trajectory.problem import TrajectoryProblem
    from lvlib.trajectory.svmc import CorrectionOptions, CorrectionQP
    from lvlib.trajectory.vmc import VMCProblem

    prob = VMCProblem(TrajectoryProblem.from_case(4), 5)
    qp = CorrectionQP(prob, CorrectionOptions())
    sol = prob.solve(prob.initial_subspace())
    u, sub, info = qp.step(sol.u, sol.subspace, 1.0)          # the real solver: a step
    assert np.all(np.isfinite(u)) and info["status"].startswith("optimal")

    def gives_up(self, *a, **k):
        raise cp.error.SolverError("Solver 'CLARABEL' failed.")

    monkeypatch.setattr(cp.Problem, "solve", gives_up)
    with pytest.raises(RuntimeError, match="gave up"):
        qp.step(sol.u, sol.subspace, 1.0)
