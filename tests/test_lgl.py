"""LGL nodes, weights, differentiation matrix and barycentric interpolation (lvlib.trajectory.lgl)."""
import numpy as np
import pytest
from numpy.polynomial import legendre as npleg

from lvlib.trajectory.lgl import (
    barycentric_weights,
    lagrange_interpolate,
    lagrange_matrix,
    lgl,
    lgl_diff_matrix,
    lgl_nodes,
    lgl_weights,
    time_nodes,
)


def test_known_nodes_and_weights():
    np.testing.assert_allclose(lgl_nodes(2), [-1, 0, 1], atol=1e-15)
    np.testing.assert_allclose(lgl_weights(2), [1 / 3, 4 / 3, 1 / 3], rtol=1e-14)
    s = 1 / np.sqrt(5)
    np.testing.assert_allclose(lgl_nodes(3), [-1, -s, s, 1], atol=1e-15)
    np.testing.assert_allclose(lgl_weights(3), [1 / 6, 5 / 6, 5 / 6, 1 / 6], rtol=1e-14)
    s = np.sqrt(3 / 7)
    np.testing.assert_allclose(lgl_nodes(4), [-1, -s, 0, s, 1], atol=1e-15)
    np.testing.assert_allclose(lgl_weights(4), [1 / 10, 49 / 90, 32 / 45, 49 / 90, 1 / 10], rtol=1e-14)


@pytest.mark.parametrize("N", [5, 10, 20, 40])
def test_nodes_ascending_and_zeros_of_dLN(N):
    x = lgl_nodes(N)
    assert x[0] == -1.0 and x[-1] == 1.0 and np.all(np.diff(x) > 0)
    dL = npleg.legder(np.eye(N + 1)[N])
    assert np.max(np.abs(npleg.legval(x[1:-1], dL))) < 1e-10 * N**2
    np.testing.assert_allclose(x, -x[::-1], atol=1e-14)


@pytest.mark.parametrize("N", [4, 8, 15, 20, 30])
def test_quadrature_exact_to_degree_2N_minus_1(N):
    x, w = lgl_nodes(N), lgl_weights(N)
    for k in range(2 * N):
        exact = 0.0 if k % 2 else 2.0 / (k + 1)
        assert abs(w @ x**k - exact) < 1e-12, k
    # and not exact at degree 2N: the quadrature of L_N^2 gives 2/N instead of 2/(2N + 1)
    LN = npleg.legval(x, np.eye(N + 1)[N])
    assert w @ LN**2 == pytest.approx(2.0 / N, rel=1e-12)


@pytest.mark.parametrize("N", [4, 8, 15, 20])
def test_diff_matrix_exact_on_polynomials(N):
    x, D = lgl_nodes(N), lgl_diff_matrix(N)
    assert D[0, 0] == pytest.approx(-N * (N + 1) / 4, rel=1e-12)
    assert D[N, N] == pytest.approx(N * (N + 1) / 4, rel=1e-12)
    np.testing.assert_allclose(np.diag(D)[1:-1], 0.0, atol=1e-11)
    rng = np.random.default_rng(N)
    c = rng.normal(size=N + 1)                    # random polynomial of degree N
    p = np.polynomial.Polynomial(c)
    np.testing.assert_allclose(D @ p(x), p.deriv()(x), atol=1e-10 * N**2 * np.abs(c).sum())
    np.testing.assert_allclose(D @ D @ p(x), p.deriv(2)(x), atol=1e-9 * N**4 * np.abs(c).sum())
    # degree N + 1 is not differentiated exactly
    assert np.max(np.abs(D @ x ** (N + 1) - (N + 1) * x**N)) > 1e-8


def test_time_scaling_and_bad_input():
    t = time_nodes(6, 10.0, 125.0)
    assert t[0] == 10.0 and t[-1] == 125.0
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match=r"order: the LGL order must be"):
            lgl(bad)
    with pytest.raises(ValueError, match=r"t0, tf: need finite t0 < tf"):
        time_nodes(6, 5.0, 5.0)
    with pytest.raises(ValueError, match=r"x: the nodes must be distinct"):
        barycentric_weights([0.0, 1.0, 1.0])


def test_interpolation_exact_at_nodes_and_on_polynomials():
    N = 12
    x = lgl_nodes(N)
    B = lagrange_matrix(x, x)
    np.testing.assert_allclose(B, np.eye(N + 1), atol=0)
    p = np.polynomial.Polynomial(np.arange(1, N + 2, dtype=float) / (N + 1))
    xs = np.linspace(-1, 1, 101)
    np.testing.assert_allclose(lagrange_interpolate(x, p(x), xs), p(xs), atol=1e-12)
    two = lagrange_interpolate(x, np.stack([p(x), 2 * p(x)], axis=1), xs)
    assert two.shape == (101, 2)
    np.testing.assert_allclose(two[:, 1], 2 * p(xs), atol=1e-12)


def test_interpolation_error_falls_spectrally():
    f = lambda x: 1.0 / (1.0 + 4.0 * x**2)         # analytic in a strip: geometric convergence
    xs = np.linspace(-1, 1, 2001)
    errs = []
    for N in (8, 16, 32, 64):
        x = lgl_nodes(N)
        errs.append(np.max(np.abs(lagrange_interpolate(x, f(x), xs) - f(xs))))
    errs = np.array(errs)
    # error at least squares with every doubling of N (geometric, not algebraic, decay)
    assert np.all(errs[1:] < errs[:-1] ** 1.6), errs
    assert errs[-1] < 1e-10
    # equispaced nodes diverge on the same function (Runge), LGL do not
    runge = lambda x: 1.0 / (1.0 + 25.0 * x**2)
    xe, xl = np.linspace(-1, 1, 33), lgl_nodes(32)
    assert np.max(np.abs(lagrange_interpolate(xe, runge(xe), xs) - runge(xs))) > 1.0
    assert np.max(np.abs(lagrange_interpolate(xl, runge(xl), xs) - runge(xs))) < 1e-2
