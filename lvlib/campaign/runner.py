"""Dispersion campaigns on :mod:`dask.distributed`: batches of flights, results on disk, resumable.

How a campaign runs (:func:`run_campaign`)
------------------------------------------
1. On the client, before any task: the arguments are checked, every flight's parameter row is
   drawn (:func:`lvlib.campaign.sample`, flight ``i`` from ``SeedSequence(seed, spawn_key=(i,))``) and
   checked, and the batch function is pickled (a controller is synthesized on the client, once,
   when the simulator is built: the H-infinity synthesis of :mod:`lvlib.control.hinf` runs in a
   forked child process, which the daemonic processes of dask's workers cannot start).
2. Flights ``0 .. N-1`` are cut into batches of ``batch_size`` consecutive indices: the boundaries
   depend on ``N`` and ``batch_size`` only, not on the number of workers.  Each batch is one task.
3. The tasks run on a :class:`distributed.LocalCluster` started in this process (``n_workers``
   worker processes of one thread each; nothing to start by hand) or on an existing cluster
   (``address``: a scheduler such as ``tcp://10.0.0.5:8786``).  Workers run BLAS single-threaded.
   A worker that dies (killed, out of memory) loses its running task; the scheduler gives the task
   to another worker, and since a batch's result depends on its rows only, the recomputed batch is
   the same.
4. Each batch's result is written to ``out_dir`` (a Parquet file, ``batch_<b>.parquet``, written
   under a hidden temporary name and renamed) as it arrives, then recorded in ``out_dir/_manifest.json``
   (written the same way) with its rows, its schema and a SHA-256 of the file.  A campaign started
   again with the same arguments reads the manifest, checks every recorded batch against it and runs
   the batches not recorded there or damaged since (a damaged file is moved aside as
   ``.damaged-<name>``): an interrupted campaign resumes where it stopped and no flight is flown twice.

The store survives damage: a manifest that cannot be read, or that does not describe a campaign, is an
error naming the file and what to do; a missing, truncated or altered batch file is recomputed; an
``out_dir`` that is a file, or a scheduler that does not answer within ``connect_timeout``, is refused
before anything is written.  Names that start with ``_`` or ``.`` are ignored by readers that discover
files (``pyarrow.dataset.dataset(out_dir)`` reads the batches alone).
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import time
import uuid
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvlib.campaign.batch import COLUMNS, TRACKING, FlightBatch, check_batch_output
from lvlib.campaign.dispersions import DispersionSpec, sample
from lvlib.flight.params import PARAM_NAMES
from lvlib.flight.result import FAILURES, MONITORS, verdict
from lvlib.flight.simulator import FlightSimulator
from lvlib.util.checks import check_bool, check_int, check_real, check_seed
from lvlib.util.threads import single_thread_blas

__all__ = ["DEFAULT_BATCH_SIZE", "DEFAULT_CONNECT_TIMEOUT", "CampaignResult", "run_campaign", "load_campaign",
           "batch_bounds"]

#: Flights per task unless told otherwise, chosen from the measured costs (``data/campaign_bench.json``):
#: a task costs some tens of milliseconds beyond its flights and a 6-DOF flight about a second of
#: compute, so 10 flights keep the scheduling overhead near 1 % of compute, while a campaign of a few
#: hundred flights still has tens of tasks to balance and the idle tail at the end stays one short task.
DEFAULT_BATCH_SIZE: int = 10
_MANIFEST = "_manifest.json"
#: the manifest's name before the store was made readable by file-discovering readers (still read)
_LEGACY_MANIFEST = "manifest.json"
_PARAM_PREFIX = "param."
_DAMAGED_PREFIX = ".damaged-"
#: seconds to wait for a scheduler given by address before refusing it
DEFAULT_CONNECT_TIMEOUT: float = 10.0


def batch_bounds(n_flights: int, batch_size: int) -> list[tuple[int, int]]:
    """The batches of a campaign: ``[(start, stop), ...]`` of consecutive flight indices.

    Parameters
    ----------
    n_flights : int
        Number of flights N, >= 1.
    batch_size : int
        Flights per batch, >= 1 (the last batch may be shorter).

    Returns
    -------
    list of tuple of int
        ``ceil(N / batch_size)`` half-open ranges covering ``0 .. N-1`` once (independent of the
        number of workers).

    Raises
    ------
    TypeError
        Non-integer arguments.
    ValueError
        Arguments below 1.
    """
    n = check_int(n_flights, "n_flights", lo=1)
    b = check_int(batch_size, "batch_size", lo=1)
    return [(s, min(s + b, n)) for s in range(0, n, b)]


@dataclass(frozen=True)
class CampaignResult:
    """A campaign's flights and the figures of its summary.

    Attributes
    ----------
    n_flights : int
        Flights asked for (N).
    seed : int
        The campaign's seed.
    batch_size : int
        Flights per batch.
    spec : DispersionSpec
        The distributions.
    description : str
        What was flown (the batch function's description).
    index : numpy.ndarray
        Flight indices of the rows below, sorted (``0 .. N-1`` when complete), int64.
    params : numpy.ndarray
        Parameter rows, shape (n, N_PARAMS) (:data:`lvlib.flight.PARAM_NAMES`).
    columns : dict
        :data:`lvlib.campaign.COLUMNS` name -> array (n,).
    complete : bool
        Whether every flight is in (False after ``max_batches`` stopped the run early).
    n_batches : int
        Batches of the whole campaign.
    n_computed : int
        Batches computed by this call (the others were read from ``out_dir``).
    n_workers : int
        Workers of the cluster (0 if no cluster was needed).
    wall_time : float
        Wall time of the call [s] (cluster start included).
    start_time : float
        Time to start (or connect to) the cluster [s].
    run_time : float
        Wall time from the first task sent to the last result written [s].
    compute_time : float
        Sum over this call's tasks of the batch function's time on the workers [s].
    out_dir : str
        Where the batches and the manifest are.
    """

    n_flights: int
    seed: int
    batch_size: int
    spec: DispersionSpec
    description: str
    index: np.ndarray
    params: np.ndarray
    columns: dict
    complete: bool
    n_batches: int
    n_computed: int
    n_workers: int
    wall_time: float
    start_time: float
    run_time: float
    compute_time: float
    out_dir: str

    @property
    def overhead(self) -> float:
        """Scheduling overhead of this call: ``n_workers * run_time / compute_time - 1`` (nan without tasks).

        Everything a worker slot spent not flying, relative to the flying: sending, scheduling,
        result transfer, writing, and the idle tail at the end of the run.
        """
        if self.n_computed == 0 or self.compute_time <= 0:
            return math.nan
        return self.n_workers * self.run_time / self.compute_time - 1.0

    def quantity(self, name: str) -> np.ndarray:
        """One figure per flight: a column, or ``delta``, ``rate``, ``bending`` (the larger of the two axes/planes).

        Parameters
        ----------
        name : str
            A name of :data:`lvlib.campaign.COLUMNS` or of :data:`lvlib.campaign.TRACKING`.

        Returns
        -------
        numpy.ndarray
            Shape (n,).

        Raises
        ------
        ValueError
            Unknown name.
        """
        c = self.columns
        pairs = {"delta": ("delta_y", "delta_z"), "rate": ("rate_y", "rate_z"),
                 "bending": ("bending_pitch", "bending_yaw")}
        if name in pairs:
            a, b = pairs[name]
            return np.maximum(c[a], c[b])
        if name in c:
            return c[name]
        raise ValueError(f"name must be one of {sorted(set(c) | set(pairs))}, got {name!r}")

    def percentiles(self, name: str, q: tuple = (50.0, 90.0, 99.0, 100.0), completed_only: bool = True
                    ) -> np.ndarray:
        """Percentiles of a figure over the flights.

        Parameters
        ----------
        name : str
            As in :meth:`quantity`.
        q : tuple of float
            Percentiles in [0, 100].
        completed_only : bool
            Leave out the flights that failed (ended early; their monitors stop at the failure).

        Returns
        -------
        numpy.ndarray
            One value per ``q`` (nan if no flight qualifies).

        Raises
        ------
        ValueError
            Unknown name or a percentile outside [0, 100].
        """
        q = np.asarray(q, dtype=float)
        if q.ndim != 1 or not np.all((q >= 0) & (q <= 100)):
            raise ValueError(f"q must be percentiles in [0, 100], got {q!r}")
        x = self.quantity(name)
        keep = np.isfinite(x) & ((self.columns["fail_code"] == 0) if completed_only else True)
        if not keep.any():
            return np.full(q.shape, np.nan)
        return np.percentile(x[keep], q)

    def worst(self, name: str, k: int = 5) -> list[tuple[int, float]]:
        """The ``k`` flights with the largest value of a figure (failed flights included, nan last).

        Parameters
        ----------
        name : str
            As in :meth:`quantity`.
        k : int
            How many, >= 1.

        Returns
        -------
        list of tuple
            ``(flight index, value)``, largest first (ties: lower index first).

        Raises
        ------
        ValueError
            Unknown name, ``k < 1``.
        """
        k = check_int(k, "k", lo=1)
        x = self.quantity(name)
        key = np.where(np.isfinite(x), x, -np.inf)
        order = np.lexsort((self.index, -key))[:k]
        return [(int(self.index[j]), float(x[j])) for j in order]

    def row(self, index: int) -> dict[str, float]:
        """The parameter row of one flight, by name.

        Parameters
        ----------
        index : int
            Flight index.

        Returns
        -------
        dict
            :data:`lvlib.flight.PARAM_NAMES` name -> value.

        Raises
        ------
        ValueError
            A flight not in the result.
        """
        j = np.searchsorted(self.index, index)
        if j >= self.index.size or self.index[j] != index:
            raise ValueError(f"index: flight {index!r} is not in the result")
        return {n: float(v) for n, v in zip(PARAM_NAMES, self.params[j])}

    def correlations(self, name: str) -> dict[str, float]:
        """Pearson correlation of a figure with each dispersed parameter, over the completed flights.

        Parameters
        ----------
        name : str
            As in :meth:`quantity`.

        Returns
        -------
        dict
            :data:`lvlib.flight.PARAM_NAMES` name -> correlation in [-1, 1], for the parameters that
            vary (wind components as drawn; nan if the figure does not vary).

        Raises
        ------
        ValueError
            Unknown name.
        """
        x = self.quantity(name)
        keep = np.isfinite(x) & (self.columns["fail_code"] == 0)
        out = {}
        for j, n in enumerate(PARAM_NAMES):
            p = self.params[keep, j]
            if p.size < 3 or np.ptp(p) == 0:
                continue
            if np.ptp(x[keep]) == 0:
                out[n] = math.nan
                continue
            out[n] = float(np.corrcoef(p, x[keep])[0, 1])
        return out

    def failure_counts(self) -> dict[str, int]:
        """How many flights fail, by cause: early ends (:data:`lvlib.flight.FAILURES`) and failed criteria.

        Returns
        -------
        dict
            ``'failed'`` (not passed), each early end's text with its count, and each criterion of
            :func:`lvlib.flight.verdict` (``attitude``, ``qalpha``, ``deflection``, ``rate``,
            ``bending``) with the number of flights exceeding it.  A flight can count under several
            causes.
        """
        c = self.columns
        out = {"failed": int(np.sum(c["passed"] == 0))}
        for code, text in FAILURES.items():
            if code:
                out[text] = int(np.sum(c["fail_code"] == code))
        j_d, j_r = PARAM_NAMES.index("delta_max"), PARAM_NAMES.index("rate_max")
        counts: dict[str, int] = {}
        for i in range(self.index.size):
            v = verdict({m: float(c[m][i]) for m in MONITORS}, float(self.params[i, j_d]), float(self.params[i, j_r]))
            for name, (_, _, ok) in v.checks.items():
                counts[name] = counts.get(name, 0) + (0 if ok else 1)
        out.update(counts)
        return out

    def summary(self, q: tuple = (50.0, 90.0, 99.0, 100.0), k: int = 5) -> dict:
        """A JSON-serializable summary: percentiles, worst flights with their rows, failure counts.

        Parameters
        ----------
        q : tuple of float
            Percentiles.
        k : int
            Worst flights per figure.

        Returns
        -------
        dict
            ``n_flights, complete, seed, batch_size, percentiles {figure: {unit, q, values}},
            worst {figure: [{index, value, fail_code, params}]}, failures, passed,
            correlations {figure: {parameter: r}}``.
        """
        pct = {f: {"unit": u, "q": list(map(float, q)), "values": [float(v) for v in self.percentiles(f, q)]}
               for f, u in TRACKING.items()}
        worst = {}
        for f in TRACKING:
            rows = []
            for i, v in self.worst(f, k):
                j = int(np.searchsorted(self.index, i))
                rows.append({"index": i, "value": v, "fail_code": int(self.columns["fail_code"][j]),
                             "params": self.row(i)})
            worst[f] = rows
        return {"n_flights": int(self.index.size), "complete": bool(self.complete), "seed": self.seed,
                "batch_size": self.batch_size, "percentiles": pct, "worst": worst,
                "failures": self.failure_counts(), "passed": int(np.sum(self.columns["passed"] > 0)),
                "correlations": {f: self.correlations(f) for f in TRACKING}}


def _run_batch(fn, P: np.ndarray, start: int) -> dict:
    """The task: fly one batch with single-threaded BLAS; columns, timing and the worker's pid."""
    with single_thread_blas():
        tic = time.perf_counter()
        out = fn(P)
        dt = time.perf_counter() - tic
    out = check_batch_output(out, P.shape[0])
    return {"start": start, "columns": out, "compute_time": dt, "pid": os.getpid()}


def _schema() -> list[str]:
    return ["index"] + [_PARAM_PREFIX + n for n in PARAM_NAMES] + list(COLUMNS)


def _file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _write_batch(path: Path, index: np.ndarray, P: np.ndarray, cols: dict) -> dict:
    """Write one batch atomically (hidden temporary file, then ``os.replace``); its manifest record."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    data = {"index": pa.array(index, type=pa.int64())}
    data.update({_PARAM_PREFIX + n: pa.array(P[:, j]) for j, n in enumerate(PARAM_NAMES)})
    data.update({c: pa.array(cols[c]) for c in COLUMNS})
    tmp = path.with_name(f".{path.name}.tmp{uuid.uuid4().hex[:8]}")
    pq.write_table(pa.table(data), tmp)
    os.replace(tmp, path)
    return {"file": path.name, "rows": int(index.size), "schema": _schema(), "sha256": _file_sha256(path)}


def _read_batch(path: Path) -> tuple[np.ndarray, np.ndarray, dict]:
    import pyarrow.parquet as pq

    t = pq.read_table(path)
    index = t.column("index").to_numpy().astype(np.int64)
    P = np.stack([t.column(_PARAM_PREFIX + n).to_numpy() for n in PARAM_NAMES], axis=1)
    return index, P, {c: t.column(c).to_numpy().astype(float) for c in COLUMNS}


def _write_manifest(out: Path, manifest: dict) -> None:
    tmp = out / f".{_MANIFEST}.tmp{uuid.uuid4().hex[:8]}"
    tmp.write_text(json.dumps(manifest, indent=1))
    os.replace(tmp, out / _MANIFEST)
    legacy = out / _LEGACY_MANIFEST
    if legacy.is_file():             # a store written before the rename: the new manifest replaces it
        legacy.unlink()


def _manifest_path(out: Path) -> Path | None:
    for name in (_MANIFEST, _LEGACY_MANIFEST):
        if (out / name).is_file():
            return out / name
    return None


def _unreadable(path: Path, what: str) -> ValueError:
    return ValueError(f"{path}: {what}, so the campaign in {path.parent} cannot be resumed from it; delete this "
                      f"file to recompute every batch (or give another out_dir), then run again")


def _read_manifest(path: Path) -> dict:
    """The manifest, checked: an identity, batches of that campaign, records of the known form."""
    try:
        m = json.loads(path.read_text())
    except UnicodeDecodeError as e:
        raise _unreadable(path, f"not a text file ({e.reason})") from None
    except json.JSONDecodeError as e:
        raise _unreadable(path, f"not valid JSON ({e.msg} at line {e.lineno}, column {e.colno})") from None
    if not isinstance(m, dict):
        raise _unreadable(path, f"expected a JSON object, found a {type(m).__name__}")
    ident = m.get("identity")
    need = ("n_flights", "seed", "batch_size", "spec", "description")
    if not isinstance(ident, dict) or any(k not in ident for k in need):
        raise _unreadable(path, f"no campaign identity (an 'identity' object with {', '.join(need)})")
    try:
        n_batches = len(batch_bounds(ident["n_flights"], ident["batch_size"]))
    except (TypeError, ValueError) as e:
        raise _unreadable(path, f"its identity is not a campaign's ({e})") from None
    done, timing = m.get("done", {}), m.get("timing", {})
    if not isinstance(done, dict) or not isinstance(timing, dict):
        raise _unreadable(path, "'done' and 'timing' must be objects keyed by batch number")
    records = {}
    for key, rec in done.items():
        if not (isinstance(key, str) and key.isdigit() and int(key) < n_batches):
            raise _unreadable(path, f"it lists batch {key!r} of a campaign of {n_batches} batches")
        if isinstance(rec, str):                       # the record of earlier stores: the file name alone
            rec = {"file": rec}
        if not (isinstance(rec, dict) and isinstance(rec.get("file"), str) and "/" not in rec["file"]):
            raise _unreadable(path, f"batch {key}'s record is not a file record")
        records[key] = rec
    m["done"], m["timing"] = records, timing
    return m


def _damage(out: Path, key: str, rec: dict, bounds: list) -> str | None:
    """Why a recorded batch cannot be used (None: it is what the manifest says)."""
    path = out / rec["file"]
    if not path.is_file():
        return "missing"
    if "sha256" in rec:
        if _file_sha256(path) != rec["sha256"]:
            return "its content differs from the SHA-256 the manifest recorded"
        return None
    try:                                               # a record without hash: read the file and check it
        index, _, _ = _read_batch(path)
    except Exception as e:   # noqa: BLE001 - any failure to read means the same: recompute
        return f"unreadable ({type(e).__name__})"
    s, e = bounds[int(key)]
    if not np.array_equal(index, np.arange(s, e)):
        return f"it holds flights {index[:3].tolist()}..., not {s}..{e - 1}"
    return None


def _quarantine(out: Path, name: str) -> Path | None:
    path = out / name
    if not path.exists():
        return None
    target = out / f"{_DAMAGED_PREFIX}{name}.{uuid.uuid4().hex[:8]}"
    os.replace(path, target)
    return target


def _identity(spec: DispersionSpec, n: int, seed: int, batch_size: int, description: str) -> dict:
    return {"n_flights": n, "seed": seed, "batch_size": batch_size, "spec": spec.digest(), "description": description,
            "param_names": list(PARAM_NAMES), "columns": list(COLUMNS)}


def _assemble(out: Path, manifest: dict, bounds: list, spec: DispersionSpec, seed: int, n: int, batch_size: int,
              description: str, **timing) -> CampaignResult:
    idx, Ps, cols = [], [], {c: [] for c in COLUMNS}
    for b in sorted(int(k) for k in manifest["done"]):
        i, P, c = _read_batch(out / manifest["done"][str(b)]["file"])
        s, e = bounds[b]
        if not np.array_equal(i, np.arange(s, e)):
            raise RuntimeError(f"{out}: batch {b} holds flights {i[:3]}..., expected {s}..{e - 1}")
        idx.append(i)
        Ps.append(P)
        for k in COLUMNS:
            cols[k].append(c[k])
    if idx:
        index = np.concatenate(idx)
        if np.unique(index).size != index.size:
            raise RuntimeError(f"{out}: a flight is recorded twice")
        params = np.concatenate(Ps)
        columns = {k: np.concatenate(v) for k, v in cols.items()}
    else:
        index, params = np.zeros(0, np.int64), np.zeros((0, len(PARAM_NAMES)))
        columns = {k: np.zeros(0) for k in COLUMNS}
    return CampaignResult(n_flights=n, seed=seed, batch_size=batch_size, spec=spec, description=description,
                          index=index, params=params, columns=columns, complete=bool(index.size == n),
                          n_batches=len(bounds), out_dir=str(out), **timing)


def load_campaign(out_dir: str | os.PathLike, spec: DispersionSpec) -> CampaignResult:
    """Read a campaign's results from its directory (complete or not) without running anything.

    Parameters
    ----------
    out_dir : str or path-like
        The campaign's directory (its ``_manifest.json``).
    spec : DispersionSpec
        The distributions it was run with (checked against the manifest's hash).

    Returns
    -------
    CampaignResult
        The flights recorded (timings 0).

    Raises
    ------
    TypeError
        If ``spec`` is not a DispersionSpec.
    ValueError
        No manifest, a manifest that cannot be read or of another specification, or a recorded batch
        file that is missing or damaged (the message names the file; ``run_campaign`` with the
        campaign's arguments recomputes it).
    """
    if not isinstance(spec, DispersionSpec):
        raise TypeError(f"spec must be a DispersionSpec, got {type(spec).__name__}")
    if not isinstance(out_dir, (str, os.PathLike)):
        raise TypeError(f"out_dir must be a path, got {type(out_dir).__name__}")
    out = Path(out_dir)
    mpath = _manifest_path(out) if out.is_dir() else None
    if mpath is None:
        raise ValueError(f"out_dir: no campaign manifest in {out}")
    m = _read_manifest(mpath)
    if m["identity"]["spec"] != spec.digest():
        raise ValueError(f"spec: {out} was run with another specification")
    ident = m["identity"]
    bounds = batch_bounds(ident["n_flights"], ident["batch_size"])
    for key, rec in m["done"].items():
        why = _damage(out, key, rec, bounds)
        if why is not None:
            raise ValueError(f"{out / rec['file']}: batch {key} is {why}; run run_campaign with the campaign's "
                             f"arguments to recompute it")
    return _assemble(out, m, bounds, spec, ident["seed"], ident["n_flights"], ident["batch_size"],
                     ident["description"], n_computed=0, n_workers=0, wall_time=0.0, start_time=0.0, run_time=0.0,
                     compute_time=0.0)


def run_campaign(fly_batch: object, n_flights: int, spec: DispersionSpec, *, seed: int,
                 batch_size: int = DEFAULT_BATCH_SIZE, address: str | None = None, n_workers: int = 2,
                 out_dir: str | os.PathLike, progress: bool = True, max_batches: int | None = None,
                 connect_timeout: float = DEFAULT_CONNECT_TIMEOUT) -> CampaignResult:
    """Fly a dispersion campaign on dask.distributed, writing each batch as it arrives (resumable).

    Parameters
    ----------
    fly_batch : FlightSimulator or callable
        A :class:`lvlib.flight.FlightSimulator` (flown through :class:`lvlib.campaign.FlightBatch`) or
        any picklable batch function of the protocol of :mod:`lvlib.campaign.batch`.
    n_flights : int
        Number of flights N, >= 1.
    spec : DispersionSpec
        The distributions (:func:`lvlib.campaign.default_spec`).
    seed : int
        The campaign's seed, >= 0 (flight ``i`` draws from ``SeedSequence(seed, spawn_key=(i,))``).
    batch_size : int
        Flights per task, >= 1 (:data:`DEFAULT_BATCH_SIZE`).
    address : str, optional
        Scheduler of an existing cluster (``tcp://host:8786``); None starts a LocalCluster of
        ``n_workers`` processes in this process and closes it at the end.
    n_workers : int
        Workers of the LocalCluster, >= 1 (ignored with ``address``).
    out_dir : str or path-like
        Directory of the batch files and the manifest (created; a campaign already there with the
        same arguments is resumed, one with other arguments is refused).
    progress : bool
        Show a progress bar (tqdm) of the batches.
    max_batches : int, optional
        Compute at most this many of the missing batches now (a campaign in slices); the result is
        then incomplete until a later call finishes it.
    connect_timeout : float
        Seconds to wait for the scheduler at ``address`` (> 0); a scheduler that does not answer is
        refused before anything is written to ``out_dir``.

    Returns
    -------
    CampaignResult
        All flights recorded in ``out_dir`` (this call's and earlier ones'), sorted by index.

    Raises
    ------
    TypeError
        A batch function that is missing, not callable or not picklable, or arguments of the wrong
        type.
    ValueError
        ``n_flights`` or ``batch_size`` below 1, a negative seed, a drawn parameter row outside the
        model's range, an ``out_dir`` holding another campaign, that is a file, or whose manifest cannot
        be read (the message names the file and what to do).  All before any task is sent.
    OSError
        No scheduler answers at ``address`` within ``connect_timeout`` (nothing written).
    """
    import cloudpickle

    if fly_batch is None:
        raise TypeError("fly_batch: missing (give a lvlib.flight.FlightSimulator or a batch function)")
    if isinstance(fly_batch, FlightSimulator):
        fly_batch = FlightBatch(fly_batch)
    if not callable(fly_batch):
        raise TypeError(f"fly_batch must be a FlightSimulator or a callable batch function, got "
                        f"{type(fly_batch).__name__}")
    n = check_int(n_flights, "n_flights", lo=1)
    if not isinstance(spec, DispersionSpec):
        raise TypeError(f"spec must be a DispersionSpec, got {type(spec).__name__}")
    seed = check_seed(seed)
    batch_size = check_int(batch_size, "batch_size", lo=1)
    n_workers = check_int(n_workers, "n_workers", lo=1)
    if max_batches is not None:
        max_batches = check_int(max_batches, "max_batches", lo=1)
    if address is not None and not isinstance(address, str):
        raise TypeError(f"address must be a scheduler address string or None, got {type(address).__name__}")
    if not isinstance(out_dir, (str, os.PathLike)):
        raise TypeError(f"out_dir must be a path, got {type(out_dir).__name__}")
    connect_timeout = check_real(connect_timeout, "connect_timeout", lo=0.0, lo_open=True)
    progress = check_bool(progress, "progress")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out_dir: {out} exists and is not a directory; give a directory (it is created)")
    try:
        blob = cloudpickle.dumps(fly_batch)
    except Exception as e:   # noqa: BLE001 - any pickling error means the same to the caller
        raise TypeError(f"fly_batch: cannot be pickled for the workers ({type(e).__name__}: {e})") from None
    del blob
    description = str(getattr(fly_batch, "description", type(fly_batch).__name__))
    P = sample(spec, np.arange(n), seed)                  # every row checked before any task
    bounds = batch_bounds(n, batch_size)

    ident = _identity(spec, n, seed, batch_size, description)
    mpath = _manifest_path(out) if out.is_dir() else None
    damaged = {}
    if mpath is not None:                                  # resume: checked, nothing written yet
        manifest = _read_manifest(mpath)
        old = manifest["identity"]
        diff = sorted(k for k in ident if k != "description" and old.get(k) != ident[k])
        if diff:
            raise ValueError(f"out_dir: {out} holds another campaign (differs in {diff}); use another directory")
        for key, rec in list(manifest["done"].items()):
            why = _damage(out, key, rec, bounds)
            if why is not None:
                damaged[key] = (rec["file"], why)
                del manifest["done"][key]
    else:
        manifest = {"identity": ident, "done": {}, "timing": {}}
    pending = [b for b in range(len(bounds)) if str(b) not in manifest["done"]]
    if max_batches is not None:
        pending = pending[:max_batches]

    tic = time.perf_counter()
    start_time = run_time = compute_time = 0.0
    workers = 0
    client = cluster = None
    if pending:                                            # connect before anything is written
        from distributed import Client, LocalCluster

        if address is None:
            cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0", silence_logs=logging.ERROR)
            client = Client(cluster)
        else:
            try:
                client = Client(address, timeout=connect_timeout)
            except (OSError, TimeoutError, ValueError) as e:
                raise OSError(f"address: no scheduler answers at {address!r} within {connect_timeout:g} s "
                              f"({type(e).__name__}: {e}); start one (`dask scheduler`) or leave address out for "
                              f"a LocalCluster; nothing was written to {out}") from None
    try:
        out.mkdir(parents=True, exist_ok=True)
        for key, (name, why) in sorted(damaged.items(), key=lambda kv: int(kv[0])):
            moved = _quarantine(out, name)
            warnings.warn(f"{out / name}: batch {key} is {why}; it is flown again"
                          + (f" (the damaged file is kept as {moved.name})" if moved else ""), RuntimeWarning,
                          stacklevel=2)
        _write_manifest(out, manifest)
        if pending:
            from distributed import as_completed
            from tqdm.auto import tqdm

            workers = len(client.scheduler_info(n_workers=-1)["workers"]) if address else n_workers
            start_time = time.perf_counter() - tic
            t_run = time.perf_counter()
            fn = client.scatter(fly_batch, broadcast=True, hash=False)
            token = uuid.uuid4().hex[:8]
            futures = [client.submit(_run_batch, fn, P[bounds[b][0]:bounds[b][1]], bounds[b][0], pure=False,
                                     key=f"lvlib-campaign-{token}-{b}") for b in pending]
            where = {f.key: b for f, b in zip(futures, pending)}
            bar = tqdm(total=len(bounds), initial=len(manifest["done"]), disable=not progress,
                       desc="batches", unit="batch")
            with bar:
                for fut, res in as_completed(futures, with_results=True):
                    b = where[fut.key]
                    s, e = bounds[b]
                    rec = _write_batch(out / f"batch_{b:06d}.parquet", np.arange(s, e), P[s:e], res["columns"])
                    manifest["done"][str(b)] = rec
                    manifest["timing"][str(b)] = {"compute_time": res["compute_time"], "pid": res["pid"]}
                    _write_manifest(out, manifest)
                    compute_time += res["compute_time"]
                    bar.update(1)
                    fut.release()
            run_time = time.perf_counter() - t_run
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return _assemble(out, manifest, bounds, spec, seed, n, batch_size, description, n_computed=len(pending),
                     n_workers=workers, wall_time=time.perf_counter() - tic, start_time=start_time,
                     run_time=run_time, compute_time=compute_time)
