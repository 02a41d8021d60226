#!/usr/bin/env python3
"""Benchmark of the Python package against the CLI, and of Dask scale-out.

Measures, on the bundled design scenario (paper_case_irregular.json, time-domain evaluator,
600 s per design):

1. the per-design cost of the Python paths over the CLI's in-process evaluation, one core:
   `ridecontrol optimize --threads 1` against `ridecontrol.optimize(map=builtins.map)`
   (every batch through Python) and `ridecontrol.dask.optimize` on a one-worker
   LocalCluster, at the batch size each one chooses;
2. the speed-up from 1 to 2 Dask workers (LocalCluster, one thread and one rayon thread per
   worker) on a 2,000-design study: `ridecontrol.dask.evaluate` of 2,000 random designs and
   `ridecontrol.dask.optimize` with pop 50 x 40 generations.

Every figure is repeated (`--repeats`); the report gives the median and the range. The
machine's load (`os.getloadavg`) is printed before each measurement: the figures mean
something only on an otherwise idle machine.

    python tools/bench_python.py [--repeats 3] [--out bench.json] [--cli target/release/ridecontrol]

Needs the package installed (`pip install .`) and distributed.
"""

import argparse
import builtins
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCN = ROOT / "scenarios" / "paper_case_irregular.json"


def load():
    return "%.2f %.2f %.2f" % os.getloadavg()


def summary(xs):
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "runs": xs}


def cli_per_design(cli, pop, gens, seed):
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run(
            [cli, "optimize", str(SCN), "--pop", str(pop), "--generations", str(gens),
             "--seed", str(seed), "--threads", "1", "--out-dir", f"{d}/o"],
            capture_output=True, text=True, check=True,
        ).stdout
    m = re.search(r"= (\d+) evaluations .* ([0-9.]+) s \(", out)
    evals, wall = int(m.group(1)), float(m.group(2))
    return wall / evals


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cli", default=str(ROOT / "target" / "release" / "ridecontrol"))
    ap.add_argument("--designs", type=int, default=2000)
    ap.add_argument("--out", default=None)
    ap.add_argument("--skip-overhead", action="store_true")
    ap.add_argument("--skip-scaling", action="store_true")
    args = ap.parse_args()

    os.environ["RAYON_NUM_THREADS"] = "1"
    import numpy as np
    from distributed import Client

    import ridecontrol as rc
    import ridecontrol.dask as rcd

    report = {"cpu": "AMD EPYC Zen 5, 2 vCPU", "build": rc.build_info()}
    scn = rc.load_scenario(SCN)
    pop, gens, seed = 50, 10, 1

    if not args.skip_overhead:
        cli_t, py_t, py_b, dk_t, dk_b = [], [], [], [], []
        with rcd.local_cluster(n_workers=1, silence_logs=40) as c1, Client(c1) as client:
            for _ in range(args.repeats):
                print(f"[load {load()}] CLI --threads 1, pop {pop} x {gens}", flush=True)
                cli_t.append(cli_per_design(args.cli, pop, gens, seed))
                print(f"[load {load()}] Python map=builtins.map", flush=True)
                r = rc.optimize(scn, pop, gens, seed, map=builtins.map)
                py_t.append(r.wall_s / r.evaluations)
                py_b.append(r.batch_size)
                print(f"[load {load()}] Dask, 1 worker", flush=True)
                r = rcd.optimize(client, scn, pop, gens, seed)
                dk_t.append(r.wall_s / r.evaluations)
                dk_b.append(r.cluster["batch_size"])
        ov = lambda ts: [t / c - 1.0 for t, c in zip(ts, cli_t)]
        report["per_design"] = {
            "cli_threads1_s": summary(cli_t),
            "python_map_s": summary(py_t),
            "python_map_batch": py_b,
            "python_map_overhead": summary(ov(py_t)),
            "dask_1worker_s": summary(dk_t),
            "dask_1worker_batch": dk_b,
            "dask_1worker_overhead": summary(ov(dk_t)),
        }
        print(json.dumps(report["per_design"], indent=1), flush=True)

    if not args.skip_scaling:
        rng = np.random.default_rng(7)
        st = rc.study(scn)
        lo, hi = np.array(st.bounds).T
        designs = lo + (hi - lo) * rng.random((args.designs, len(lo)))
        res = {}
        for n in (1, 2):
            ev, op, batches = [], [], []
            with rcd.local_cluster(n_workers=n, silence_logs=40) as cl, Client(cl) as client:
                for _ in range(args.repeats):
                    print(f"[load {load()}] Dask evaluate {args.designs} designs, {n} worker(s)", flush=True)
                    t0 = time.perf_counter()
                    e = rcd.evaluate(client, scn, designs)
                    ev.append(time.perf_counter() - t0)
                    batches.append(e["cluster"]["batch_size"])
                    print(f"[load {load()}] Dask optimize pop 50 x 40, {n} worker(s)", flush=True)
                    r = rcd.optimize(client, scn, 50, 40, seed)
                    op.append(r.wall_s)
            res[n] = {"evaluate_s": summary(ev), "optimize_s": summary(op), "batch": batches,
                      "optimize_evaluations": r.evaluations}
        report["scaling"] = {
            "workers": res,
            "evaluate_speedup": summary([a / b for a, b in zip(res[1]["evaluate_s"]["runs"], res[2]["evaluate_s"]["runs"])]),
            "optimize_speedup": summary([a / b for a, b in zip(res[1]["optimize_s"]["runs"], res[2]["optimize_s"]["runs"])]),
        }
        print(json.dumps(report["scaling"], indent=1), flush=True)

    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    sys.exit(main())
