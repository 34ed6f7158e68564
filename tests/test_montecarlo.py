"""Monte Carlo over the Table 4.1 box."""
import control
import numpy as np
import pytest

from lvlib.control import lqg
from lvlib.control import montecarlo as mc
from lvlib.control import params as cp
from lvlib.control import plant as fp
from lvlib.control import uncertainty as un
from lvlib.control.margins import loop_gain, loop_margins

P = fp.PlantParams()
D = lqg.design_lqi(P, cp.LQI_PI2_WEIGHTS)


def _plant_from_transfer_functions(delta):
    """The perturbed plant of eq. 4.7 built here from its transfer functions (eq. 4.2, 4.4, 4.6) and the
    Table 4.1 ranges, independently of lvlib's state-space builder."""
    r = np.array([0.10, 0.10, 0.40, 0.40, 0.40, 0.25, 0.25, 0.25, 0.30, 0.30, 0.30])   # Table 4.1
    p0 = np.array([P.mu_alpha, P.mu_c, *P.K, *P.omega, *P.zeta])
    mu_a, mu_c, K1, K2, K3, w1, w2, w3, z1, z2, z3 = p0 * (1 + r * np.asarray(delta))
    g = control.tf([mu_c], [1.0, 0.0, -mu_a])
    for K, w, z in ((K1, w1, z1), (K2, w2, z2), (K3, w3, z3)):
        g = g + control.tf([K], [1.0, 2 * z * w, w * w])
    wa, za = P.omega_act, P.zeta_act
    return control.ss(g * control.tf([wa * wa], [1.0, 2 * za * wa, wa * wa]))


def test_stability_map_counts_match_an_independent_eigenvalue_computation():
    """Which samples are unstable, and their number, against closed loops built with control.feedback from
    plants assembled here; the unstable poles are the first bending mode (Fig. 4.11(c))."""
    st = mc.stability_map(P, D.controller, n=16, seed=11)
    ref = np.array([np.max(control.feedback(_plant_from_transfer_functions(d), D.controller[0, 1],
                                            sign=+1).poles().real) >= 0 for d in st.delta])
    np.testing.assert_array_equal(st.unstable, ref)
    assert 0 < int(ref.sum()) < 16                     # both outcomes occur among these samples
    assert st.fraction_unstable == pytest.approx(ref.mean())
    assert np.all((st.freq[st.unstable] > 15) & (st.freq[st.unstable] < 45))
    again = mc.stability_map(P, D.controller, n=16, seed=11)
    np.testing.assert_array_equal(st.abscissa, again.abscissa)      # seeded
    i, j = fp.PARAM_NAMES.index("omega1"), fp.PARAM_NAMES.index("K1")
    frac = st.binned_fraction(i, j, 2)
    for a, sa in enumerate((st.delta[:, i] < 0, st.delta[:, i] >= 0)):   # two bins per axis, split at 0
        for b, sb in enumerate((st.delta[:, j] < 0, st.delta[:, j] >= 0)):
            sel = sa & sb
            assert (np.isnan(frac[a, b]) if not sel.any() else frac[a, b] == pytest.approx(ref[sel].mean()))


def test_sample_margins_match_single_loop_and_grid():
    sm = mc.sample_margins(P, D.controller, n=6, seed=3)
    for row, m in zip(sm.delta, sm.margins):
        ref = loop_margins(loop_gain(fp.pitch_plant(un.perturbed_params(P, row)), D.controller))
        assert m.stable == ref.stable
        if ref.stable:
            assert m.grm_db == pytest.approx(ref.grm_db, abs=1e-9)
    gm = mc.grid_margins(P, D.controller, sm.delta, sm.stable)
    for k in np.nonzero(sm.stable)[0]:
        assert gm.grm_db[k] == pytest.approx(sm.margins[k].grm_db, abs=0.02)
        assert gm.gm_db[k] == pytest.approx(sm.margins[k].gm_db, abs=0.02)
        assert gm.pm_deg[k] == pytest.approx(sm.margins[k].pm_deg, abs=0.2)
    assert np.all(np.isnan(gm.grm_db[~sm.stable]))


def test_step_response_nominal_settles():
    y = mc.step_responses(P, D.controller, np.zeros((1, 11)), np.linspace(0, 20, 401))
    assert y[0, -1] == pytest.approx(1.0, abs=0.02)


def test_bad_samples():
    with pytest.raises(ValueError, match=r"sample outside the uncertainty box: max \|delta\| = 2 > 1"):
        mc.stability_map(P, D.controller, delta=np.full((2, 11), 2.0))
    with pytest.raises(ValueError, match=r"n must be an integer in \[1, inf\]"):
        mc.sample_margins(P, D.controller, n=-1)
    with pytest.raises(ValueError, match=r"n must be an integer in \[1, inf\]"):
        mc.sample_margins(P, D.controller, n=0)          # the worst of no sample does not exist
    with pytest.raises(ValueError, match="delta: at least one sample"):
        mc.sample_margins(P, D.controller, delta=np.zeros((0, 11)))
    with pytest.raises(TypeError, match="controller"):
        mc.stability_map(P, D, n=3)
