"""Bad inputs to the public callables of the book's harnesses in lvlib.experiments (see ``tests/badinput.py``).

The section 4.4 harness (:mod:`lvlib.experiments.scheduling_study`): its inputs are the scheduled plant,
vertex designs, flights and payloads read back from data files.  Cheap objects only: a short
zero-incidence gravity turn stands in for the case-4 flight where the flight's content does not matter.
"""
from __future__ import annotations

import numpy as np
import pytest
from badinput import Bad, run

import lvlib.scheduling as ls
from lvlib.experiments import ensemble as en
from lvlib.experiments import scheduling_study as ss
from lvlib.models.dynamics import evaluate3
from lvlib.models.rigid6 import Rigid6Model
from lvlib.models.scenario import default_scenario
from lvlib.trajectory.guess import gravity_turn

SC = default_scenario(4)
_tk = np.linspace(SC.t0, SC.tf, 12)
FLIGHT = evaluate3(SC, _tk, *gravity_turn(SC, _tk, np.deg2rad(2.0)))
PLANT = ls.scheduled_plant(SC, FLIGHT)
MODEL = Rigid6Model(SC)

S = "lvlib.experiments.scheduling_study."
SCHEDULING_STUDY_CASES = [
    Bad(S + "study_plant", lambda: ss.study_plant("flight"), "flight", TypeError),
    Bad(S + "vertex_designs", lambda: ss.vertex_designs("plant"), "plant", TypeError),
    Bad(S + "vertex_designs", lambda: ss.vertex_designs(PLANT, weights="w"), "weights", TypeError,
        label="weights"),
    Bad(S + "schedule", lambda: ss.schedule([]), "vertices"),
    Bad(S + "schedule", lambda: ss.schedule(["vertex"]), "vertices", TypeError, label="type"),
    Bad(S + "flight_payload", lambda: ss.flight_payload("flight"), "flight", TypeError),
    Bad(S + "flight_payload", lambda: ss.flight_payload(FLIGHT, dt=0.0), "dt"),
    Bad(S + "flight_from_payload", lambda: ss.flight_from_payload({}), "payload"),
    Bad(S + "flight_from_payload", lambda: ss.flight_from_payload([1, 2]), "payload", TypeError, label="type"),
    Bad(S + "controller_payload", lambda: ss.controller_payload("K"), "K", TypeError),
    Bad(S + "controller_from_payload", lambda: ss.controller_from_payload({"A": [[0.0]]}), "payload"),
    Bad(S + "controller_from_payload",
        lambda: ss.controller_from_payload({"A": [[np.nan]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]]}),
        "payload", label="nan"),
    Bad(S + "choose_rate", lambda: ss.choose_rate([]), "margins"),
    Bad(S + "choose_rate", lambda: ss.choose_rate(["m"]), "margins", TypeError, label="type"),
    Bad(S + "linearization_check", lambda: ss.linearization_check("plant", MODEL, FLIGHT, [60.0]), "plant",
        TypeError),
    Bad(S + "linearization_check", lambda: ss.linearization_check(PLANT, MODEL, FLIGHT, [1e4]), "times"),
    Bad(S + "linearization_check", lambda: ss.linearization_check(PLANT, MODEL, FLIGHT, [60.0], rel_step=0.0),
        "rel_step"),
]

E = "lvlib.experiments.ensemble."
#: the ensemble tools the chapters import by module path (lvlib.experiments.ensemble)
ENSEMBLE_CASES = [
    Bad(E + "clopper_pearson", lambda: en.clopper_pearson(5, 3), r"need n >= 1 and 0 <= k <= n, got k=5, n=3"),
    Bad(E + "clopper_pearson", lambda: en.clopper_pearson(1, 3, 1.5), r"confidence must be in \(0, 1\)",
        label="confidence"),
    Bad(E + "landings", lambda: en.landings([]), "the ensemble is empty"),
    Bad(E + "landings", lambda: en.landings([1.0, 2.0], tol=-1), "tol must be positive and finite", label="tol"),
    Bad(E + "landings", lambda: en.landings([1.0, 2.0], seeds=[1]), "1 seeds for 2 values", label="seeds"),
    Bad(E + "perturbed_runs", lambda: en.perturbed_runs(3, [1, 2]), "fn must be callable", TypeError),
    Bad(E + "perturbed_runs", lambda: en.perturbed_runs(lambda: 1, [1], size=-1.0), r"size must be in \(0, 1e-6\]",
        label="size"),
]

NO_INPUT = {
    **{S + n: "takes no arguments" for n in ("scenario", "case4_trajectory", "case4_flight", "design_weights")},
    S + "Linearization": "result record built by the harness, not user input",
}


@pytest.mark.parametrize("case", SCHEDULING_STUDY_CASES + ENSEMBLE_CASES,
                         ids=[c.id for c in SCHEDULING_STUDY_CASES + ENSEMBLE_CASES])
def test_bad_input(case):
    run(case)


def test_landings_nan_is_a_member_that_did_not_converge():
    """Documented behaviour: a non-finite value is a member that did not converge, kept out of the optima."""
    g = en.landings([1.0, np.nan, 1.2, np.inf], tol=0.5)
    assert len(g.optima) == 1 and g.optima[0].members == (0, 2)
    assert np.isnan(g.values[1]) and g.to_dict()["values"][1] is None
    with pytest.raises(ValueError, match="no member converged"):
        en.landings([np.nan, np.nan])
