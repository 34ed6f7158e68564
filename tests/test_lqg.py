"""Set-point LQG (eq. 4.9-4.13) and LQI (eq. 4.14-4.20) against independent references.

The gains are compared with python-control's ``lqr`` / ``lqe`` (the LQI through ``lqr``'s own
``integral_action`` augmentation), the closed loops with ``control.feedback`` and the margins with
``control.stability_margins``.  The calibrated nominal margins are *not* asserted against the values
they were calibrated to (that would test the calibration's target, not the design).
"""
import control
import numpy as np
import pytest
from control_reference import closed_loop_stable, reference_loop, reference_margins

from lvlib.control import lqg
from lvlib.control import params as cp
from lvlib.control import plant as fp
from lvlib.control.lti import split_2dof
from lvlib.control.margins import loop_gain, loop_margins

P = fp.PlantParams()
G = fp.pitch_plant(P)
A, B, C, _ = fp.plant_matrices(P)
DESIGNS = {
    "set-point LQG": lqg.design_lqg(P),
    "LQI PI1": lqg.design_lqi(P, cp.LQI_PI1_WEIGHTS),
    "LQI PI2": lqg.design_lqi(P, cp.LQI_PI2_WEIGHTS),
}


def test_riccati_gains_match_python_control():
    rng = np.random.default_rng(3)
    A0 = rng.normal(size=(4, 4))
    B0 = rng.normal(size=(4, 2))
    C0 = rng.normal(size=(1, 4))
    Q0 = np.diag([1.0, 2.0, 0.0, 0.5])
    R0 = np.array([[2.0, 0.3], [0.3, 1.0]])
    np.testing.assert_allclose(lqg.lqr_gain(A0, B0, Q0, R0), control.lqr(A0, B0, Q0, R0)[0], rtol=1e-8)
    W0 = B0 @ B0.T
    np.testing.assert_allclose(lqg.kalman_gain(A0, C0, W0, [[0.7]]),
                               control.lqe(A0, B0, C0, np.eye(2), [[0.7]])[0], rtol=1e-8)


def test_lqg_gains_are_python_controls_lqr_and_lqe():
    d, w = DESIGNS["set-point LQG"], cp.LQG_WEIGHTS
    Q = w.q_theta * C.T @ C
    Q[0, 0] += w.q_rate
    K_ref = control.lqr(A, B, Q, [[1.0]])[0]
    np.testing.assert_allclose(d.K, K_ref, rtol=1e-6, atol=1e-7 * np.abs(K_ref).max())
    # process noise w_proc through B, w_rigid on (theta_dot, theta); unit measurement noise
    Gn = np.hstack([B, np.eye(10)[:, :2]])
    L_ref = control.lqe(A, Gn, C, np.diag([w.w_proc, w.w_rigid, w.w_rigid]), [[w.v_meas]])[0]
    np.testing.assert_allclose(d.L, L_ref, rtol=1e-6, atol=1e-7 * np.abs(L_ref).max())


@pytest.mark.parametrize("name", ["LQI PI1", "LQI PI2"])
def test_lqi_gain_is_python_controls_integral_lqr(name):
    """Eq. 4.14-4.16 is LQR on [x_dot; e] with input u_dot; python-control's integral_action builds
    the same augmentation itself ([x; z], z' = C_int x with C_int = -C for e = r - y)."""
    d = DESIGNS[name]
    w = d.weights
    Qt = np.zeros((11, 11))
    Qt[:10, :10] = w.p2 * C.T @ C
    Qt[10, 10] = w.p1
    K_ref = control.lqr(control.ss(A, B, C, 0), Qt, [[1.0]], integral_action=-C)[0]
    np.testing.assert_allclose(d.K, K_ref, rtol=1e-6, atol=1e-7 * np.abs(K_ref).max())


@pytest.mark.parametrize("name", list(DESIGNS))
def test_closed_loop_stable_with_unit_dc_gain(name):
    """Closed by control.feedback (stability) and control.interconnect (y/r): stable, and unit DC
    gain (the feedforward N of eq. 4.11 for the LQG, the integrator for the LQI)."""
    K = DESIGNS[name].controller
    assert closed_loop_stable(G, K)
    g = control.ss(G, inputs="u", outputs="y", name="g")
    k = control.ss(K.A, K.B, K.C, K.D, inputs=["r", "y"], outputs="u", name="k")
    T_yr = control.interconnect([g, k], inplist="r", outlist="y")
    assert control.dcgain(T_yr) == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("name", list(DESIGNS))
def test_nominal_margins_match_python_control(name):
    """loop_margins against control.stability_margins on the loop python-control forms itself."""
    K = DESIGNS[name].controller
    m = loop_margins(loop_gain(G, K))
    ref = reference_margins(reference_loop(G, K))
    assert m.stable and ref.stable
    assert m.grm_db == pytest.approx(ref.grm_db, abs=1e-3)
    assert m.gm_db == pytest.approx(ref.gm_db, abs=1e-3)
    assert m.pm_deg == pytest.approx(ref.pm_deg, abs=1e-3)


def test_lqi_has_integrator_lqg_has_none():
    lam = np.linalg.eigvals(DESIGNS["LQI PI2"].controller.A)
    assert np.min(np.abs(lam)) < 1e-12
    assert np.min(np.abs(np.linalg.eigvals(DESIGNS["set-point LQG"].controller.A))) > 1e-3


def test_split_2dof():
    K = DESIGNS["LQI PI2"].controller
    Kr, Ky = split_2dof(K)
    assert Kr.ninputs == 1 and Ky.ninputs == 1
    s = 1j * np.logspace(-2, 2, 20)
    np.testing.assert_allclose(Kr(s).ravel(), K[0, 0](s).ravel(), rtol=1e-12)
    np.testing.assert_allclose(Ky(s).ravel(), K[0, 1](s).ravel(), rtol=1e-12)
    with pytest.raises(ValueError, match=r"K must be 1x2 \(inputs r, y\)"):
        split_2dof(Ky)
