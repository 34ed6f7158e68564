"""Margins of open-loop-unstable loops on cases with known answers."""
import control
import numpy as np
import pytest

from lvlib.control import margins as mg
from lvlib.control.lti import ss_freqresp


def test_first_order_unstable():
    # L = 2/(s-1): stable for k > 1/2 -> GRM = -6.02 dB at w = 0; |L| = 1 at sqrt(3), PM 60 deg
    m = mg.loop_margins(control.tf([2.0], [1.0, -1.0]))
    assert m.stable
    assert m.grm_db == pytest.approx(20 * np.log10(0.5), abs=1e-9)
    assert m.grm_freq == 0.0
    assert m.gm_db == np.inf
    assert m.pm_deg == pytest.approx(60.0, abs=1e-8)
    assert m.pm_freq == pytest.approx(np.sqrt(3.0), rel=1e-9)
    assert m.interval_stable == (False, True)


def test_third_order_stable_analytic():
    # L = 4/(s+1)^3: phase -180 at sqrt(3), |L| = 1/2 -> GM 6.02 dB
    m = mg.loop_margins(control.tf([4.0], [1.0, 3.0, 3.0, 1.0]))
    wc = np.sqrt(4 ** (2 / 3) - 1)
    assert m.grm_db == -np.inf
    assert m.gm_db == pytest.approx(20 * np.log10(2.0), abs=1e-8)
    assert m.gm_freq == pytest.approx(np.sqrt(3.0), rel=1e-8)
    assert m.pm_deg == pytest.approx(180 - 3 * np.degrees(np.arctan(wc)), abs=1e-7)


def test_unstable_with_gain_window_against_eigen_sweep():
    # unstable pole, two lags: stable only in a gain window
    L = control.ss(control.tf([5.0], np.polymul([1.0, -1.0], np.polymul([0.1, 1.0], [0.1, 1.0]))))
    m = mg.loop_margins(L)
    ks = np.logspace(-2, 2, 4001)
    A, B, C = (np.asarray(x) for x in (L.A, L.B, L.C))
    st = np.array([np.linalg.eigvals(A - k * B @ C).real.max() < 0 for k in ks])
    lo, hi = ks[st].min(), ks[st].max()
    assert m.stable
    assert 20 * np.log10(lo) == pytest.approx(m.grm_db, abs=0.02)
    assert 20 * np.log10(hi) == pytest.approx(m.gm_db, abs=0.02)
    assert m.grm_db < 0 < m.gm_db


def test_unstable_loop_reports_nearest_window():
    m = mg.loop_margins(control.tf([0.5], [1.0, -1.0]))  # needs k > 2
    assert not m.stable
    assert m.grm_db == pytest.approx(20 * np.log10(2.0), abs=1e-9)  # positive: increase gain


def test_cross_check_and_disk_margin():
    L = control.tf([2.0], [1.0, -1.0])
    cc = mg.cross_check(L)
    assert cc.max_gain_mismatch_db < 1e-6 and cc.max_pm_mismatch_deg < 1e-6
    dm = mg.disk_margin(L)
    assert dm.alpha == pytest.approx(2.0 / 3.0, rel=1e-3)  # 1/max|S - 1/2|, S = (s-1)/(s+1)


def test_cross_check_counts_a_crossing_without_counterpart_as_infinite(monkeypatch):
    """20/(s + 1)^3 is unstable in closed loop (critical gain 8 at sqrt(3) rad/s, gain crossover near 2.5 rad/s).
    Both methods find those crossings; if python-control reports none, the mismatch must not read 0."""
    L = control.tf([20.0], [1.0, 3.0, 3.0, 1.0])
    m = mg.loop_margins(L)
    assert not m.stable and m.critical_freqs[0] == pytest.approx(np.sqrt(3.0)) and len(m.crossover_pm_deg) == 1
    cc = mg.cross_check(L, m)
    assert cc.max_gain_mismatch_db < 1e-6 and cc.max_pm_mismatch_deg < 1e-6
    none = tuple(np.array([]) for _ in range(6))
    monkeypatch.setattr(mg.control, "stability_margins", lambda sys, returnall=False:
                        none if returnall else (np.inf, np.inf, np.nan, np.nan, np.nan, np.nan))
    cc = mg.cross_check(L, m)
    assert cc.max_gain_mismatch_db == np.inf and cc.max_pm_mismatch_deg == np.inf


def test_ss_freqresp_modal_and_solve_agree():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(6, 6)) - 3 * np.eye(6)
    B, C, D = rng.normal(size=(6, 2)), rng.normal(size=(3, 6)), rng.normal(size=(3, 2))
    w = np.logspace(-1, 2, 7)
    ref = np.array([C @ np.linalg.solve(1j * x * np.eye(6) - A, B) + D for x in w])
    np.testing.assert_allclose(ss_freqresp(A, B, C, D, w), ref, rtol=1e-9)


def test_bad_input():
    with pytest.raises(ValueError, match=r"L must be a SISO loop gain"):
        mg.loop_margins(control.ss(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2))))
