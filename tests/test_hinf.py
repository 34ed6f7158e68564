"""2-DOF H-infinity synthesis (section 4.3.2) and the two-loop rewriting (eq. 4.34)."""
import time

import control
import numpy as np
import pytest
from control_reference import reference_loop, reference_margins

from lvlib.control import lqg
from lvlib.control.hinf import (
    HINF_SETTINGS,
    HinfSettings,
    check_hinf_assumptions,
    design_2dof_hinf,
    generalized_plant,
    hinfsyn_bounded,
    reduce_controller,
    tzw_formula,
)
from lvlib.control.lti import closed_loop_2dof, split_2dof
from lvlib.control.margins import loop_margins
from lvlib.control.params import TWO_LOOP_WEIGHTS
from lvlib.control.plant import PlantParams, pitch_plant, rigid_pitch_plant
from lvlib.control.twoloop import (
    design_two_loop,
    inner_plant,
    mixed_sensitivity_plant,
    outer_weights,
    two_loop_2dof,
    two_loop_closed_loop,
)
from lvlib.control.weights import (
    WeightSet,
    control_weight,
    model_reference,
    performance_weight_1,
    primary_weight_set,
    weight_set_1,
    weight_set_2,
)

OMEGA = np.logspace(-3, 3.5, 300)


@pytest.fixture(scope="module")
def G():
    return pitch_plant()


@pytest.fixture(scope="module", params=[("set1", "role"), ("set2", "role"),
                                        ("set2", "reciprocal")])
def design(request, G):
    which, reading = request.param
    ws = weight_set_1(reading=reading) if which == "set1" else weight_set_2(reading=reading)
    return design_2dof_hinf(G, ws)


def test_generalized_plant_is_eq_4_28(G, design):
    """lft(P, K) equals the closed-form T_zw of eq. 4.28 at every frequency."""
    P = generalized_plant(G, design.weights)
    assert P.ninputs == 3 and P.noutputs == 4
    T_lft = P.lft(design.K, nu=1, ny=2)(1j * OMEGA)
    T_eq = tzw_formula(G, design.K_r, design.K_y, design.weights, OMEGA)
    scale = np.max(np.abs(T_eq))
    np.testing.assert_allclose(T_lft, T_eq, atol=1e-8 * scale)


def test_gamma_achieved_is_closed_loop_norm(G, design):
    """gamma_achieved against the peak of sigma_max(T_zw(j w)) of the closed form of eq. 4.28
    (tzw_formula, from G, K_r, K_y and the weights: not the lft / control.norm the synthesis used)."""
    s = design.synthesis
    w = np.logspace(-4, 4, 4000)
    sig = np.linalg.svd(np.moveaxis(tzw_formula(G, design.K_r, design.K_y, design.weights, w), -1, 0),
                        compute_uv=False)[:, 0]
    k = int(np.argmax(sig))                       # refine around the grid peak
    wf = np.linspace(w[max(k - 1, 0)], w[min(k + 1, w.size - 1)], 2001)
    sig_f = np.linalg.svd(np.moveaxis(tzw_formula(G, design.K_r, design.K_y, design.weights, wf), -1, 0),
                          compute_uv=False)[:, 0]
    peak = max(sig.max(), sig_f.max())
    assert peak <= s.gamma_achieved * (1 + 1e-6)          # a grid can only under-estimate the norm
    assert peak >= s.gamma_achieved * (1 - 1e-3)
    # the suboptimal controller is computed at backoff * gamma_opt and achieves a norm between the two
    assert s.gamma_solve == pytest.approx(HINF_SETTINGS.backoff * s.gamma_opt)
    assert s.gamma_opt * (1 - 2 * HINF_SETTINGS.gamma_rtol) <= s.gamma_achieved <= s.gamma_solve * (1 + 1e-6)
    # the backoff removes the ~5e8 rad/s pole of the optimal controller
    assert s.max_pole < 1e3


@pytest.mark.parametrize("n, grm_db, gm_db, pm_deg", [(1, -6.805, 5.307, 26.93), (2, -6.430, 4.583, 25.09)])
def test_primary_design_margins_by_python_control(G, n, grm_db, gm_db, pm_deg):
    """The primary design of each weight set (issue 13): its margins by loop_margins equal python-control's
    stability_margins on the loop python-control forms from the plant and the controller, and are pinned
    to the values measured that way (a change of the design or of the margin code shows here)."""
    K = design_2dof_hinf(G, primary_weight_set(n)).K
    ref = reference_margins(reference_loop(G, K))
    m = loop_margins(-(G * K[0, 1]))
    assert ref.stable and m.stable
    assert (m.grm_db, m.gm_db, m.pm_deg) == pytest.approx((ref.grm_db, ref.gm_db, ref.pm_deg), abs=1e-3)
    assert (ref.grm_db, ref.gm_db, ref.pm_deg) == pytest.approx((grm_db, gm_db, pm_deg), abs=0.01)


def test_primary_weight_sets_are_the_printed_formulas_with_reciprocal_w_u():
    """Eq. 4.29-4.33 written out here with the values printed in section 4.3.3, W_u read as the
    reciprocal of the printed formula (``|W_u(0)| = eps_u``, ``|W_u(j inf)| = M_u``), and the model
    reference ``omega_m^2 / (s^2 + 2 zeta_m omega_m s + omega_m^2)`` with zeta_m = 0.9, omega_m = 2."""
    s = 1j * np.logspace(-3, 4, 50)

    def w_u(M_u, omega_u, eps_u, k):                    # 1 / ((s / M_u^(1/k) + w_u) / (s + w_u eps_u^(1/k)))^k
        return ((s + omega_u * eps_u ** (1 / k)) / (s / M_u ** (1 / k) + omega_u)) ** k

    M = 4.0 / (s ** 2 + 3.6 * s + 4.0)
    printed = {1: ((s / 3.0 + 0.8) / (s + 0.8 * 0.5), w_u(10.0, 25.0, 0.01, 3)),               # eq. 4.29, 4.30
               2: ((s ** 2 + 3.511 * s + 0.5178) / (2.884 * s ** 2 + 2.027 * s + 0.01546),     # eq. 4.32
                   w_u(10.0, 20.0, 0.01, 3))}                                                   # eq. 4.33
    for n, (W_p, W_u) in printed.items():
        ws = primary_weight_set(n)
        for got, ref in ((ws.W_p, W_p), (ws.W_u, W_u), (ws.M, M)):
            np.testing.assert_allclose(np.ravel(got(s)), ref, rtol=1e-12)
        assert abs(ws.W_u(0)) == pytest.approx(0.01, rel=1e-12)            # eps_u at low frequency
        assert abs(ws.W_u(1e9j)) == pytest.approx(10.0, rel=1e-6)          # M_u at high frequency
        assert ws.name == f"set {n} (primary)"


def test_gamma_opt_agrees_with_control_hinfsyn(G):
    ws = weight_set_1(reading="reciprocal")
    P = generalized_plant(G, ws)
    _, _, gam, _ = control.hinfsyn(P, 2, 1)
    res = hinfsyn_bounded(P, 2, 1)
    assert res.gamma_opt == pytest.approx(gam, rel=3 * HINF_SETTINGS.gamma_rtol)


def test_nominal_closed_loop_stable(G, design):
    cl = closed_loop_2dof(G, design.K)
    assert np.max(cl.poles().real) < 0


def test_2dof_split_reproduces_closed_loop(G, design):
    """y = S G K_r r + S d and u = S K_r r + K_y S d (eq. 4.25-4.26) from the columns of K."""
    K_r, K_y = split_2dof(design.K)
    s = 1j * OMEGA
    g, kr, ky = (np.ravel(x(s)) for x in (G, K_r, K_y))
    S = 1 / (1 - g * ky)
    H = closed_loop_2dof(G, design.K)(s)          # outputs [y, u], inputs [r, d]
    np.testing.assert_allclose(H[0, 0], S * g * kr, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(H[0, 1], S, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(H[1, 0], S * kr, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(H[1, 1], ky * S, rtol=1e-7, atol=1e-12)
    # the same transfer functions through control.feedback (independent construction)
    Tyr = control.feedback(G, K_y, sign=1) * K_r
    np.testing.assert_allclose(np.ravel(Tyr(s)), H[0, 0], rtol=1e-6, atol=1e-10)


def test_weighted_closed_loop_below_gamma(G, design):
    """Every entry of T_zw is bounded by the achieved gamma (H-inf norm >= entry norm)."""
    T = tzw_formula(G, design.K_r, design.K_y, design.weights, np.logspace(-3, 4, 3000))
    assert np.max(np.abs(T)) <= design.synthesis.gamma_achieved * (1 + 1e-6)


def test_printed_wu_gives_useless_gamma(G):
    d = design_2dof_hinf(G, weight_set_1(reading="printed"))
    assert d.synthesis.gamma_opt > 50


def test_w_t_augmentation_eq_4_31(G):
    base = weight_set_1(reading="role")
    ws = WeightSet(base.W_p, base.W_u, base.M, W_T=control.tf([0.1], [1.0]), name="z3")
    d = design_2dof_hinf(G, ws)
    P = generalized_plant(G, ws)
    assert P.noutputs == 5
    T_lft = P.lft(d.K, nu=1, ny=2)(1j * OMEGA)
    T_eq = tzw_formula(G, d.K_r, d.K_y, ws, OMEGA)
    np.testing.assert_allclose(T_lft, T_eq, atol=1e-8 * np.max(np.abs(T_eq)))
    # adding an output cannot lower the optimal gamma
    assert d.synthesis.gamma_opt >= design_2dof_hinf(G, base).synthesis.gamma_opt * (1 - 1e-3)


def test_reduced_controller_keeps_stability(G):
    d = design_2dof_hinf(G, weight_set_2(reading="role"), order=10)
    assert d.order == 10
    assert np.max(closed_loop_2dof(G, d.K).poles().real) < 0


# -- two-loop structure, eq. 4.34 ------------------------------------------------------------

@pytest.fixture(scope="module")
def two_loop(G):
    K_lqg = -lqg.design_lqg().controller[0, 1]
    return design_two_loop(G, K_lqg)


def test_two_loop_equivalence_exact(G, two_loop):
    """The 2-DOF form of eq. 4.34 has the closed loop of the literal two-loop diagram."""
    cl_diagram = two_loop_closed_loop(G, two_loop.K_lqg, two_loop.K_inf)
    cl_2dof = closed_loop_2dof(G, two_loop.design.K)
    s = 1j * OMEGA
    a = cl_diagram(s)[:, 0, :]
    b = cl_2dof(s)[:, 0, :]
    np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-10)
    pa, pb = np.sort_complex(cl_diagram.poles()), np.sort_complex(cl_2dof.poles())
    np.testing.assert_allclose(pa, pb, rtol=1e-7, atol=1e-7)


def test_two_loop_parts_are_eq_4_34(two_loop):
    s = 1j * OMEGA
    kl, ki = np.ravel(two_loop.K_lqg(s)), np.ravel(two_loop.K_inf(s))
    K_r, K_y = split_2dof(two_loop.design.K)
    np.testing.assert_allclose(np.ravel(K_r(s)), kl * ki, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.ravel(K_y(s)), -kl * (1 + ki), rtol=1e-9, atol=1e-12)
    # with a static K_inf = 0 the two-loop controller is the LQG feedback alone
    K0 = two_loop_2dof(two_loop.K_lqg, control.ss([], [], [], [[0.0]]))
    np.testing.assert_allclose(np.ravel(K0[0, 1](s)), -kl, rtol=1e-12)


def test_mixed_sensitivity_plant_is_weighted_loop(two_loop):
    """z1 = W_p e, z2 = W_u u, e = r - G' u (checked against control.interconnect)."""
    W_p, W_u = outer_weights(TWO_LOOP_WEIGHTS)
    P = mixed_sensitivity_plant(two_loop.inner, W_p, W_u)
    g = control.ss(two_loop.inner, inputs="u", outputs="yg", name="G")
    wp = control.ss(W_p, inputs="e", outputs="z1", name="Wp")
    wu = control.ss(W_u, inputs="u", outputs="z2", name="Wu")
    se = control.summing_junction(inputs=["r", "-yg"], output="e", name="se")
    ref = control.interconnect([g, wp, wu, se], inplist=["r", "u"], outlist=["z1", "z2", "e"])
    s = 1j * OMEGA
    np.testing.assert_allclose(P(s), ref(s), rtol=1e-8, atol=1e-12)


def test_two_loop_margins_match_python_control(G, two_loop):
    """The two-loop row's margins by loop_margins against control.stability_margins on the loop
    python-control forms from the plant and the 2-DOF controller (not against the calibration targets)."""
    K = two_loop.design.K
    m = loop_margins(-(G * two_loop.design.K_y))
    ref = reference_margins(reference_loop(G, K))
    assert m.stable and ref.stable
    assert m.grm_db == pytest.approx(ref.grm_db, abs=1e-3)
    assert m.gm_db == pytest.approx(ref.gm_db, abs=1e-3)
    assert m.pm_deg == pytest.approx(ref.pm_deg, abs=1e-3)


# -- bad input -------------------------------------------------------------------------------

def test_integrator_weight_rejected(G):
    with pytest.raises(ValueError, match="pole"):
        generalized_plant(G, WeightSet(control.tf([1], [1, 0]), control_weight(10, 25, 0.01, 3),
                                       model_reference(0.9, 2.0)))


def test_strictly_proper_wu_rejected_before_sb10ad(G):
    ws = WeightSet(performance_weight_1(3, 0.8, 0.5), control.tf([1.0], [1.0, 25.0]),
                   model_reference(0.9, 2.0))
    with pytest.raises(ValueError, match="biproper"):
        generalized_plant(G, ws)
    # the same plant assembled by hand has D12 = 0: the pre-check catches it
    P = generalized_plant(G, weight_set_1())
    D = np.array(P.D)
    D[1, 2] = 0.0
    P0 = control.ss(P.A, P.B, P.C, D)
    with pytest.raises(ValueError, match=r"\(A2\) D12"):       # raised by the pre-check, not by SB10AD
        check_hinf_assumptions(P0, 2, 1)
    with pytest.raises(ValueError, match=r"\(A2\) D12"):
        hinfsyn_bounded(P0, 2, 1)


def test_undamped_mode_rejected():
    G0 = control.ss(control.tf([7.07], [1, 0, -3.22]) + control.tf([30.0], [1, 0, 900.0]))
    with pytest.raises(ValueError, match="imaginary axis"):
        hinfsyn_bounded(generalized_plant(G0, weight_set_1()), 2, 1)


def test_unstabilizable_rejected():
    P = generalized_plant(rigid_pitch_plant(), weight_set_1())
    B = np.array(P.B)
    B[:, 2] = 0.0                       # u reaches nothing: the rigid body cannot be stabilized
    D = np.array(P.D)
    with pytest.raises(ValueError, match=r"\(A1\) \(A, B2\) is not stabilizable \(mode 1\.794\+0j\)"):
        check_hinf_assumptions(control.ss(P.A, B, P.C, D), 2, 1)


def test_bad_partition_and_non_siso():
    P = generalized_plant(rigid_pitch_plant(), weight_set_1())
    with pytest.raises(ValueError, match="partition"):
        check_hinf_assumptions(P, 0, 1)
    with pytest.raises(ValueError, match="SISO"):
        generalized_plant(control.ss(np.eye(2) * -1, np.eye(2), np.eye(2), np.zeros((2, 2))),
                          weight_set_1())
    with pytest.raises(ValueError, match=r"order must be an integer in \[1, 2\]"):
        reduce_controller(control.ss(-np.eye(2), np.ones((2, 1)), np.ones((1, 2)), 0), 3)


def test_inner_loop_must_be_stable():
    with pytest.raises(ValueError, match="unstable"):
        inner_plant(pitch_plant(), control.ss([], [], [], [[0.0]]))


def test_synthesis_time_is_bounded(G):
    """hinfsyn_bounded with a bound far below one SB10AD call raises TimeoutError naming the bound, and
    returns about that soon (the child is not waited for); with the default bound the same synthesis
    finishes, and its gamma_opt is python-control's."""
    P = generalized_plant(G, weight_set_1(reading="reciprocal"))
    tic = time.perf_counter()
    with pytest.raises(TimeoutError, match="SB10AD gamma iteration did not finish within 0.0 s"):
        hinfsyn_bounded(P, 2, 1, HinfSettings(timeout_s=1e-4))
    assert time.perf_counter() - tic < 5.0
    _, _, gam, _ = control.hinfsyn(P, 2, 1)
    assert hinfsyn_bounded(P, 2, 1).gamma_opt == pytest.approx(gam, rel=3 * HINF_SETTINGS.gamma_rtol)


def test_infeasible_gamma_range_reports():
    settings = HinfSettings(gamma_max=1e-3, gamma_start=1e-4)
    with pytest.raises(RuntimeError, match="admissible"):
        design_2dof_hinf(pitch_plant(PlantParams()), weight_set_1(), settings=settings)
