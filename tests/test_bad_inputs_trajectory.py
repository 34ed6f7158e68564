"""Bad inputs to every public callable of lvlib.trajectory and of the Chapter-3 harness (experiments.vmc_study).

Each case names the argument the error message must mention (see ``tests/badinput.py``).  None of the
calls below reaches a solver: the checks run at the API boundary, before anything is built.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from badinput import Bad, run

from lvlib.experiments import vmc_study
from lvlib.models.dynamics import evaluate3
from lvlib.models.scenario import default_scenario
from lvlib.trajectory import boundary, dip, guess, lgl, problem, psm, reference, result, sqp, svmc, vmc

SC = default_scenario(1)
BC = boundary.Boundary.from_scenario(SC)
TK = np.linspace(SC.t0, SC.tf, 6)
GUID = result.Guidance(TK, np.zeros(6), np.zeros(6))
FL = evaluate3(
    SC, TK, np.column_stack([np.linspace(200, 57e3, 6), np.zeros(6), np.linspace(0, 35e3, 6)]),
    np.tile([400.0, 0.0, 300.0], (6, 1)), 0.0, 0.0)

T = "lvlib.trajectory."
E = "lvlib.experiments.vmc_study."
CASES = [
    # LGL nodes, weights and differentiation matrix at once (imported by module path in the chapters)
    Bad(T + "lgl.lgl", lambda: lgl.lgl(0), "order: the LGL order must be >= 1"),
    Bad(T + "lgl.lgl", lambda: lgl.lgl(2.5), "order: the LGL order must be an integer", label="float"),
    # boundary
    Bad(T + "boundary.Boundary", lambda: boundary.Boundary(20.0, 20.0, BC.r0, BC.v0, BC.rf, BC.vf), r"\btf\b"),
    Bad(T + "boundary.Boundary", lambda: boundary.Boundary(10.0, 125.0, BC.r0, np.zeros(3), BC.rf, BC.vf), "velocity",
        label="v0"),
    Bad(T + "boundary.Boundary", lambda: boundary.Boundary.from_scenario("case 1"), r"\bsc\b", TypeError,
        label="from_scenario"),
    Bad(T + "boundary.hermite_prey", lambda: boundary.hermite_prey(SC, TK), r"\bbc\b", TypeError),
    Bad(T + "boundary.check_n_nodes", lambda: boundary.check_n_nodes(3), "n_nodes"),
    Bad(T + "boundary.check_n_nodes", lambda: boundary.check_n_nodes(4.0), "n_nodes", label="float"),
    Bad(T + "boundary.check_time_grid", lambda: boundary.check_time_grid([1.0, np.nan], "tk"), r"\btk\b"),
    # guesses
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK[::-1], 0.04), r"\btk\b"),
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK, np.nan), "kick", label="kick"),
    Bad(T + "guess.downrange_gravity_turn", lambda: guess.downrange_gravity_turn(SC, [10.0]), r"\btk\b"),
    Bad(T + "guess.linear_guidance", lambda: guess.linear_guidance(SC, [10.0, 10.0]), "t_nodes"),
    # LGL
    Bad(T + "lgl.legendre", lambda: lgl.legendre(-1, 0.5), r"\bN\b"),
    Bad(T + "lgl.lgl_nodes", lambda: lgl.lgl_nodes(0), "order"),
    Bad(T + "lgl.lgl_weights", lambda: lgl.lgl_weights(2.5), "order"),
    Bad(T + "lgl.lgl_diff_matrix", lambda: lgl.lgl_diff_matrix(True), "order"),
    Bad(T + "lgl.time_nodes", lambda: lgl.time_nodes(4, 5.0, 5.0), "t0, tf"),
    Bad(T + "lgl.tau_of_t", lambda: lgl.tau_of_t(1.0, 2.0, 1.0), "t0, tf"),
    Bad(T + "lgl.barycentric_weights", lambda: lgl.barycentric_weights([0.0, 1.0, 1.0]), r"\bx\b"),
    Bad(T + "lgl.lagrange_interpolate", lambda: lgl.lagrange_interpolate([0.0, 1.0], [1.0, 2.0, 3.0], 0.5),
        "f_nodes"),
    Bad(T + "lgl.lagrange_matrix", lambda: lgl.lagrange_matrix([0.0, 1.0], [0.5], weights=[1.0]), "weights"),
    # result
    Bad(T + "result.Guidance", lambda: result.Guidance(TK[::-1], np.zeros(6), np.zeros(6)), "t_nodes"),
    Bad(T + "result.Guidance", lambda: result.Guidance(TK, np.zeros(6), np.zeros(6), kind="cubic"), "interpolation",
        label="kind"),
    Bad(T + "result.rk4_step", lambda: result.rk4_step(None, 0.0, np.zeros(2), 0.1), r"\bf\b", TypeError),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, method="euler"), "method"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, (TK, TK)), "guidance", TypeError, label="guidance"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, dt=0.0), r"\bdt\b", label="dt"),
    Bad(T + "result.package_result",
        lambda: result.package_result(SC, "x", 6, TK, FL.r, FL.v, FL.theta, FL.psi, {"theta": 0}, success=True,
                                      message="", constraint_violation=0.0, iterations=0, n_fev=0, wall_time=0.0),
        "guidance", TypeError),
    Bad(T + "result.package_result",
        lambda: result.package_result(SC, "x", 6, TK, FL.r[:5], FL.v, FL.theta, FL.psi, GUID, success=True,
                                      message="", constraint_violation=0.0, iterations=0, n_fev=0, wall_time=0.0),
        r"\br\b", label="r"),
    # SQP
    Bad(T + "sqp.SQPOptions", lambda: sqp.SQPOptions(maxiter=0), "maxiter"),
    Bad(T + "sqp.SQPOptions", lambda: sqp.SQPOptions(ftol=-1.0), "ftol", label="ftol"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ca.SX.sym("z", 1, 2), ca.SX(0.0)), r"\bz\b"),
    Bad(T + "sqp.solve_nlp", lambda: sqp.solve_nlp(ca.SX.sym("z", 2), ca.SX(0.0), [0.0]), "z0"),
    # VMC and sequential VMC
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(vdot_tol=0.0), "vdot_tol"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(sqp={"maxiter": 3}), "sqp", TypeError, label="sqp"),
    Bad(T + "vmc.Subspace", lambda: vmc.Subspace(np.array([np.nan, 0.0, 0.0]), np.zeros((2, 3))), "x_r"),
    Bad(T + "vmc.VMCProblem", lambda: vmc.VMCProblem(SC, 4), "n_nodes"),
    Bad(T + "vmc.VMCProblem", lambda: vmc.VMCProblem(SC, 6, options=svmc.CorrectionOptions()), "options",
        TypeError, label="options"),
    Bad(T + "vmc.end_elimination", lambda: vmc.end_elimination(lgl.lgl_diff_matrix(3), 1.0, 1.0), r"\bD\b"),
    Bad(T + "vmc.solve_vmc", lambda: vmc.solve_vmc(SC, 4), "n_nodes"),
    Bad(T + "vmc.solve_vmc", lambda: vmc.solve_vmc(None, 6), "problem", TypeError, label="problem"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(move_fraction=1.5), "move_fraction"),
    Bad(T + "svmc.CorrectionQP", lambda: svmc.CorrectionQP(SC), "prob", TypeError),
    Bad(T + "svmc.svmc_from_problem", lambda: svmc.svmc_from_problem(SC), "prob", TypeError),
    Bad(T + "svmc.solve_svmc", lambda: svmc.solve_svmc(SC, 2), "n_nodes"),
    # DIP, PSM, reference
    Bad(T + "dip.DIPOptions", lambda: dip.DIPOptions(step=0.0), "step"),
    Bad(T + "dip.build_dip_nlp", lambda: dip.build_dip_nlp(SC, 3), "n_nodes"),
    Bad(T + "dip.build_dip_nlp", lambda: dip.build_dip_nlp(SC, 5, options=psm.PSMOptions()), "options", TypeError,
        label="options"),
    Bad(T + "dip.solve_dip", lambda: dip.solve_dip(SC, 5, guess=(np.zeros(4), np.zeros(5))), "guess"),
    Bad(T + "dip.solve_dip", lambda: dip.solve_dip("sc", 5), "problem", TypeError, label="problem"),
    Bad(T + "psm.PSMOptions", lambda: psm.PSMOptions(inversion="acos"), "inversion"),
    Bad(T + "psm.node_derivatives", lambda: psm.node_derivatives(np.zeros((1, 3)), 0.0, 1.0), r"\bR\b"),
    Bad(T + "psm.node_derivatives", lambda: psm.node_derivatives(np.zeros((4, 3)), 1.0, 1.0), "t0, tf",
        label="interval"),
    Bad(T + "psm.build_psm_nlp", lambda: psm.build_psm_nlp(SC, 2), "n_nodes"),
    Bad(T + "psm.solve_psm", lambda: psm.solve_psm(SC, 5, guess=np.zeros((4, 3))), "guess"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(n_intervals=2), "n_intervals"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(n_intervals=40, command_knots=7),
        "command_knots", label="command_knots"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(yaw="left"), "yaw", label="yaw"),
    Bad(T + "reference.ReferenceNLP", lambda: reference.ReferenceNLP(SC, 9.8, reference.ReferenceOptions()),
        "vehicle", TypeError),
    Bad(T + "reference.ReferenceNLP", lambda: reference.ReferenceNLP(SC.vehicle, -1.0, reference.ReferenceOptions()),
        r"\bg\b", label="g"),
    Bad(T + "reference.reference_nlp", lambda: reference.reference_nlp(SC, rebuild="yes"), "rebuild", TypeError),
    Bad(T + "reference.reference_nlp", lambda: reference.reference_nlp(SC, options=dip.DIPOptions()), "options",
        TypeError, label="options"),
    Bad(T + "reference.reference_grid", lambda: reference.reference_grid(SC, n_intervals=3), "n_intervals"),
    Bad(T + "reference.solve_reference", lambda: reference.solve_reference(SC, guess=(TK, TK)), "guess", label="guess"),
    Bad(T + "reference.solve_reference", lambda: reference.solve_reference("case 4"), "problem", TypeError,
        label="problem"),
    # the problem
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem(SC, rate_max=0.0), "rate_max"),
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem(SC.vehicle), "scenario", TypeError,
        label="scenario"),
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem(SC, qalpha_limit="on"), "qalpha_limit",
        TypeError, label="qalpha_limit"),
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem.from_case(5), "case", label="from_case"),
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem(SC).assess(GUID), "result", TypeError,
        label="assess"),
    Bad(T + "problem.as_problem", lambda: problem.as_problem(SC.mission), "problem", TypeError),
    Bad(T + "problem.Assessment", lambda: problem.Assessment("1", 0.0, 0.0, True, True, True, 0.0, True), "cost",
        TypeError),
    Bad(T + "problem.constraint_table", lambda: problem.constraint_table(("vmc",)), "methods"),
    Bad(T + "result.guidance_kinks", lambda: result.guidance_kinks(TK), "guidance", TypeError),
    Bad(T + "reference.solve_reference", lambda: reference.solve_reference(SC, warm={"r": 0}), "warm"),
    Bad(T + "reference.solve_reference", lambda: reference.solve_reference(SC, options=dip.DIPOptions()), "options",
        TypeError, label="options"),
    Bad(T + "reference.warm_start_guess", lambda: reference.warm_start_guess(GUID, TK), "warm"),
    # the Chapter-3 harness
    Bad(E + "Configuration", lambda: vmc_study.Configuration("x", "y", svmc.CorrectionOptions(), vmc.VMCOptions()),
        "vmc", TypeError),
    Bad(E + "summary", lambda: vmc_study.summary(FL), "res", TypeError),
    Bad(E + "series", lambda: vmc_study.series(FL, step=0), "step"),
    Bad(E + "series", lambda: vmc_study.series(GUID), "flight", TypeError, label="flight"),
    Bad(E + "flown_in", lambda: vmc_study.flown_in(SC, GUID), "res", TypeError),
    Bad(E + "solve_configuration", lambda: vmc_study.solve_configuration("consistent", SC, 6), "config"),
    Bad(E + "table33_cell", lambda: vmc_study.table33_cell("published", 5, 6), "case"),
    Bad(E + "Start", lambda: vmc_study.Start("gt", frozenset({"gravity turn"})), "warm, guess"),
    Bad(E + "Start", lambda: vmc_study.Start("gt", {"gravity turn"}, guess=(TK,)), "lineage", TypeError,
        label="lineage"),
    Bad(E + "reference_starts", lambda: vmc_study.reference_starts(SC, seeds=[1]), "seeds", TypeError),
    Bad(E + "reference_starts", lambda: vmc_study.reference_starts(SC, seeds={"x": 3}), "seeds", label="item"),
    Bad(E + "solve_start", lambda: vmc_study.solve_start(SC, "cold"), "start", TypeError),
    Bad(E + "yardstick", lambda: vmc_study.yardstick({"a": 1}), "rows", TypeError),
    Bad(E + "polish", lambda: vmc_study.polish(SC, GUID), "result", TypeError),
    Bad(E + "guidance_record", lambda: vmc_study.guidance_record({"theta": [0.0]}), "guidance", TypeError),
    Bad(E + "guidance_from_record", lambda: vmc_study.guidance_from_record({"theta": [0.0]}), "record"),
    Bad(E + "flyable_guidance", lambda: vmc_study.flyable_guidance(5), "case"),
    Bad(E + "flyable_guidance", lambda: vmc_study.flyable_guidance(4, path="data/none.json"), "path", label="path"),
    Bad(E + "yardstick_guidance", lambda: vmc_study.yardstick_guidance(True), "case"),
    Bad(E + "flown_result", lambda: vmc_study.flown_result(SC, (TK, TK)), "guidance", TypeError),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
