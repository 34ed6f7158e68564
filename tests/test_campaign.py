"""Dispersion campaigns: per-flight streams, batch independence, workers, a killed worker, resuming.

The campaign machinery is exercised with the cheap surrogate batch function
(:class:`lvlib.campaign.SurrogateBatch`, same protocol as the 6-DOF loop); the properties tested
(reproducible rows, results independent of batching, worker count and worker deaths, resumable
storage) do not depend on what a batch computes.
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

from lvlib.campaign import (
    COLUMNS,
    Dispersion,
    DispersionSpec,
    SurrogateBatch,
    batch_bounds,
    default_spec,
    load_campaign,
    run_campaign,
    sample,
)
from lvlib.flight import PARAM_NAMES, FlightParams
from lvlib.models.scenario import default_scenario

cloudpickle.register_pickle_by_value(sys.modules[__name__])     # the wrappers below travel to the workers

SC = default_scenario(4)
SPEC = default_spec(SC)
FN = SurrogateBatch(n_steps=100)
SEED = 16


class Logged:
    """A batch function that leaves a marker file per call (first flight's row hash, pid), then sleeps."""

    def __init__(self, fn, log_dir: str, sleep: float = 0.0, fail_at: int | None = None):
        self.fn, self.log_dir, self.sleep, self.fail_at = fn, log_dir, sleep, fail_at
        self.description = fn.description

    def __call__(self, P):
        tag = hashlib.sha256(P.tobytes()).hexdigest()[:12]
        Path(self.log_dir, f"{tag}_{os.getpid()}_{time.monotonic_ns()}").write_text("")
        if self.fail_at is not None and np.array_equal(P[0], sample(SPEC, [self.fail_at], SEED)[0]):
            raise RuntimeError("interrupted")
        time.sleep(self.sleep)
        return self.fn(P)


def serial(n: int, batch_size: int) -> dict:
    """The campaign without dask: the batch function on each batch's rows, in order."""
    P = sample(SPEC, np.arange(n), SEED)
    cols = [FN(P[s:e]) for s, e in batch_bounds(n, batch_size)]
    return {c: np.concatenate([o[c] for o in cols]) for c in COLUMNS}


def same(res, ref: dict) -> bool:
    return all(np.array_equal(res.columns[c], ref[c], equal_nan=True) for c in COLUMNS)


def test_rows_depend_on_seed_and_index_only():
    P = sample(SPEC, np.arange(40), SEED)
    assert np.array_equal(sample(SPEC, [17], SEED)[0], P[17])
    assert np.array_equal(sample(SPEC, [25, 3], SEED), P[[25, 3]])
    assert not np.array_equal(sample(SPEC, [17], SEED + 1)[0], P[17])
    assert len({tuple(r) for r in P}) == 40
    nom = FlightParams.nominal(SC).vector()
    for j, n in enumerate(PARAM_NAMES):           # parameters not dispersed keep the nominal value
        if n in ("delta_max", "rate_max", "bias_pitch", "bias_yaw", "wind_width"):
            assert np.all(P[:, j] == nom[j])


def test_laws_and_wind_direction():
    P = sample(SPEC, np.arange(2000), 3)
    c = {n: P[:, j] for j, n in enumerate(PARAM_NAMES)}
    for i in (1, 2, 3):                                         # Table 4.1
        assert 0.75 <= c[f"omega_scale_{i}"].min() and c[f"omega_scale_{i}"].max() <= 1.25
        assert 0.6 <= c[f"gain_scale_{i}"].min() and c[f"gain_scale_{i}"].max() <= 1.4
        assert 0.7 <= c[f"zeta_scale_{i}"].min() and c[f"zeta_scale_{i}"].max() <= 1.3
    speed = np.hypot(c["wind_peak_y"], c["wind_peak_z"])
    assert speed.max() <= 60.0 + 1e-9 and abs(speed.mean() - 30.0) < 2.0
    ang = np.arctan2(c["wind_peak_y"], c["wind_peak_z"])
    assert np.histogram(ang, bins=4, range=(-np.pi, np.pi))[0].min() > 400      # every direction
    assert abs(np.std(c["thrust_scale"]) - 0.01) < 0.001
    spec = DispersionSpec(SPEC.nominal, (Dispersion("cp_shift", "fixed", 0.25),))
    assert np.all(sample(spec, np.arange(5), 0)[:, PARAM_NAMES.index("cp_shift")] == 0.25)


def test_flight_alone_equals_flight_in_batch():
    P = sample(SPEC, np.arange(30), SEED)
    whole = FN(P)
    for i in (0, 13, 29):
        alone = FN(P[i:i + 1])
        for c in COLUMNS:
            assert np.array_equal(alone[c], whole[c][i:i + 1], equal_nan=True), c


def test_batch_bounds_cover_every_flight_once_in_order():
    """For every N and batch size: ceil(N / b) consecutive half-open ranges, each of b flights but the
    last (1 .. b), covering 0 .. N-1 exactly once; and the serial campaign does not depend on b."""
    for n in (1, 2, 19, 20, 21, 95, 100, 101):
        for b in (1, 3, 19, 20, 21, 200):
            bounds = batch_bounds(n, b)
            assert len(bounds) == -(-n // b), (n, b)
            flights = np.concatenate([np.arange(s, e) for s, e in bounds])
            np.testing.assert_array_equal(flights, np.arange(n))
            sizes = [e - s for s, e in bounds]
            assert all(k == b for k in sizes[:-1]) and 1 <= sizes[-1] <= b, (n, b, sizes)
    ref = serial(41, 41)
    for b in (1, 8, 40):
        assert all(np.array_equal(serial(41, b)[c], ref[c], equal_nan=True) for c in COLUMNS), b
    with pytest.raises(ValueError, match="n_flights"):
        batch_bounds(0, 20)


def test_one_and_two_workers_identical(tmp_path):
    n, b = 90, 10
    r1 = run_campaign(FN, n, SPEC, seed=SEED, batch_size=b, n_workers=1, out_dir=tmp_path / "w1", progress=False)
    r2 = run_campaign(FN, n, SPEC, seed=SEED, batch_size=b, n_workers=2, out_dir=tmp_path / "w2", progress=False)
    ref = serial(n, b)
    assert r1.complete and r2.complete and r1.n_computed == r2.n_computed == 9
    assert np.array_equal(r1.index, np.arange(n)) and np.array_equal(r2.index, np.arange(n))
    assert np.array_equal(r1.params, r2.params) and np.array_equal(r1.params, sample(SPEC, np.arange(n), SEED))
    assert same(r1, ref) and same(r2, ref)
    pids = {v["pid"] for v in json.loads((tmp_path / "w2" / "_manifest.json").read_text())["timing"].values()}
    assert len(pids) == 2                                       # both workers flew
    again = load_campaign(tmp_path / "w2", SPEC)
    assert same(again, ref) and again.n_computed == 0


@pytest.fixture(scope="module")
def cluster():
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        yield c


def test_interrupted_campaign_resumes_without_duplicates(tmp_path, cluster):
    n, b = 70, 10
    log = tmp_path / "log"
    log.mkdir()
    out = tmp_path / "c"
    ref = serial(n, b)
    # 1. stopped after three batches (a campaign in slices)
    part = run_campaign(Logged(FN, str(log)), n, SPEC, seed=SEED, batch_size=b, address=cluster.scheduler_address,
                        out_dir=out, progress=False, max_batches=3)
    assert not part.complete and part.index.size == 30 and same(part, {c: v[:30] for c, v in ref.items()})
    # 2. interrupted by an error in the batch of flight 50: the batches that finished are kept
    with pytest.raises(RuntimeError, match="interrupted"):
        run_campaign(Logged(FN, str(log), fail_at=50), n, SPEC, seed=SEED, batch_size=b,
                     address=cluster.scheduler_address, out_dir=out, progress=False)
    time.sleep(0.5)                                             # tasks of the closed client settle
    kept = load_campaign(out, SPEC)
    assert 30 <= kept.index.size < n and 50 not in kept.index
    # 3. resumed: only the missing batches are flown
    calls_before = len(list(log.iterdir()))
    full = run_campaign(Logged(FN, str(log)), n, SPEC, seed=SEED, batch_size=b, address=cluster.scheduler_address,
                        out_dir=out, progress=False)
    assert full.complete and full.n_computed == (n - kept.index.size) // b
    assert len(list(log.iterdir())) - calls_before == full.n_computed
    assert np.array_equal(full.index, np.arange(n)) and same(full, ref)
    files = sorted(p.name for p in out.glob("batch_*.parquet"))
    assert len(files) == 7 and not list(out.glob("*.tmp*"))
    # a different campaign in the same directory is refused before any task
    with pytest.raises(ValueError, match="another campaign"):
        run_campaign(FN, n, SPEC, seed=SEED + 1, batch_size=b, address=cluster.scheduler_address, out_dir=out,
                     progress=False)


def test_killed_worker_is_recomputed(tmp_path):
    """SIGKILL a worker while it flies a batch: the scheduler reruns the batch; result complete and identical."""
    from distributed import LocalCluster

    n, b = 60, 10
    log = tmp_path / "log"
    log.mkdir()
    killed = []

    def killer():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            marks = sorted(log.iterdir())
            if marks:
                pid = int(marks[0].name.split("_")[1])
                os.kill(pid, signal.SIGKILL)                    # it is sleeping inside its task
                killed.append((marks[0].name.split("_")[0], pid))
            time.sleep(0.01)

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cl:
        th = threading.Thread(target=killer)
        th.start()
        res = run_campaign(Logged(FN, str(log), sleep=0.4), n, SPEC, seed=SEED, batch_size=b,
                           address=cl.scheduler_address, out_dir=tmp_path / "c", progress=False)
        th.join()
    assert killed, "no worker was killed"
    tag, pid = killed[0]
    runs = [m.name for m in log.iterdir() if m.name.startswith(tag + "_")]
    assert len(runs) >= 2                                       # the killed batch was flown again
    assert any(int(r.split("_")[1]) != pid for r in runs)       # by another worker process
    assert res.complete and np.array_equal(res.index, np.arange(n)) and same(res, serial(n, b))
