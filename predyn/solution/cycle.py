"""The full gait cycle of a symmetric step: the step, then its mirror image."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from predyn.solution.solution import SOLUTION_FILE, Solution

#: subfolder of a prediction folder that holds the full gait cycle.
CYCLE_DIR = "cycle"


def cycle_folder(folder: Path, step: bool = False) -> Path:
    """The folder whose solution is the motion to show or export: ``folder/cycle`` when it holds
    one (unless ``step``), else ``folder``."""
    cycle = Path(folder) / CYCLE_DIR
    if not step and (cycle / SOLUTION_FILE).is_file():
        return cycle
    return Path(folder)


def full_cycle(step: Solution, mirror: object, shift: np.ndarray,
               control_mirror=None) -> Solution:  # noqa: ANN001
    """The gait cycle: the step, then its mirror image moved by ``shift`` (nq,: the step's
    displacement, L e_x on level ground; m) and by T in time.

    The second half's points continue the collocation pattern (node, midpoint, node, ...), so
    the cycle is a valid :class:`Solution` with 4N+1 points whose ``sample`` works over
    [0, 2T]. ``control_mirror(name, u) -> u'`` mirrors force-element unknowns (contact forces
    swap feet, lateral components change sign); without it controls are dropped.
    """
    T = step.final_time
    shift = np.asarray(shift, float)
    act = step.actuated

    def cat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.concatenate([a, b[:, 1:]], axis=1)

    tau_m = mirror.mirror_v(step.tau_full())[act]
    controls = {}
    if control_mirror is not None:
        for name, u in step.controls.items():
            controls[name] = cat(u, control_mirror(name, u))
    return Solution(
        t=np.concatenate([step.t, step.t[1:] + T]),
        q=cat(step.q, mirror.mirror_q(step.q) + shift[:, None]),
        v=cat(step.v, mirror.mirror_v(step.v)), a=cat(step.a, mirror.mirror_v(step.a)),
        tau=cat(step.tau, tau_m), dof_names=list(step.dof_names),
        tau_names=list(step.tau_names), controls=controls,
        translations=list(step.translations), model_path=step.model_path,
        root=step.root, converged=step.converged, status=step.status,
        objective=2 * step.objective, iterations=step.iterations,
        solve_time_s=step.solve_time_s, summary={"of": "gait cycle (step + mirrored step)"})
