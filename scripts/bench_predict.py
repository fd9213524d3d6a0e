"""Benchmark of ``predyn predict CONFIG``: the whole command's wall time, with the walk's gait
figures drawn by a child process beside the validation (as shipped,
``predyn.viz.background.drawing``) against the previous version's drawing in place.

Usage::

    OMP_NUM_THREADS=1 python scripts/bench_predict.py [--config configs/walk.yaml]
        [--repeat 3] [--cold]

Each round runs the command once each way, in turn, in this process (``predyn.cli.main``;
the first, untimed round imports and warms both), into a scratch folder. The in-place runs
replace ``drawing`` by a block that draws nothing in the background. Prints a table (the
median and the spread of the rounds) and, last, one JSON line.
"""

from __future__ import annotations

import argparse
import contextlib
import io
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

from predyn import cli  # noqa: E402
from predyn.viz import background  # noqa: E402

WAYS = ("background", "in place")


def predict(config: Path, out: Path, way: str, cold: bool) -> float:
    """Seconds of one ``predyn predict`` run (its output swallowed)."""
    shipped = background.drawing
    if way == "in place":
        background.drawing = contextlib.nullcontext
    argv = ["predict", str(config), "--out", str(out), "--quiet"] + (["--cold"] if cold else [])
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            t0 = time.perf_counter()
            code = cli.main(argv)
            wall = time.perf_counter() - t0
    finally:
        background.drawing = shipped
    if code:
        raise SystemExit(f"predyn predict {config} exited with {code}")
    return wall


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", type=Path, default=ROOT / "configs" / "walk.yaml")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cold", action="store_true", help="predict --cold (a minute per run)")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error(f"--repeat: expected a whole number >= 1, got {args.repeat}")
    runs: dict[str, list[float]] = {w: [] for w in WAYS}
    with tempfile.TemporaryDirectory() as tmp:
        for way in WAYS:  # warm-up: imports, font cache
            predict(args.config, Path(tmp) / "warm", way, args.cold)
        for _ in range(args.repeat):
            for way in WAYS:
                runs[way].append(predict(args.config, Path(tmp) / "run", way, args.cold))
    print(f"{'figures':12s} {'median s':>9s} {'min s':>7s} {'max s':>7s}  "
          f"({args.config.name}, {args.repeat} rounds)")
    for way in WAYS:
        r = runs[way]
        print(f"{way:12s} {statistics.median(r):9.2f} {min(r):7.2f} {max(r):7.2f}")
    ratio = statistics.median(runs["background"]) / statistics.median(runs["in place"])
    print(f"background / in place: {ratio:.2f}")
    print(json.dumps({"omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
                      "config": str(args.config), "cold": args.cold,
                      "ways": {w: {"median_s": statistics.median(r), "runs_s": r}
                               for w, r in runs.items()},
                      "background_over_in_place": ratio}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
