"""Bad inputs to every public callable of lvlib.scheduling (see ``tests/badinput.py``).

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
from lvlib.control.margins import loop_gain, loop_margins
from lvlib.control.plant import PlantParams, pitch_plant
from lvlib.control.weights import primary_weight_set
from lvlib.models.dynamics import evaluate3
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import gravity_turn

SC = default_scenario(4)
_tk = np.linspace(SC.t0, SC.tf, 12)
FLIGHT = evaluate3(SC, _tk, *gravity_turn(SC, _tk, np.deg2rad(2.0)))
PLANT = ls.scheduled_plant(SC, FLIGHT)
P = PlantParams()
K = design_lqi(P).controller                                  # 1x2, inputs [r, y]
K3 = control.ss([[-1.0]], [[1.0, 1.0, 1.0]], [[1.0]], [[0.0, 0.0, 0.0]])
SCHED = ls.polytopic_controller([K, K], [20.0, 60.0])
LM = loop_margins(loop_gain(pitch_plant(P), K))
FM = ls.frozen_margins(PLANT, K, [30.0])
DS = ls.discretize_schedule(SCHED, 0.01, 20.0, 21.0)
KD = control.ss(*ls.tustin(*(np.asarray(M) for M in (K.A, K.B, K.C, K.D)), 0.01), 0.01)
A2 = -np.eye(2)

S = "lvlib.scheduling."
CASES = [
    # plant
    Bad(S + "plant.ascent_flight", lambda: ls.ascent_flight(SC, "result"), "result", TypeError),
    Bad(S + "plant.scheduled_plant", lambda: ls.scheduled_plant(SC, "flight"), "flight", TypeError),
    Bad(S + "plant.scheduled_plant", lambda: ls.scheduled_plant(SC, FLIGHT, actuator=(30.0, -1.0)), "actuator",
        label="actuator"),
    Bad(S + "plant.ScheduledPlant", lambda: replace(PLANT, mu_c=PLANT.mu_c[:3]), "mu_c"),
    Bad(S + "plant.check_times", lambda: ls.check_times([0.0, 200.0], 0.0, 125.0), "t"),
    Bad(S + "plant.check_times", lambda: ls.check_times("x", 0.0, 1.0), "t", TypeError, label="type"),
    # vertices
    Bad(S + "vertices.VertexDesign", lambda: ls.VertexDesign(0.0, "params", K, LM, False), "params", TypeError),
    Bad(S + "vertices.design_vertices", lambda: ls.design_vertices(PLANT, "design"), "design", TypeError),
    Bad(S + "vertices.design_vertices", lambda: ls.design_vertices(PLANT, lambda p: K, times=(60.0, 30.0)),
        "times", label="order"),
    Bad(S + "vertices.design_vertices", lambda: ls.design_vertices(PLANT, lambda p: K, times=(30.0,),
                                                                 mu_alpha_floor=0.0), "mu_alpha_floor",
        label="floor"),
    Bad(S + "vertices.hinf_vertices", lambda: ls.hinf_vertices(PLANT, "weights"), "weights", TypeError),
    Bad(S + "vertices.hinf_vertices", lambda: ls.hinf_vertices(PLANT, primary_weight_set(1), times=(500.0,)),
        "times", label="range"),
    Bad(S + "vertices.lqi_vertices", lambda: ls.lqi_vertices(PLANT, weights=3), "weights", TypeError),
    Bad(S + "vertices.check_plant", lambda: ls.check_plant(P), "plant", TypeError),
    # polytopic
    Bad(S + "polytopic.PolytopicController", lambda: ls.PolytopicController(np.array([0.0]), np.zeros((1, 2, 2)),
                                                                            np.zeros((1, 2, 1)), np.zeros((1, 1, 2)),
                                                                            np.zeros((1, 1, 2))), "B"),
    Bad(S + "polytopic.polytopic_controller", lambda: ls.polytopic_controller([K, K3], [0.0, 1.0]), "controllers"),
    Bad(S + "polytopic.polytopic_controller", lambda: ls.polytopic_controller([K], [0.0, 1.0]), "same non-zero length",
        label="length"),
    Bad(S + "polytopic.balanced_realization", lambda: ls.balanced_realization(control.ss([[1.0]], [[1.0]], [[1.0]],
                                                                                           [[0.0]])), "stable"),
    Bad(S + "polytopic.controller_distance", lambda: ls.controller_distance(K, K3, np.logspace(-1, 1, 5)), "Kb"),
    Bad(S + "polytopic.controller_distance", lambda: ls.controller_distance(K, K, [0.0, 1.0]), "omega",
        label="omega"),
    Bad(S + "polytopic.realization_distance", lambda: ls.realization_distance(K, K3), "same order"),
    # analysis
    Bad(S + "analysis.check_controller", lambda: ls.check_controller(K3), "controller"),
    Bad(S + "analysis.check_controller", lambda: ls.check_controller("K"), "controller", TypeError, label="type"),
    Bad(S + "analysis.controller_at", lambda: ls.controller_at(3.0, 1.0), "controller", TypeError),
    Bad(S + "analysis.controller_at", lambda: ls.controller_at(SCHED, np.nan), "t must be finite", label="t nan"),
    Bad(S + "polytopic.controller_distance", lambda: ls.controller_distance(K, K, []), "omega: at least one",
        label="no frequency"),
    Bad(S + "analysis.frozen_margins", lambda: ls.frozen_margins(PLANT, K, [-5.0]), "times"),
    Bad(S + "analysis.FrozenMargins", lambda: replace(FM, pm_deg=np.zeros(3)), "pm_deg"),
    Bad(S + "analysis.sampled_stability", lambda: ls.sampled_stability(PLANT, K, [30.0], n=0), "n"),
    Bad(S + "analysis.sampled_stability", lambda: ls.sampled_stability(PLANT, K, [30.0], seed=None), "seed",
        TypeError, label="seed"),
    Bad(S + "analysis.SampledStability", lambda: ls.SampledStability(np.zeros(2), 1, np.zeros(3), np.zeros(2),
                                                                     np.zeros(2)), "n_unstable"),
    Bad(S + "analysis.plant_interpolation_error", lambda: ls.plant_interpolation_error(PLANT, (30.0,), (40.0,)),
        "vertex_times"),
    Bad(S + "analysis.InterpolationError", lambda: ls.InterpolationError(np.zeros(2), np.zeros(2), np.zeros(1),
                                                                         np.zeros(2)), "mu_c_rel"),
    Bad(S + "analysis.simulate_ltv", lambda: ls.simulate_ltv(PLANT, K, 1.0), "reference", TypeError),
    Bad(S + "analysis.simulate_ltv", lambda: ls.simulate_ltv(PLANT, K, np.sin, dt=-1.0), "dt", label="dt"),
    Bad(S + "analysis.LTVResult", lambda: ls.LTVResult(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(1),
                                                       np.zeros(2), np.zeros(2), np.zeros(2), 0.1), "y"),
    Bad(S + "analysis.smoothness", lambda: ls.smoothness(K, [0.0, 1.0], [1.0]), "controller", TypeError),
    Bad(S + "analysis.smoothness", lambda: ls.smoothness(SCHED, [1.0], [1.0]), "times", label="times"),
    Bad(S + "analysis.Smoothness", lambda: ls.Smoothness(np.zeros(2), np.ones(3), np.zeros((3, 3)), 0.0, 0.0, 1.0,
                                                         0.0), "sigma_db"),
    # discrete
    Bad(S + "discrete.check_dt", lambda: ls.check_dt(0.0), "dt"),
    Bad(S + "discrete.check_dt", lambda: ls.check_dt("1"), "dt", TypeError, label="type"),
    Bad(S + "discrete.tustin", lambda: ls.tustin(A2, np.ones((3, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0.01),
        "shapes"),
    Bad(S + "discrete.tustin", lambda: ls.tustin(A2, np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), -0.01), "dt",
        label="dt"),
    Bad(S + "discrete.zoh", lambda: ls.zoh(A2, np.ones((3, 1)), 0.01), "shapes"),
    Bad(S + "discrete.w_plane", lambda: ls.w_plane(K), "discrete-time"),
    Bad(S + "discrete.w_plane", lambda: ls.w_plane(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.1)), "z = -1",
        label="pole"),
    Bad(S + "discrete.discrete_loop", lambda: ls.discrete_loop(pitch_plant(P), K, 0.01, delay=-1), "delay"),
    Bad(S + "discrete.discrete_loop", lambda: ls.discrete_loop(control.ss(A2, np.eye(2), np.eye(2), np.zeros((2, 2))),
                                                               K, 0.01), "G", label="mimo"),
    Bad(S + "discrete.discrete_margins", lambda: ls.discrete_margins(pitch_plant(P), K, float("nan")), "dt"),
    Bad(S + "discrete.discrete_frozen_margins", lambda: ls.discrete_frozen_margins(PLANT, K, [30.0], 0.01, delay=1.5),
        "delay", TypeError),
    Bad(S + "discrete.DiscreteFrozenMargins", lambda: ls.DiscreteFrozenMargins(np.zeros(2), 0.01, 1, np.zeros(1),
                                                                               np.zeros(2), np.zeros(2), np.zeros(2)),
        "stable"),
    Bad(S + "discrete.discrete_sampled_stability", lambda: ls.discrete_sampled_stability(PLANT, K, [30.0], 0.01,
                                                                                         delay=0), "delay"),
    Bad(S + "discrete.DiscreteSchedule", lambda: ls.DiscreteSchedule(0.0, 0.01, np.zeros((2, 3, 3)), 1,
                                                                     "interpolate-then-discretize"), "M"),
    Bad(S + "discrete.discretize_schedule", lambda: ls.discretize_schedule(K, 0.01, 0.0, 1.0), "controller", TypeError),
    Bad(S + "discrete.discretize_schedule", lambda: ls.discretize_schedule(SCHED, 0.01, 0.0, 1.0, order="reverse"),
        "order", label="order"),
    Bad(S + "discrete.discretize_schedule", lambda: ls.discretize_schedule(SCHED, 0.01, 2.0, 1.0), "t_start",
        label="span"),
    # channels
    Bad(S + "channels.gimbal_deflections", lambda: ls.gimbal_deflections([1.0, np.nan], 0.0), "u_pitch"),
    Bad(S + "channels.gimbal_deflections", lambda: ls.gimbal_deflections(np.ones(2), np.ones(3)), "broadcast",
        label="shape"),
    Bad(S + "channels.channel_commands", lambda: ls.channel_commands("a", 0.0), "delta_y", TypeError),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)


def test_step_methods_document_that_they_do_not_check():
    # the inner-loop methods are unchecked by design (documented); a wrong work vector fails in numpy
    with pytest.raises((ValueError, IndexError), match="out of bounds|shape|broadcast"):
        DS.step(0, np.zeros(3), 0.0, 0.0)
    assert KD.dt == 0.01


def test_controller_at_holds_the_nearest_vertex_outside_the_schedule():
    """Documented: a schedule has no end of validity of its own; before the first and after the last vertex
    it holds that vertex's controller (the book's schedule holds its 120 s vertex to burnout at 125 s)."""
    two = ls.polytopic_controller([K, control.ss(K.A, 2.0 * K.B, K.C, 2.0 * K.D)], [20.0, 60.0])
    assert not np.array_equal(two.at(20.0).B, two.at(60.0).B)
    for t, vertex in ((500.0, 60.0), (0.0, 20.0)):
        held, at_vertex = ls.controller_at(two, t), two.at(vertex)
        for a, b in zip((held.A, held.B, held.C, held.D), (at_vertex.A, at_vertex.B, at_vertex.C, at_vertex.D)):
            np.testing.assert_array_equal(a, b)
