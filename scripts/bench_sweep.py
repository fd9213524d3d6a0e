"""Benchmark of ``predyn sweep``: 16 sagittal walks serial vs a 2-worker LocalCluster, and
with vs without continuation.

Usage::

    python scripts/bench_sweep.py [--points 16] [--workers 2] [--out DIR]

* serial: the 16 predictions (speed 1.0 ... 1.6 m/s, step length kept) one after the other in
  this process, each written as a result folder (``predyn.studies.point.predict``), cold;
* cluster: the same 16 as ``run_sweep`` on a LocalCluster of ``--workers`` single-threaded
  processes, every point cold (``--continuation none``); speed-up = serial / cluster wall;
* continuation: the same sweep, each point warm-started from its neighbour along the speed
  (2 chains on 2 workers); iterations per point against the cold ones.

Every process has imported predyn before the clock starts (the serial loop's by running here,
the workers' by ``client.run``); the cluster's start is not timed. The machine's load average
before and after, wall and CPU seconds per point are printed: on a shared machine the other
load decides the speed-up. Prints a table and, last, one JSON line with every figure.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "walk_sagittal.yaml"


def _import_everything() -> None:
    import predyn.studies.point  # noqa: F401
    import predyn.tasks.walk.run  # noqa: F401
    import predyn.viz.gait_plots  # noqa: F401
    import predyn.viz.plots  # noqa: F401


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="keep the result folders here")
    args = ap.parse_args()

    from predyn.cluster import open_client
    from predyn.config.loader import config_from_data
    from predyn.studies.point import predict
    from predyn.studies.sweep import plan, run_sweep

    out = args.out or Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    speeds = [float(x) for x in np.round(np.linspace(1.0, 1.6, args.points), 6)]
    vary = [("speed", speeds)]
    load0 = os.getloadavg()

    t0 = time.perf_counter()
    serial = []
    serial_point_s, serial_cpu_s = [], []
    for p in plan(CONFIG, vary, out / "serial", continuation=None):
        t1, c1 = time.perf_counter(), time.process_time()
        sol = predict(config_from_data(p.data, CONFIG), p.folder).solution
        serial_point_s.append(time.perf_counter() - t1)
        serial_cpu_s.append(time.process_time() - c1)
        serial.append((sol.converged, sol.iterations))
    serial_wall = time.perf_counter() - t0

    runs = {}
    with open_client(workers=args.workers) as client:
        # the serial loop runs in a process that has imported everything; so do the workers
        client.run(_import_everything)
        for name, cont in (("cold", None), ("continuation", "first")):
            pts = plan(CONFIG, vary, out / name, continuation=cont, chains=args.workers)
            t0 = time.perf_counter()
            res = run_sweep(CONFIG, vary, out / name, client, continuation=cont,
                            resume=False, points=pts)
            runs[name] = {"wall_s": time.perf_counter() - t0,
                          "converged": sum(bool(r["converged"]) for r in res.rows),
                          "iterations": [int(r.get("iterations", 0)) for r in res.rows],
                          "point_s": [float(r.get("wall_time_s", 0.0)) for r in res.rows],
                          "cpu_s": [float(r.get("cpu_time_s", 0.0)) for r in res.rows]}
    load1 = os.getloadavg()

    cold, warm = runs["cold"], runs["continuation"]
    figures = {
        "points": args.points, "workers": args.workers, "cores": os.cpu_count(),
        "load_average_before": load0, "load_average_after": load1,
        "serial_wall_s": serial_wall, "serial_converged": sum(c for c, _ in serial),
        "serial_iterations_mean": float(np.mean([i for _, i in serial])),
        "cluster_wall_s": cold["wall_s"], "cluster_converged": cold["converged"],
        "speedup": serial_wall / cold["wall_s"],
        "cold_iterations_mean": float(np.mean(cold["iterations"])),
        "continuation_wall_s": warm["wall_s"], "continuation_converged": warm["converged"],
        "continuation_iterations_mean": float(np.mean(warm["iterations"])),
        "continuation_iterations": warm["iterations"], "cold_iterations": cold["iterations"],
        # per-point wall time inside each run: contention shows as longer points, idle
        # workers as concurrency (sum of point times / wall) below the worker count
        "serial_point_s_mean": float(np.mean(serial_point_s)),
        "cluster_point_s_mean": float(np.mean(cold["point_s"])),
        "cluster_concurrency": float(np.sum(cold["point_s"]) / cold["wall_s"]),
        # CPU seconds per point: the same work in both when the machine's other load only
        # stretches the wall time
        "serial_point_cpu_s_mean": float(np.mean(serial_cpu_s)),
        "cluster_point_cpu_s_mean": float(np.mean(cold["cpu_s"])),
    }
    rows = [("serial, cold (this process)", serial_wall, figures["serial_iterations_mean"],
             figures["serial_converged"]),
            (f"LocalCluster {args.workers} workers, cold", cold["wall_s"],
             figures["cold_iterations_mean"], cold["converged"]),
            (f"LocalCluster {args.workers} workers, continuation", warm["wall_s"],
             figures["continuation_iterations_mean"], warm["converged"])]
    print(f"{args.points} sagittal walks, speed {speeds[0]}-{speeds[-1]} m/s; load average "
          f"before {load0[0]:.2f}, after {load1[0]:.2f} ({os.cpu_count()} cores)")
    print(f"{'run':<38} {'wall s':>8} {'it/point':>9} {'converged':>10}")
    for name, wall, it, ok in rows:
        print(f"{name:<38} {wall:8.1f} {it:9.1f} {ok:>7}/{args.points}")
    print(f"speed-up serial / cluster: {figures['speedup']:.2f}x; s per point: serial "
          f"{figures['serial_point_s_mean']:.2f}, on a worker "
          f"{figures['cluster_point_s_mean']:.2f}; concurrency "
          f"{figures['cluster_concurrency']:.2f} of {args.workers}; CPU s per point: serial "
          f"{figures['serial_point_cpu_s_mean']:.2f}, on a worker "
          f"{figures['cluster_point_cpu_s_mean']:.2f}")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
