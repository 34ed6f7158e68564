"""The Table 4.2 harness: the compared designs, their sampled and mu robustness, the search for the
primary H-infinity design and the plant-sensitivity study (sections 4.2-4.3.5).

Book code, not library: it fixes the designs the chapters compare and summarizes them in the numbers
the chapters print.  The designs (:data:`DESIGN_NAMES`, built by :func:`design_by_name` with the
book's weights on any plant):

* ``"H-inf set 1"``, ``"H-inf set 2"``: the primary 2-DOF H-infinity designs
  (:func:`lvlib.control.weights.primary_weight_set`: the printed weights, W_u in the reciprocal
  reading);
* ``"H-inf set 1 (role W_u)"``, ``"H-inf set 2 (role W_u)"``: the same weights with W_u in the role
  reading, the alternative;
* ``"set-point LQG"``, ``"LQI PI1"``, ``"LQI PI2"`` (Table 4.2's LQI row) and ``"two-loop"``.

Margins follow the one definition of :mod:`lvlib.control.margins` (all crossings; worst cases over
the stable samples).  Verdicts on the dissertation's claims use the four labels of :data:`VERDICTS`
(:func:`verdict`).  The library verbs called are :func:`lvlib.control.hinf.design_2dof_hinf`,
:func:`lvlib.control.lqg.design_lqg`, :func:`lvlib.control.lqg.design_lqi`,
:func:`lvlib.control.twoloop.design_two_loop`, :func:`lvlib.control.margins.loop_margins`,
:func:`lvlib.control.montecarlo.stability_map`, :func:`lvlib.control.montecarlo.grid_margins`,
:func:`lvlib.control.montecarlo.sample_margins` and :func:`lvlib.control.mu.mu_analysis`.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import control
import numpy as np

from lvlib.control import montecarlo as mc
from lvlib.control import params as cp
from lvlib.control.checks import check_lti
from lvlib.control.hinf import design_2dof_hinf
from lvlib.control.lqg import design_lqg, design_lqi
from lvlib.control.margins import loop_gain, loop_margins
from lvlib.control.mu import mu_analysis
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.twoloop import design_two_loop
from lvlib.control.uncertainty import sample_uniform
from lvlib.control.weights import WeightParams1, WeightParams2, primary_weight_set, weight_set_1, weight_set_2
from lvlib.util.checks import check_bool, check_int, check_seed

__all__ = [
    "DESIGN_NAMES",
    "design_by_name",
    "ComparisonDesign",
    "comparison_designs",
    "SampledWorst",
    "sampled_worst",
    "WorstOfSamples",
    "worst_of_samples",
    "MuSummary",
    "mu_summary",
    "VERDICTS",
    "verdict",
    "PLANT_VARIANTS",
    "VariantResult",
    "plant_variant_study",
    "SWEEP_GRID",
    "SweepPoint",
    "weight_sweep",
]

#: Every design the Chapter-4 harness builds, by name (:func:`design_by_name`).
DESIGN_NAMES: tuple[str, ...] = ("H-inf set 1", "H-inf set 2", "LQI PI2", "two-loop", "set-point LQG",
                                 "LQI PI1", "H-inf set 1 (role W_u)", "H-inf set 2 (role W_u)")


def design_by_name(name: str, params: PlantParams = PlantParams()) -> control.StateSpace:
    """The 2-DOF controller (inputs ``[r, y]``) of a named design, synthesized for the plant ``params``.

    The weights are the book's, whatever the plant: :func:`lvlib.control.weights.primary_weight_set`
    (H-infinity), :data:`lvlib.control.params.LQG_WEIGHTS`, ``LQI_PI1_WEIGHTS``, ``LQI_PI2_WEIGHTS``
    and ``TWO_LOOP_WEIGHTS`` (the two-loop design around the set-point LQG's feedback part).  On a
    changed plant the design is recomputed, as a designer would, but not re-tuned.

    Parameters
    ----------
    name : str
        One of :data:`DESIGN_NAMES`.
    params : PlantParams
        Design plant.

    Returns
    -------
    control.StateSpace
        The controller ``u = K_r r + K_y y``.

    Raises
    ------
    ValueError
        Unknown ``name``, or a synthesis that fails on this plant.
    TypeError
        If ``params`` is not a ``PlantParams``.
    """
    if name not in DESIGN_NAMES:
        raise ValueError(f"name must be one of {DESIGN_NAMES}, got {name!r}")
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    if name == "set-point LQG":
        return design_lqg(params, cp.LQG_WEIGHTS).controller
    if name.startswith("LQI"):
        return design_lqi(params, cp.LQI_PI1_WEIGHTS if name == "LQI PI1" else cp.LQI_PI2_WEIGHTS).controller
    G = pitch_plant(params)
    if name == "two-loop":
        return design_two_loop(G, -design_lqg(params, cp.LQG_WEIGHTS).controller[0, 1]).design.K
    n = int(name.split()[2])
    ws = primary_weight_set(n) if "role" not in name else \
        (weight_set_1(reading="role") if n == 1 else weight_set_2(reading="role"))
    return design_2dof_hinf(G, ws).K


@dataclass(frozen=True)
class ComparisonDesign:
    """One row of Table 4.2: a label and a 2-DOF controller (inputs ``[r, y]``).

    Attributes
    ----------
    name : str
        Label, one of :data:`DESIGN_NAMES` (also the key of ``data/hinf_robustness.json``).
    K : control.StateSpace
        The 2-DOF controller ``u = K_r r + K_y y``.
    """

    name: str
    K: control.StateSpace


def comparison_designs(params: PlantParams = PlantParams(),
                       alternatives: bool = True) -> tuple[ComparisonDesign, ...]:
    """The designs of Table 4.2 on the nominal plant ``params``, in table order.

    The primary 2-DOF H-infinity designs of weight sets 1 and 2, the LQI with PI2 (Table 4.2's LQI
    row), the two-loop design, and (``alternatives``) the two H-infinity designs with W_u in the role
    reading.

    Parameters
    ----------
    params : PlantParams
        Nominal (design) plant.
    alternatives : bool
        Also return the role-reading H-infinity designs.

    Returns
    -------
    tuple of ComparisonDesign
        Four or six designs.

    Raises
    ------
    TypeError
        If ``params`` is not a ``PlantParams`` or ``alternatives`` not a bool.
    """
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    names = DESIGN_NAMES[:4] + (DESIGN_NAMES[6:] if check_bool(alternatives, "alternatives") else ())
    return tuple(ComparisonDesign(n, design_by_name(n, params)) for n in names)


@dataclass(frozen=True)
class SampledWorst:
    """Stability and worst margins over many uniform samples of the Table 4.1 box.

    Attributes
    ----------
    n, seed : int
        Number of samples and seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    n_unstable : int
        Unstable closed loops.
    unstable_freq_range : tuple of float
        Range of ``|Im|`` of the rightmost pole over the unstable samples (rad/s), or NaN.
    worst_grm_db, worst_gm_db, worst_pm_deg : float
        Worst margins over the *stable* samples (grid margins of
        :func:`lvlib.control.montecarlo.grid_margins`, ~0.01 dB / 0.1 deg).
    """

    n: int
    seed: int
    n_unstable: int
    unstable_freq_range: tuple[float, float]
    worst_grm_db: float
    worst_gm_db: float
    worst_pm_deg: float


def sampled_worst(params: PlantParams, K: control.StateSpace, n: int = 10_000,
                  seed: int = 4, margins: bool = True) -> SampledWorst:
    """Stability map and (optionally) grid margins of ``n`` seeded samples.

    The margins take ~30 s per 10^4 stable samples here, the stability map ~2 s.

    Parameters
    ----------
    params : PlantParams
        Nominal plant.
    K : control.StateSpace
        2-DOF controller.
    n : int
        Number of samples.
    seed : int
        Seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    margins : bool
        Also compute the grid margins of the stable samples.

    Returns
    -------
    SampledWorst
        Counts, unstable-pole frequency range and worst margins.

    Raises
    ------
    TypeError
        If ``K`` is not a ``StateSpace`` or ``n``, ``seed`` not integers (``seed=None`` refused).
    ValueError
        If ``n < 0``.
    """
    check_lti(K, "K", statespace=True)
    n, seed = check_int(n, "n", lo=1), check_seed(seed)
    st = mc.stability_map(params, K, n=n, seed=seed)
    uns = st.unstable
    fr = (float(st.freq[uns].min()), float(st.freq[uns].max())) if uns.any() \
        else (float("nan"), float("nan"))
    if margins and (~uns).any():
        gmg = mc.grid_margins(params, K, st.delta, ~uns)
        w = (float(np.nanmax(gmg.grm_db)), float(np.nanmin(gmg.gm_db)),
             float(np.nanmin(gmg.pm_deg)))
    else:
        w = (float("nan"),) * 3
    return SampledWorst(n, seed, int(uns.sum()), fr, *w)


@dataclass(frozen=True)
class WorstOfSamples:
    """Exact worst-case margins over a small sample set (Table 4.2's "worst case from 50").

    Attributes
    ----------
    n, seed : int
        Number of samples and seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    n_unstable : int
        Unstable closed loops.
    worst_grm_db, worst_gm_db, worst_pm_deg : float
        Worst margins (dB, dB, deg) by :func:`lvlib.control.margins.loop_margins` over the
        stable samples.
    n_exact : int
        Number of samples whose margins were computed exactly.
    """

    n: int
    seed: int
    n_unstable: int
    worst_grm_db: float
    worst_gm_db: float
    worst_pm_deg: float
    n_exact: int


def worst_of_samples(params: PlantParams, K: control.StateSpace, n: int = 50, seed: int = 2018,
                     n_check: int = 3) -> WorstOfSamples:
    """Worst exact margins of ``n`` seeded samples, screened by grid margins.

    Same result as :func:`lvlib.control.montecarlo.sample_margins` (exact margins of every
    sample) up to the grid accuracy of the screening (~0.01 dB / 0.1 deg), at a fraction of
    the cost: the stable samples are screened with :func:`lvlib.control.montecarlo.grid_margins`;
    exact margins are computed for every unstable sample and for the ``n_check`` worst stable
    samples of each column.

    Parameters
    ----------
    params : PlantParams
        Nominal plant.
    K : control.StateSpace
        2-DOF controller.
    n : int
        Number of samples.
    seed : int
        Seed of :func:`lvlib.control.uncertainty.sample_uniform`.
    n_check : int
        Stable candidates per margin column computed exactly.

    Returns
    -------
    WorstOfSamples
        Worst exact margins and counts.

    Raises
    ------
    TypeError
        If ``K`` is not a ``StateSpace`` or ``n``, ``seed``, ``n_check`` not integers.
    ValueError
        If ``n < 0`` or ``n_check < 1``.
    """
    check_lti(K, "K", statespace=True)
    n_check = check_int(n_check, "n_check", lo=1)
    d = sample_uniform(n, seed)
    st = mc.stability_map(params, K, delta=d)
    stable = ~st.unstable
    cand = set(np.nonzero(~stable)[0].tolist())
    if stable.any():
        g = mc.grid_margins(params, K, d, stable)
        for col, sign in ((g.grm_db, -1.0), (g.gm_db, 1.0), (g.pm_deg, 1.0)):
            key = np.where(stable, sign * col, np.inf)
            cand.update(np.argsort(key)[:n_check].tolist())
    idx = np.array(sorted(cand), dtype=int)
    sm = mc.sample_margins(params, K, delta=d[idx])
    return WorstOfSamples(n, seed, int((~stable).sum()), sm.worst_grm_db, sm.worst_gm_db,
                          sm.worst_pm_deg, int(idx.size))


@dataclass(frozen=True)
class MuSummary:
    """Mixed real-mu bounds of one design (:func:`lvlib.control.mu.mu_analysis`).

    Attributes
    ----------
    omega, upper : numpy.ndarray
        Frequencies (rad/s) and certified upper bound (-).
    peak_upper, peak_freq : float
        Refined peak of the upper bound (-) and its frequency (rad/s).
    grid_peak : float
        Peak on the 200-point base grid alone (-).
    lower, lower_freq : float
        Lower bound 1/scale of the smallest destabilizing real perturbation found (-) and the
        frequency of its imaginary-axis pole (rad/s).
    lower_delta : numpy.ndarray
        The normalized perturbation (11,).
    """

    omega: np.ndarray
    upper: np.ndarray
    peak_upper: float
    peak_freq: float
    grid_peak: float
    lower: float
    lower_freq: float
    lower_delta: np.ndarray


def mu_summary(params: PlantParams, K: control.StateSpace, seed: int = 0) -> MuSummary:
    """Run :func:`lvlib.control.mu.mu_analysis` (10-20 s per design here) and keep what the book uses.

    Parameters
    ----------
    params : PlantParams
        Nominal plant.
    K : control.StateSpace
        2-DOF controller (nominally stable).
    seed : int
        Seed of the lower-bound search.

    Returns
    -------
    MuSummary
        Bounds and the worst perturbation.

    Raises
    ------
    TypeError
        If ``K`` is not a ``StateSpace`` or ``seed`` not an integer (``None`` refused).
    ValueError
        If the nominal closed loop is unstable.
    """
    check_lti(K, "K", statespace=True)
    r = mu_analysis(params, K, seed=seed)
    return MuSummary(np.asarray(r.omega), np.asarray(r.upper), float(r.peak_upper),
                     float(r.peak_freq), float(r.grid_peak), float(r.lower.mu_lower),
                     float(r.lower.freq), np.asarray(r.lower.delta))


#: The four verdict labels of the book's checks of the dissertation's claims.
VERDICTS: tuple[str, ...] = ("reproduced", "reproduced with calibrated inputs", "qualitatively", "not reproduced")


def verdict(holds: bool, calibrated: str = "", qualitative: bool = False) -> str:
    """The label of a checked claim: one of :data:`VERDICTS`.

    Parameters
    ----------
    holds : bool
        The claim holds in this reproduction (computed, not typed).
    calibrated : str
        The calibrated inputs the claim depends on (e.g. ``"LQG weights"``), or ``""``.  A claim
        that holds because an input was calibrated to it is "reproduced with calibrated inputs".
    qualitative : bool
        The claim holds in kind but its numbers differ from the dissertation's.

    Returns
    -------
    str
        ``"not reproduced"`` if not ``holds``; else ``"qualitatively"``, or
        ``"reproduced with calibrated inputs (<which>)"``, or ``"reproduced"``.

    Raises
    ------
    TypeError
        If ``holds`` or ``qualitative`` is not a bool, or ``calibrated`` not a str.
    """
    check_bool(holds, "holds")
    check_bool(qualitative, "qualitative")
    if not isinstance(calibrated, str):
        raise TypeError(f"calibrated must be a str naming the calibrated inputs, got {type(calibrated).__name__}")
    if not holds:
        return VERDICTS[3]
    if qualitative:
        return VERDICTS[2]
    return f"{VERDICTS[1]} ({calibrated})" if calibrated else VERDICTS[0]


#: Plant variants of the sensitivity study: (label, changed ``PlantParams`` fields).  Each assumed
#: bending and actuator value is moved: the sign and size of ``K1``, ``omega1`` down and up, the
#: damping down and up, the actuator bandwidth and damping.
PLANT_VARIANTS: tuple[tuple[str, dict], ...] = (
    ("nominal", {}),
    ("K1 = -30", {"K": (-30.0, -12.0, 7.5)}),
    ("K1 = 15", {"K": (15.0, -12.0, 7.5)}),
    ("K1 = 60", {"K": (60.0, -12.0, 7.5)}),
    ("K1 = 120", {"K": (120.0, -12.0, 7.5)}),
    ("omega1 = 25", {"omega": (25.0, 82.8, 162.0)}),
    ("omega1 = 40", {"omega": (40.0, 82.8, 162.0)}),
    ("omega1 = 50", {"omega": (50.0, 82.8, 162.0)}),
    ("zeta_i = 0.005", {"zeta": (0.005, 0.005, 0.005)}),
    ("zeta_i = 0.02", {"zeta": (0.02, 0.02, 0.02)}),
    ("omega_act = 20", {"omega_act": 20.0}),
    ("omega_act = 60", {"omega_act": 60.0}),
    ("omega_act = 100", {"omega_act": 100.0}),
    ("zeta_act = 0.5", {"zeta_act": 0.5}),
    ("zeta_act = 0.9", {"zeta_act": 0.9}),
)


@dataclass(frozen=True)
class VariantResult:
    """One design on one plant variant (:func:`plant_variant_study`).

    Attributes
    ----------
    variant, design : str
        Labels (:data:`PLANT_VARIANTS`, :data:`DESIGN_NAMES`).
    designed : bool
        The design could be computed for this plant (False: the synthesis failed; then nothing else).
    stable : bool
        Nominal closed loop stable.
    grm_db, gm_db, pm_deg : float
        Nominal margins [dB, dB, deg] (``nan`` if not stable).
    meets_spec : bool
        GRM and PM meet :data:`lvlib.control.params.SPEC`.
    n, n_unstable : int
        Samples of the Table 4.1 box around this plant, and how many are unstable (``n_unstable = -1``
        if the nominal loop is unstable).
    mu_upper, mu_lower : float
        Peak of the real-mu upper bound and the lower bound (``nan`` unless computed).
    """

    variant: str
    design: str
    designed: bool
    stable: bool
    grm_db: float
    gm_db: float
    pm_deg: float
    meets_spec: bool
    n: int
    n_unstable: int
    mu_upper: float = float("nan")
    mu_lower: float = float("nan")


def plant_variant_study(designs: Sequence[str], variants: Sequence[tuple[str, dict]] = PLANT_VARIANTS,
                        n: int = 1000, seed: int = 7, with_mu: bool = False,
                        params: PlantParams = PlantParams()) -> tuple[VariantResult, ...]:
    """Each design recomputed on each plant variant: nominal margins, sampled stability, optionally mu.

    For a variant the plant ``params.replace(**changes)`` is the design plant and the centre of the
    Table 4.1 box; the designs keep the book's weights (:func:`design_by_name`); the same ``n`` seeded
    samples are used for every variant and design.

    Parameters
    ----------
    designs : sequence of str
        Names from :data:`DESIGN_NAMES`.
    variants : sequence of (str, dict)
        Labels and changed :class:`~lvlib.control.plant.PlantParams` fields.
    n : int
        Samples per variant and design.
    seed : int
        Seed of the samples.
    with_mu : bool
        Also run :func:`lvlib.control.mu.mu_analysis` on every nominally stable design (10-20 s each).
    params : PlantParams
        The plant the variants change.

    Returns
    -------
    tuple of VariantResult
        Variant-major order.

    Raises
    ------
    ValueError
        Unknown design name, ``n < 0``, or a variant that is not a valid plant.
    TypeError
        Bad types of ``seed``, ``with_mu`` or ``params``.
    """
    bad = [d for d in designs if d not in DESIGN_NAMES]
    if bad or isinstance(designs, str):
        raise ValueError(f"designs must be names from {DESIGN_NAMES}, got {list(designs) if bad else designs!r}")
    n, seed = check_int(n, "n", lo=0), check_seed(seed)
    check_bool(with_mu, "with_mu")
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    delta = sample_uniform(n, seed)
    out = []
    for label, changes in variants:
        try:
            q = params.replace(**dict(changes))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"variants: {label!r} is not a valid plant: {exc}") from exc
        G = pitch_plant(q)
        for name in designs:
            try:
                K = design_by_name(name, q)
            except (RuntimeError, ValueError, TimeoutError):
                out.append(VariantResult(label, name, False, False, *(float("nan"),) * 3, False, n, -1))
                continue
            m = loop_margins(loop_gain(G, K))
            if not m.stable:
                out.append(VariantResult(label, name, True, False, *(float("nan"),) * 3, False, n, -1))
                continue
            nu = int(mc.stability_map(q, K, delta=delta).unstable.sum()) if n else 0
            mu_u = mu_l = float("nan")
            if with_mu:
                r = mu_analysis(q, K, seed=0)
                mu_u, mu_l = float(r.peak_upper), float(r.lower.mu_lower)
            out.append(VariantResult(label, name, True, True, m.grm_db, m.gm_db, m.pm_deg,
                                     cp.SPEC.met(m.grm_db, m.pm_deg), n, nu, mu_u, mu_l))
    return tuple(out)


#: The grid of the search for the primary design: per weight set, the values of ``omega_u`` [rad/s]
#: (W_u's bandwidth, motivated in the text by the bending modes) and of a second parameter the
#: structure exposes (set 1: ``M_S`` of W_p1; set 2, whose W_p2 is fixed numbers: ``M_u`` of W_u2).
SWEEP_GRID: dict[int, tuple[tuple[float, ...], str, tuple[float, ...]]] = {
    1: ((15.0, 17.5, 20.0, 22.5, 25.0, 27.5, 30.0, 35.0, 40.0), "M_S", (1.5, 2.0, 2.5, 3.0, 3.5, 4.0)),
    2: ((15.0, 17.5, 20.0, 22.5, 25.0, 27.5, 30.0, 35.0, 40.0), "M_u", (3.0, 5.0, 10.0, 20.0, 50.0, 100.0)),
}


@dataclass(frozen=True)
class SweepPoint:
    """One grid point of :func:`weight_sweep`.

    Attributes
    ----------
    weight_set : int
        1 or 2.
    reading : str
        Reading of W_u.
    omega_u : float
        W_u bandwidth [rad/s].
    param, value : str, float
        The second parameter and its value.
    gamma_opt : float
        Optimal gamma of the synthesis (-), ``nan`` if it failed.
    grm_db, gm_db, pm_deg : float
        Nominal margins [dB, dB, deg] (``nan`` if the synthesis failed or the loop is unstable).
    meets_spec : bool
        GRM and PM meet :data:`lvlib.control.params.SPEC`.
    n, n_unstable : int
        Samples and unstable samples (``-1`` if not evaluated).
    """

    weight_set: int
    reading: str
    omega_u: float
    param: str
    value: float
    gamma_opt: float
    grm_db: float
    gm_db: float
    pm_deg: float
    meets_spec: bool
    n: int
    n_unstable: int


def weight_sweep(weight_set: int, reading: str, n: int = 2000, seed: int = 4,
                 grid: dict[int, tuple[tuple[float, ...], str, tuple[float, ...]]] | None = None,
                 params: PlantParams = PlantParams()) -> tuple[SweepPoint, ...]:
    """Synthesize the 2-DOF H-infinity design on a grid of weight parameters and evaluate each.

    Every point keeps the other printed values of the weight set; its nominal margins (one
    definition, :mod:`lvlib.control.margins`) are checked against the specification and its stability
    over ``n`` seeded samples of the Table 4.1 box is counted.  This is the search behind
    :data:`lvlib.control.params.PRIMARY_WU_READING`.

    Parameters
    ----------
    weight_set : int
        1 or 2.
    reading : str
        Reading of W_u (:data:`lvlib.control.weights.WU_READINGS`).
    n : int
        Samples per grid point.
    seed : int
        Seed of the samples.
    grid : dict, optional
        As :data:`SWEEP_GRID` (default).
    params : PlantParams
        Design plant.

    Returns
    -------
    tuple of SweepPoint
        ``omega_u``-major order.

    Raises
    ------
    ValueError
        ``weight_set`` not 1 or 2, an unknown reading, or ``n < 0``.
    TypeError
        Bad types of ``seed`` or ``params``.
    """
    if isinstance(weight_set, bool) or weight_set not in (1, 2):
        raise ValueError(f"weight_set must be 1 or 2, got {weight_set!r}")
    if reading not in ("printed", "role", "reciprocal"):
        raise ValueError(f"reading must be 'printed', 'role' or 'reciprocal', got {reading!r}")
    n, seed = check_int(n, "n", lo=0), check_seed(seed)
    if not isinstance(params, PlantParams):
        raise TypeError(f"params must be a PlantParams, got {type(params).__name__}")
    wus, pname, pvals = (grid or SWEEP_GRID)[weight_set]
    G = pitch_plant(params)
    delta = sample_uniform(n, seed)
    base = WeightParams1() if weight_set == 1 else WeightParams2()
    build = weight_set_1 if weight_set == 1 else weight_set_2
    out = []
    for wu in wus:
        for v in pvals:
            ws = build(replace(base, omega_u=float(wu), **{pname: float(v)}), reading)
            try:
                d = design_2dof_hinf(G, ws)
            except (RuntimeError, ValueError, TimeoutError):
                out.append(SweepPoint(weight_set, reading, float(wu), pname, float(v), *(float("nan"),) * 4,
                                      False, n, -1))
                continue
            m = loop_margins(loop_gain(G, d.K))
            ok = m.stable
            nu = int(mc.stability_map(params, d.K, delta=delta).unstable.sum()) if ok and n else -1
            nan = float("nan")
            out.append(SweepPoint(weight_set, reading, float(wu), pname, float(v), d.synthesis.gamma_opt,
                                  m.grm_db if ok else nan, m.gm_db if ok else nan, m.pm_deg if ok else nan,
                                  ok and cp.SPEC.met(m.grm_db, m.pm_deg), n, nu))
    return tuple(out)
