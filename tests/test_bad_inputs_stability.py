"""Bad inputs to lvlib.scheduling.stability and lvlib.scheduling.coordinates (see ``tests/badinput.py``).

Each case names the argument the error message must mention.  The flight is a short zero-incidence
gravity turn evaluated at a few samples (no trajectory solve).
"""
from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest
from badinput import Bad, run

import lvlib.scheduling as ls
from lvlib.control.lqg import design_lqi
from lvlib.control.plant import PlantParams
from lvlib.models.dynamics import evaluate3
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import gravity_turn

SC = default_scenario(4)
_tk = np.linspace(SC.t0, SC.tf, 12)
PLANT = ls.scheduled_plant(SC, evaluate3(SC, _tk, *gravity_turn(SC, _tk, np.deg2rad(2.0))))
K = design_lqi(PlantParams()).controller
SCHED = ls.polytopic_controller([K, K], [20.0, 60.0])
STEPS = ls.closed_loop_steps(PLANT, SCHED, 0.01, t_start=50.0, t_end=50.5, scaling="none")
K3 = control.ss(-np.eye(3), np.ones((3, 2)), np.ones((1, 3)), np.zeros((1, 2)))
W = np.logspace(-1, 2, 20)

S = "lvlib.scheduling."
CASES = [
    Bad(S + "stability.closed_loop_steps", lambda: ls.closed_loop_steps("plant", SCHED, 0.01), "plant", TypeError),
    Bad(S + "stability.closed_loop_steps", lambda: ls.closed_loop_steps(PLANT, K, 0.01), "controller", TypeError),
    Bad(S + "stability.closed_loop_steps", lambda: ls.closed_loop_steps(PLANT, SCHED, -0.01), "dt"),
    Bad(S + "stability.closed_loop_steps", lambda: ls.closed_loop_steps(PLANT, SCHED, 0.01, scaling="qr"), "scaling",
        label="scaling"),
    Bad(S + "stability.closed_loop_steps", lambda: ls.closed_loop_steps(PLANT, SCHED, 0.01, t_start=60.0, t_end=50.0),
        "t_start", label="span"),
    Bad(S + "stability.ClosedLoopSteps", lambda: replace(STEPS, Phi=STEPS.Phi[:1]), "Phi"),
    Bad(S + "stability.ClosedLoopSteps", lambda: replace(STEPS, dt=0.0), "dt", label="dt"),
    Bad(S + "stability.common_lyapunov", lambda: ls.common_lyapunov("steps"), "steps", TypeError),
    Bad(S + "stability.common_lyapunov", lambda: ls.common_lyapunov(STEPS, cond_max=0.5), "cond_max"),
    Bad(S + "stability.common_lyapunov", lambda: ls.common_lyapunov(STEPS, solver="MOSEK"), "solver", label="solver"),
    Bad(S + "stability.lyapunov_decrease", lambda: ls.lyapunov_decrease(STEPS, np.eye(2)), "P"),
    Bad(S + "stability.lyapunov_decrease", lambda: ls.lyapunov_decrease(STEPS, -np.eye(STEPS.order)), "P",
        label="indefinite"),
    Bad(S + "stability.transition_growth", lambda: ls.transition_growth(STEPS, start_every=0), "start_every"),
    Bad(S + "stability.transition_growth", lambda: ls.transition_growth([1.0]), "steps", TypeError, label="type"),
    Bad(S + "coordinates.similarity", lambda: ls.similarity(K, K3, W), "Ka and Kb"),
    Bad(S + "coordinates.similarity", lambda: ls.similarity("K", K, W), "Ka", TypeError, label="type"),
    Bad(S + "coordinates.similarity", lambda: ls.similarity(K, K, [-1.0]), "omega", label="omega"),
    Bad(S + "coordinates.shared_coordinates", lambda: ls.shared_coordinates([K], W), "controllers"),
    Bad(S + "coordinates.shared_coordinates", lambda: ls.shared_coordinates([K, K], W, ratio=0.0), "ratio",
        label="ratio"),
]

NO_INPUT = {
    S + "stability.LyapunovResult": "result record built by the library, not user input",
    S + "stability.TransitionGrowth": "result record built by the library, not user input",
    S + "coordinates.Similarity": "result record built by the library, not user input",
}


@pytest.mark.parametrize("case", CASES, ids=[f"{c.target.rsplit('.', 1)[-1]}-{c.label or c.match}" for c in CASES])
def test_bad_input(case):
    run(case)
