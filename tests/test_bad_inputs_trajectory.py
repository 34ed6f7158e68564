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
SHORT = result.Guidance(np.linspace(10.0, 50.0, 5), np.zeros(5), np.zeros(5))     # covers 10-50 s of the turn
ZS = ca.SX.sym("z", 2)
NLP2 = sqp.NLP(ZS, ZS[0] ** 2 + ZS[1] ** 2)
_PS = ca.SX.sym("p")
NLP_P = sqp.NLP(ZS, (ZS[0] - _PS) ** 2 + ZS[1] ** 2, p=_PS)


def _nan_guidance():
    g = result.Guidance(TK, np.zeros(6), np.zeros(6))
    g.theta[2] = np.nan                                   # a Guidance's arrays can be changed in place
    return g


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
    Bad(T + "boundary.Boundary", lambda: boundary.Boundary("10", 125.0, BC.r0, BC.v0, BC.rf, BC.vf), r"\bt0\b",
        TypeError, label="t0 type"),
    Bad(T + "boundary.Boundary", lambda: boundary.Boundary(10.0, np.nan, BC.r0, BC.v0, BC.rf, BC.vf),
        r"\btf must be finite", label="tf nan"),
    Bad(T + "boundary.hermite_prey", lambda: boundary.hermite_prey(SC, TK), r"\bbc\b", TypeError),
    Bad(T + "boundary.hermite_prey", lambda: boundary.hermite_prey(BC, [SC.t0 - 1.0, SC.tf]),
        r"t: times in \[9, 125\] s leave the boundary interval", label="before t0"),
    Bad(T + "boundary.hermite_prey", lambda: boundary.hermite_prey(BC, [SC.t0, SC.tf * (1 + 1e-8)]),
        r"t: times .* leave the boundary interval", label="after tf"),
    Bad(T + "boundary.check_n_nodes", lambda: boundary.check_n_nodes(3), "n_nodes"),
    Bad(T + "boundary.check_n_nodes", lambda: boundary.check_n_nodes(4.0), "n_nodes", label="float"),
    Bad(T + "boundary.check_time_grid", lambda: boundary.check_time_grid([1.0, np.nan], "tk"), r"\btk\b"),
    # guesses
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK[::-1], 0.04), r"\btk\b"),
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK, np.nan), "kick", label="kick"),
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK, 0.04, kick_duration=0.0),
        r"kick_duration must be in \(0,", label="kick_duration"),
    Bad(T + "guess.gravity_turn", lambda: guess.gravity_turn(SC, TK, 0.04, yaw_amplitude=2.0),
        r"yaw_amplitude must be in \(-1.5708, 1.5708\)", label="yaw_amplitude"),
    Bad(T + "guess.downrange_gravity_turn", lambda: guess.downrange_gravity_turn(SC, [10.0]), r"\btk\b"),
    Bad(T + "guess.linear_guidance", lambda: guess.linear_guidance(SC, [10.0, 10.0]), "t_nodes"),
    Bad(T + "guess.linear_guidance", lambda: guess.linear_guidance(SC, [0.0, SC.tf]),
        r"t_nodes: nodes span \[0, 125\] s, outside the turn", label="before t0"),
    Bad(T + "guess.linear_guidance", lambda: guess.linear_guidance(SC, [SC.t0, SC.tf + 1e-6]),
        r"t_nodes: .* outside the turn", label="after tf"),
    # LGL
    Bad(T + "lgl.legendre", lambda: lgl.legendre(-1, 0.5), r"\bN\b"),
    Bad(T + "lgl.lgl_nodes", lambda: lgl.lgl_nodes(0), "order"),
    Bad(T + "lgl.lgl_weights", lambda: lgl.lgl_weights(2.5), "order"),
    Bad(T + "lgl.lgl_diff_matrix", lambda: lgl.lgl_diff_matrix(True), "order"),
    Bad(T + "lgl.time_nodes", lambda: lgl.time_nodes(4, 5.0, 5.0), "t0, tf"),
    Bad(T + "lgl.tau_of_t", lambda: lgl.tau_of_t(1.0, 2.0, 1.0), "t0, tf"),
    Bad(T + "lgl.tau_of_t", lambda: lgl.tau_of_t([1.0, np.nan], 0.0, 2.0), r"t: the times must be finite",
        label="t nan"),
    Bad(T + "lgl.barycentric_weights", lambda: lgl.barycentric_weights([0.0, 1.0, 1.0]), r"\bx\b"),
    Bad(T + "lgl.barycentric_weights", lambda: lgl.barycentric_weights([0.0, np.nan]), r"x: the nodes must be finite",
        label="nan"),
    Bad(T + "lgl.lagrange_interpolate", lambda: lgl.lagrange_interpolate([0.0, 1.0], [1.0, 2.0, 3.0], 0.5),
        "f_nodes"),
    Bad(T + "lgl.lagrange_interpolate", lambda: lgl.lagrange_interpolate([0.0, 1.0], [1.0, 2.0], np.nan),
        r"x: the evaluation points must be finite", label="x nan"),
    Bad(T + "lgl.lagrange_interpolate", lambda: lgl.lagrange_interpolate([0.0, np.inf], [1.0, 2.0], 0.5),
        r"x_nodes: the nodes must be finite", label="x_nodes inf"),
    Bad(T + "lgl.lagrange_interpolate",
        lambda: lgl.lagrange_interpolate([0.0, np.nan], [1.0, 2.0], 0.5, weights=[1.0, -1.0]),
        r"x_nodes: the nodes must be finite", label="x_nodes nan, weights given"),
    Bad(T + "lgl.lagrange_matrix", lambda: lgl.lagrange_matrix([0.0, 1.0], [0.5], weights=[1.0]), "weights"),
    Bad(T + "lgl.lagrange_matrix", lambda: lgl.lagrange_matrix([0.0, 1.0], [0.5, np.inf]),
        r"x: the evaluation points must be finite", label="x inf"),
    # result
    Bad(T + "result.Guidance", lambda: result.Guidance(TK[::-1], np.zeros(6), np.zeros(6)), "t_nodes"),
    Bad(T + "result.Guidance", lambda: result.Guidance(TK, np.zeros(6), np.zeros(6), kind="cubic"), "interpolation",
        label="kind"),
    Bad(T + "result.Guidance", lambda: result.Guidance(TK, np.zeros(6), np.zeros(6), kind=None), r"Guidance: kind",
        TypeError, label="kind type"),
    Bad(T + "result.Guidance", lambda: result.Guidance([10.0, np.nan, 125.0], np.zeros(3), np.zeros(3)),
        r"t_nodes must be a finite", label="t_nodes nan"),
    Bad(T + "result.rk4_step", lambda: result.rk4_step(None, 0.0, np.zeros(2), 0.1), r"\bf\b", TypeError),
    Bad(T + "result.rk4_step", lambda: result.rk4_step(lambda t, x: -x, 0.0, np.zeros(2), np.nan),
        r"h: the step must be finite", label="h nan"),
    Bad(T + "result.rk4_step", lambda: result.rk4_step(lambda t, x: -x, 0.0, np.zeros(2), "0.1"), r"\bh\b",
        TypeError, label="h type"),
    Bad(T + "result.rk4_step", lambda: result.rk4_step(lambda t, x: np.zeros(3), 0.0, np.zeros(2), 0.1),
        r"f: f\(t, x\) must return an array of the shape of x \(2,\), got \(3,\)", label="f shape"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, method="euler"), "method"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, (TK, TK)), "guidance", TypeError, label="guidance"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, dt=0.0), r"\bdt\b", label="dt"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, dt=1000.0),
        r"dt: must be <= \(t_f - t_0\) / 100 = 1.15 s", label="dt coarse"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, method="rk4", dt=1.2),
        r"dt: must be <= \(t_f - t_0\) / 100", label="dt coarse rk4"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, GUID, dt="0.05"), r"\bdt\b", TypeError,
        label="dt type"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, SHORT),
        r"guidance: nodes span \[10, 50\] s, which does not cover the turn \[10, 125\] s", label="short guidance"),
    Bad(T + "result.reintegrate", lambda: result.reintegrate(SC, _nan_guidance()), r"guidance: theta must be finite",
        label="nan guidance"),
    Bad(T + "result.check_guidance", lambda: result.check_guidance(None, SC.t0, SC.tf), "guidance is missing",
        TypeError),
    Bad(T + "result.check_guidance", lambda: result.check_guidance(SHORT, SC.t0, SC.tf, name="calm"),
        r"calm: nodes span .* does not cover", label="span"),
    Bad(T + "result.check_guidance", lambda: result.check_guidance(GUID, SC.t0 - 1e-8, SC.tf), "does not cover",
        label="starts late"),
    Bad(T + "result.check_guidance", lambda: result.check_guidance(_nan_guidance(), SC.t0, SC.tf), "theta",
        label="nan"),
    Bad(T + "result.check_guidance", lambda: result.check_guidance(GUID, SC.t0, np.nan), r"t_end must be finite",
        label="t_end nan"),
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
    Bad(T + "sqp.SQPOptions", lambda: sqp.SQPOptions(maxiter=10.0), "SQPOptions: maxiter must be an integer",
        TypeError, label="maxiter float"),
    Bad(T + "sqp.SQPOptions", lambda: sqp.SQPOptions(feas_tol=np.inf), "SQPOptions: feas_tol must be finite",
        label="feas_tol"),
    Bad(T + "sqp.SQPOptions", lambda: sqp.SQPOptions(ftol="1e-9"), "SQPOptions: ftol", TypeError, label="ftol str"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ca.SX.sym("z", 1, 2), ca.SX(0.0)), r"\bz\b"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, str), r"f: expected a CasADi expression", TypeError, label="f"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, 1.0), r"f: expected a CasADi expression", TypeError, label="f float"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(np.zeros(2), ZS[0]), r"z: expected a CasADi symbol", TypeError,
        label="z array"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, ZS[0], c_ineq="z >= 0"), r"c_ineq: expected a CasADi expression",
        TypeError, label="c_ineq"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, ZS[0], c_eq=[ZS[0], "z1 = 0"]), r"c_eq\[1\]: expected a CasADi",
        TypeError, label="c_eq item"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, ZS[0], p=[1.0]), r"p: expected a CasADi symbol", TypeError, label="p"),
    Bad(T + "sqp.NLP", lambda: sqp.NLP(ZS, ZS[0], expand="yes"), r"\bexpand\b", TypeError, label="expand"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0], lbz=[0.0]), r"lbz must have shape \(2,\)", label="solve lbz"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0], ubz=np.zeros((2, 1))), r"ubz must have shape \(2,\)",
        label="solve ubz"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0], lbz=[1.0, 0.0], ubz=[0.0, 1.0]),
        r"lbz > ubz at entry 0 \(1 > 0\)", label="solve lbz > ubz"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0], lbz=[np.nan, 0.0]), r"lbz must not be NaN", label="solve nan"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0, 0.0]), r"z0 has 3 entries, expected 2", label="solve z0"),
    Bad(T + "sqp.NLP", lambda: NLP2.solve([0.0, 0.0], options={"maxiter": 3}), r"options must be an SQPOptions",
        TypeError, label="solve options"),
    Bad(T + "sqp.NLP", lambda: NLP_P.solve([0.0, 0.0]), r"p is missing", label="solve p missing"),
    Bad(T + "sqp.NLP", lambda: NLP_P.solve([0.0, 0.0], p=[np.nan]), r"p must be finite", label="solve p nan"),
    Bad(T + "sqp.solve_nlp", lambda: sqp.solve_nlp(ca.SX.sym("z", 2), ca.SX(0.0), [0.0]), "z0"),
    # VMC and sequential VMC
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(vdot_tol=0.0), "vdot_tol"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(sqp={"maxiter": 3}), "sqp", TypeError, label="sqp"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(n_modes=2.5), "VMCOptions: n_modes must be an integer",
        TypeError, label="n_modes float"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(n_modes=-1), r"VMCOptions: n_modes must be an integer in \[0,",
        label="n_modes"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(consistency="exact"), "VMCOptions: consistency must be one of",
        label="consistency"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(k_ref=np.inf), "VMCOptions: k_ref must be finite", label="k_ref"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(v_bounds=(0.2, 3.0, 4.0)), "VMCOptions: v_bounds must be a pair",
        TypeError, label="v_bounds pair"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(v_bounds=(0.2, np.nan)),
        r"VMCOptions: v_bounds\[1\] must be finite", label="v_bounds nan"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(theta_max=np.pi / 2), r"VMCOptions: theta_max must be in \(0,",
        label="theta_max"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(asin_clip=0.0), r"VMCOptions: asin_clip must be in \(0, 1\)",
        label="asin_clip"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(prey="cubic"), "VMCOptions: prey must be one of", label="prey"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(elastic_penalty=0.0), "VMCOptions: elastic_penalty",
        label="elastic_penalty"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(graph="MX"), "VMCOptions: graph must be one of", label="graph"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(expand=1), "VMCOptions: expand must be True or False", TypeError,
        label="expand"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(interp="cubic"), "VMCOptions: interp must be one of",
        label="interp"),
    Bad(T + "vmc.VMCOptions", lambda: vmc.VMCOptions(reintegrate="no"), "VMCOptions: reintegrate", TypeError,
        label="reintegrate"),
    Bad(T + "vmc.Subspace", lambda: vmc.Subspace(np.array([np.nan, 0.0, 0.0]), np.zeros((2, 3))), "x_r"),
    Bad(T + "vmc.Subspace", lambda: vmc.Subspace(np.zeros(2), np.zeros((2, 3))), "Subspace: x_r must have 3 entries",
        label="x_r shape"),
    Bad(T + "vmc.Subspace", lambda: vmc.Subspace(np.zeros(3), np.zeros(4)), "Subspace: c must have 3 columns",
        label="c shape"),
    Bad(T + "vmc.VMCProblem", lambda: vmc.VMCProblem(SC, 4), "n_nodes"),
    Bad(T + "vmc.VMCProblem", lambda: vmc.VMCProblem(SC, 6, options=svmc.CorrectionOptions()), "options",
        TypeError, label="options"),
    Bad(T + "vmc.end_elimination", lambda: vmc.end_elimination(lgl.lgl_diff_matrix(3), 1.0, 1.0), r"\bD\b"),
    Bad(T + "vmc.solve_vmc", lambda: vmc.solve_vmc(SC, 4), "n_nodes"),
    Bad(T + "vmc.solve_vmc", lambda: vmc.solve_vmc(None, 6), "problem", TypeError, label="problem"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(move_fraction=1.5), "move_fraction"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(shrink=2), r"CorrectionOptions: shrink must be in "
        r"\(0, 1\), got 2", label="shrink"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(grow=-1), r"CorrectionOptions: grow must be in "
        r"\(1, inf", label="grow"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(grow=1.0), r"CorrectionOptions: grow",
        label="grow 1"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(grow=np.inf), r"CorrectionOptions: grow must be "
        "finite", label="grow inf"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(solver="NOPE"),
        r"CorrectionOptions: solver 'NOPE' is not an installed cvxpy solver; installed: .*CLARABEL", label="solver"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(solver=None), r"CorrectionOptions: solver",
        TypeError, label="solver None"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(max_iter=-1), r"CorrectionOptions: max_iter",
        label="max_iter"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(max_iter=3.0), r"CorrectionOptions: max_iter "
        "must be an integer", TypeError, label="max_iter float"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(improve_steps=-2), r"CorrectionOptions: "
        "improve_steps", label="improve_steps"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(restore_steps=True), r"CorrectionOptions: "
        "restore_steps", TypeError, label="restore_steps bool"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(penalty=0.0), r"CorrectionOptions: penalty",
        label="penalty"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(regularization=-0.1),
        r"CorrectionOptions: regularization must be in \[0,", label="regularization"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(improve_rtol=0.0), r"CorrectionOptions: "
        "improve_rtol", label="improve_rtol"),
    Bad(T + "svmc.CorrectionOptions", lambda: svmc.CorrectionOptions(floor_xr=np.nan), r"CorrectionOptions: floor_xr "
        "must be finite", label="floor_xr"),
    Bad(T + "svmc.CorrectionQP", lambda: svmc.CorrectionQP(SC), "prob", TypeError),
    Bad(T + "svmc.svmc_from_problem", lambda: svmc.svmc_from_problem(SC), "prob", TypeError),
    Bad(T + "svmc.solve_svmc", lambda: svmc.solve_svmc(SC, 2), "n_nodes"),
    # DIP, PSM, reference
    Bad(T + "dip.DIPOptions", lambda: dip.DIPOptions(step=0.0), "step"),
    Bad(T + "dip.DIPOptions", lambda: dip.DIPOptions(reintegrate=None), "DIPOptions: reintegrate", TypeError,
        label="reintegrate"),
    Bad(T + "dip.DIPOptions", lambda: dip.DIPOptions(sqp=None), "DIPOptions: sqp", TypeError, label="sqp"),
    Bad(T + "dip.build_dip_nlp", lambda: dip.build_dip_nlp(SC, 3), "n_nodes"),
    Bad(T + "dip.build_dip_nlp", lambda: dip.build_dip_nlp(SC, 5, options=psm.PSMOptions()), "options", TypeError,
        label="options"),
    Bad(T + "dip.solve_dip", lambda: dip.solve_dip(SC, 5, guess=(np.zeros(4), np.zeros(5))), "guess"),
    Bad(T + "dip.solve_dip", lambda: dip.solve_dip("sc", 5), "problem", TypeError, label="problem"),
    Bad(T + "psm.PSMOptions", lambda: psm.PSMOptions(inversion="acos"), "inversion"),
    Bad(T + "psm.PSMOptions", lambda: psm.PSMOptions(reintegrate=0), "PSMOptions: reintegrate", TypeError,
        label="reintegrate"),
    Bad(T + "psm.PSMOptions", lambda: psm.PSMOptions(vdot_tol=np.nan), "PSMOptions: vdot_tol must be finite",
        label="vdot_tol"),
    Bad(T + "psm.PSMOptions", lambda: psm.PSMOptions(interpolation=3), "PSMOptions: interpolation", TypeError,
        label="interpolation type"),
    Bad(T + "psm.node_derivatives", lambda: psm.node_derivatives(np.zeros((1, 3)), 0.0, 1.0), r"\bR\b"),
    Bad(T + "psm.node_derivatives", lambda: psm.node_derivatives(np.zeros((4, 3)), 1.0, 1.0), "t0, tf",
        label="interval"),
    Bad(T + "psm.build_psm_nlp", lambda: psm.build_psm_nlp(SC, 2), "n_nodes"),
    Bad(T + "psm.solve_psm", lambda: psm.solve_psm(SC, 5, guess=np.zeros((4, 3))), "guess"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(n_intervals=2), "n_intervals"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(n_intervals=40, command_knots=7),
        "command_knots", label="command_knots"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(yaw="left"), "yaw", label="yaw"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(yaw="zero", yaw_regularization=1.0),
        r"yaw_regularization = 1.0 with yaw='zero'", label="yaw_regularization with zero yaw"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(yaw_regularization=-1.0),
        r"ReferenceOptions: yaw_regularization must be in \[0,", label="yaw_regularization"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(n_intervals=40.0),
        "ReferenceOptions: n_intervals must be an integer", TypeError, label="n_intervals float"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(max_iter=0), "ReferenceOptions: max_iter",
        label="max_iter"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(tol=np.nan), "ReferenceOptions: tol",
        label="tol"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(reintegrate="yes"),
        "ReferenceOptions: reintegrate", TypeError, label="reintegrate"),
    Bad(T + "reference.ReferenceOptions", lambda: reference.ReferenceOptions(command_knots=1),
        r"ReferenceOptions: command_knots must be an integer in \[2,", label="command_knots 1"),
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
    Bad(T + "problem.TrajectoryProblem", lambda: problem.TrajectoryProblem(SC, rate_max="2 deg/s"), "rate_max",
        TypeError, label="rate_max type"),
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


# ------------------------------------------------------------------------------------------------------
# values that look suspicious but are legitimate: documented behaviour, tested here


def test_tau_of_t_is_the_affine_map_outside_the_interval_too():
    """``tau_of_t`` extrapolates (documented): t outside [t0, tf] gives tau outside [-1, 1] on the same line."""
    np.testing.assert_array_equal(lgl.tau_of_t([-1.0, 0.0, 2.0, 4.0, 6.0], 0.0, 2.0), [-2.0, -1.0, 1.0, 3.0, 5.0])


def test_time_checks_allow_rounding_at_the_ends():
    """Node times computed from t_0 and t_f (rounding ~1e-14 s) are inside the interval for every check."""
    eps = 1e-10 * SC.tf                                   # below the 1e-9 relative tolerance
    pos, vel, _ = boundary.hermite_prey(BC, [BC.t0 - eps, BC.tf + eps])
    np.testing.assert_allclose(pos, [BC.r0, BC.rf], rtol=0, atol=1e-3)
    th, ps = guess.linear_guidance(SC, [SC.t0 - eps, SC.tf + eps])
    assert th[0] == 0.0 and ps[0] == 0.0
    inner = result.Guidance(TK + np.r_[0.5e-9, np.zeros(4), -0.5e-9], np.zeros(6), np.zeros(6))
    assert result.check_guidance(inner, SC.t0, SC.tf) is inner         # 1e-9 s absolute tolerance
    # a guidance may extend beyond the interval it is checked on (the flight's turn, a shorter flight)
    assert result.check_guidance(GUID, SC.t0 + 5.0, SC.tf - 5.0) is GUID
    # the nodes of every method lie inside the interval
    assert boundary.hermite_prey(BC, lgl.time_nodes(19, BC.t0, BC.tf))[0].shape == (20, 3)


def test_flight_and_reintegration_share_one_guidance_rule():
    import lvlib.flight as lf
    import lvlib.trajectory as tr

    assert lf.check_guidance is tr.check_guidance is result.check_guidance


def test_reintegration_step_bound_is_inclusive():
    """``dt = (t_f - t_0) / MIN_REINTEGRATION_STEPS`` (1.15 s here) is the coarsest grid allowed."""
    dt = (SC.tf - SC.t0) / result.MIN_REINTEGRATION_STEPS
    guid = result.Guidance(TK, np.linspace(0.0, -0.6, 6), np.zeros(6))
    rei = result.reintegrate(SC, guid, method="rk4", dt=dt)
    assert len(rei.flight.t) == result.MIN_REINTEGRATION_STEPS + 1


def test_rk4_step_accepts_a_negative_or_zero_step():
    x = np.array([1.0, 2.0])
    np.testing.assert_array_equal(result.rk4_step(lambda t, y: -y, 0.0, x, 0.0), x)
    back = result.rk4_step(lambda t, y: -y, 0.1, result.rk4_step(lambda t, y: -y, 0.0, x, 0.1), -0.1)
    np.testing.assert_allclose(back, x, rtol=1e-7)      # RK4: O(h^5) per step


def test_valid_options_edges():
    """The edges of the options' ranges that stay valid (and are used)."""
    vmc.VMCOptions(n_modes=0)                                # the cubic prey, never corrected
    vmc.VMCOptions(v_bounds=[0.5, 2.0], n_modes=np.int64(3), expand=np.bool_(False))
    reference.ReferenceOptions(yaw="zero")                    # zero yaw with the default weight 0
    reference.ReferenceOptions(yaw="zero", yaw_regularization=0.0, n_intervals=np.int64(40), command_knots=5)
    svmc.CorrectionOptions(move_fraction=1.0, regularization=0.0, max_iter=0, solver="clarabel")
    svmc.CorrectionOptions(solver="osqp")                    # cvxpy takes any case
    sqp.SQPOptions(feas_tol=0.0, maxiter=np.int64(1))
    psm.PSMOptions(inversion="asin", asin_clip=0.999)
    dip.DIPOptions(step=200.0)                               # one RK4 step per node interval
