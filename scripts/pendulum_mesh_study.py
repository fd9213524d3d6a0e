"""Mesh study of the pendulum predictions: objective and errors against the number of intervals.

    python scripts/pendulum_mesh_study.py

Prints a table and a final JSON line.
"""

from __future__ import annotations

import json
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

from predyn.studies.pendulum import case_config, default_config_dir  # noqa: E402
from predyn.tasks.trajectory.build import build  # noqa: E402

NODES = (20, 40, 80, 160)


def main() -> None:
    rows = []
    print(f"{'case':>4} {'N':>4} {'objective':>12} {'angle %':>9} {'torque %':>9}")
    for case in (1, 2, 4):
        base = case_config(case, default_config_dir())
        for n in NODES:
            cfg = base.model_copy(update={"transcription": base.transcription.model_copy(
                update={"nodes": n})})
            sol = build(cfg, log=None).run()
            s = sol.summary
            rows.append({"case": case, "nodes": n, "objective": sol.objective,
                         "angle_error": s["angle_error"], "torque_error": s["torque_error"]})
            print(f"{case:>4} {n:>4} {sol.objective:12.7g} {100 * s['angle_error']:9.4f} "
                  f"{100 * s['torque_error']:9.4f}")
    print(json.dumps({"pendulum_mesh_study": rows}))


if __name__ == "__main__":
    main()
