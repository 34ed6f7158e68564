"""M-Delta LFT and mu bounds."""
import control
import numpy as np
import pytest
import slycot

from lvlib.control import lqg, mu
from lvlib.control import params as cp
from lvlib.control import plant as fp
from lvlib.control import uncertainty as un
from lvlib.control.lti import ss_freqresp

P = fp.PlantParams()
LFT = mu.plant_lft(P)
D = lqg.design_lqi(P, cp.LQI_PI2_WEIGHTS)


def test_lft_reproduces_perturbed_plant():
    assert LFT.nblock == 14 and LFT.pairs == (4, 8, 12)
    d = np.vstack([un.sample_uniform(8, 0), un.sample_vertices(4, seed=1), np.zeros(11)])
    A1, B1, _ = mu.lft_plant_matrices(LFT, d)
    A2, B2, _ = un.batch_plant_matrices(P, d)
    np.testing.assert_allclose(A1, A2, rtol=0, atol=1e-12 * np.abs(A2).max())
    np.testing.assert_array_equal(B1, B2)


def test_closed_loop_lft_poles_are_perturbed_poles():
    M = mu.closed_loop_lft(LFT, D.controller)
    row = un.sample_uniform(1, 9)[0]
    Dl = np.diag(row[list(LFT.block_param)])
    Acl = M.A + M.B @ Dl @ np.linalg.solve(np.eye(14) - M.D @ Dl, M.C)
    ref = un.closed_loop_eigvals(P, row[None], D.controller)[0]
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(Acl)), np.sort_complex(ref),
                               rtol=1e-7, atol=1e-7)


def test_dg_bound_exact_on_diagonal_and_certified():
    Z = np.diag([0.5, -2.0, 1.0 + 0j])
    ub, _ = mu.dg_upper(Z)
    assert 2.0 - 1e-9 <= ub <= 2.0 + 1e-3
    # a purely imaginary scalar has real mu 0 (no real delta makes 1 - z delta = 0)
    assert mu.dg_upper(np.array([[3.0j]]), iters=200)[0] < 0.05
    rng = np.random.default_rng(2)
    Zr = rng.normal(size=(4, 4)) + 1j * rng.normal(size=(4, 4))
    ub, th = mu.dg_upper(Zr, pairs=(1,), iters=200)
    Dm, Gm = mu.dg_scaling_matrices(th, 4, (1,))
    assert np.linalg.eigvalsh(Dm).min() > 0 and np.allclose(Gm, Gm.conj().T)
    lmi = Zr.conj().T @ Dm @ Zr + 1j * (Gm @ Zr - Zr.conj().T @ Gm) - (ub ** 2) * Dm
    assert np.linalg.eigvalsh(0.5 * (lmi + lmi.conj().T)).max() <= 1e-8 * ub ** 2
    # independent blocks: compare with SLICOT AB13MD
    ub_ind, _ = mu.dg_upper(Zr, iters=300)
    ref = slycot.ab13md(Zr, np.ones(4, dtype=np.int64), np.ones(4, dtype=np.int64))[0]
    assert ub_ind == pytest.approx(ref, rel=0.03)
    assert ub <= ub_ind * (1 + 1e-3)  # repeated structure: smaller set, smaller bound


@pytest.mark.parametrize("w", [1.0, 20.0, 31.98])
def test_dg_upper_bound_against_ab13md_on_the_plant_sized_problem(w):
    """The 14 x 14 M(j w) of the LQI loop: with independent 1x1 blocks the D-G bound of mu_upper must
    agree with SLICOT AB13MD (its own optimizer, called here directly), and the repeated-omega
    structure may only lower it; the mu_upper ``method="ab13md"`` path returns AB13MD's bound."""
    M = mu.closed_loop_lft(LFT, D.controller)
    Z = ss_freqresp(M.A, M.B, M.C, M.D, np.array([w]))[0]
    ref = slycot.ab13md(Z, np.ones(14, dtype=np.int64), np.ones(14, dtype=np.int64))[0]
    ub_ind = mu.mu_upper(M, np.array([w]), iters=300)[0]
    assert ub_ind == pytest.approx(ref, rel=0.01)
    ub_rep = mu.mu_upper(M, np.array([w]), LFT.pairs, iters=300)[0]
    assert ub_rep <= ub_ind * (1 + 1e-6)
    ub_ab, th = mu.mu_upper(M, np.array([w]), method="ab13md", return_scalings=True)
    assert ub_ab[0] == pytest.approx(min(ref, mu.complex_mu_upper(Z)), rel=1e-6)
    # the returned scalings certify the bound in the D-G inequality
    Dm, Gm = mu.dg_scaling_matrices(th[0], 14)
    lmi = Z.conj().T @ Dm @ Z + 1j * (Gm @ Z - Z.conj().T @ Gm) - (ub_ab[0] ** 2) * Dm
    assert np.linalg.eigvalsh(0.5 * (lmi + lmi.conj().T)).max() <= 1e-7 * ub_ab[0] ** 2 * np.abs(Dm).max()


def test_ab13md_failure_raises_instead_of_a_silent_bound(monkeypatch):
    M = mu.closed_loop_lft(LFT, D.controller)

    def broken(*args, **kwargs):
        raise slycot.exceptions.SlycotArithmeticError("forced failure", 5)

    monkeypatch.setattr(slycot, "ab13md", broken)
    with pytest.raises(RuntimeError, match=r"AB13MD failed at omega = 5 rad/s"):
        mu.mu_upper(M, np.array([5.0]), method="ab13md")


def test_lower_bound_is_a_boundary_point_below_upper_bound():
    wc = mu.lower_bound_at(P, D.controller, 32.0)
    assert wc is not None
    lam = un.closed_loop_eigvals(P, wc.delta[None], D.controller, allow_outside=True)[0]
    assert np.min(np.abs(lam - 32.0j)) < 1e-5
    M = mu.closed_loop_lft(LFT, D.controller)
    Z = ss_freqresp(M.A, M.B, M.C, M.D, np.array([32.0]))[0]
    Dl = np.diag(wc.delta[list(LFT.block_param)])
    assert np.linalg.svd(np.eye(14) - Z @ Dl, compute_uv=False)[-1] < 1e-6
    ub = mu.mu_upper(M, np.array([32.0]), LFT.pairs, iters=200)[0]
    assert ub >= wc.mu_lower * (1 - 1e-6)


def test_mu_rejects_unstable_nominal_loop():
    """Open loop (the plant's unstable rigid pole) and the PI2 design with its feedback sign reversed are
    unstable nominal loops (python-control's feedback says so): both the upper bound and the lower-bound
    search refuse them, at an admissible smax; the stabilizing design is accepted."""
    zero = control.ss([], [], [], [[0.0, 0.0]])
    flipped = D.controller * control.ss([], [], [], [[1.0, 0.0], [0.0, -1.0]])      # u = K_r r - K_y y
    G = fp.pitch_plant(P)
    for K in (zero, flipped):
        poles = control.feedback(G, K[0, 1], sign=+1).poles()          # u = K_y y, positive feedback
        assert np.max(poles.real) > 0
        with pytest.raises(ValueError, match="nominal closed loop is unstable"):
            mu.mu_analysis(P, K, n_freq=5)
        with pytest.raises(ValueError, match="nominal closed loop is unstable"):
            mu.worst_case(P, K, smax=1.0)
    assert mu.worst_case(P, D.controller, smax=1.0).mu_lower > 0


def test_mu_analysis_bounds_consistent():
    r = mu.mu_analysis(P, D.controller, n_freq=40, seed=0)
    assert r.peak_upper >= r.lower.mu_lower * (1 - 1e-6)  # upper >= lower everywhere
    assert r.peak_upper >= r.grid_peak
    assert r.lower.mu_lower > 1 and not r.robustly_stable  # the PI2 design is not robust
    j = np.argmin(np.abs(r.omega - r.lower.freq))
    assert r.upper[j] >= r.lower.mu_lower * (1 - 1e-3)


def test_worst_case_is_not_worse_than_any_vertex():
    """The search must find the vertex family that destabilizes the set-1 H-inf design at scale 1.33
    (a bending mode that is not the rightmost pole at scale 1, missed by a ranking at scale 1)."""
    from lvlib.control.hinf import design_2dof_hinf
    from lvlib.control.weights import weight_set_1

    K = design_2dof_hinf(fp.pitch_plant(P), weight_set_1(reading="role")).K
    V = un.sample_vertices()
    lo, hi = np.zeros(len(V)), np.full(len(V), 3.0)
    ok = un.spectral_abscissa(P, V * 3.0, K, allow_outside=True) > 0
    for _ in range(20):                       # independent bisection of every vertex direction
        mid = 0.5 * (lo + hi)
        uns = un.spectral_abscissa(P, V * mid[:, None], K, allow_outside=True) > 0
        hi, lo = np.where(uns, mid, hi), np.where(uns, lo, mid)
    best_vertex = hi[ok].min()
    wc = mu.worst_case(P, K, seed=0)
    assert wc.scale <= best_vertex * (1 + 1e-5)
    lam = un.closed_loop_eigvals(P, wc.delta[None], K, allow_outside=True)[0]
    assert np.min(np.abs(lam - 1j * wc.freq)) < 1e-5 * wc.freq   # a boundary point at j freq


def test_zero_iterations_is_the_bound_at_the_starting_scaling():
    """Documented: iters=0 optimizes nothing; the D-G bound at the starting scaling is still an upper bound,
    no tighter than the optimized one, and above the AB13MD reference."""
    M = mu.closed_loop_lft(LFT, D.controller)
    w = np.array([20.0])
    Z = ss_freqresp(M.A, M.B, M.C, M.D, w)[0]
    ref = slycot.ab13md(Z, np.ones(14, dtype=np.int64), np.ones(14, dtype=np.int64))[0]
    ub0 = mu.mu_upper(M, w, iters=0)[0]
    ub = mu.mu_upper(M, w, iters=300)[0]
    assert ub <= ub0 * (1 + 1e-9)
    assert ub0 >= ref * (1 - 0.01)
