"""LTI helpers: one 2-DOF closed loop, one controller split, one crossing-finder family, weighted outputs."""
import control
import numpy as np
import pytest

from lvlib.control import lqg, lti
from lvlib.control import plant as fp
from lvlib.control import uncertainty as un

P = fp.PlantParams()
G = fp.pitch_plant(P)
K = lqg.design_lqi(P).controller
S = 1j * np.logspace(-2, 2.5, 60)


def _interconnect_2dof(Gs, Ks):
    """y = G u + d, u = K [r; y], built from blocks by python-control (independent reference)."""
    g = control.ss(Gs, inputs="u", outputs="yg", name="G")
    k = control.ss(Ks, inputs=["r", "y"], outputs="u", name="K")
    add = control.summing_junction(inputs=["yg", "d"], output="y", name="add")
    return control.interconnect([g, k, add], inplist=["r", "d"], outlist=["y", "u"])


def test_closed_loop_2dof_matches_interconnect_and_feedback():
    cl = lti.closed_loop_2dof(G, K)
    ref = _interconnect_2dof(G, K)
    np.testing.assert_allclose(cl(S), ref(S), rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(cl.poles()), np.sort_complex(ref.poles()), rtol=1e-7, atol=1e-7)
    K_r, K_y = lti.split_2dof(K)
    Tyr = control.feedback(G, K_y, sign=1) * K_r          # S G K_r by control.feedback
    np.testing.assert_allclose(np.ravel(Tyr(S)), cl(S)[0, 0], rtol=1e-6, atol=1e-10)


def test_closed_loop_2dof_with_plant_feedthrough():
    """The algebraic loop 1 - D_G D_Ky is solved (a biproper plant and controller)."""
    Gd = control.ss(control.tf([0.5, 1.0, 2.0], [1.0, 3.0, 1.0]))
    Kd = control.ss([[-2.0]], [[1.0, -0.5]], [[0.7]], [[0.3, 0.4]])
    cl = lti.closed_loop_2dof(Gd, Kd)
    g, kr, ky = np.ravel(Gd(S)), np.ravel(Kd[0, 0](S)), np.ravel(Kd[0, 1](S))
    sens = 1.0 / (1.0 - g * ky)              # eq. 4.25-4.26 pointwise
    ref = np.array([[sens * g * kr, sens], [sens * kr, ky * sens]])
    np.testing.assert_allclose(cl(S), ref, rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError, match="algebraic loop"):
        lti.closed_loop_2dof(control.ss([], [], [], [[2.0]]), control.ss([], [], [], [[0.0, 0.5]]))


def test_batched_closed_loop_is_stack_of_single():
    d = un.sample_uniform(5, 3)
    A, B, C = un.batch_plant_matrices(P, d)
    Acl, Bcl, Ccl, Dcl = lti.closed_loop_2dof_matrices(A, B, C, K)
    for k in range(d.shape[0]):
        single = lti.closed_loop_2dof_matrices(A[k], B[k], C, K)
        for Mb, Ms in zip((Acl[k], Bcl[k], Ccl[k], Dcl), single):
            np.testing.assert_array_equal(Mb, Ms)
    # the feedback-only form of the same controller gives the same state matrix
    Ky = lti.split_2dof(K)[1]
    np.testing.assert_array_equal(lti.closed_loop_2dof_matrices(A, B, C, Ky)[0], Acl)


def test_controller_matrices_split():
    km = lti.controller_matrices(K)
    A, B, C, D = lti.abcd(K)
    np.testing.assert_array_equal(km.B_r, B[:, :1])
    np.testing.assert_array_equal(km.B_y, B[:, 1:])
    assert (km.D_r, km.D_y) == (D[0, 0], D[0, 1])
    k1 = lti.controller_matrices(control.ss([[-1.0]], [[2.0]], [[3.0]], [[4.0]]))
    assert k1.D_y == 4.0 and k1.D_r == 0.0 and not k1.B_r.any()
    with pytest.raises(ValueError, match="inputs"):
        lti.controller_matrices(control.ss([[-1.0]], [[1.0, 1.0, 1.0]], [[1.0]], [[0.0, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="one output"):
        lti.controller_matrices(control.ss([[-1.0]], [[1.0]], [[1.0], [1.0]], [[0.0], [0.0]]))
    with pytest.raises(ValueError, match=r"K must be 1x2 \(inputs r, y\)"):
        lti.split_2dof(control.ss([[-1.0]], [[2.0]], [[3.0]], [[4.0]]))


def test_abcd_and_freqresp():
    W = control.tf([1.0, 2.0], [1.0, 3.0, 5.0])
    A, B, C, D = lti.abcd(W)
    assert A.shape == (2, 2) and B.shape == (2, 1) and C.shape == (1, 2) and D.shape == (1, 1)
    np.testing.assert_allclose(lti.siso_freqresp(W, S.imag), np.ravel(W(S)), rtol=1e-12)
    A0, B0, C0, D0 = lti.abcd(control.ss([], [], [], [[2.0]]))
    assert A0.shape == (0, 0) and B0.shape == (0, 1) and C0.shape == (1, 0)
    with pytest.raises(TypeError, match=r"sys must be a control\.StateSpace or TransferFunction"):
        lti.abcd(np.eye(2))
    with pytest.raises(ValueError, match="SISO"):
        lti.siso_freqresp(K, S.imag)


def test_crossing_family_analytic():
    x = np.linspace(0.1, 10.0, 200)
    roots = lti.find_crossings(np.sin, x)
    np.testing.assert_allclose(roots, np.pi * np.arange(1, 4), atol=1e-12)
    np.testing.assert_array_equal(lti.find_crossings(np.sin, x, np.sin(x)), roots)
    assert lti.sign_change_brackets(np.array([1.0, 0.0, -1.0])).tolist() == [False, False]
    # linear interpolation is exact for a piecewise linear function, vectorized over rows
    f = np.vstack([x - 2.5, 7.0 - x])
    mask, t = lti.interpolated_crossings(f)
    xi = x[:-1] + t * (x[1:] - x[:-1])
    assert mask.sum(axis=1).tolist() == [1, 1]
    np.testing.assert_allclose(xi[mask], [2.5, 7.0], rtol=1e-12)
    assert lti.refine_crossing(lambda v: v ** 3 - 2.0, 0.0, 2.0) == pytest.approx(2 ** (1 / 3), rel=1e-12)


def test_append_output_weights_is_series_connection():
    """z_k = W_k s_k with s_1 = x1 + w, s_2 = w (checked against control.interconnect)."""
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    B = np.array([[1.0], [1.0]])
    W1 = control.tf([2.0, 1.0], [1.0, 4.0])
    W2 = control.tf([1.0, 3.0, 1.0], [1.0, 2.0, 5.0])
    Aa, Ba, Cz, Dz = lti.append_output_weights(A, B, [(np.array([[1.0, 0.0]]), np.array([[1.0]])),
                                                      (np.zeros((1, 2)), np.array([[1.0]]))], [W1, W2])
    assert Aa.shape == (5, 5) and Cz.shape == (2, 5)
    base = control.ss(A, B, np.array([[1.0, 0.0]]), [[1.0]], inputs="w", outputs="s1", name="base")
    w1 = control.ss(W1, inputs="s1", outputs="z1", name="W1")
    w2 = control.ss(W2, inputs="w", outputs="z2", name="W2")
    ref = control.interconnect([base, w1, w2], inplist=["w"], outlist=["z1", "z2"])
    np.testing.assert_allclose(control.ss(Aa, Ba, Cz, Dz)(S), ref(S), rtol=1e-10, atol=1e-12)
    with pytest.raises(ValueError, match=r"1 signals but 2 weights"):
        lti.append_output_weights(A, B, [(np.zeros((1, 2)), np.ones((1, 1)))], [W1, W2])
