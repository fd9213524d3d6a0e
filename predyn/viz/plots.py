"""PNG plots of predicted motions (angles in degrees, as a person reads them)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from predyn.atomic import atomic_write  # noqa: E402

QUANTITIES = {
    "angle": ("q", "joint angle (deg)", np.degrees),
    "velocity": ("v", "joint velocity (deg/s)", np.degrees),
    "torque": ("tau", "joint torque (N m)", lambda x: x),
}


def save_png(fig, path: Path) -> Path:
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110), mode="wb")
    plt.close(fig)
    return path


def plot_comparison(entries: list[tuple[str, object]], reference, dof: int, title: str,
                    prefix: Path) -> list[Path]:
    """One figure per quantity (angle, velocity, torque) of DOF ``dof``: every labelled
    solution in ``entries`` against the reference motion (dashed black), like the paper's
    Figs. 6-17. Returns the PNG paths ``<prefix>_<quantity>.png``."""
    paths = []
    t_end = max(s.final_time for _, s in entries)
    if reference is not None:
        t_end = max(t_end, reference.final_time)
    for qname, (key, ylabel, conv) in QUANTITIES.items():
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for label, sol in entries:
            t = np.linspace(0, sol.final_time, 400)
            s = sol.sample(t)
            idx = dof if key != "tau" else list(sol.actuated).index(dof)
            ax.plot(t, conv(s[key][idx]), label=label)
        if reference is not None:
            t = np.linspace(0, reference.final_time, 600)
            r = reference.sample(t)
            y = conv(r[key][dof])
            ax.plot(t, y, "k--", label="forward dynamics")
            if key == "tau":
                # Torques of failed measures reach the +-10 N m bounds; keep the true
                # torque's scale readable (as the paper's torque figures do).
                pad = 0.6 * (np.max(y) - np.min(y))
                ax.set_ylim(np.min(y) - pad, np.max(y) + pad)
                ax.text(0.01, 0.01, "curves beyond the frame are clipped",
                        transform=ax.transAxes, fontsize=7, color="0.4")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, t_end)
        ax.set_title(f"{title}: {qname}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        paths.append(save_png(fig, Path(f"{prefix}_{qname}.png")))
    return paths


def plot_solution(solution, reference, out: Path) -> list[Path]:
    """Angle, velocity and torque of every actuated DOF of one solution (one PNG each)."""
    out = Path(out)
    paths = []
    t = np.linspace(0, solution.final_time, 400)
    s = solution.sample(t)
    ref = reference.sample(t) if reference is not None else None
    for qname, (key, ylabel, conv) in QUANTITIES.items():
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        rows = solution.tau_names if key == "tau" else solution.dof_names
        for i, name in enumerate(rows[:12]):
            ax.plot(t, conv(s[key][i]), label=name)
            if ref is not None:
                j = solution.dof_names.index(name)
                ax.plot(t, conv(ref[key][j]), "k--", lw=0.8,
                        label="forward dynamics" if i == 0 else None)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        paths.append(save_png(fig, out / f"{qname}.png"))
    return paths
