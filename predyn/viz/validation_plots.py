"""The validation figure: predicted gait curves over normative mean +/- SD bands.

Reads the result dict of :func:`predyn.validation.compare_folder` (curves in the norms'
units: degrees, body weights, N m/kg, over 0-100 % of the cycle from heel strike) and nothing
else, so it knows nothing of how the curves were made.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from predyn.viz.plots import plt, save_png  # plots selects the Agg backend first

#: Panels in reading order: sagittal angles, pelvis, forces, moments, arms.
PANELS = (
    ("hip_flexion", "hip flexion"), ("knee_flexion", "knee flexion"),
    ("ankle_dorsiflexion", "ankle dorsiflexion"), ("pelvic_tilt", "pelvic tilt (anterior +)"),
    ("pelvic_obliquity", "pelvic obliquity (up +)"),
    ("pelvic_rotation", "pelvic rotation (forward +)"),
    ("vgrf_bw", "vertical GRF"), ("apgrf_bw", "fore-aft GRF (anterior +)"),
    ("hip_extensor_moment", "hip moment (extensor +)"),
    ("knee_extensor_moment", "knee moment (extensor +)"),
    ("ankle_plantarflexor_moment", "ankle moment (plantarflexor +)"),
    ("shoulder_flexion", "shoulder flexion"), ("shoulder_abduction", "shoulder abduction"),
    ("elbow_flexion", "elbow flexion"),
)
UNIT_LABEL = {"deg": "deg", "BW": "body weights", "N m/kg": "N m/kg"}
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:red")


def plot_validation(result: dict[str, object], path: str | Path) -> Path:
    """Write the figure (one panel per curve; bands: normative mean +/- 1 SD, light: 2 SD)."""
    curves = result["curves"]
    fig, axes = plt.subplots(4, 4, figsize=(13, 9.5))
    sets: dict[str, str] = {}
    with_sd: set[str] = set()
    r_primary = result["summary"]["curve_r"].get(result["summary"]["primary_set"], {})
    for ax, (name, title) in zip(axes.flat, PANELS, strict=False):
        c = curves.get(name)
        if c is None:
            continue
        for comp in c["comparisons"]:
            color = COLORS[list(sets).index(comp["set"]) % len(COLORS)] if comp["set"] in sets \
                else COLORS[len(sets) % len(COLORS)]
            sets.setdefault(comp["set"], comp["label"])
            if comp["sd"] is not None:
                with_sd.add(comp["set"])
            pct, mean = np.asarray(comp["pct"]), np.asarray(comp["mean"])
            if comp["sd"] is not None:
                sd = np.asarray(comp["sd"])
                ax.fill_between(pct, mean - 2 * sd, mean + 2 * sd, color=color, alpha=0.10,
                                lw=0)
                ax.fill_between(pct, mean - sd, mean + sd, color=color, alpha=0.25, lw=0)
            ax.plot(pct, mean, color=color, lw=0.8, ls="--")
        if c["available"]:
            ax.plot(c["pct"], c["predicted"], color="k", lw=1.6)
            if name in r_primary:
                title += f"  (r = {r_primary[name]:.2f})"
        else:
            ax.text(0.5, 0.5, "not in this model", transform=ax.transAxes, ha="center",
                    color="0.4")
        ax.set_title(title, fontsize=9)
        ax.set_xlim(0, 100)
        ax.set_ylabel(UNIT_LABEL.get(c["unit"], c["unit"]), fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(PANELS):]:
        ax.axis("off")
    legend = axes.flat[len(PANELS)]
    legend.plot([], [], color="k", lw=1.6, label="predicted")
    for k, (sid, label) in enumerate(sets.items()):
        legend.fill_between([], [], [], color=COLORS[k % len(COLORS)], alpha=0.3,
                            label=f"{label}: mean +/- 1, 2 SD" if sid in with_sd
                            else f"{label}: mean (no SD)")
    legend.legend(loc="center", fontsize=8, frameon=False)
    s = result["summary"]
    fig.suptitle(f"{result.get('name') or result['folder']}: {s['features_within_2sd']}/"
                 f"{s['features_judged']} features within 2 SD; {result['side']} limb, "
                 "0 % = its heel strike (from the forces)", fontsize=11)
    for ax in axes[-1]:
        ax.set_xlabel("gait cycle (%)", fontsize=8)
    # fixed margins: the tight layout measures every label's extent (gait_plots'
    # FIXED_MARGINS; scripts/bench_figures.py)
    fig.subplots_adjust(left=0.045, right=0.99, bottom=0.05, top=0.93, wspace=0.28,
                        hspace=0.42)
    return save_png(fig, Path(path))
