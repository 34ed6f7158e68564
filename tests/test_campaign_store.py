"""A campaign store that survives damage: each damage either recomputes what it broke (the campaign then
completes, identical to an undamaged run) or is an error naming the file and what to do.

Reference: the campaign without dask (the batch function on each batch's rows, in order) and an undamaged
run; the surrogate batch function stands for the 6-DOF loop (the store does not depend on what a batch
computes).
"""
from __future__ import annotations

import json
import socket
import time
from pathlib import Path

import numpy as np
import pytest

from lvlib.campaign import COLUMNS, SurrogateBatch, batch_bounds, default_spec, load_campaign, run_campaign, sample
from lvlib.models.scenario import default_scenario

SPEC = default_spec(default_scenario(4))
FN = SurrogateBatch(n_steps=50)
SEED, N, B = 16, 40, 10


def serial() -> dict:
    P = sample(SPEC, np.arange(N), SEED)
    cols = [FN(P[s:e]) for s, e in batch_bounds(N, B)]
    return {c: np.concatenate([o[c] for o in cols]) for c in COLUMNS}


REF = serial()


def same(res) -> bool:
    return res.complete and all(np.array_equal(res.columns[c], REF[c], equal_nan=True) for c in COLUMNS)


@pytest.fixture(scope="module")
def address():
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        yield c.scheduler_address


def fly(out: Path, address: str, **kw):
    return run_campaign(FN, N, SPEC, seed=SEED, batch_size=B, address=address, out_dir=out, progress=False, **kw)


@pytest.fixture
def store(tmp_path, address):
    out = tmp_path / "c"
    assert same(fly(out, address))
    return out


def test_manifest_records_rows_schema_and_hash(store):
    m = json.loads((store / "_manifest.json").read_text())
    assert sorted(m["done"], key=int) == [str(b) for b in range(N // B)]
    rec = m["done"]["2"]
    assert rec["file"] == "batch_000002.parquet" and rec["rows"] == B and "index" in rec["schema"]
    assert len(rec["sha256"]) == 64
    assert not list(store.glob(".*tmp*")) and not list(store.glob("*.tmp*"))


@pytest.mark.parametrize("damage", ["truncated", "altered", "deleted", "not parquet"])
def test_damaged_batch_is_recomputed(store, address, damage):
    path = store / "batch_000001.parquet"
    data = path.read_bytes()
    if damage == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif damage == "altered":
        path.write_bytes(data[:100] + bytes([data[100] ^ 0xFF]) + data[101:])
    elif damage == "deleted":
        path.unlink()
    else:
        path.write_text("not a parquet file")
    with pytest.raises(ValueError, match="batch_000001.parquet"):
        load_campaign(store, SPEC)                      # reading alone: the file named
    with pytest.warns(RuntimeWarning, match=r"batch_000001\.parquet: batch 1 is .*flown again"):
        res = fly(store, address)
    assert same(res) and res.n_computed == 1
    assert same(load_campaign(store, SPEC))
    kept = list(store.glob(".damaged-batch_000001.parquet.*"))
    assert len(kept) == (0 if damage == "deleted" else 1)


def test_a_reader_that_discovers_files_reads_the_batches_alone(store, address):
    import pyarrow.dataset as ds

    (store / "batch_000003.parquet").write_bytes(b"garbage")
    with pytest.warns(RuntimeWarning):
        fly(store, address)
    (store / ".batch_000000.parquet.tmpdeadbeef").write_bytes(b"a write cut off")   # a killed writer's leftover
    t = ds.dataset(store, format="parquet").to_table()
    assert t.num_rows == N and sorted(t.column("index").to_pylist()) == list(range(N))


@pytest.mark.parametrize("text, what", [
    ('{"identity": {"n_flights": 40', "not valid JSON"),
    ("[]", "expected a JSON object"),
    ('{"done": {}}', "no campaign identity"),
    ("<binary>", None),
])
def test_unreadable_manifest_is_an_error_naming_it(store, address, text, what):
    path = store / "_manifest.json"
    if what is None:
        path.write_bytes(b"\xff\xfe\x00garbage")
        what = "not a text file|not valid JSON"
    else:
        path.write_text(text)
    for call in (lambda: fly(store, address), lambda: load_campaign(store, SPEC)):
        with pytest.raises(ValueError, match=rf"_manifest\.json: ({what}).*delete this file"):
            call()


def test_manifest_listing_a_batch_the_campaign_does_not_have(store, address):
    path = store / "_manifest.json"
    m = json.loads(path.read_text())
    m["done"]["7"] = m["done"]["0"]
    path.write_text(json.dumps(m))
    with pytest.raises(ValueError, match=r"_manifest\.json: it lists batch '7' of a campaign of 4 batches"):
        fly(store, address)


def test_store_of_the_earlier_layout_resumes(store, address):
    """A manifest named manifest.json with file names alone (stores written before the hashes): read, checked by
    reading each batch, and replaced by the new manifest without flying anything."""
    m = json.loads((store / "_manifest.json").read_text())
    m["done"] = {k: v["file"] for k, v in m["done"].items()}
    (store / "manifest.json").write_text(json.dumps(m))
    (store / "_manifest.json").unlink()
    res = fly(store, address)
    assert same(res) and res.n_computed == 0
    assert not (store / "manifest.json").exists() and "sha256" not in json.loads(
        (store / "_manifest.json").read_text())["done"]["0"]        # kept as recorded: no hash was ever taken


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("addr", [f"tcp://127.0.0.1:{_free_port()}", "tcp://head-node:8786"],
                         ids=["nothing listening", "the README's example address"])
def test_dead_scheduler_is_refused_before_anything_is_written(tmp_path, addr):
    out = tmp_path / "new"
    tic = time.perf_counter()
    with pytest.raises(OSError, match=r"address: no scheduler answers .* nothing was written"):
        run_campaign(FN, N, SPEC, seed=SEED, batch_size=B, address=addr, out_dir=out, progress=False,
                     connect_timeout=2.0)
    assert time.perf_counter() - tic < 15
    assert not out.exists()
    # the folder is still free for a campaign of other arguments
    res = run_campaign(FN, 20, SPEC, seed=SEED + 1, batch_size=B, n_workers=1, out_dir=out, progress=False)
    assert res.complete


def test_out_dir_that_is_a_file(tmp_path):
    f = tmp_path / "results.txt"
    f.write_text("")
    with pytest.raises(ValueError, match=r"out_dir: .*results\.txt exists and is not a directory"):
        run_campaign(FN, N, SPEC, seed=SEED, batch_size=B, out_dir=f, progress=False)
    with pytest.raises(ValueError, match="connect_timeout"):
        run_campaign(FN, N, SPEC, seed=SEED, batch_size=B, out_dir=tmp_path / "x", progress=False, connect_timeout=0)
