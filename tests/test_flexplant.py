"""Plant (eq. 4.1-4.8) and Table 4.1 uncertainty."""
import control
import numpy as np
import pytest

from lvlib.control import params as cp
from lvlib.control import plant as fp
from lvlib.control import uncertainty as un

P = fp.PlantParams()


def test_state_order_and_poles():
    G = fp.pitch_plant(P)
    assert G.nstates == 10 and list(fp.STATE_NAMES)[0] == "theta_dot"
    assert fp.STATE_NAMES[9] == "delta"
    lam = np.linalg.eigvals(G.A)
    # rigid body +-sqrt(mu_alpha), eq. (4.2)
    assert np.min(np.abs(lam - np.sqrt(P.mu_alpha))) < 1e-9
    assert np.min(np.abs(lam + np.sqrt(P.mu_alpha))) < 1e-9
    for w, z in zip(P.omega + (P.omega_act,), P.zeta + (P.zeta_act,)):
        pole = -z * w + 1j * w * np.sqrt(1 - z * z)
        assert np.min(np.abs(lam - pole)) < 1e-8 * w


def test_transfer_function_matches_state_space():
    w = np.logspace(-1, 3, 40)
    for act in (True, False):
        G = fp.pitch_plant(P, actuator=act)
        g_ss = np.array([G(1j * x) for x in w]).ravel()
        np.testing.assert_allclose(fp.freqresp(P, w, actuator=act), g_ss, rtol=1e-9)
    Gr = fp.rigid_pitch_plant(P, actuator=False)
    np.testing.assert_allclose(np.array([Gr(1j * x) for x in w]).ravel(),
                               P.mu_c / (-(w ** 2) - P.mu_alpha), rtol=1e-12)


@pytest.mark.parametrize("kw, message", [(dict(zeta=(0.01, -0.01, 0.01)), "damping ratios must be > 0"),
                                         (dict(zeta_act=0.0), "damping ratios must be > 0"),
                                         (dict(mu_alpha=-1.0), "mu_alpha must be > 0"),
                                         (dict(omega=(30.0, 0.0, 1.0)), "natural frequencies must be > 0"),
                                         (dict(K=(1.0, 2.0)), r"K must have 3 entries \(three bending modes\)"),
                                         (dict(mu_c=float("nan")), "mu_c must be finite")])
def test_bad_plant_params(kw, message):
    with pytest.raises(ValueError, match=message):
        P.replace(**kw)


def test_perturbed_params_and_box():
    d = np.zeros(11)
    d[fp.PARAM_NAMES.index("omega1")] = 1.0
    d[fp.PARAM_NAMES.index("zeta3")] = -1.0
    d[fp.PARAM_NAMES.index("mu_c")] = 0.5
    q = un.perturbed_params(P, d)
    assert q.omega[0] == pytest.approx(1.25 * P.omega[0])
    assert q.zeta[2] == pytest.approx(0.7 * P.zeta[2])
    assert q.mu_c == pytest.approx(1.05 * P.mu_c)
    assert q.omega_act == P.omega_act
    for bad, message in ((np.full(11, 1.01), "sample outside the uncertainty box"),
                         (np.zeros(10), r"delta must be one sample of shape \(11,\)"),
                         (np.full(11, np.nan), "delta must be finite")):
        with pytest.raises(ValueError, match=message):
            un.perturbed_params(P, bad)
    with pytest.raises(ValueError, match=r"sample outside the uncertainty box: max \|delta\| = 1\.5 > 1"):
        un.check_delta(np.full((3, 11), -1.5))


def test_sampling_seeded():
    a, b = un.sample_uniform(20, 7), un.sample_uniform(20, 7)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a).max() <= 1
    v = un.sample_vertices()
    assert v.shape == (2048, 11) and np.all(np.abs(v) == 1)
    assert len({tuple(r) for r in v}) == 2048
    with pytest.raises(ValueError, match=r"random vertices need an explicit seed"):
        un.sample_vertices(5)


def test_batch_matrices_and_freqresp_match_single():
    d = np.vstack([un.sample_uniform(6, 1), un.sample_vertices(2, seed=3)])
    A, B, C = un.batch_plant_matrices(P, d)
    w = np.logspace(0, 2.5, 30)
    g = un.batch_freqresp(P, d, w)
    for k, row in enumerate(d):
        q = un.perturbed_params(P, row)
        Ak, Bk, Ck, _ = fp.plant_matrices(q)
        np.testing.assert_array_equal(A[k], Ak)
        np.testing.assert_array_equal(B[k], Bk)
        np.testing.assert_allclose(g[k], fp.freqresp(q, w), rtol=1e-12)
    A2, B2, _ = un.batch_plant_matrices(P, d, actuator=False)
    Ak, Bk, _, _ = fp.plant_matrices(un.perturbed_params(P, d[0]), actuator=False)
    np.testing.assert_array_equal(A2[0], Ak)
    np.testing.assert_array_equal(B2[0], Bk)


def test_one_builder_single_is_batch_of_one():
    """plant_matrices and freqresp are batches of one of the batched builders, bit for bit."""
    q = P.replace(K=(20.0, -5.0, 3.0), omega=(35.0, 80.0, 150.0), zeta=(0.02, 0.015, 0.012))
    vals = np.vstack([fp.param_vector(P), fp.param_vector(q)])
    w = np.logspace(-1, 3, 50)
    for act in (True, False):
        for flex in (True, False):
            A, B, C, D = fp.plant_matrices_batch(vals, (q.omega_act, q.zeta_act) if act else None, flex)
            for k, pk in enumerate((P, q)):
                for M1, M2 in zip(fp.plant_matrices(pk, actuator=act, flexible=flex), (A[k], B[k], C, D)):
                    np.testing.assert_array_equal(M1, M2)
            g = fp.plant_freqresp_batch(vals, w, (q.omega_act, q.zeta_act) if act else None, flex)
            np.testing.assert_array_equal(g[1], fp.freqresp(q, w, actuator=act, flexible=flex))
    with pytest.raises(ValueError, match=r"values must have shape \(N, 11\)"):
        fp.plant_matrices_batch(vals[:, :10], None)
    with pytest.raises(ValueError, match=r"actuator must be \(omega_act > 0, zeta_act > 0\)"):
        fp.plant_matrices_batch(vals, (30.0, 0.0))
    with pytest.raises(TypeError, match=r"params must be a PlantParams"):
        fp.pitch_plant(fp.param_vector(P))


def _eigvec(A, lam):
    """The unit eigenvector of A for the eigenvalue nearest lam."""
    ev, V = np.linalg.eig(A)
    j = int(np.argmin(np.abs(ev - lam)))
    return ev[j], V[:, j] / np.linalg.norm(V[:, j])


def test_named_states_and_parameters_carry_their_dynamics():
    """Each named state behaves as its name says (by name and by index constant): the rigid pole
    +sqrt(mu_alpha) moves only theta and theta_dot, with theta_dot = lambda theta; bending pole i only
    thb_i and thb_i_dot, likewise; the actuator input enters delta_dot with omega_act^2, and delta_dot =
    lambda delta at the actuator pole; theta_m = theta + sum thb_i.  Each named parameter, changed in
    the parameter vector alone, moves the pole it names."""
    A, B, C, _ = (np.asarray(M) for M in fp.plant_matrices(P))
    name = {n: i for i, n in enumerate(fp.STATE_NAMES)}
    consts = {"theta_dot": fp.X_THETA_DOT, "theta": fp.X_THETA, "delta_dot": fp.X_DELTA_DOT, "delta": fp.X_DELTA,
              **{f"thb{i + 1}_dot": fp.X_MODE_RATE[i] for i in range(3)},
              **{f"thb{i + 1}": fp.X_MODE[i] for i in range(3)}}
    for idx in (name, consts):
        pairs = [("theta", np.sqrt(P.mu_alpha))] + \
                [(f"thb{i + 1}", -P.zeta[i] * P.omega[i] + 1j * P.omega[i] * np.sqrt(1 - P.zeta[i] ** 2))
                 for i in range(3)]
        for x, lam in pairs:
            lam_got, v = _eigvec(A, lam)
            assert abs(lam_got - lam) < 1e-8 * abs(lam)
            own = [idx[x], idx[x + "_dot"]]
            assert np.linalg.norm(np.delete(v, own)) < 1e-9, x             # nothing else moves
            assert v[idx[x + "_dot"]] == pytest.approx(lam * v[idx[x]], rel=1e-9), x
        lam_a = -P.zeta_act * P.omega_act + 1j * P.omega_act * np.sqrt(1 - P.zeta_act ** 2)
        lam_got, v = _eigvec(A, lam_a)
        assert v[idx["delta_dot"]] == pytest.approx(lam_got * v[idx["delta"]], rel=1e-9)
        np.testing.assert_array_equal(np.nonzero(B[:, 0])[0], [idx["delta_dot"]])
        assert B[idx["delta_dot"], 0] == pytest.approx(P.omega_act ** 2)
        np.testing.assert_array_equal(np.sort(np.nonzero(C[0])[0]),
                                      np.sort([idx["theta"], idx["thb1"], idx["thb2"], idx["thb3"]]))
    # parameters, by name and by index constant
    pidx = {n: i for i, n in enumerate(fp.PARAM_NAMES)}
    for by in (pidx, {"mu_alpha": fp.P_MU_ALPHA, **{f"omega{i + 1}": fp.P_OMEGA[i] for i in range(3)},
                      **{f"zeta{i + 1}": fp.P_ZETA[i] for i in range(3)}}):
        for key, field, i, factor in (("mu_alpha", "mu_alpha", None, 1.3), ("omega1", "omega", 0, 1.1),
                                      ("omega3", "omega", 2, 0.9), ("zeta2", "zeta", 1, 1.5)):
            v = fp.param_vector(P)
            v[by[key]] *= factor
            A2 = fp.plant_matrices_batch(v[None, :], (P.omega_act, P.zeta_act))[0][0]
            q = P.replace(**{field: getattr(P, field) * factor if i is None else
                             tuple(x * (factor if j == i else 1.0) for j, x in enumerate(getattr(P, field)))})
            ref = np.sort_complex(np.linalg.eigvals(np.asarray(fp.plant_matrices(q)[0])))
            np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A2)), ref, rtol=1e-9, err_msg=key)
    assert fp.param_vector(P)[pidx["mu_c"]] == P.mu_c and fp.param_vector(P)[fp.P_MU_C] == P.mu_c
    assert all(fp.param_vector(P)[pidx[f"K{i + 1}"]] == P.K[i] == fp.param_vector(P)[fp.P_K[i]] for i in range(3))
    # the parameter vector of a plant is read back by perturbed_params at delta = 0
    assert un.perturbed_params(P, np.zeros(11)) == P


def test_closed_loop_eigvals_match_python_control():
    K = control.ss(control.tf([-2.0, -1.0], [0.05, 1.0]))  # u = K y (positive convention)
    ctrl = control.ss(np.asarray(K.A), np.hstack([np.zeros((1, 1)), np.asarray(K.B)]),
                      np.asarray(K.C), np.hstack([np.zeros((1, 1)), np.asarray(K.D)]))
    d = un.sample_uniform(3, 5)
    ev = un.closed_loop_eigvals(P, d, ctrl)
    for k, row in enumerate(d):
        G = fp.pitch_plant(un.perturbed_params(P, row))
        cl = control.feedback(G, K, sign=+1)
        ref = np.sort_complex(np.linalg.eigvals(cl.A))
        np.testing.assert_allclose(np.sort_complex(ev[k]), ref, rtol=1e-8, atol=1e-8)


def test_provenance_table_complete():
    names = [r[0] for r in cp.PROVENANCE]
    for n in ("mu_alpha", "mu_c", "K1", "omega1", "zeta1", "omega_act", "zeta_act", "dK"):
        assert n in names
    assert all(len(r) == 4 and r[3] for r in cp.PROVENANCE)


def test_half_width_of_one_or_more_is_a_sign_uncertainty():
    """Documented: K and mu_c may reach 1 or more (the factor 1 + r delta changes sign in the box); the
    aerodynamic gain, frequencies and dampings may not."""
    from lvlib.control.params import UncertaintyRanges

    r = UncertaintyRanges(K=1.5)
    d = np.zeros(11)
    d[fp.PARAM_NAMES.index("K1")] = -1.0
    assert un.perturbed_params(P, d, r).K[0] == pytest.approx(-0.5 * P.K[0])
    for name in ("mu_alpha", "omega", "zeta"):
        with pytest.raises(ValueError, match=f"{name} must be < 1"):
            UncertaintyRanges(**{name: 1.0})
