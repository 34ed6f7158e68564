"""Bad inputs to lvlib.trajectory.smooth and its harness (experiments.smooth_study): each error names the argument.

None of the calls reaches a solver: the checks run before anything is built.
"""
from __future__ import annotations

import numpy as np
import pytest
from badinput import Bad, run

from lvlib.experiments import smooth_study as ss
from lvlib.models.dynamics import evaluate3
from lvlib.models.scenario import default_scenario
from lvlib.trajectory import smooth
from lvlib.trajectory.problem import TrajectoryProblem
from lvlib.trajectory.result import Guidance

T = "lvlib.trajectory.smooth."
E = "lvlib.experiments.smooth_study."
SC = default_scenario(1)
P = TrajectoryProblem(SC)
TK = np.linspace(SC.t0, SC.tf, 6)
LIN = Guidance(TK, np.zeros(6), np.zeros(6))
FL = evaluate3(SC, TK, np.column_stack([np.linspace(200, 57e3, 6), np.zeros(6), np.linspace(0, 35e3, 6)]),
               np.tile([400.0, 0.0, 300.0], (6, 1)), 0.0, 0.0)

CASES = [
    Bad(T + "SmoothOptions", lambda: smooth.SmoothOptions(form="spline"), "form"),
    Bad(T + "SmoothOptions", lambda: smooth.SmoothOptions(n_intervals=3), "n_intervals", label="n_intervals"),
    Bad(T + "SmoothOptions", lambda: smooth.SmoothOptions(tol=0.0), "tol", label="tol"),
    Bad(T + "SmoothOptions", lambda: smooth.SmoothOptions(max_iter=10.5), "max_iter", TypeError, label="max_iter"),
    Bad(T + "SmoothOptions", lambda: smooth.SmoothOptions(reintegrate="yes"), "reintegrate", TypeError,
        label="reintegrate"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance(TK, np.zeros(6), np.zeros(6)), "theta_rate"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance(TK, np.zeros(6), np.zeros(6), "linear", *[np.zeros(6)] * 4),
        "kind", label="kind"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance(TK[::-1], *[np.zeros(6)] * 2, "cubic", *[np.zeros(6)] * 4),
        "t_nodes", label="t_nodes"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance.from_accelerations(TK, 0, 0, 0, 0, np.zeros(5),
                                                                               np.zeros(6)),
        "theta_acc", label="from_accelerations shape"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance.from_accelerations(TK, "0", 0, 0, 0, np.zeros(6),
                                                                               np.zeros(6)),
        "theta0", TypeError, label="from_accelerations theta0"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance.from_record({"t_nodes": TK}), "record", label="record"),
    Bad(T + "SmoothGuidance", lambda: smooth.SmoothGuidance.from_accelerations(TK, 0, 0, 0, 0, np.zeros(6),
                                                                               np.zeros(6)).derivatives(TK, 3),
        "order", label="derivatives order"),
    Bad(T + "SmoothNLP", lambda: smooth.SmoothNLP("vehicle", 9.81, smooth.SmoothOptions()), "vehicle", TypeError),
    Bad(T + "SmoothNLP", lambda: smooth.SmoothNLP(SC.vehicle, 9.81, {"form": "commands"}), "options", TypeError,
        label="options"),
    Bad(T + "SmoothNLP", lambda: smooth.SmoothNLP(SC.vehicle, -1.0, smooth.SmoothOptions()), r"\bg\b", label="g"),
    Bad(T + "smooth_nlp", lambda: smooth.smooth_nlp(P, "attitude"), "options", TypeError),
    Bad(T + "solve_minmax_attitude", lambda: smooth.solve_minmax_attitude(P, None, smooth.SmoothOptions()), "options"),
    Bad(T + "solve_minmax_attitude", lambda: smooth.solve_minmax_attitude(
        P, None, smooth.SmoothOptions(form="attitude"), attitude0=(0.0, 0.0)), "attitude0", label="attitude0"),
    Bad(T + "solve_minmax_attitude", lambda: smooth.solve_minmax_attitude(
        P, None, smooth.SmoothOptions(form="attitude"), acc_max=-1.0), "acc_max", label="acc_max"),
    Bad(T + "solve_minmax_attitude", lambda: smooth.solve_minmax_attitude(
        P, "result", smooth.SmoothOptions(form="attitude")), "warm", label="warm"),
    Bad(T + "solve_lexicographic", lambda: smooth.solve_lexicographic(P, None, 0.0), "epsilon"),
    Bad(T + "solve_lexicographic", lambda: smooth.solve_lexicographic(P, None, 0.01), "base", TypeError,
        label="base"),
    Bad(T + "solve_lexicographic", lambda: smooth.solve_lexicographic(P, None, 0.01, "commands"), "options",
        TypeError, label="options"),
    Bad(T + "command_metrics", lambda: smooth.command_metrics("guidance", 0.03), "guidance", TypeError),
    Bad(T + "command_metrics", lambda: smooth.command_metrics(Guidance(TK, np.zeros(6), np.zeros(6), "pchip"), 0.03),
        "kind", label="kind"),
    Bad(T + "command_metrics", lambda: smooth.command_metrics(LIN, 0.0), "rate_max", label="rate_max"),
    Bad(T + "command_metrics", lambda: smooth.command_metrics(LIN, 0.03, window=1.0, dt=2.0), r"\bdt\b", label="dt"),
    Bad(T + "delta_v_budget", lambda: smooth.delta_v_budget(LIN, 9.81), "flight", TypeError),
    Bad(T + "delta_v_budget", lambda: smooth.delta_v_budget(FL, 0.0), r"\bg\b", label="g"),
    Bad(E + "smooth_record", lambda: ss.smooth_record("guidance"), "guidance", TypeError),
    Bad(E + "smoothed_yardstick_guidance", lambda: ss.smoothed_yardstick_guidance(5), "case"),
    Bad(E + "flown_guidance", lambda: ss.flown_guidance(True), "case"),
]

NO_INPUT = {T + n: "result record built by the library, not user input" for n in ("CommandMetrics", "DeltaVBudget")}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
