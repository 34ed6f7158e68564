"""Bad inputs to lvlib.flight.shaping and its harness (experiments.shaped_flight): each error names the argument."""
from __future__ import annotations

import control
import numpy as np
import pytest
from badinput import Bad, run

from lvlib.experiments import shaped_flight as sf
from lvlib.flight import shaping
from lvlib.models.rigid6 import body_frame6
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.result import Guidance

T = "lvlib.flight.shaping."
E = "lvlib.experiments.shaped_flight."
M = control.tf([4.0], [1.0, 3.6, 4.0])
SC = default_scenario(4)
LIN = Guidance(np.linspace(SC.t0, SC.tf, 5), np.zeros(5), np.zeros(5))

CASES = [
    Bad(T + "reference_model_parameters", lambda: shaping.reference_model_parameters(control.ss(M)), r"\bM\b",
        TypeError),
    Bad(T + "reference_model_parameters", lambda: shaping.reference_model_parameters(control.tf([1.0], [1.0, 1.0])),
        r"\bM\b", label="first order"),
    Bad(T + "settling_time", lambda: shaping.settling_time(M, band=1.5), "band"),
    Bad(T + "settling_time", lambda: shaping.settling_time("M"), r"\bM\b", TypeError, label="M"),
    Bad(T + "settling_time", lambda: shaping.settling_time(M, horizon=0.5), "settled", label="horizon short"),
    Bad(T + "inverse_reference_model", lambda: shaping.inverse_reference_model(np.zeros(3), np.zeros(3), np.zeros(3),
                                                                               0.0, 0.9), r"\bw\b"),
    Bad(T + "inverse_reference_model", lambda: shaping.inverse_reference_model(np.zeros(3), np.zeros(2), np.zeros(3),
                                                                               2.0, 0.9), "same shape", label="shape"),
    Bad(T + "shaped_plan", lambda: shaping.shaped_plan(SC, LIN, 0.005, M), "SmoothGuidance", TypeError),
    Bad("lvlib.models.rigid6.body_frame6", lambda: body_frame6(0.0, 0.0, 0.0, "numpy"), "xp", TypeError),
    Bad(E + "published_guidance", lambda: sf.published_guidance(5), "case"),
    Bad(E + "plan", lambda: sf.plan(0), "case"),
    Bad(E + "plan", lambda: sf.plan(4, "yardstick"), "guidance", label="guidance"),
    Bad(E + "plan", lambda: sf.plan(4, "flown", "advance"), "path", label="path"),
    Bad(E + "plan", lambda: sf.plan(4, "published", "shaped"), "shaped", label="shaped needs flown"),
    Bad(E + "controller_for", lambda: sf.controller_for("hinf3"), "controller"),
    Bad(E + "simulator", lambda: sf.simulator(4, "pid"), "controller"),
]

NO_INPUT = {E + n: "takes no arguments" for n in ("criteria", "settle_window")}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
