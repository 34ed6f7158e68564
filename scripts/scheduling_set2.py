"""Section 4.4 part 1, the weight set: the nine vertices designed with weight set 2 beside set 1, the rule that
chooses the set for the flight, the shared-coordinates test of the vertex realizations, and the first two
intervals of the schedule.

Reads ``data/scheduling_vehicle.json`` (the flight), ``data/scheduling_vertices.json`` (the set-1 vertices),
``data/scheduling_checks.json`` (the set-1 frozen-time checks), ``data/scheduling_discrete.json`` (the
set-1 sampled loop) and ``data/flight_bench.json`` (the flight's speed) and writes
``data/scheduling_set2.json`` (about 2 minutes):

* ``set2``: per vertex the set-2 design (matrices, gamma, largest pole, nominal margins) and the
  steady-state tracking error ``1 - T_ry(0)`` of both sets' vertex loops;
* ``frozen``: nominal margins of the set-2 schedule at 251 frozen times; ``samples``: unstable counts of
  10^3 Table 4.1 samples at the midpoints and the end (continuous, and sampled at the flight's rate);
* ``discrete``: set-2 sampled-loop margins at every candidate rate (126 frozen times), at 251 times at
  the flight's rate, and at the largest unstable pole up to 2 kHz;
* ``rule``: the rates the speed budget allows and the decision (:func:`decide`);
* ``coordinates``: the least-squares similarity between neighbouring vertex realizations
  (:func:`lvlib.scheduling.coordinates.similarity`), raw and balanced, both sets;
* ``first_intervals``: at the first three midpoints the matrix interpolation, the average of the two
  vertex transfer functions and a design made there; and the schedule with vertices 7.5 s apart
  over the first 30 s.

Usage::

    .venv/bin/python scripts/scheduling_set2.py
"""
from __future__ import annotations

import time

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.margins import loop_gain, loop_margins
from lvlib.control.plant import pitch_plant
from lvlib.control.weights import primary_weight_set
from lvlib.experiments import scheduling_study as ss
from lvlib.experiments.provenance import provenance, read_json, write_json
from lvlib.scheduling.analysis import frozen_margins, sampled_stability
from lvlib.scheduling.coordinates import SHARED_RATIO, shared_coordinates
from lvlib.scheduling.discrete import discrete_frozen_margins, discrete_margins, discrete_sampled_stability
from lvlib.scheduling.polytopic import balanced_realization, controller_distance, polytopic_controller
from lvlib.scheduling.vertices import VERTEX_TIMES, hinf_vertices
from lvlib.util.report import print_table
from lvlib.util.threads import single_thread_blas

FROZEN_TIMES = np.linspace(0.0, 125.0, 251)
SWEEP_TIMES = np.linspace(0.0, 125.0, 126)
MIDPOINTS = tuple(0.5 * (a + b) for a, b in zip(VERTEX_TIMES[:-1], VERTEX_TIMES[1:]))
SAMPLE_TIMES = MIDPOINTS + (125.0,)
N_SAMPLES = 1000
SEED = 44
DELAY = 1
FLIGHT_RATE = 200.0          # the 6-DOF flight's controller rate [Hz] (scheduling_discrete.json's choice)
CONVERGENCE_RATES = (200.0, 250.0, 400.0, 1000.0, 2000.0)
OMEGA = np.logspace(-2, 3, 600)
DENSE_TIMES = (0.0, 7.5, 15.0, 22.5, 30.0)


def _lm(m) -> dict:
    return {"stable": bool(m.stable), "grm_db": m.grm_db, "gm_db": m.gm_db, "pm_deg": m.pm_deg}


def _dm(m) -> dict:
    return {"dt": m.dt, "stable": m.stable.tolist(), "grm_db": m.grm_db.tolist(), "gm_db": m.gm_db.tolist(),
            "pm_deg": m.pm_deg.tolist()}


def steady_state_error(G: control.StateSpace, K: control.StateSpace) -> float:
    """``1 - T_ry(0)`` of the loop ``u = K_r r + K_y y`` (positive convention), ``T_ry = G K_r / (1 - G K_y)``."""
    A, B, C, D = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    Kr = control.ss(A, B[:, :1], C, D[:, :1])
    Ky = control.ss(A, B[:, 1:], C, D[:, 1:])
    T = control.feedback(G, Ky, sign=1) * Kr
    return float(1.0 - np.real(control.dcgain(T)))


def allowed_rates(bench: dict) -> list[float]:
    """Candidate rates the flight's speed budget allows: measured flight time scaled by the rate within target."""
    fly, target, rate0 = float(bench["fly_s"]), float(bench["target_fly_s"]), 1.0 / float(bench["dt"])
    return [f for f in ss.CANDIDATE_RATES if fly * f / rate0 <= target]


def decide(frozen2, sweep2: dict, samples2: dict, allowed: list[float], spec: cp.Specification = cp.SPEC) -> dict:
    """The rule stated before the results (see the chapter): set 2 for the later flight if its schedule meets the
    specification at every frozen time in continuous time and, at a rate the speed budget allows, in the
    sampled loop, with no unstable Table 4.1 sample there; else set 1, with the numbers that rule set 2 out."""
    cont_ok = bool(np.all(frozen2.stable) and frozen2.grm_db.max() <= spec.grm_max_db
                   and frozen2.pm_deg.min() >= spec.pm_min_deg)
    ok_rates = [f for f in allowed if bool(np.all(sweep2[f].meets(spec)))]
    rate = min(ok_rates) if ok_rates else float("nan")
    samp_ok = bool(ok_rates) and samples2.get(rate, 1) == 0
    chosen = 2 if (cont_ok and ok_rates and samp_ok) else 1
    return {"continuous_ok": cont_ok, "allowed_rates": allowed, "rates_meeting": ok_rates, "rate": rate,
            "chosen_set": chosen}


def main() -> None:
    tic = time.perf_counter()
    fl = ss.flight_from_payload(read_json("data/scheduling_vehicle.json")["flight"])
    vd = read_json("data/scheduling_vertices.json")
    read_json("data/scheduling_checks.json")        # the set-1 checks this file sits beside (the chapter reads it)
    dis1 = read_json("data/scheduling_discrete.json")
    bench = read_json("data/flight_bench.json")
    plant = ss.study_plant(fl)
    w2 = primary_weight_set(2)
    K1s = [ss.controller_from_payload(v["K"]) for v in vd["hinf"]]
    with single_thread_blas():
        t0 = time.perf_counter()
        V2 = hinf_vertices(plant, w2)
        t_design = time.perf_counter() - t0
        K2s = [v.controller for v in V2]
        K1 = polytopic_controller(K1s, VERTEX_TIMES, name="set 1")
        K2 = polytopic_controller(K2s, VERTEX_TIMES, name="set 2")
        verts = []
        for v, k1 in zip(V2, K1s):
            G = plant.system(v.t)
            syn = v.hinf.synthesis
            verts.append({"t": v.t, "K": ss.controller_payload(v.controller), "gamma": syn.gamma_achieved,
                          "max_pole": syn.max_pole, "margins": _lm(v.margins), "order": v.controller.nstates,
                          "sse_set1": steady_state_error(pitch_plant(v.params), k1),
                          "sse_set2": steady_state_error(pitch_plant(v.params), v.controller),
                          "sse_set1_true_plant": steady_state_error(G, k1),
                          "sse_set2_true_plant": steady_state_error(G, v.controller)})
        fz = frozen_margins(plant, K2, FROZEN_TIMES)
        samp = sampled_stability(plant, K2, SAMPLE_TIMES, n=N_SAMPLES, seed=SEED)
        sweep = {f: discrete_frozen_margins(plant, K2, SWEEP_TIMES, 1.0 / f, DELAY) for f in ss.CANDIDATE_RATES}
        at_rate = discrete_frozen_margins(plant, K2, FROZEN_TIMES, 1.0 / FLIGHT_RATE, DELAY)
        allowed = allowed_rates(bench)
        dsamp = {f: int(np.sum(discrete_sampled_stability(plant, K2, SAMPLE_TIMES, 1.0 / f, n=N_SAMPLES, seed=SEED,
                                                          delay=DELAY)))
                 for f in sorted({FLIGHT_RATE, *[f for f in allowed if np.all(sweep[f].meets())]})}
        rule = decide(fz, sweep, dsamp, allowed)
        t_star = plant.t_star
        G, Kt = plant.system(t_star), K2.at(t_star)
        cont = loop_margins(loop_gain(G, Kt))
        conv = [{"rate": f, **_lm(discrete_margins(G, Kt, 1.0 / f, DELAY))} for f in CONVERGENCE_RATES]
        # shared coordinates, raw and balanced, both sets
        coords = {}
        for name, Ks in (("set1", K1s), ("set2", K2s)):
            for real, cs in (("raw", Ks), ("balanced", [balanced_realization(k)[0] for k in Ks])):
                ok, pairs = shared_coordinates(cs, OMEGA)
                coords[f"{name}_{real}"] = {"shared": ok, **{k: [getattr(p, k) for p in pairs] for k in (
                    "departure", "transfer", "ratio", "t_norm", "residual", "residual_identity")}}
        # the first intervals (set 1, the flight's schedule)
        w1 = ss.design_weights()
        first = []
        for i, tm in enumerate(MIDPOINTS[:3]):
            G = plant.system(tm)
            direct = hinf_vertices(plant, w1, times=(tm,))[0].controller
            avg = 0.5 * K1s[i] + 0.5 * K1s[i + 1]
            row = {"t": tm, "mu_alpha": float(plant.values(tm)[0, 0]),
                   "mu_alpha_vertices": [float(plant.values(VERTEX_TIMES[i])[0, 0]),
                                         float(plant.values(VERTEX_TIMES[i + 1])[0, 0])]}
            for lab, C in (("matrices", K1.at(tm)), ("transfer_average", avg), ("direct", direct)):
                row[lab] = {**_lm(loop_margins(loop_gain(G, C))),
                            "to_direct": float(np.max(controller_distance(C, direct, OMEGA)))}
            first.append(row)
        Vd = hinf_vertices(plant, w1, times=DENSE_TIMES)
        Kd = polytopic_controller([v.controller for v in Vd], DENSE_TIMES)
        dense = []
        for a, b in zip(DENSE_TIMES[:-1], DENSE_TIMES[1:]):
            tm = 0.5 * (a + b)
            G = plant.system(tm)
            direct = hinf_vertices(plant, w1, times=(tm,))[0].controller
            dense.append({"t": tm, "interpolated": _lm(loop_margins(loop_gain(G, Kd.at(tm)))),
                          "direct": _lm(loop_margins(loop_gain(G, direct))),
                          "to_direct": float(np.max(controller_distance(Kd.at(tm), direct, OMEGA)))})
    rows = [(v["t"], v["gamma"], v["margins"]["grm_db"], v["margins"]["pm_deg"], 100 * v["sse_set1"],
             100 * v["sse_set2"]) for v in verts]
    print_table(rows, ["t s", "gamma", "GRM", "PM", "sse1 %", "sse2 %"], [".0f", ".3f", ".2f", ".2f", ".2f", ".2f"])
    print(f"set 2 frozen: worst GRM {fz.grm_db.max():.2f} dB, min PM {fz.pm_deg.min():.2f} deg; "
          f"sampled at {FLIGHT_RATE:.0f} Hz min PM {at_rate.pm_deg.min():.2f}; allowed rates {allowed}; rule {rule}")
    for k, c in coords.items():
        print(f"{k}: shared {c['shared']}, ratio {min(c['ratio']):.2f}-{max(c['ratio']):.2f}")
    payload = {
        "vertex_times": list(VERTEX_TIMES), "weights": w2.name, "flight_rate": FLIGHT_RATE,
        "set1_chosen_rate": dis1["chosen_rate"], "set2": verts,
        "frozen_times": FROZEN_TIMES.tolist(),
        "frozen": {"stable": fz.stable.tolist(), "grm_db": fz.grm_db.tolist(), "gm_db": fz.gm_db.tolist(),
                   "pm_deg": fz.pm_deg.tolist()},
        "sample_times": list(SAMPLE_TIMES), "n_samples": N_SAMPLES,
        "samples": {"continuous": samp.n_unstable.tolist(), "discrete": {f"{f:.0f}": n for f, n in dsamp.items()}},
        "discrete": {"candidate_rates": list(ss.CANDIDATE_RATES), "sweep_times": SWEEP_TIMES.tolist(),
                     "rates": [_dm(sweep[f]) for f in ss.CANDIDATE_RATES], "at_flight_rate": _dm(at_rate),
                     "convergence": {"t": t_star, "continuous": _lm(cont), "discrete": conv}},
        "speed": {"fly_s": bench["fly_s"], "target_fly_s": bench["target_fly_s"], "rate_hz": 1.0 / bench["dt"]},
        "rule": rule, "coordinates": coords, "shared_ratio": SHARED_RATIO,
        "first_intervals": first, "dense_times": list(DENSE_TIMES), "dense": dense,
        "timing_s": {"nine_designs": t_design, "total": time.perf_counter() - tic},
    }
    out = write_json("data/scheduling_set2.json", payload,
                     provenance(__file__, seeds={"samples": SEED},
                                settings={"n_samples": N_SAMPLES, "delay": DELAY, "flight_rate": FLIGHT_RATE,
                                          "omega": [float(OMEGA[0]), float(OMEGA[-1]), int(OMEGA.size)]}))
    print(f"wrote {out} in {time.perf_counter() - tic:.0f} s")


if __name__ == "__main__":
    main()
