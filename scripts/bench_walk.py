"""Benchmark of the walk prediction: cold run, repeated run, warm-started re-solve, mesh sweep.

Usage::

    OMP_NUM_THREADS=1 python scripts/bench_walk.py [--nodes 10 20 40] [--full55] [--max-iter N]

* cold: ``predyn predict configs/walk_sagittal.yaml`` in a fresh process (wall time, s);
* repeat: the same solve again in this process (no compiled-code cache is used by the walk, so
  "warm cache" = a second identical run);
* warm start: the speed changed by +0.05 m/s (step length kept), started from the previous
  solution stretched to the new step time (``Solution.resampled_guess``, ``Study.solve(...,
  warm_start=True)``);
* mesh sweep: the sagittal walk with 10/20/40 intervals (variables, iterations, solve time);
* ``--full55``: the 55-DOF walk exactly as the README runs it (``predyn predict
  configs/walk.yaml`` in a fresh process: sagittal stage, then the 55-DOF solve), then a
  warm-started 55-DOF re-solve at +0.05 m/s from its solution.

Peak memory is the largest resident set of the child processes so far (``ru_maxrss``).

Prints a table and, last, one JSON line with every figure.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402

from predyn.config import load_config  # noqa: E402
from predyn.studies import walk  # noqa: E402


def _config(base: Path, tmp: Path, **changes: object) -> Path:
    data = yaml.safe_load(base.read_text())
    model = data.get("model")
    if isinstance(model, str):
        data["model"] = str((base.parent / model).resolve())
    for key, value in changes.items():
        section, _, field = key.partition(".")
        if field:
            data.setdefault(section, {})[field] = value
        else:
            data[section] = value
    data.setdefault("solver", {})["progress_every"] = 0
    path = tmp / f"bench_{abs(hash(json.dumps(changes, sort_keys=True)))}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _solve(path: Path, out: Path, guess_from=None):  # noqa: ANN001
    t0 = time.perf_counter()
    cfg = load_config(path)
    pred = walk.build(cfg, out, log=None)
    guess = walk.kinematic_guess(pred)
    if guess_from is not None:
        guess = guess_from.resampled_guess(pred.step_time)
    sol = pred.study.solve(guess, warm_start=guess_from is not None)
    sol, _ = walk.postprocess(pred, sol, None, t0)
    return sol, time.perf_counter() - t0


def _cli(path: Path, out: Path) -> tuple[float, int, dict, float]:
    """``predyn predict path --out out`` in a fresh process: wall s, exit code, summary, MB."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "predyn", "predict", str(path), "--out",
                           str(out), "--quiet", "--no-html"], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").is_file() \
        else {}
    rss_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    return wall, proc.returncode, summary, rss_mb


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, nargs="*", default=[10, 20, 40])
    ap.add_argument("--full55", action="store_true", help="also time the 55-DOF walk")
    ap.add_argument("--max-iter", type=int, default=3000)
    args = ap.parse_args()
    figures: dict[str, object] = {"omp_num_threads": os.environ.get("OMP_NUM_THREADS")}
    rows: list[tuple[str, str, str, str, str]] = []
    sag = ROOT / "configs" / "walk_sagittal.yaml"
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        path = _config(sag, tmp, **{"solver.max_iterations": args.max_iter})
        cold, rc, summ, rss = _cli(path, tmp / "cold")
        figures["cold_wall_s"] = cold
        figures["cold_exit"] = rc
        figures["cold_iterations"] = summ.get("iterations")
        figures["cold_peak_rss_mb"] = rss
        rows.append(("cold CLI (sagittal)", str(summ.get("iterations", "-")),
                     f"{summ.get('solve_time_s', float('nan')):.1f}", f"{cold:.1f}",
                     "ok" if rc == 0 else f"exit {rc}"))

        first, wall = _solve(path, tmp / "repeat")
        figures["repeat"] = {"wall_s": wall, "solve_s": first.solve_time_s,
                             "iterations": first.iterations, "converged": first.converged}
        rows.append(("repeat (sagittal)", str(first.iterations), f"{first.solve_time_s:.1f}",
                     f"{wall:.1f}", str(first.converged)))

        v = float(first.summary["speed_m_s"]) + 0.05
        path2 = _config(sag, tmp, speed=v, **{"solver.max_iterations": args.max_iter})
        warm, wall = _solve(path2, tmp / "warm", guess_from=first)
        cold2, wall_c = _solve(path2, tmp / "cold2")
        figures["warm_start"] = {"speed_m_s": v, "wall_s": wall, "solve_s": warm.solve_time_s,
                                 "iterations": warm.iterations, "converged": warm.converged,
                                 "from_pattern_iterations": cold2.iterations,
                                 "from_pattern_solve_s": cold2.solve_time_s}
        rows.append((f"warm start {v:.2f} m/s", str(warm.iterations),
                     f"{warm.solve_time_s:.1f}", f"{wall:.1f}", str(warm.converged)))
        rows.append(("  same from pattern", str(cold2.iterations),
                     f"{cold2.solve_time_s:.1f}", f"{wall_c:.1f}", str(cold2.converged)))

        sweep = []
        for n in args.nodes:
            p = _config(sag, tmp, **{"transcription.nodes": n,
                                     "solver.max_iterations": args.max_iter})
            sol, wall = _solve(p, tmp / f"n{n}")
            sweep.append({"nodes": n, "iterations": sol.iterations,
                          "solve_s": sol.solve_time_s, "wall_s": wall,
                          "converged": sol.converged,
                          "s_per_iteration": sol.solve_time_s / max(sol.iterations, 1)})
            rows.append((f"sagittal N={n}", str(sol.iterations), f"{sol.solve_time_s:.1f}",
                         f"{wall:.1f}", str(sol.converged)))
        figures["sagittal_nodes"] = sweep

        if args.full55:
            p = _config(ROOT / "configs" / "walk.yaml", tmp,
                        **{"solver.max_iterations": args.max_iter})
            wall, rc, summ, rss = _cli(p, tmp / "h55")
            its = summ.get("iterations") or 0
            figures["human55"] = {"nodes": summ.get("nodes"), "iterations": its,
                                  "solve_s": summ.get("solve_time_s"), "wall_s": wall,
                                  "exit": rc, "converged": summ.get("converged"),
                                  "status": summ.get("status"), "objective": summ.get("objective"),
                                  "s_per_iteration": (summ.get("solve_time_s") or 0) / max(its, 1),
                                  "peak_rss_mb": rss}
            rows.append((f"human55 N={summ.get('nodes')} (CLI)", str(its),
                         f"{summ.get('solve_time_s', float('nan')):.1f}", f"{wall:.1f}",
                         str(summ.get("converged"))))
            if summ.get("converged"):
                from predyn.solution import Solution

                v55 = float(summ["speed_m_s"]) + 0.05
                p2 = _config(ROOT / "configs" / "walk.yaml", tmp, speed=v55,
                             **{"solver.max_iterations": args.max_iter})
                warm, wall = _solve(p2, tmp / "h55warm", guess_from=Solution.load(tmp / "h55"))
                figures["human55_warm_start"] = {
                    "speed_m_s": v55, "wall_s": wall, "solve_s": warm.solve_time_s,
                    "iterations": warm.iterations, "converged": warm.converged,
                    "s_per_iteration": warm.solve_time_s / max(warm.iterations, 1)}
                rows.append((f"human55 warm {v55:.2f} m/s", str(warm.iterations),
                             f"{warm.solve_time_s:.1f}", f"{wall:.1f}", str(warm.converged)))

    print(f"{'run':28s} {'iter':>6s} {'solve s':>8s} {'wall s':>8s}  converged")
    for r in rows:
        print(f"{r[0]:28s} {r[1]:>6s} {r[2]:>8s} {r[3]:>8s}  {r[4]}")
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
