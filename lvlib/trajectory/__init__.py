"""Optimal trajectory generation (dissertation Chapter 3): VMC, sequential VMC, DIP, PSM and a full-space reference.

Every method solves the one problem :class:`TrajectoryProblem` (eq. 3.32-3.41, Table 3.1's load limit
and this book's command-rate bound; a :class:`~lvlib.models.scenario.Scenario` is accepted as a
convenience), takes ``n_nodes``, the number of nodes of the dissertation's tables, and returns the one
result type :class:`TrajectoryResult` (nodal solution, guidance, re-integration through eq. 3.18, solver
status), judged by one success rule after re-integration (:meth:`TrajectoryProblem.assess`):

- :func:`solve_vmc`, :func:`solve_svmc`  virtual motion camouflage in one subspace / sequential VMC
  (:mod:`lvlib.trajectory.vmc`, :mod:`lvlib.trajectory.svmc`)
- :func:`solve_dip`                      direct input programming (:mod:`lvlib.trajectory.dip`)
- :func:`solve_psm`                      Legendre pseudospectral method (:mod:`lvlib.trajectory.psm`)
- :func:`solve_reference`                full-space collocation + IPOPT, the bar (:mod:`lvlib.trajectory.reference`)

Shared pieces: :mod:`lvlib.trajectory.problem` (the problem, the success rule, how each method imposes
each constraint), :mod:`lvlib.trajectory.result` (result type, packaging, re-integration, the check of a guidance
to fly, terminal tolerances), :mod:`lvlib.trajectory.boundary` (boundary conditions, cubic prey),
:mod:`lvlib.trajectory.guess` (initial guesses), :mod:`lvlib.trajectory.lgl` (LGL nodes, weights,
differentiation), :mod:`lvlib.trajectory.sqp` (the one SLSQP wrapper), :mod:`lvlib.trajectory.scaling`
(the NLPs' scaling constants).
"""
from lvlib.trajectory.boundary import Boundary, check_n_nodes, check_time_grid, hermite_prey
from lvlib.trajectory.dip import DIPOptions, build_dip_nlp, solve_dip
from lvlib.trajectory.guess import downrange_gravity_turn, gravity_turn, linear_guidance
from lvlib.trajectory.lgl import (
    barycentric_weights,
    lagrange_interpolate,
    lagrange_matrix,
    legendre,
    lgl_diff_matrix,
    lgl_nodes,
    lgl_weights,
    tau_of_t,
    time_nodes,
)
from lvlib.trajectory.problem import (
    CONSTRAINT_HANDLING,
    RATE_MAX,
    Assessment,
    TrajectoryProblem,
    as_problem,
    constraint_table,
)
from lvlib.trajectory.psm import PSMOptions, build_psm_nlp, node_derivatives, solve_psm
from lvlib.trajectory.reference import (
    ReferenceNLP,
    ReferenceOptions,
    reference_grid,
    reference_nlp,
    solve_reference,
    warm_start_guess,
)
from lvlib.trajectory.result import (
    MIN_REINTEGRATION_STEPS,
    TERMINAL_POS_TOL,
    TERMINAL_VEL_TOL,
    Guidance,
    Reintegration,
    TrajectoryResult,
    check_guidance,
    guidance_kinks,
    package_result,
    reintegrate,
    rk4_step,
)
from lvlib.trajectory.smooth import (
    VERTICAL_END,
    CommandMetrics,
    DeltaVBudget,
    SmoothGuidance,
    SmoothNLP,
    SmoothOptions,
    command_metrics,
    delta_v_budget,
    smooth_nlp,
    solve_lexicographic,
    solve_minmax_attitude,
)
from lvlib.trajectory.sqp import NLP, SQPOptions, SQPResult, solve_nlp
from lvlib.trajectory.svmc import CorrectionOptions, CorrectionQP, solve_svmc, svmc_from_problem
from lvlib.trajectory.vmc import Subspace, VMCOptions, VMCProblem, VMCSolution, end_elimination, solve_vmc

__all__ = [
    # the problem every method solves
    "TrajectoryProblem", "as_problem", "Assessment", "RATE_MAX", "CONSTRAINT_HANDLING", "constraint_table",
    # methods and their options
    "solve_vmc", "solve_svmc", "solve_dip", "solve_psm", "solve_reference",
    "VMCOptions", "CorrectionOptions", "DIPOptions", "PSMOptions", "ReferenceOptions", "SQPOptions",
    # smooth guidance: the lexicographic smoothness stage, attitude and rate as states, what a vehicle feels
    "solve_lexicographic", "solve_minmax_attitude", "SmoothOptions", "SmoothGuidance", "SmoothNLP", "smooth_nlp",
    "command_metrics", "CommandMetrics", "delta_v_budget", "DeltaVBudget", "VERTICAL_END",
    # the result type
    "TrajectoryResult", "Guidance", "Reintegration", "reintegrate", "package_result", "check_guidance",
    "TERMINAL_POS_TOL", "TERMINAL_VEL_TOL", "MIN_REINTEGRATION_STEPS",
    # building blocks
    "VMCProblem", "VMCSolution", "Subspace", "end_elimination", "CorrectionQP", "svmc_from_problem",
    "build_dip_nlp", "build_psm_nlp", "node_derivatives", "warm_start_guess",
    "ReferenceNLP", "reference_nlp", "reference_grid", "guidance_kinks",
    "Boundary", "hermite_prey", "check_n_nodes", "check_time_grid",
    "gravity_turn", "downrange_gravity_turn", "linear_guidance",
    "rk4_step", "NLP", "SQPResult", "solve_nlp",
    "legendre", "lgl_nodes", "lgl_weights", "lgl_diff_matrix", "time_nodes", "tau_of_t", "barycentric_weights",
    "lagrange_interpolate", "lagrange_matrix",
]
