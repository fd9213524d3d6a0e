"""PNG plots of a predicted gait cycle: sagittal joint angles and torques, GRF, CoP path.

Everything over the gait cycle in percent (0 % = heel strike of the leading foot), angles in
degrees, torques in N m, forces in body weights (BW).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from predyn.viz.plots import plt, save_png  # plots selects the Agg backend first

JOINTS = ("hip_flexion", "knee_flexion", "ankle_flexion")
LABELS = {"hip_flexion": "hip flexion", "knee_flexion": "knee flexion",
          "ankle_flexion": "ankle dorsiflexion"}
#: Margins of each figure (fractions of its size), fixed: matplotlib's tight layout measures
#: every label's extent (scripts/bench_figures.py: these four figures and the validation
#: figure 1.9 s against 2.9 s with it).
FIXED_MARGINS = {
    "panels_3": {"left": 0.065, "right": 0.99, "bottom": 0.15, "top": 0.91, "wspace": 0.2},
    "grf": {"left": 0.08, "right": 0.99, "bottom": 0.15, "top": 0.91, "wspace": 0.28},
    "cop": {"left": 0.1, "right": 0.98, "bottom": 0.13, "top": 0.92, "wspace": 0.35},
}


def _fine(solution, n: int = 400) -> tuple[np.ndarray, dict[str, np.ndarray]]:  # noqa: ANN001
    t = np.linspace(0.0, solution.final_time, n)
    return t, solution.sample(t)


def _joint_panels(pct: np.ndarray, names: list[str], values: np.ndarray, side: str,
                  suffix: str, ylabel: str, path: Path) -> Path:
    """One panel per sagittal joint: ``side`` solid, the other leg dashed."""
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
    other = "left" if side == "right" else "right"
    for ax, joint in zip(axes, JOINTS, strict=True):
        for sd, style in ((side, "-"), (other, "--")):
            n = f"{sd}_{joint}"
            if n in names:
                ax.plot(pct, values[names.index(n)], style, label=sd)
        ax.set_title(LABELS[joint] + suffix)
        ax.set_xlabel("gait cycle (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(ylabel)
    axes[0].legend()
    fig.subplots_adjust(**FIXED_MARGINS["panels_3"])
    return save_png(fig, path)


def plot_gait(cycle, out: str | Path, body_weight: float, side: str = "right",  # noqa: ANN001
              outlines: dict[str, np.ndarray] | None = None) -> list[Path]:
    """Write ``gait_angles.png``, ``gait_torques.png``, ``gait_grf.png``, ``gait_cop.png``.

    ``cycle`` is the gait-cycle :class:`~predyn.solution.Solution` with extras ``grf_<side>``
    and ``cop_<side>``; ``side`` is the leg shown (its heel strikes at 0 %); ``outlines`` the
    (2, n) sole points of each foot at q = 0, drawn under the CoP path.
    """
    out = Path(out)
    paths = []
    t, s = _fine(cycle)
    pct = 100 * t / cycle.final_time
    names = cycle.dof_names

    paths.append(_joint_panels(pct, names, np.degrees(s["q"]), side, "", "angle (deg)",
                               out / "gait_angles.png"))
    paths.append(_joint_panels(pct, cycle.tau_names, s["tau"], side, " torque",
                               "torque (N m)", out / "gait_torques.png"))

    tp = 100 * cycle.t / cycle.final_time
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for sd, style in ((side, "-"), ("left" if side == "right" else "right", "--")):
        g = cycle.extras.get(f"grf_{sd}")
        if g is None:
            continue
        axes[0].plot(tp, g[2] / body_weight, style, label=sd)
        axes[1].plot(tp, g[0] / body_weight, style, label=sd)
    axes[0].set_title("vertical GRF")
    axes[1].set_title("fore-aft GRF")
    for ax in axes:
        ax.set_xlabel("gait cycle (%)")
        ax.set_ylabel("force (BW)")
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.subplots_adjust(**FIXED_MARGINS["grf"])
    paths.append(save_png(fig, out / "gait_grf.png"))

    fig, axes = plt.subplots(1, 2, figsize=(8, 3.6))
    for ax, sd in zip(axes, ("left", "right"), strict=True):
        cop = cycle.extras.get(f"cop_{sd}_sole", cycle.extras.get(f"cop_{sd}"))
        if cop is None:
            continue
        if outlines is not None and sd in outlines:
            hull = _hull(outlines[sd].T)
            ax.fill(hull[:, 0], hull[:, 1], color="0.85", label="contact points' hull")
            ax.plot(outlines[sd][0], outlines[sd][1], "k+", label="contact points")
        valid = ~np.isnan(cop[0])
        ax.plot(cop[0][valid], cop[1][valid], ".-", label="CoP")
        ax.set_title(f"{sd} foot CoP (sole coordinates)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.subplots_adjust(**FIXED_MARGINS["cop"])
    paths.append(save_png(fig, out / "gait_cop.png"))
    return paths


def _hull(points: np.ndarray) -> np.ndarray:
    from scipy.spatial import ConvexHull, QhullError

    try:
        h = ConvexHull(points)
        return points[h.vertices]
    except QhullError:
        return points
