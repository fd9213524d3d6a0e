"""Solve the library gaits cold from their configs and store them in predyn/data/gaits/.

    python scripts/build_gait_library.py [--only NAME]

Each entry is the best solution found of its config's problem among these starts:

- ``cold``: ``predyn predict CONFIG --cold`` (the config's own start, without the library);
- ``library``: the config solved warm from the library's current entry, if there is one;
- ``arms-down``: from the best of those, the same problem with the arms held down (declared
  ranges: shoulder abduction -10..30 deg, elbow flexion 0..60 deg) solved warm, then the
  config's problem (arms free) solved warm from that. The iterates of a 55-DOF solve raise
  the arms early and keep them up; hanging arms are a better optimum of the same problem
  (lower objective), which this continuation reaches. Nothing of it stays in the problem.

The solve with the lowest objective is kept (all solve the same problem, whose measure does
not depend on the start), then polished: solved warm from itself, so that its IPOPT
multipliers belong to the NLP a walk started from it builds (scaled from the entry). Kept as
``solution.npz`` + ``summary.json`` + ``multipliers.npz`` (see predyn.tasks.walk.library):
the library only ever improves. ``--polish``: only that last step, on the current entries.
Prints a table and ends with one JSON line.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from predyn.config import load_config
from predyn.config.loader import config_from_data, read_yaml
from predyn.solution import Solution
from predyn.tasks.walk import run as walk
from predyn.tasks.walk.library import LIBRARY, MULTIPLIERS, SCALES

ROOT = Path(__file__).resolve().parents[1]
#: library name -> config it is solved from
GAITS = {"human55_walk_1.3": ROOT / "configs" / "walk.yaml"}
#: the declared arm ranges of the arms-down continuation (deg; each applies to both sides)
ARMS_DOWN = {"left_shoulder_abduction": [-10.0, 30.0], "left_elbow_flexion": [0.0, 60.0]}


def warm(config: Path, start: Solution, out: Path, joint_ranges: dict | None = None):
    """The config (with other joint ranges if given) solved warm from ``start``."""
    data = read_yaml(config)
    if joint_ranges is not None:
        data["joint_ranges"] = joint_ranges
    cfg = config_from_data(data, config)
    pred = walk.build(cfg, out, log=sys.stdout)
    step = pred.study.solve(start.resampled_guess(pred.step_time), warm_start=True,
                            keep_failed=out)
    step, _ = walk.postprocess(pred, step, out, time.perf_counter())
    return step


def polish(name: str, config: Path, dest: Path) -> dict[str, object]:
    """Re-solve the entry warm from itself and store that solve and its multipliers."""
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "polish"
        step = warm(config, Solution.load(dest), out)
        row = {"name": name, "start": "polish", "converged": step.converged,
               "status": step.status, "iterations": step.iterations,
               "wall_s": round(time.perf_counter() - t0, 1), "objective": step.objective}
        print(f"{name:20s} polish     {step.status:28s} {step.iterations:4d} it "
              f"{row['wall_s']:7.1f} s objective {step.objective:.4f}", flush=True)
        if step.converged and step.multipliers is not None:
            # the polish's start gave its NLP's scales: kept beside, so that a walk started
            # from the entry builds the very NLP the multipliers belong to
            scales = Path(tmp) / SCALES
            scales.mkdir()
            shutil.copy2(dest / "solution.npz", scales / "solution.npz")
            shutil.copy2(dest / "summary.json", scales / "summary.json")
            for f in ("solution.npz", "summary.json"):
                shutil.copy2(out / f, dest / f)
            np.savez(dest / MULTIPLIERS, **step.multipliers)
            if (dest / SCALES).exists():
                shutil.rmtree(dest / SCALES)
            shutil.copytree(scales, dest / SCALES)
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", choices=sorted(GAITS))
    ap.add_argument("--polish", action="store_true",
                    help="only re-solve each current entry warm from itself (multipliers)")
    args = ap.parse_args(argv)
    rows = []
    for name, config in GAITS.items():
        if args.only and name != args.only:
            continue
        dest = LIBRARY / name
        if args.polish:
            if (dest / "solution.npz").is_file():
                rows.append(polish(name, config, dest))
            continue
        with tempfile.TemporaryDirectory() as tmp:
            runs = {}

            def record(start: str, step, out: Path, t0: float, name: str = name,
                       runs: dict = runs) -> None:
                row = {"name": name, "start": start, "converged": step.converged,
                       "status": step.status, "iterations": step.iterations,
                       "wall_s": round(time.perf_counter() - t0, 1),
                       "objective": step.objective, "effort": step.summary.get("effort")}
                rows.append(row)
                print(f"{name:20s} {start:10s} {step.status:28s} {step.iterations:4d} it "
                      f"{row['wall_s']:7.1f} s objective {step.objective:.4f}", flush=True)
                if step.converged:
                    runs[start] = (step.objective, out)

            t0 = time.perf_counter()
            out = Path(tmp) / "cold"
            record("cold", walk.run(load_config(config), out, log=sys.stdout, cold=True), out,
                   t0)
            if (dest / "solution.npz").is_file():
                t0 = time.perf_counter()
                out = Path(tmp) / "library"
                record("library", warm(config, Solution.load(dest), out), out, t0)
            if runs:
                t0 = time.perf_counter()
                base = Solution.load(min(runs.values())[1])
                held = warm(config, base, Path(tmp) / "held", ARMS_DOWN)
                if held.converged:
                    out = Path(tmp) / "arms-down"
                    record("arms-down", warm(config, held, out), out, t0)
            if not runs:
                print(f"{name}: no converged solve; library unchanged")
                continue
            best, (objective, out) = min(runs.items(), key=lambda kv: kv[1][0])
            if dest.exists():
                shutil.rmtree(dest)
            dest.mkdir(parents=True)
            for f in ("solution.npz", "summary.json"):
                shutil.copy2(out / f, dest / f)
            print(f"{name}: kept the {best} solve (objective {objective:.4f})")
        rows.append(polish(name, config, dest))
    print(json.dumps({"library": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
