"""Bad inputs to every public callable of lvlib.campaign (see ``tests/badinput.py``).

Every error of :func:`lvlib.campaign.run_campaign` is raised before a cluster is started or a task
sent (the cases run in milliseconds).
"""
from __future__ import annotations

import threading

import numpy as np
import pytest
from badinput import Bad, run

import lvlib.campaign as lc
from lvlib.flight import N_PARAMS
from lvlib.models.scenario import default_scenario

SC = default_scenario(4)
SPEC = lc.default_spec(SC)
FN = lc.SurrogateBatch(n_steps=10)
NOM = SPEC.nominal
BAD_NOM = tuple(np.nan if j == 2 else v for j, v in enumerate(NOM))
U = lc.Dispersion("cd_scale", "uniform", 0.9, 1.1)
WIDE = lc.DispersionSpec(NOM, (lc.Dispersion("cd_scale", "uniform", -1.0, 1.0),))
LOCK = threading.Lock()                                          # not picklable


def rc(fn=FN, n=10, spec=SPEC, **kw):
    args = dict(seed=1, out_dir="/nonexistent/never-created", progress=False)
    args.update(kw)
    return lc.run_campaign(fn, n, spec, **args)


C = "lvlib.campaign."
CASES = [
    Bad(C + "runner.run_campaign", lambda: rc(progress="no"), "progress must be True or False", TypeError,
        label="progress str"),
    Bad(C + "runner.run_campaign", lambda: rc(connect_timeout=0.0), "connect_timeout must be in", label="timeout 0"),
    # dispersions
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd_scale", "lognormal", 1.0, 0.1), "law"),
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd", "uniform", 0.9, 1.1), "name", label="name"),
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd_scale", "uniform", 1.1, 0.9), "a <= b",
        label="bounds"),
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd_scale", "normal", 1.0, 0.0), "standard deviation",
        label="sigma"),
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd_scale", "uniform", np.nan, 1.0), "a",
        label="nan"),
    Bad(C + "dispersions.Dispersion", lambda: lc.Dispersion("cd_scale", "uniform", "0.9", 1.0), "a", TypeError,
        label="type"),
    Bad(C + "dispersions.DispersionSpec", lambda: lc.DispersionSpec(BAD_NOM, (U,)), "nominal.*cp_shift"),
    Bad(C + "dispersions.DispersionSpec", lambda: lc.DispersionSpec(NOM[:5], (U,)), "nominal", label="shape"),
    Bad(C + "dispersions.DispersionSpec", lambda: lc.DispersionSpec(NOM, (U, U)), "more than once", label="twice"),
    Bad(C + "dispersions.DispersionSpec", lambda: lc.DispersionSpec(NOM, U), "dispersions", TypeError,
        label="type"),
    Bad(C + "dispersions.DispersionSpec",
        lambda: lc.DispersionSpec(NOM, (lc.Dispersion("wind_speed", "uniform", 0.0, 1.0),)),
        "together", label="polar"),
    Bad(C + "dispersions.default_spec", lambda: lc.default_spec("case 4"), "sc", TypeError),
    Bad(C + "dispersions.default_spec", lambda: lc.default_spec(SC, ranges=(0.1,)), "ranges", TypeError,
        label="ranges"),
    Bad(C + "dispersions.sample", lambda: lc.sample(SPEC, [0, -1], 1), "indices"),
    Bad(C + "dispersions.sample", lambda: lc.sample(SPEC, [0.5], 1), "indices", TypeError, label="float"),
    Bad(C + "dispersions.sample", lambda: lc.sample(SPEC, [0], None), "seed", TypeError, label="seed"),
    Bad(C + "dispersions.sample", lambda: lc.sample("spec", [0], 1), "spec", TypeError, label="spec"),
    Bad(C + "dispersions.sample", lambda: lc.sample(WIDE, np.arange(20), 1), "cd_scale.*> 0", label="range"),
    Bad(C + "dispersions.check_indices", lambda: lc.check_indices([[1, 2]]), "indices"),
    # the task
    Bad(C + "batch.check_batch_output", lambda: lc.check_batch_output([1.0], 1), "mapping", TypeError),
    Bad(C + "batch.check_batch_output", lambda: lc.check_batch_output({"qalpha": [1.0]}, 1), "missing",
        label="missing"),
    Bad(C + "batch.check_batch_output",
        lambda: lc.check_batch_output({c: np.zeros(2) for c in lc.COLUMNS}, 3), "qalpha.*3 flights",
        label="length"),
    Bad(C + "batch.FlightBatch", lambda: lc.FlightBatch(FN), "simulator", TypeError),
    Bad(C + "batch.SurrogateBatch", lambda: lc.SurrogateBatch(n_steps=0), "n_steps"),
    Bad(C + "batch.SurrogateBatch", lambda: lc.SurrogateBatch(unstable_gain=-1.0), "unstable_gain",
        label="gain"),
    Bad(C + "batch.SurrogateBatch", lambda: lc.SurrogateBatch()(np.zeros((2, N_PARAMS))), "P.*> 0",
        label="call"),
    # the campaign
    Bad(C + "runner.batch_bounds", lambda: lc.batch_bounds(10, 0), "batch_size"),
    Bad(C + "runner.batch_bounds", lambda: lc.batch_bounds(10.0, 2), "n_flights", TypeError, label="type"),
    Bad(C + "runner.run_campaign", lambda: rc(n=0), "n_flights", label="N=0"),
    Bad(C + "runner.run_campaign", lambda: rc(n=-5), "n_flights", label="N<0"),
    Bad(C + "runner.run_campaign", lambda: rc(fn=None), "fly_batch.*missing", TypeError, label="missing"),
    Bad(C + "runner.run_campaign", lambda: rc(fn="sim"), "fly_batch", TypeError, label="callable"),
    Bad(C + "runner.run_campaign", lambda: rc(fn=lambda P, _l=LOCK: FN(P)), "pickled", TypeError,
        label="pickle"),
    Bad(C + "runner.run_campaign", lambda: rc(spec="table 4.1"), "spec", TypeError, label="spec"),
    Bad(C + "runner.run_campaign", lambda: rc(spec=WIDE, n=20), "cd_scale", label="drawn row"),
    Bad(C + "runner.run_campaign", lambda: rc(seed=None), "seed", TypeError, label="seed"),
    Bad(C + "runner.run_campaign", lambda: rc(batch_size=0), "batch_size", label="batch"),
    Bad(C + "runner.run_campaign", lambda: rc(n_workers=0), "n_workers", label="workers"),
    Bad(C + "runner.run_campaign", lambda: rc(address=8786), "address", TypeError, label="address"),
    Bad(C + "runner.run_campaign", lambda: rc(out_dir=None), "out_dir", TypeError, label="out_dir"),
    Bad(C + "runner.run_campaign", lambda: rc(max_batches=0), "max_batches", label="max_batches"),
    Bad(C + "runner.load_campaign", lambda: lc.load_campaign("/nonexistent/x", SPEC), "out_dir"),
    Bad(C + "runner.load_campaign", lambda: lc.load_campaign("/tmp", "spec"), "spec", TypeError, label="spec"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case):
    run(case)
