"""Bad inputs to every public callable of lvlib.flight and lvlib.experiments.flight_study (see ``tests/badinput.py``).

Each case names the argument the error message must mention.  No case compiles a step: the checks run
before the simulator is built.  The bad inputs of a built simulator (``fly``, ``fly_batch``: a
missing or non-finite guidance, an out-of-range flight time, a controller of the wrong size) are in
``tests/test_flight.py``, on the book's simulator.
"""
from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest
from badinput import Bad, run

import lvlib
import lvlib.flight as lf
from lvlib.experiments import flight_study as fs
from lvlib.experiments import tracking as tr
from lvlib.experiments.vmc_study import flyable_guidance
from lvlib.models.rigid6 import Perturbation6, Rigid6Model
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.result import Guidance

SC = default_scenario(4)
G = flyable_guidance(4)
PLAN = lf.command_plan(SC, G, 0.01, t_end=12.0)
K1 = control.ss([[-1.0]], [[1.0, -1.0]], [[1.0]], [[0.0, 0.0]])
K_SISO = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
FC = lf.flight_controller(K1, 0.01, 12.0)
MODEL = Rigid6Model(SC)
NOM = lf.FlightParams.nominal(SC)
MON = {m: 0.0 for m in lf.MONITORS}
P0 = NOM.vector()


def _bad_guidance():
    g = Guidance(G.t_nodes.copy(), G.theta.copy(), G.psi.copy(), kind=G.kind)
    g.theta[3] = np.nan                                   # a Guidance's arrays can be changed in place
    return g


def _with(i, v):
    p = P0.copy()
    p[i] = v
    return p


F = "lvlib.flight."
TR = "lvlib.trajectory.result."
CASES = [
    # one call to a simulator
    Bad(F + "assembly.flight_simulator", lambda: lf.flight_simulator("case 4", G, K1), "scenario", TypeError),
    Bad(F + "assembly.flight_simulator", lambda: lf.flight_simulator(SC, "guidance", K1), "guidance", TypeError,
        label="guidance"),
    Bad(F + "assembly.flight_simulator", lambda: lf.flight_simulator(SC, G, K_SISO), "controller",
        label="controller"),
    Bad(F + "assembly.flight_simulator", lambda: lf.flight_simulator(SC, G, K1, dt=0.0), "dt", label="dt"),
    # specification
    Bad(F + "params.Actuator", lambda: lf.Actuator(rate_max=0.0), "rate_max"),
    Bad(F + "params.Actuator", lambda: lf.Actuator(omega="fast"), "omega", TypeError, label="type"),
    Bad(F + "params.Sensor", lambda: lf.Sensor(bias_pitch=np.inf), "bias_pitch"),
    Bad(F + "params.Sensor", lambda: lf.Sensor(station=-5.0), r"Sensor: station must be in \[0, inf\]",
        label="aft of the nozzle"),
    Bad(F + "params.Criteria", lambda: lf.Criteria(actuator_use_max=1.5), "actuator_use_max"),
    Bad(F + "params.Criteria", lambda: lf.Criteria(divergence=0.01), "divergence", label="divergence"),
    Bad(F + "params.FlightParams", lambda: lf.FlightParams(Perturbation6()), "wind"),
    Bad(F + "params.FlightParams", lambda: lf.FlightParams("p"), "perturbation", TypeError, label="type"),
    Bad(F + "params.FlightParams", lambda: lf.FlightParams.from_vector(np.ones(3)), "shape", label="from_vector"),
    Bad(F + "params.check_param_matrix", lambda: lf.check_param_matrix(np.ones((2, 5))), "shape"),
    Bad(F + "params.check_param_matrix", lambda: lf.check_param_matrix(_with(lf.PARAM_NAMES.index("cd_scale"), np.nan)),
        "cd_scale", label="nan"),
    Bad(F + "params.check_param_matrix", lambda: lf.check_param_matrix(_with(lf.PARAM_NAMES.index("rate_max"), 0.0)),
        "rate_max", label="positive"),
    Bad(F + "params.check_param_matrix", lambda: lf.check_param_matrix(np.empty((0, lf.N_PARAMS))), "at least one",
        label="empty"),
    Bad(F + "params.check_param_matrix", lambda: lf.check_param_matrix("x"), "params", TypeError, label="type"),
    # command
    # lvlib.flight.check_guidance is lvlib.trajectory.check_guidance (one rule with the 3-DOF re-integration)
    Bad(TR + "check_guidance", lambda: lf.check_guidance(None, 10.0, 125.0), "missing", TypeError),
    Bad(TR + "check_guidance", lambda: lf.check_guidance(_bad_guidance(), 10.0, 125.0), "theta", label="nan"),
    Bad(TR + "check_guidance", lambda: lf.check_guidance(G, 10.0, 130.0), "cover", label="span"),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, None, 0.005), "guidance", TypeError),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, _bad_guidance(), 0.005), "theta", label="nan"),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, G, 0.005, t_end=200.0), "t_end", label="t_end"),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, G, 0.005, t_end=5.0), "t_end", label="t_end_early"),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, G, 0.005, t_end=100.0021), "whole number",
        label="t_end_grid"),
    Bad(F + "plan.command_plan", lambda: lf.command_plan(SC, G, -1.0), "dt", label="dt"),
    Bad(F + "plan.planned_flight", lambda: lf.planned_flight(SC, "guidance"), "guidance", TypeError),
    Bad(F + "plan.body_axis_attitude", lambda: lf.body_axis_attitude(np.zeros((2, 3)), np.zeros((2, 3)),
                                                                     np.zeros((3, 3))), "shape"),
    Bad(F + "plan.body_axis_attitude", lambda: lf.body_axis_attitude(np.zeros((2, 3)), np.zeros((2, 3)),
                                                                     np.zeros((2, 3)), 0.0), "blend_speed",
        label="blend"),
    Bad(F + "plan.CommandPlan", lambda: replace(PLAN, theta_cmd=PLAN.theta_cmd[:-1]), "theta_cmd"),
    # controller
    Bad(F + "controller.flight_controller", lambda: lf.flight_controller(K_SISO, 0.01, 12.0), "wrong size"),
    Bad(F + "controller.flight_controller", lambda: lf.flight_controller(control.ss([[0.5]], [[1.0, 1.0]], [[1.0]],
                                                                                    [[0.0, 0.0]], 0.01), 0.01, 12.0),
        "continuous", TypeError, label="discrete"),
    Bad(F + "controller.flight_controller", lambda: lf.flight_controller("K", 0.01, 12.0), "K", TypeError,
        label="type"),
    Bad(F + "controller.flight_controller", lambda: lf.flight_controller(K1, 0.01, -1.0), "t_end", label="t_end"),
    Bad(F + "controller.flight_controller", lambda: lf.flight_controller(FC.schedule, 0.02, 12.0), "sampled",
        label="dt"),
    Bad(F + "controller.FlightController", lambda: lf.FlightController("K", "schedule"), "schedule", TypeError),
    # simulation
    Bad(F + "simulator.FlightOptions", lambda: lf.FlightOptions(substeps=0), "substeps"),
    Bad(F + "simulator.FlightOptions", lambda: lf.FlightOptions(rigid_steps=0), "rigid_steps", label="rigid"),
    Bad(F + "simulator.FlightOptions", lambda: lf.FlightOptions(substeps=3), "multiple of 2 \\* rigid_steps",
        label="grid"),
    Bad(F + "simulator.FlightOptions", lambda: lf.FlightOptions(backend="gpu"), "backend", label="backend"),
    Bad(F + "simulator.FlightOptions", lambda: lf.FlightOptions(chunk=2.5), "chunk", TypeError, label="chunk"),
    Bad(F + "simulator.StateLayout", lambda: lf.StateLayout(24, 0), "n_c"),
    Bad(F + "simulator.cache_dir", lambda: lf.cache_dir(3), "base", TypeError),
    Bad(F + "simulator.FlightSimulator", lambda: lf.FlightSimulator(MODEL, PLAN, K1), "controller", TypeError),
    Bad(F + "simulator.FlightSimulator", lambda: lf.FlightSimulator(MODEL, "plan", FC), "plan", TypeError,
        label="plan"),
    Bad(F + "simulator.FlightSimulator", lambda: lf.FlightSimulator(Rigid6Model(SC, modes=None), PLAN, FC),
        "three bending modes", label="modes"),
    Bad(F + "simulator.FlightSimulator", lambda: lf.FlightSimulator(MODEL, PLAN, lf.flight_controller(K1, 0.02, 12.0)),
        "sampled", label="dt"),
    Bad(F + "simulator.FlightSimulator", lambda: lf.FlightSimulator(MODEL, PLAN, lf.flight_controller(K1, 0.01, 5.0)),
        "steps", label="span"),
    # results
    Bad(F + "result.verdict", lambda: lf.verdict({"qalpha": 1.0}, 0.1, 0.3), "missing"),
    Bad(F + "result.verdict", lambda: lf.verdict({**MON, "fail_code": np.nan}, 0.1, 0.3), "fail_code must be one of",
        label="fail_code nan"),
    Bad(F + "result.verdict", lambda: lf.verdict({**MON, "fail_code": 7}, 0.1, 0.3), "fail_code must be one of",
        label="fail_code unknown"),
    Bad(F + "result.verdict", lambda: lf.verdict(MON, 0.0, 0.3), "delta_max", label="limit"),
    Bad(F + "result.verdict", lambda: lf.verdict(MON, 0.1, 0.3, criteria="strict"), "criteria", TypeError,
        label="criteria"),
    Bad(F + "result.Verdict", lambda: lf.Verdict("yes", {}, ""), "passed", TypeError),
    Bad(F + "result.Flight6", lambda: lf.Flight6("K", np.zeros(3), np.zeros((2, 40)), {}, MON, None, P0,
                                                 np.zeros(3), np.zeros(3), 0.0, "c", 2), "one row per sample"),
    Bad(F + "result.BatchFlights", lambda: lf.BatchFlights("K", P0[None, :], np.zeros((1, 3)), np.zeros((1, 40)),
                                                           np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1, bool), (),
                                                           None, None, 0.0, "c"), "monitors"),
    # terminal miss
    Bad(F + "miss.miss_decomposition", lambda: lf.miss_decomposition(SC, PLAN, "flight"), "flight", TypeError),
    Bad(F + "miss.miss_decomposition", lambda: lf.miss_decomposition(SC, "plan", None), "plan", TypeError,
        label="plan"),
    Bad(F + "miss.MissDecomposition", lambda: lf.MissDecomposition(np.zeros(2), np.zeros(3), {}, {}, 0.05),
        "r_target"),
    # the ramped hand-over (this book's variant of the command)
    Bad(F + "handover.ramped_handover", lambda: lf.ramped_handover("plan"), "plan", TypeError),
    Bad(F + "handover.ramped_handover", lambda: lf.ramped_handover(PLAN, rate=0.0), "rate", label="rate"),
    Bad(F + "handover.ramped_handover", lambda: lf.ramped_handover(PLAN, rate=1e-6), "rate", label="never joins"),
    Bad(F + "handover.handover_join_times", lambda: lf.handover_join_times(PLAN, rate=np.nan), "rate"),
]

#: the book's harness (lvlib.experiments.flight_study): kept apart from CASES while the module is not
#: listed in lvlib.experiments.__all__ (the meta-test requires CASES to name public callables only)
HARNESS_CASES = [
    Bad("lvlib.experiments.flight_study.case4_controller", lambda: fs.case4_controller("pid"), "controller"),
    Bad("lvlib.experiments.flight_study.case4_simulator", lambda: fs.case4_simulator("pid"), "controller"),
    Bad("lvlib.experiments.flight_study.case4_plan", lambda: fs.case4_plan(-1.0), "dt"),
    Bad("lvlib.experiments.flight_study.case_plan", lambda: fs.case_plan(5), "case"),
    Bad("lvlib.experiments.flight_study.case_simulator", lambda: fs.case_simulator(0), "case"),
    Bad("lvlib.experiments.flight_study.case_simulator", lambda: fs.case_simulator(2, "pid"), "controller",
        label="controller"),
    Bad("lvlib.experiments.flight_study.history", lambda: fs.history(None, step=0), "step"),
    Bad("lvlib.experiments.flight_study.ramped_simulator", lambda: fs.ramped_simulator("pid"), "controller"),
    # the facade's verb for the book's nominal flight
    Bad("lvlib.nominal_flight", lambda: lvlib.nominal_flight(5), "case"),
    Bad("lvlib.nominal_flight", lambda: lvlib.nominal_flight(4, "pid"), "controller", label="controller"),
    # the book's tracking analysis
    Bad("lvlib.experiments.tracking.reference_tracking", lambda: tr.reference_tracking(K1, None, 15.0), "M"),
    Bad("lvlib.experiments.tracking.reference_tracking",
        lambda: tr.reference_tracking(control.tf([4.0], [1.0, 3.6, 4.0]), "f", 15.0), "flight", TypeError,
        label="flight"),
    Bad("lvlib.experiments.tracking.TrackingBreakdown", lambda: tr.TrackingBreakdown(np.zeros(3), np.zeros((2, 3)),
                                                                      np.zeros((2, 3)), np.zeros((1, 3)), 0.0), "m"),
]


@pytest.mark.parametrize("case", CASES + HARNESS_CASES, ids=[c.id for c in CASES + HARNESS_CASES])
def test_bad_input(case):
    run(case)


#: callables of the harness without an input that could be bad (for the meta-test's NO_INPUT)
NO_INPUT = {f"lvlib.experiments.flight_study.{n}": "takes no arguments"
            for n in ("case4_guidance", "case4_model", "flight_rate", "reference_model")}


def test_every_flight_callable_has_a_case():
    import inspect

    covered = {c.target for c in CASES + HARNESS_CASES}
    names = {f"{o.__module__}.{o.__qualname__}" for o in (getattr(lf, n) for n in lf.__all__) if callable(o)
             and not inspect.isclass(o) or inspect.isclass(o) and o.__module__.startswith("lvlib")}
    names |= {f"{o.__module__}.{o.__qualname__}" for m in (fs, tr) for o in (getattr(m, n) for n in m.__all__)
              if callable(o)}
    assert not names - covered - set(NO_INPUT), sorted(names - covered - set(NO_INPUT))


def test_verdict_counts_an_unmeasured_monitor_as_not_met():
    """A NaN monitor (not measured, e.g. a flight that ended before the settled window) fails its check."""
    v = lf.verdict({**MON, "error_settled": np.nan}, 0.1, 0.3)
    assert v.checks["attitude"][2] is False and not v.passed
    assert all(ok for k, (_, _, ok) in v.checks.items() if k != "attitude")
    assert lf.verdict(MON, 0.1, 0.3).passed
