"""Swing-side compensations of a stride against another (deg): the brace table of docs/tasks.md.

    python scripts/compare_sides.py normal=out/stride brace=out/stride_knee_brace

Over the named side's swing (``--side right``, the middle of its swing: 65-95 % of the cycle
from its heel strike, the stride's own time), per stride: the side's largest hip abduction
(circumduction), the pelvis list toward it (hip hiking: its side up), the other ankle's least
angle (vaulting: plantarflexion in its mid-stance) and the side's largest knee flexion.
Positive: hip adduction, knee flexion, ankle dorsiflexion, pelvis list raising the left side.
Prints a table and one JSON line.
"""

from __future__ import annotations

import sys

import numpy as np
from compare_angles import named_folders, print_table  # scripts/: run from there

from predyn.solution import Solution

WINDOW = (0.65, 0.95)  # fraction of the stride: the middle of the leading side's swing


def figures(folder: str, side: str = "right") -> dict[str, float]:
    sol = Solution.load(folder)
    other = "left" if side == "right" else "right"
    t = np.linspace(0.0, sol.final_time, 401)
    q = np.degrees(sol.sample(t)["q"])
    n = sol.dof_names
    w = (t >= WINDOW[0] * sol.final_time) & (t <= WINDOW[1] * sol.final_time)
    hiking_sign = -1.0 if side == "right" else 1.0  # list > 0 raises the left side

    def over(dof: str, fn, sign: float = 1.0) -> float:  # noqa: ANN001
        return float(fn(sign * q[n.index(dof)][w])) if dof in n else float("nan")

    return {
        "hip_abduction_max": over(f"{side}_hip_adduction", np.max, -1.0),
        "pelvis_hiking_max": over("pelvis_list", np.max, hiking_sign),
        "other_ankle_min": over(f"{other}_ankle_flexion", np.min),
        "knee_max": over(f"{side}_knee_flexion", np.max),
    }


def main(argv: list[str]) -> int:
    print_table({name: figures(folder) for name, folder in named_folders(argv)}, "stride")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
