"""Benchmark of a walk's figures: the four gait figures and the validation figure drawn
over a result folder, with the shipped fixed margins against matplotlib's tight layout.

Usage::

    OMP_NUM_THREADS=1 python scripts/bench_figures.py [DIR] [--config configs/walk.yaml]
        [--repeat 3]

DIR: a walk's result folder (``predyn predict CONFIG --out DIR``); without it the README
command's walk (``configs/walk.yaml`` from its library gait, 0 iterations) is predicted into
a scratch folder first, untimed. Each round draws every figure once with the shipped margins
(``fixed``: ``predyn.viz.gait_plots.plot_gait`` and
``predyn.viz.validation_plots.plot_validation``) and once with ``tight``, the previous
version's layout (every ``Figure.subplots_adjust`` of the two modules replaced by
``Figure.tight_layout``, which measures every label's extent), the two in turn so that both
see the same machine. The comparison with the norms and the model are computed once,
untimed: only the drawing and writing of the PNG files is timed. Prints a table (the median
and the spread of the rounds) and, last, one JSON line with every figure.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from matplotlib.figure import Figure  # noqa: E402

from predyn.config import load_config  # noqa: E402
from predyn.solution import Solution, read_summary  # noqa: E402
from predyn.tasks.walk import run as walk  # noqa: E402
from predyn.validation import compare_folder  # noqa: E402
from predyn.viz.gait_plots import plot_gait  # noqa: E402
from predyn.viz.validation_plots import plot_validation  # noqa: E402

LAYOUTS = ("fixed", "tight")


def draw(cycle: Solution, pred, result: dict, out: Path, layout: str) -> float:  # noqa: ANN001
    """Seconds to draw and write the gait figures of ``cycle`` and the validation figure
    into ``out`` with ``layout`` (one of :data:`LAYOUTS`)."""
    plain = Figure.subplots_adjust

    def tight(fig: Figure, **_: object) -> None:
        # (tight_layout itself ends in subplots_adjust: the plain one meanwhile)
        Figure.subplots_adjust = plain
        try:
            fig.tight_layout()
        finally:
            Figure.subplots_adjust = tight

    if layout == "tight":
        Figure.subplots_adjust = tight
    try:
        t0 = time.perf_counter()
        plot_gait(cycle, out, pred.body_weight, pred.config.leading, walk.foot_outlines(pred))
        plot_validation(result, out / "validation.png")
        return time.perf_counter() - t0
    finally:
        Figure.subplots_adjust = plain


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", type=Path)
    ap.add_argument("--config", type=Path, default=ROOT / "configs" / "walk.yaml")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error(f"--repeat: expected a whole number >= 1, got {args.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        cfg = load_config(args.config)
        folder = args.folder
        if folder is None:
            folder = Path(tmp) / "walk"
            walk.run(cfg, folder, log=None, plots=False)
        if read_summary(folder).get("name") != cfg.name:
            ap.error(f"{folder}: not a walk of {args.config} (its summary names another)")
        pred = walk.build(cfg, None, log=None)
        result = compare_folder(folder, write=False)
        cycle = Solution.load(folder / walk.CYCLE_DIR)
        walls: dict[str, list[float]] = {k: [] for k in LAYOUTS}
        for k in range(args.repeat):
            for layout in LAYOUTS:
                out = Path(tmp) / f"{layout}_{k}"
                out.mkdir()
                walls[layout].append(draw(cycle, pred, result, out, layout))
    rows = {k: {"median_s": statistics.median(v), "min_s": min(v), "max_s": max(v),
                "runs_s": v} for k, v in walls.items()}
    ratio = rows["fixed"]["median_s"] / rows["tight"]["median_s"]
    print(f"{'layout':8s} {'median s':>9s} {'min s':>7s} {'max s':>7s}  (5 figures, "
          f"{args.repeat} rounds)")
    for k, r in rows.items():
        print(f"{k:8s} {r['median_s']:9.2f} {r['min_s']:7.2f} {r['max_s']:7.2f}")
    print(f"fixed / tight: {ratio:.2f}")
    print(json.dumps({"omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
                      "folder": str(args.folder) if args.folder else None,
                      "layouts": rows, "fixed_over_tight": ratio}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
