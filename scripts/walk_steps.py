"""Which unknowns IPOPT moves in a walk's fine solve, iteration by iteration.

Usage::

    OMP_NUM_THREADS=1 python scripts/walk_steps.py RUN [--top 6] [--hold DOF=LO,HI ...]
        [--json FILE]

``RUN`` is the folder of a walk refined from a coarse mesh, as ``bench_walk.py --keep DIR``
keeps a cold run (``RUN/config.yaml``, the coarse solution in ``RUN/out/coarse``). The fine
mesh is solved again warm from that coarse solution (``walk.refine``, as the cold walk does)
with every IPOPT iterate recorded (through the progress callback), and for each iteration
the largest components of the step x_{k+1} − x_k (the scaled unknowns IPOPT sees) are named:
``q:left_elbow_pronation@24`` is that DOF's angle at collocation point 24 (``v``, ``a``,
``tau`` alike; a force element's unknowns by their row). A step whose largest components
span a whole trajectory of one DOF moves it rigidly: a direction the measure barely sees
(docs/walking.md, Speed: the arms' long-axis rotations, from iteration 22 of the cold walk's
fine solve). ``--hold DOF=LO,HI`` (degrees; repeatable; the left DOF of a twin pair holds
both) declares that range on the config first, a diagnostic of what a direction costs when
it cannot move (the arms may not be held in a shipped walk). The re-solve's result folder
is ``RUN/steps``, its IPOPT log (level 7) ``RUN/steps_ipopt.txt``.

Prints one line per iteration and ends with one JSON line (iterations, IPOPT's numerical
factorizations, objective, status and, per iteration, the step's largest component and the
named top ones).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from predyn.config.loader import CONFIG_COPY, config_from_data, read_yaml  # noqa: E402
from predyn.solution import Solution  # noqa: E402
from predyn.solve import ipopt  # noqa: E402
from predyn.solve.stats import log_options, parse_ipopt_log  # noqa: E402
from predyn.tasks.walk import run as walk  # noqa: E402


class IterateRecorder:
    """Every iterate of the solves made while it is active, per NLP (IPOPT's callback)."""

    def __init__(self) -> None:
        self.solves: list[tuple[object, list[np.ndarray]]] = []

    def __enter__(self) -> IterateRecorder:
        init, evaluate = ipopt._Progress.__init__, ipopt._Progress.eval
        self._saved = (init, evaluate)
        solves = self.solves

        def recording_init(progress, nlp, display):  # noqa: ANN001, ANN202
            init(progress, nlp, display)
            solves.append((nlp, []))

        def recording_eval(progress, arg):  # noqa: ANN001, ANN202
            out = evaluate(progress, arg)
            solves[-1][1].append(progress.last_x.copy())
            return out

        ipopt._Progress.__init__, ipopt._Progress.eval = recording_init, recording_eval
        return self

    def __exit__(self, *exc: object) -> None:
        ipopt._Progress.__init__, ipopt._Progress.eval = self._saved


def label(nlp, index: int, names: dict[str, list[str]]) -> str:  # noqa: ANN001
    """The unknown behind scaled component ``index`` of the NLP's x: ``kind:row@point``
    (``names``: the DOF of the q, v, a rows under ``"dof"``, of the torque rows under
    ``"tau"``)."""
    e = np.zeros(nlp.x.shape[0])
    e[index] = 1.0
    for kind, value in nlp.unpack(e).items():
        if not isinstance(value, np.ndarray) or value.ndim != 2:
            continue
        hit = np.argwhere(value != 0)
        if hit.size:
            row, col = (int(i) for i in hit[0])
            rows = names["dof"] if kind in ("q", "v", "a") else names.get(kind, [])
            who = rows[row] if row < len(rows) else str(row)
            return f"{kind}:{who}@{col}"
    return f"x[{index}]"


def parse_hold(hold: str) -> tuple[str, list[float]] | None:
    """``DOF=LO,HI`` (degrees) as (DOF, [LO, HI]), or None when it is not of that form."""
    dof, _, values = hold.partition("=")
    parts = values.split(",")
    try:
        bounds = [float(v) for v in parts]
    except ValueError:
        return None
    if not dof.strip() or len(bounds) != 2 or not np.all(np.isfinite(bounds)):
        return None
    return dof.strip(), bounds


def held_config(run: Path, holds: dict[str, list[float]], log: Path):  # noqa: ANN201
    """RUN's config with the declared ranges ``holds`` (deg) and IPOPT's detailed log
    written to ``log`` (:func:`predyn.solve.stats.log_options`)."""
    data = read_yaml(run / CONFIG_COPY)
    if holds:
        data["joint_ranges"] = {**(data.get("joint_ranges") or {}), **holds}
    solver = data.setdefault("solver", {})
    solver["progress_every"] = 0
    solver["ipopt"] = {**(solver.get("ipopt") or {}), **log_options(log)}
    return config_from_data(data, run / CONFIG_COPY)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="a refined walk's folder (bench_walk.py --keep)")
    ap.add_argument("--top", type=int, default=6, help="components named per iteration")
    ap.add_argument("--hold", action="append", default=[], metavar="DOF=LO,HI",
                    help="a declared joint range (deg) for the re-solve (repeatable)")
    ap.add_argument("--json", type=Path, help="also write the JSON line to this file")
    args = ap.parse_args(argv)
    coarse_dir = args.run / "out" / walk.COARSE_DIR
    if not (args.run / CONFIG_COPY).is_file() or not (coarse_dir / "solution.npz").is_file():
        ap.error(f"{args.run}: expected {CONFIG_COPY} and out/{walk.COARSE_DIR}/solution.npz "
                 "(a refined walk kept by bench_walk.py --keep)")
    holds = {}
    for hold in args.hold:
        parsed = parse_hold(hold)
        if parsed is None:
            ap.error(f"--hold: expected DOF=LO,HI in degrees, got {hold!r}")
        holds[parsed[0]] = parsed[1]
    out = args.run / "steps"
    ipopt_log = args.run / "steps_ipopt.txt"
    cfg = held_config(args.run, holds, ipopt_log)
    coarse = Solution.load(coarse_dir)
    names = {"dof": coarse.dof_names, "tau": coarse.tau_names}
    t0 = time.perf_counter()
    with IterateRecorder() as recorder:
        sol = walk.refine(cfg, coarse, out, None, t0, plots=False)
    nlp, iterates = recorder.solves[-1]  # (the fine solve's last NLP)
    steps = []
    for k in range(1, len(iterates)):
        d = iterates[k] - iterates[k - 1]
        top = np.argsort(-np.abs(d))[:args.top]
        named = [(label(nlp, int(i), names), float(d[i])) for i in top]
        steps.append({"iteration": k, "max": float(np.abs(d).max()), "top": named})
        print(f"{k:3d}  |dx|inf {steps[-1]['max']:9.3e}  "
              + "  ".join(f"{n} {v:+.2e}" for n, v in named), flush=True)
    # (the log of the last solve: each solve of the refinement writes it anew)
    counts = parse_ipopt_log(ipopt_log.read_text(errors="replace"))
    result = {"run": str(args.run), "holds": args.hold, "iterations": sol.iterations,
              "numeric_factorizations": counts["numeric_factorizations"],
              "status": sol.status, "objective": sol.objective,
              "wall_s": round(time.perf_counter() - t0, 1), "steps": steps}
    line = json.dumps(result)
    if args.json is not None:
        args.json.write_text(line + "\n")
    print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
