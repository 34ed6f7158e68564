"""Weighting functions of section 4.3.3 (eq. 4.29, 4.30, 4.32, 4.33) and M(s)."""
import control
import numpy as np
import pytest

from lvlib.control.weights import (
    WU_READINGS,
    WeightSet,
    check_weight,
    control_weight,
    crossover_frequency,
    model_reference,
    performance_weight_1,
    performance_weight_2,
    weight_set_1,
    weight_set_2,
)

W_LO, W_HI = 1e-7j, 1e8j


def mag(W, s):
    return float(np.abs(W(s)))


@pytest.mark.parametrize("M_S, omega_b, eps_S", [(3.0, 0.8, 0.5), (2.0, 5.0, 1e-4)])
def test_wp1_asymptotes_and_crossover(M_S, omega_b, eps_S):
    W = performance_weight_1(M_S, omega_b, eps_S)
    assert mag(W, W_LO) == pytest.approx(1.0 / eps_S, rel=1e-6)
    assert mag(W, W_HI) == pytest.approx(1.0 / M_S, rel=1e-6)
    # |jw/M + wb| = |jw + wb eps|  ->  w = wb sqrt((1 - eps^2) / (1 - 1/M^2))
    w_c = omega_b * np.sqrt((1 - eps_S ** 2) / (1 - 1 / M_S ** 2))
    assert crossover_frequency(W) == pytest.approx(w_c, rel=1e-9)
    assert W.poles()[0].real == pytest.approx(-omega_b * eps_S)


def test_wp1_is_low_pass():
    W = performance_weight_1(3.0, 0.8, 0.5)
    m = np.abs(W(1j * np.logspace(-3, 3, 200))).ravel()
    assert np.all(np.diff(m) < 0)


@pytest.mark.parametrize("reading", WU_READINGS)
@pytest.mark.parametrize("M_u, omega_u, eps_u, k", [(10.0, 25.0, 0.01, 3), (10.0, 20.0, 0.01, 3),
                                                    (5.0, 10.0, 0.1, 1), (10.0, 25.0, 0.01, 2)])
def test_wu_asymptotes_and_crossover(reading, M_u, omega_u, eps_u, k):
    W = control_weight(M_u, omega_u, eps_u, k, reading)
    lo, hi = {"printed": (1 / eps_u, 1 / M_u), "role": (1 / M_u, 1 / eps_u),
              "reciprocal": (eps_u, M_u)}[reading]
    assert mag(W, W_LO) == pytest.approx(lo, rel=1e-6)
    assert mag(W, W_HI) == pytest.approx(hi, rel=1e-6)
    m, e = M_u ** (1 / k), eps_u ** (1 / k)
    if reading == "role":      # |jw + wu/m| = |e jw + wu|
        w_c = omega_u * np.sqrt((1 - m ** -2) / (1 - e ** 2))
    else:                      # |jw/m + wu| = |jw + wu e| (printed and its reciprocal)
        w_c = omega_u * np.sqrt((1 - e ** 2) / (1 - m ** -2))
    assert crossover_frequency(W) == pytest.approx(w_c, rel=1e-9)
    # order k, all poles real and stable; roll-off rate 20 k dB/decade between the corners
    assert len(W.poles()) == k and np.all(W.poles().real < 0)
    z = np.abs(W.zeros()[0]); p = np.abs(W.poles()[0])
    w1, w2 = min(z, p), max(z, p)
    if w2 / w1 > 50:
        wa, wb = 3 * w1, w2 / 3
        slope = (20 * np.log10(mag(W, 1j * wb) / mag(W, 1j * wa))) / np.log10(wb / wa)
        assert abs(slope) == pytest.approx(20 * k, rel=0.15)


def test_wu_printed_is_low_pass_and_role_readings_high_pass():
    w = 1j * np.logspace(-2, 4, 300)
    for reading, sign in (("printed", -1), ("role", 1), ("reciprocal", 1)):
        m = np.abs(control_weight(10, 25, 0.01, 3, reading)(w)).ravel()
        assert np.all(sign * np.diff(m) > 0), reading


def test_wu_reciprocal_is_inverse_of_printed():
    w = 1j * np.logspace(-2, 4, 50)
    a = control_weight(10, 25, 0.01, 3, "printed")(w)
    b = control_weight(10, 25, 0.01, 3, "reciprocal")(w)
    np.testing.assert_allclose(a * b, 1.0, rtol=1e-10)


def test_wp2_is_the_printed_polynomial():
    """W_p2 against eq. 4.32 evaluated directly (numpy.polyval of the printed coefficients)."""
    W = performance_weight_2()
    s = 1j * np.logspace(-4, 4, 200)
    printed = np.polyval([1.0, 3.511, 0.5178], s) / np.polyval([2.884, 2.027, 0.01546], s)
    np.testing.assert_allclose(np.ravel(W(s)), printed, rtol=1e-12)
    assert np.all(W.poles().real < 0)
    # two slopes (eq. 4.32): 20 dB/decade of low-frequency gain between its poles, flat elsewhere
    assert sorted(-W.poles().real) == pytest.approx(np.sort(-np.roots([2.884, 2.027, 0.01546]).real))


def test_model_reference():
    M = model_reference(0.9, 2.0)
    assert mag(M, 0j) == pytest.approx(1.0)
    p = M.poles()
    assert np.abs(p) == pytest.approx([2.0, 2.0])
    assert -p[0].real / abs(p[0]) == pytest.approx(0.9)


def test_default_weight_sets_have_the_properties_the_text_states():
    """Section 4.3.3 states what each parameter means; the default sets must have those properties
    (checked on the weights' frequency responses, not on the dataclass literals)."""
    ws1 = weight_set_1(reading="role")
    # W_p1: "M_S = 3" bounds the peak of S -> |W_p1(j inf)| = 1/3; "eps_S = 0.5" the steady-state
    # error -> |W_p1(0)| = 2; "omega_S = 0.8 rad/s" the bandwidth -> 0 dB just below 0.8 rad/s
    assert mag(ws1.W_p, W_LO) == pytest.approx(2.0, rel=1e-6)
    assert mag(ws1.W_p, W_HI) == pytest.approx(1.0 / 3.0, rel=1e-6)
    assert 0.6 < crossover_frequency(ws1.W_p) < 0.8
    # W_u1 in the role reading: |K S| <= M_u = 10 at low and <= eps_u = 0.01 at high frequency,
    # third order ("k = 3": 60 dB/decade), 0 dB near omega_u = 25 rad/s
    assert mag(ws1.W_u, W_LO) == pytest.approx(0.1, rel=1e-6)
    assert mag(ws1.W_u, W_HI) == pytest.approx(100.0, rel=1e-6)
    assert len(ws1.W_u.poles()) == 3
    assert 15.0 < crossover_frequency(ws1.W_u) < 25.0
    ws2 = weight_set_2(reading="role")
    assert mag(ws2.W_u, W_LO) == pytest.approx(0.1, rel=1e-6)
    assert 12.0 < crossover_frequency(ws2.W_u) < 20.0      # "omega_u2 = 20"
    for ws in (ws1, ws2, weight_set_2(reading="printed")):
        assert isinstance(ws, WeightSet) and ws.W_T is None
        # M(s): unit DC gain, "zeta = 0.9, omega_n = 2 rad/s"
        assert mag(ws.M, 0j) == pytest.approx(1.0)
        p = ws.M.poles()
        assert np.abs(p) == pytest.approx([2.0, 2.0]) and -p[0].real / abs(p[0]) == pytest.approx(0.9)


@pytest.mark.parametrize("call, message", [
    (lambda: performance_weight_1(-3, 0.8, 0.5), "M_S must be finite and > 0"),
    (lambda: performance_weight_1(3, 0.0, 0.5), "omega_b must be finite and > 0"),
    (lambda: performance_weight_1(3, 0.8, 0.0), "eps_S must be finite and > 0"),  # pure integrator
    (lambda: performance_weight_1(3, np.nan, 0.5), "omega_b must be finite and > 0"),
    (lambda: control_weight(10, 25, 0.01, 0), "k must be a positive integer"),
    (lambda: control_weight(10, 25, 0.01, 1.5), "k must be a positive integer"),
    (lambda: control_weight(10, -25, 0.01, 3), "omega_u must be finite and > 0"),
    (lambda: control_weight(10, 25, 0.01, 3, reading="inverse"), "reading must be one of"),
    (lambda: performance_weight_2((1, 1), (1, -1)), "W_p2 has a pole at 1: weights must be strictly"),  # unstable pole
    (lambda: performance_weight_2((1, 1, 1), (1, 1)), "W_p2 is improper"),
    (lambda: model_reference(0.0, 2.0), "zeta must be finite and > 0"),
    (lambda: model_reference(0.9, -2.0), "omega_n must be finite and > 0"),
    (lambda: check_weight(control.tf([1], [1, 0]), "W"), "W has a pole at 0"),  # integrator
    (lambda: check_weight(control.tf([1], [1, 1]), "W_u", biproper=True), "W_u must be biproper"),
    (lambda: check_weight(control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 2]]]), "W"), "W must be SISO"),
])
def test_bad_input_raises(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize("args, message", [((0.8, 0.8, 0.5), r"M_S must be >= 1 \(\|S\(j inf\)\| = 1"),
                                           ((3.0, 0.8, 3.0), "eps_S must be < M_S"),
                                           ((1.5, 0.8, 2.0), "eps_S must be < M_S")])
def test_sensitivity_weight_bounds_must_be_achievable(args, message):
    """eq. 4.29: a peak bound below 1 cannot be met by a strictly proper loop; eps_S >= M_S is not low-pass."""
    with pytest.raises(ValueError, match=message):
        performance_weight_1(*args)
    from lvlib.control.weights import WeightParams1

    with pytest.raises(ValueError, match=message):
        WeightParams1(M_S=args[0], omega_b=args[1], eps_S=args[2])


def test_crossover_frequency_of_a_gain_that_never_crosses_is_nan():
    """Documented: NaN when |W| does not cross 1 in the interval (a constant below or above 1)."""
    assert np.isnan(crossover_frequency(control.tf([0.5], [1.0])))
    assert np.isnan(crossover_frequency(control.tf([2.0], [1.0])))
    assert crossover_frequency(control.tf([2.0], [1.0, 1.0])) == pytest.approx(np.sqrt(3.0), rel=1e-6)
