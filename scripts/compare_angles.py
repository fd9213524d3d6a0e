"""Leg angles of walk result folders side by side (deg): the slope table of docs/tasks.md.

    python scripts/compare_angles.py level=out/walk up=out/walk_slope down=out/walk_slope_down

Right leg, over the gait cycle from its heel strike (``DIR/cycle``): hip, knee and ankle at
heel strike, the knee's largest flexion in the first 15 % (loading response), the ankle's
least angle (push-off plantarflexion) and the hip's largest flexion. Positive: hip flexion,
knee flexion, ankle dorsiflexion. Prints a table and one JSON line.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from predyn.solution import Solution
from predyn.solution.cycle import CYCLE_DIR

COLUMNS = ("hip_hs", "knee_hs", "ankle_hs", "knee_max_0_15", "ankle_min", "hip_max")


def angles(folder: str, side: str = "right") -> dict[str, float]:
    cycle = Solution.load(f"{folder}/{CYCLE_DIR}")
    t = np.linspace(0.0, cycle.final_time, 201)
    q = np.degrees(cycle.sample(t)["q"])
    hip, knee, ankle = (q[cycle.dof_names.index(f"{side}_{j}_flexion")]
                        for j in ("hip", "knee", "ankle"))
    return dict(zip(COLUMNS, (hip[0], knee[0], ankle[0], knee[:31].max(), ankle.min(),
                              hip.max()), strict=True))


def print_table(rows: dict[str, dict[str, float]], first: str = "walk") -> None:
    """A markdown table of ``rows`` (name -> column -> value, deg) and one JSON line."""
    cols = list(next(iter(rows.values())))
    print(f"| {first} | " + " | ".join(cols) + " |")
    print("|---" * (len(cols) + 1) + "|")
    for name, r in rows.items():
        print(f"| {name} | " + " | ".join(f"{r[c]:.1f}" for c in cols) + " |")
    print(json.dumps(rows))


def named_folders(argv: list[str]) -> list[tuple[str, str]]:
    """``name=DIR`` arguments as (name, DIR); a bare DIR names itself."""
    return [(name, folder or name) for name, _, folder in (a.partition("=") for a in argv)]


def main(argv: list[str]) -> int:
    print_table({name: {k: float(v) for k, v in angles(folder).items()}
                 for name, folder in named_folders(argv)})
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
