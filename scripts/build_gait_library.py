"""Solve the library gaits from their configs and store them in predyn/data/gaits/.

    python scripts/build_gait_library.py [--only NAME] [--starts A,B] [--from DIR] [--polish]
        [--max-iterations N]

Each entry is the best solution found of its config's problem among its starts (``GAITS``):

- ``cold``: ``predyn predict CONFIG --cold`` (the config's own start, without the library);
- ``held-warm``: as ``cold``, the held 55-DOF solve warm from the sagittal stage's motion
  (``walk.run(held_warm=True)``): a route to a lower optimum than ``cold``'s on the 1.3 m/s
  walk (0.15837 against 0.15948 s; docs/walking.md, Results), not robust enough for every
  walk's own cold start (walk_fast's held solve had not converged after 176 iterations);
- ``library``: the config solved warm from the library's current entry, if there is one;
- ``nearest``: the config solved as ``predyn predict CONFIG`` solves it: from the library's
  nearest entry (the entry itself once it exists; before, the nearest plain step, a
  stride from its step and mirror image), or the config's own start without a match;
- ``arms-down``: from the best of those (or the current entry), the same problem with the
  arms held down (declared ranges: shoulder abduction -10..30 deg, elbow flexion 0..60 deg)
  solved warm, then the config's problem (arms free) solved warm from that. The iterates of
  a 55-DOF solve raise the arms early and keep them up; hanging arms are a better optimum of
  the same problem (lower objective), which this continuation reaches. Nothing of it stays
  in the problem.
- ``arms-hanging``: as ``arms-down``, the shoulder's flexion held to -30..30 deg as well:
  ``arms-down`` lets the arms rise forward (from the cold walk it ends with them overhead,
  flexion 162-175 deg), this holds them hanging. Not among the shipped entry's starts
  (docs/walking.md, Results: from the cold walk it finds a lower optimum, 0.1369 s, with
  the arms flung through 123 deg; not shipped).
- ``pelvis-held``: as ``arms-down``, with the pelvis rotation held to -10..10 deg (declared)
  and then released: the 55-DOF optimum turns the whole body about the stance hip by ~40 deg
  each way (docs/walking.md, Results); this looks for a lower optimum without that turn. It
  made the shipped entry under the power cost (from the effort-only entry, then
  ``arms-down`` from it: docs/walking.md, Results).
- ``via-stride``: from the best so far (or the current entry), the full gait cycle without the
  mirror symmetry (``task: stride``, twice the intervals) solved warm from that step and its
  mirror image, then the step solved warm from the stride's first half. The stride has more
  freedom and can leave a local optimum of the step; its gait stays symmetric, and its first
  half leads the step to a lower optimum (measured: 0.0765 -> 0.0752 s, docs/tasks.md).
- ``level-first`` (a stair): level walking at the stair's speed and step from the library's
  level gait, then a 0.03 m stair, then the config's stair, each warm-started from the one
  before. The cold stair (sagittal stage, then rise continuation) ends with the arms raised;
  this path keeps them hanging (docs/tasks.md).
- ``from`` (with ``--from DIR``): the config solved warm from the solution in DIR, a solve
  made elsewhere (another mesh, a longer continuation).

The solve with the lowest objective is kept (all solve the same problem: the measure and the
objective's weights do not depend on the start, ``HermiteSimpson.weight_guess``), then
polished: solved warm from itself at IPOPT's tolerance ``POLISH_TOLERANCE`` (1e-7; at the
configs' 1e-4 a walk stops 3-6 % above an optimum a few tens of iterations away), so that it
is that optimum and its IPOPT multipliers belong to the NLP a walk started from it builds
(scaled from the entry). Kept as
``solution.npz`` + ``summary.json`` + ``multipliers.npz`` (see predyn.tasks.walk.library):
``--polish``: only that last step, on the current entries. ``--max-iterations N``: IPOPT's
iteration limit of every solve of the build (the configs' own otherwise, 3000), so that a
start that crawls (a stair warm from an entry of another measure ran past 7 min) ends as not
converged instead of holding the build. ``--tolerance TOL``: IPOPT's tolerance of every
solve of the build, the polish's too.
Prints a table and ends with one JSON line.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path

from pydantic import BaseModel

from predyn.config.loader import config_from_data, read_yaml
from predyn.solution import Solution, copy_solution
from predyn.solve.multipliers import MULTIPLIERS_FILE
from predyn.solve.multipliers import save as save_multipliers
from predyn.tasks.walk import run as walk
from predyn.tasks.walk.library import LIBRARY, SCALES, entries
from predyn.tasks.walk.run import STAIR_FIRST_RISE

ROOT = Path(__file__).resolve().parents[1]
#: every start this script knows (see the docstring)
STARTS = ("cold", "held-warm", "library", "nearest", "arms-down", "arms-hanging", "pelvis-held",
          "via-stride", "level-first", "from")
#: library name -> (config it is solved from, its starts in order; see the docstring)
GAITS = {"human55_walk_1.3": (ROOT / "configs" / "walk.yaml",
                              ("cold", "held-warm", "library", "pelvis-held", "arms-down",
                               "via-stride")),
         # fast walking: from the 1.3 m/s walk (``--from`` its walk_fast folder the first
         # time), so that walk_fast and the tasks near it start from a gait of their speed
         "human55_walk_1.6": (ROOT / "configs" / "walk_fast.yaml",
                              ("library", "pelvis-held", "arms-down")),
         "human55_stair_0.17": (ROOT / "configs" / "stair_step.yaml",
                                ("level-first", "library")),
         # the +5 deg ramp: from the level entry (``--from`` the walk_slope folder `predyn
         # predict` made from it the first time), which it took 193 iterations to leave
         "human55_slope_5": (ROOT / "configs" / "walk_slope.yaml", ("library",)),
         # the -5 deg ramp: from the level entry (95 iterations, 2 min, the first time)
         "human55_slope_down_5": (ROOT / "configs" / "walk_slope_down.yaml", ("nearest",)),
         # the tasks of a condition (loads, a stride, a brace, a weak ankle): each config's own
         # solve, so that `predyn predict` of the shipped config starts from its optimum (from
         # the level entry the backpack walk reached a 1.2 % higher one, the braced stride
         # took 246 iterations; docs/tasks.md); the first builds of the backpack and the weak
         # ankle also ``--from`` their solves from the previous level entry (lower optima),
         # the braced stride's ``--starts from --from`` its 246-iteration solve
         "human55_backpack_1.3": (ROOT / "configs" / "walk_backpack.yaml", ("nearest",)),
         "human55_stride_1.3": (ROOT / "configs" / "stride.yaml", ("nearest",)),
         "human55_stride_brace_1.3": (ROOT / "configs" / "stride_knee_brace.yaml",
                                      ("nearest",)),
         "human55_stride_weak_ankle_1.3": (ROOT / "configs" / "stride_weak_ankle.yaml",
                                           ("nearest",))}
#: the declared arm ranges of the arms-down continuation (deg; each applies to both sides)
ARMS_DOWN = {"left_shoulder_abduction": [-10.0, 30.0], "left_elbow_flexion": [0.0, 60.0]}
#: the arms-hanging continuation's: arms-down's with the shoulder's flexion too (arms-down
#: lets the arms rise forward, overhead from the cold walk); the ranges a cold walk holds its
#: arms to first (``walk.ARMS_HELD``)
ARMS_HANGING = {k: list(v) for k, v in walk.ARMS_HELD.items()}
#: the declared pelvis rotation range of the pelvis-held continuation (deg)
PELVIS_HELD = {"pelvis_rotation": [-10.0, 10.0]}
#: each held-and-released continuation's declared ranges
HELD = {"arms-down": ARMS_DOWN, "arms-hanging": ARMS_HANGING, "pelvis-held": PELVIS_HELD}


@dataclass(frozen=True)
class ConfigFile:
    """An entry's config file as this build solves it: with the build's iteration limit
    (``--max-iterations``) and IPOPT tolerance (``--tolerance``) in every solve (None: the
    config's own)."""

    path: Path
    max_iterations: int | None = None
    tolerance: float | None = None

    def data(self) -> dict:
        """The file's mapping, with the build's iteration limit and tolerance."""
        data = read_yaml(self.path)
        solver = dict(data.get("solver") or {})
        if self.max_iterations is not None:
            solver["max_iterations"] = self.max_iterations
        if self.tolerance is not None:
            solver["tolerance"] = self.tolerance
        if solver:
            data["solver"] = solver
        return data

    def config(self, data: dict | None = None) -> BaseModel:
        """The config of ``data`` (default: :meth:`data`), paths relative to the file."""
        return config_from_data(self.data() if data is None else data, self.path)


def warm(config: ConfigFile, start: Solution, out: Path, joint_ranges: dict | None = None,
         ground: dict | None = None, first_step: bool = False):
    """The config (with other joint ranges or ground if given) solved warm from ``start``
    (stretched to the step's or stride's time; ``first_step``: its first step as it is, a
    stride's)."""
    data = config.data()
    if joint_ranges is not None:
        data["joint_ranges"] = joint_ranges
    if ground is not None:
        data["ground"] = ground
    cfg = config.config(data)
    pred = walk.build(cfg, out, log=sys.stdout)
    guess = start.sample if first_step else start.resampled_guess(pred.horizon_time)
    # a start on the config's very ground keeps it (a stair placed again under the start's
    # feet lies a few mm elsewhere: then the polish's NLP is not the one `predyn predict`
    # builds from the entry, which keeps the entry's stair, and it does not start at once)
    kept = walk.own_ground(pred, start.summary.get("ground")) if ground is None else None
    step = pred.study.solve(walk.ground_start(pred, guess, kept), warm_start=True,
                            keep_failed=out)
    step, _ = walk.postprocess(pred, step, out, time.perf_counter())
    return step


def level_first(config: ConfigFile, out: Path):
    """The stair of ``config`` climbed from the library's level gait (see the docstring)."""
    rise = float(config.data()["ground"]["rise"])
    level = next(g for g in entries(LIBRARY)
                 if g.ground.get("kind", "flat") == "flat" and not g.condition)
    step = level.solution
    for stage, ground in (("level", {"kind": "flat"}),
                          ("low", {"kind": "stairs", "rise": STAIR_FIRST_RISE}),
                          ("stair", {"kind": "stairs", "rise": rise})):
        data = config.data()
        data["ground"] = ground
        # scales from each stage's cold guess (walk.predict with a start)
        step = walk.predict(config.config(data), out.parent / f"{out.name}_{stage}",
                            start=step).solution
        print(f"[level-first] {stage}: {step.status}, {step.iterations} it, objective "
              f"{step.objective:.5f}", flush=True)
        if not step.converged:
            break
    return step, out.parent / f"{out.name}_stair"


def via_stride(config: ConfigFile, start: Solution, out: Path):
    """The step of ``config`` from the stride solved from ``start`` (see the docstring)."""
    data = config.data()
    data["task"] = "stride"
    transcription = dict(data.get("transcription") or {})
    transcription["nodes"] = 2 * int(transcription.get("nodes", 12))
    data["transcription"] = transcription
    pred = walk.build(config.config(data), None, log=sys.stdout)
    guess = walk.stride_guess(pred, start, pred.step_length)
    stride = pred.study.solve(walk.ground_start(pred, guess), warm_start=True)
    print(f"[via-stride] stride: {stride.status}, {stride.iterations} it, objective "
          f"{stride.objective:.5f}", flush=True)
    return warm(config, stride, out, first_step=True) if stride.converged else stride


#: how much (relative) a polish may raise the entry's objective and still replace it
POLISH_RISE = 1e-4
#: IPOPT's tolerance of the polish when the build names none (``--tolerance``): at the
#: configs' 1e-4 a walk stops 3-6 % above an optimum a few tens of iterations away, at
#: 1e-6 and below it reaches it (docs/walking.md, Results)
POLISH_TOLERANCE = 1e-7


def polish(name: str, config: ConfigFile, dest: Path) -> dict[str, object]:
    """Re-solve the entry warm from itself and store that solve and its multipliers.

    A polish that ends at a higher optimum (a warm start without multipliers can drift: a
    1.1 m/s entry climbed from 0.14254 to 0.14319 s in 71 iterations) is reported and not
    kept: the entry stays as it was, unless it has no multipliers yet (a new entry).
    """
    t0 = time.perf_counter()
    entry = Solution.load(dest)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "polish"
        step = warm(replace(config, tolerance=config.tolerance or POLISH_TOLERANCE), entry,
                    out)
        row = {"name": name, "start": "polish", "converged": step.converged,
               "status": step.status, "iterations": step.iterations,
               "wall_s": round(time.perf_counter() - t0, 1), "objective": step.objective}
        print(f"{name:20s} polish     {step.status:28s} {step.iterations:4d} it "
              f"{row['wall_s']:7.1f} s objective {step.objective:.4f}", flush=True)
        # (an entry without multipliers, a new one, takes its polish whatever it costs: a
        # walk from an entry without them stalls at the optimum, docs/walking.md, Speed)
        higher = step.objective > entry.objective * (1 + POLISH_RISE)
        rose = higher and (dest / MULTIPLIERS_FILE).is_file()
        if higher:
            row["kept"] = not rose
            print(f"{name}: the polish rose from {entry.objective:.5f} to "
                  f"{step.objective:.5f}; " + ("the entry is left as it was" if rose else
                                               "kept, as the entry had no multipliers"),
                  flush=True)
        if step.converged and step.multipliers is not None and not rose:
            # the polish's start gave its NLP's scales: kept beside, so that a walk started
            # from the entry builds the very NLP the multipliers belong to
            # (copy_solution: the model path relative to the entry's folder, not to the
            # temporary one it was solved in)
            if (dest / SCALES).exists():
                shutil.rmtree(dest / SCALES)
            copy_solution(dest, dest / SCALES)
            copy_solution(out, dest)
            save_multipliers(dest, step.multipliers)
    return row


def best_so_far(runs: dict[str, tuple[float, Path]], dest: Path) -> Solution | None:
    """The lowest converged solve of this build, else the current entry, else None."""
    if runs:
        return Solution.load(min(runs.values())[1])
    return Solution.load(dest) if (dest / "solution.npz").is_file() else None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", choices=sorted(GAITS))
    ap.add_argument("--starts", help="comma-separated starts to run instead of the entry's "
                    "own (see above), e.g. library,via-stride")
    ap.add_argument("--from", dest="source", type=Path,
                    help="a solution folder to start from as well (the 'from' start)")
    ap.add_argument("--polish", action="store_true",
                    help="only re-solve each current entry warm from itself (multipliers)")
    ap.add_argument("--max-iterations", type=int, metavar="N",
                    help="IPOPT's iteration limit of every solve (default: the configs')")
    ap.add_argument("--tolerance", type=float, metavar="TOL",
                    help="IPOPT's tolerance of every solve (default: the configs', and "
                         "POLISH_TOLERANCE 1e-7 for the polish: a walk that stops at the "
                         "configs' 1e-4 lies 3-6 %% above the optimum found from it)")
    args = ap.parse_args(argv)
    if args.max_iterations is not None and args.max_iterations < 1:
        ap.error(f"--max-iterations: expected a whole number >= 1, got {args.max_iterations}")
    if args.tolerance is not None and not 0.0 < args.tolerance < 1.0:
        ap.error(f"--tolerance: expected a number in (0, 1), got {args.tolerance}")
    if args.starts and not set(args.starts.split(",")) <= set(STARTS):
        ap.error(f"--starts: expected names from {list(STARTS)}, got {args.starts!r}")
    rows = []
    for name, (path, starts) in GAITS.items():
        config = ConfigFile(path, args.max_iterations, args.tolerance)
        if args.only and name != args.only:
            continue
        dest = LIBRARY / name
        if args.polish:
            if (dest / "solution.npz").is_file():
                rows.append(polish(name, config, dest))
            continue
        with tempfile.TemporaryDirectory() as tmp:
            runs = {}

            def record(start: str, step, out: Path, t0: float, name: str = name,
                       runs: dict = runs) -> None:
                row = {"name": name, "start": start, "converged": step.converged,
                       "status": step.status, "iterations": step.iterations,
                       "wall_s": round(time.perf_counter() - t0, 1),
                       "objective": step.objective, "effort": step.summary.get("effort")}
                rows.append(row)
                print(f"{name:20s} {start:11s} {step.status:28s} {step.iterations:4d} it "
                      f"{row['wall_s']:7.1f} s objective {step.objective:.4f}", flush=True)
                if step.converged:
                    runs[start] = (step.objective, out)

            chosen = args.starts.split(",") if args.starts else list(starts)
            if args.source is not None and "from" not in chosen:
                chosen.append("from")
            for start in chosen:
                t0 = time.perf_counter()
                out = Path(tmp) / start
                if start in ("cold", "held-warm"):
                    record(start, walk.run(config.config(), out, log=sys.stdout, cold=True,
                                           held_warm=start == "held-warm"),
                           out, t0)
                elif start == "nearest":
                    record(start, walk.run(config.config(), out, log=sys.stdout), out, t0)
                elif start == "library" and (dest / "solution.npz").is_file():
                    record(start, warm(config, Solution.load(dest), out), out, t0)
                elif start == "from" and args.source is not None:
                    record(start, warm(config, Solution.load(args.source), out), out, t0)
                elif start == "level-first":
                    step, out = level_first(config, out)
                    record(start, step, out, t0)
                elif start == "via-stride" and (base := best_so_far(runs, dest)) is not None:
                    record(start, via_stride(config, base, out), out, t0)
                elif start in HELD and (base := best_so_far(runs, dest)) is not None:
                    held = warm(config, base, Path(tmp) / "held", HELD[start])
                    print(f"[{start}] held: {held.status}, {held.iterations} it, objective "
                          f"{held.objective:.5f}", flush=True)
                    if held.converged:
                        record(start, warm(config, held, out), out, t0)
            if not runs:
                print(f"{name}: no converged solve; library unchanged")
                continue
            best, (objective, out) = min(runs.items(), key=lambda kv: kv[1][0])
            if dest.exists():
                shutil.rmtree(dest)
            copy_solution(out, dest)
            print(f"{name}: kept the {best} solve (objective {objective:.4f})")
        rows.append(polish(name, config, dest))
    print(json.dumps({"library": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
