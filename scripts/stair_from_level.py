"""A 55-DOF stair climbed from the library's level gait, stage by stage (an experiment).

    python scripts/stair_from_level.py [configs/stair_step.yaml] [OUT_PREFIX]

Stages, each warm-started from the one before (``predyn.studies.point.predict`` with
``start=``): level walking at the stair's speed and step from the shipped library gait, a
0.03 m stair, the config's stair. It tests whether a start inside the hanging-arms basin keeps
the arms down on the stair (`predyn predict configs/stair_step.yaml`, which starts from the
sagittal stage, ends with them raised: docs/tasks.md). Prints one line per stage (status,
iterations, objective, wall, right shoulder abduction range in deg) and one JSON line.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import yaml

from predyn.config.loader import config_from_data
from predyn.solution import Solution
from predyn.studies.point import predict
from predyn.tasks.walk.library import LIBRARY, entries
from predyn.tasks.walk.run import STAIR_FIRST_RISE


def main(argv: list[str]) -> int:
    path = Path(argv[0] if argv else "configs/stair_step.yaml").resolve()
    prefix = argv[1] if len(argv) > 1 else "out/stair_from_level"
    data = yaml.safe_load(path.read_text())
    data["model"] = str((path.parent / data["model"]).resolve())
    rise = float(data["ground"]["rise"])
    prev: Solution = entries(LIBRARY)[0].solution
    rows = []
    for stage, ground in (("level", {"kind": "flat"}),
                          ("low", {"kind": "stairs", "rise": STAIR_FIRST_RISE}),
                          ("stair", {"kind": "stairs", "rise": rise})):
        data["ground"] = ground
        cfg = config_from_data(data, path)
        t0 = time.perf_counter()
        out = Path(f"{prefix}_{stage}")
        sol = predict(cfg, out=out, start=prev).solution
        summary = json.loads((out / "summary.json").read_text())
        abd = summary["joint_range_deg"].get("right_shoulder_abduction", [float("nan")] * 2)
        row = {"stage": stage, "status": sol.status, "iterations": sol.iterations,
               "objective": sol.objective, "wall_s": time.perf_counter() - t0,
               "shoulder_abduction_deg": abd,
               "nosing_clearance_m": summary.get("nosing_clearance_m")}
        rows.append(row)
        print(f"{stage}: {sol.status}, {sol.iterations} iterations, objective "
              f"{sol.objective:.5f}, {row['wall_s']:.0f} s, shoulder abduction "
              f"{abd[0]:.0f}..{abd[1]:.0f} deg", flush=True)
        if not sol.converged:
            break
        prev = sol
    print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
