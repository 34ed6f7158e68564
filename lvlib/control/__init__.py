"""Robust control of the flexible launch vehicle in the pitch plane (Kim 2018, Chapter 4).

Modules (lowest first):

- :mod:`lvlib.control.checks`      the check of python-control systems (generic checks: :mod:`lvlib.util.checks`)
- :mod:`lvlib.control.params`      every assumed Chapter-4 value with its provenance
- :mod:`lvlib.control.plant`       the flexible pitch plant (eq. 4.1-4.8): one builder of the plant
  matrices from parameter vectors, the state and parameter indices
- :mod:`lvlib.control.lti`         LTI helpers: realizations, frequency responses, the 2-DOF controller
  split and closed loop (eq. 4.25-4.26), crossing finders, weighted outputs
- :mod:`lvlib.control.uncertainty` the Table 4.1 parameter box, samples, perturbed plants
- :mod:`lvlib.control.lqg`         set-point LQG and LQI (section 4.2)
- :mod:`lvlib.control.weights`     the H-infinity weights and model reference (section 4.3.3); the
  primary design's weights per set, :func:`primary_weight_set`
- :mod:`lvlib.control.hinf`        2-DOF H-infinity synthesis (section 4.3.2)
- :mod:`lvlib.control.twoloop`     the two-loop comparison design (section 4.3.5)
- :mod:`lvlib.control.margins`     GRM / GM / PM of open-loop-unstable loops
- :mod:`lvlib.control.montecarlo`  sampled robustness (Table 4.2)
- :mod:`lvlib.control.mu`          real-mu robust-stability analysis (eq. 4.24)

The package re-exports the public API: the values of the dissertation and their records, the plant, the
designs, margins, sampled robustness and mu-analysis, with their result types.  Helpers the designs are built
from (realizations, crossing finders, batch evaluations, the SB10AD wrapper, LFT pieces, the mu bounds'
building blocks) stay in their modules and are imported from there (``from lvlib.control.lti import abcd``).

The book's harnesses and calibrations are in :mod:`lvlib.experiments` (``table42``,
``calibration``), outside the library.
"""
from lvlib.control.hinf import (
    HinfResult,
    HinfSettings,
    TwoDofDesign,
    design_2dof_hinf,
    generalized_plant,
    hinf_norm,
    reduce_controller,
)
from lvlib.control.lqg import Design, design_lqg, design_lqi, kalman_gain, lqr_gain
from lvlib.control.lti import closed_loop_2dof, split_2dof
from lvlib.control.margins import CrossCheck, DiskMargin, LoopMargins, cross_check, disk_margin, loop_gain, loop_margins
from lvlib.control.montecarlo import (
    GridMargins,
    SampleMargins,
    StabilityMap,
    grid_margins,
    sample_margins,
    stability_map,
    step_responses,
)
from lvlib.control.mu import LFT, MuResult, WorstCase, closed_loop_lft, mu_analysis, mu_upper, plant_lft, worst_case
from lvlib.control.params import (
    LQG_WEIGHTS,
    LQI_PI1_WEIGHTS,
    LQI_PI2_WEIGHTS,
    PROVENANCE,
    SPEC,
    TWO_LOOP_WEIGHTS,
    UNCERTAINTY,
    LQGWeights,
    LQIWeights,
    OuterWeights,
    Specification,
    UncertaintyRanges,
)
from lvlib.control.plant import PARAM_NAMES, STATE_NAMES, PlantParams, freqresp, pitch_plant, rigid_pitch_plant
from lvlib.control.twoloop import TwoLoopDesign, design_two_loop
from lvlib.control.uncertainty import perturbed_params, sample_uniform, sample_vertices
from lvlib.control.weights import (
    WeightParams1,
    WeightParams2,
    WeightSet,
    control_weight,
    model_reference,
    performance_weight_1,
    performance_weight_2,
    primary_weight_set,
    weight_set_1,
    weight_set_2,
)

__all__ = [
    # values (params)
    "LQGWeights", "LQIWeights", "OuterWeights", "Specification", "UncertaintyRanges",
    "LQG_WEIGHTS", "LQI_PI1_WEIGHTS", "LQI_PI2_WEIGHTS", "TWO_LOOP_WEIGHTS", "SPEC", "UNCERTAINTY", "PROVENANCE",
    # plant
    "PlantParams", "STATE_NAMES", "PARAM_NAMES", "pitch_plant", "rigid_pitch_plant", "freqresp",
    # the 2-DOF loop
    "split_2dof", "closed_loop_2dof",
    # uncertainty
    "perturbed_params", "sample_uniform", "sample_vertices",
    # LQG / LQI
    "Design", "design_lqg", "design_lqi", "lqr_gain", "kalman_gain",
    # weights
    "WeightParams1", "WeightParams2", "WeightSet", "performance_weight_1", "performance_weight_2",
    "control_weight", "model_reference", "weight_set_1", "weight_set_2", "primary_weight_set",
    # H-infinity
    "HinfSettings", "HinfResult", "TwoDofDesign", "generalized_plant", "design_2dof_hinf", "reduce_controller",
    "hinf_norm",
    # two-loop
    "TwoLoopDesign", "design_two_loop",
    # margins
    "LoopMargins", "loop_margins", "loop_gain", "CrossCheck", "cross_check", "DiskMargin", "disk_margin",
    # Monte Carlo
    "SampleMargins", "sample_margins", "StabilityMap", "stability_map", "GridMargins", "grid_margins",
    "step_responses",
    # mu
    "LFT", "plant_lft", "closed_loop_lft", "mu_upper", "WorstCase", "worst_case", "MuResult", "mu_analysis",
]
