"""Which unknowns IPOPT moves in a walk's fine solve, iteration by iteration.

Usage::

    OMP_NUM_THREADS=1 python scripts/walk_steps.py RUN [--top 6] [--hold DOF=LO,HI ...]
        [--set KEY=VALUE ...] [--limits N] [--json FILE]

``RUN`` is the folder of a walk refined from a coarse mesh, as ``bench_walk.py --keep DIR``
keeps a cold run (``RUN/config.yaml``, the coarse solution in ``RUN/out/coarse``). The fine
mesh is solved again warm from that coarse solution (``walk.refine``, as the cold walk does)
with every IPOPT iterate recorded (``predyn.solve.ipopt.recording_iterates``), and for each
iteration the largest components of the step x_{k+1} − x_k (the scaled unknowns IPOPT sees)
are named: ``q:left_elbow_pronation@24`` is that DOF's angle at collocation point 24 (``v``, ``a``,
``tau`` alike; a force element's unknowns by their row). A step whose largest components
span a whole trajectory of one DOF moves it rigidly: a direction the measure barely sees
(docs/walking.md, Speed: the arms' long-axis rotations, from iteration 22 of the cold walk's
fine solve). ``--hold DOF=LO,HI`` (degrees; repeatable; the left DOF of a twin pair holds
both) declares that range on the config first, a diagnostic of what a direction costs when
it cannot move (the arms may not be held in a shipped walk); ``--set KEY=VALUE`` sets a
config key the same way (``arm_clearance=false``, ``solver.ipopt.mu_init=1.0e-4``; VALUE
as YAML, where a float needs its point: ``1e-4`` is a string). The re-solve's result folder
is ``RUN/steps``, its IPOPT log (level 7) ``RUN/steps_ipopt.txt``.

Each step also reports ``alpha_max``, the largest step the fraction-to-the-boundary rule
allowed it (the first trial of its line search in the log,
:func:`predyn.solve.stats.line_search_starts`; 1: nothing cut it). ``--limits N`` names the
N bounds the step came closest to, as the fraction of the distance to each left after it
(only those with less than 20 % left): an unknown's bound (``q:left_knee_flexion@44
(lower) 1e-06``) or an inequality row's, judged by its linearization g(x_k) + J(x_k)
(x_{k+1} − x_k), which is what IPOPT's slack follows (``body_clearance[63] 0.04 (0.36)``: 4 %
left by the linear model, 36 % by the row itself). A row is named by its constraint group
and its index in it.

Prints one line per iteration and ends with one JSON line (iterations, IPOPT's numerical
factorizations, objective, status and, per iteration, the step's largest component, the
named top ones, ``alpha_max`` and, with ``--limits``, the rows).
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

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

from predyn.config.loader import CONFIG_COPY, config_from_data, read_yaml  # noqa: E402
from predyn.config.overrides import apply_overrides, parse_assignment  # noqa: E402
from predyn.errors import ConfigError  # noqa: E402
from predyn.solution import Solution  # noqa: E402
from predyn.solve import ipopt  # noqa: E402
from predyn.solve.stats import line_search_starts, log_options, parse_ipopt_log  # noqa: E402
from predyn.tasks.walk import run as walk  # noqa: E402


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


#: a row is named by ``--limits`` when its linearization leaves less than this fraction of
#: its distance to the bound
LIMIT_FRACTION = 0.2


def _fractions_left(before: np.ndarray, after: np.ndarray, lower: np.ndarray,
                    upper: np.ndarray) -> list[tuple[float, int, int]]:
    """(fraction of the distance to a bound left after the step, index, +1 lower / -1
    upper) of every finite one-sided bound whose fraction is below :data:`LIMIT_FRACTION`."""
    out = []
    for bound, sign in ((lower, 1), (upper, -1)):
        finite = np.isfinite(bound) & (lower != upper)
        dist = np.where(finite, sign * (before - bound), 0.0)
        ok = finite & (dist > 0)
        left = np.where(ok, sign * (after - bound) / np.where(ok, dist, 1.0), np.inf)
        out += [(float(left[i]), int(i), sign) for i in np.flatnonzero(left < LIMIT_FRACTION)]
    return out


class RowLimits:
    """The bounds a step came closest to (``--limits``; module docstring): of the unknowns
    (exactly) and of the inequality rows (their linear model, and the row itself)."""

    def __init__(self, nlp, names: dict[str, list[str]] | None = None) -> None:  # noqa: ANN001
        self.nlp, self.unknown_names = nlp, names or {"dof": []}  # (:func:`label`'s)
        self.lbx, self.ubx = np.asarray(nlp.lbx, float), np.asarray(nlp.ubx, float)
        self.rows = np.flatnonzero(np.asarray(nlp.lbg) != np.asarray(nlp.ubg))
        self.lower, self.upper = np.asarray(nlp.lbg)[self.rows], np.asarray(nlp.ubg)[self.rows]
        self.jacobian = ca.Function("inequality_jacobian", [nlp.x], [ca.jacobian(
            nlp.g[self.rows.tolist()], nlp.x)]) if self.rows.size else None
        self.names = {}
        for group, rows in nlp.constraint_groups.items():
            for i in range(rows.start, rows.stop):
                self.names[i] = f"{group}[{i - rows.start}]"

    def closest(self, x0: np.ndarray, x1: np.ndarray, g0: np.ndarray, g1: np.ndarray,
                count: int) -> list[tuple[str, float, float]]:
        """Up to ``count`` bounds (name, fraction of the distance to it left by the linear
        model, by the function itself), the smallest first, each below
        :data:`LIMIT_FRACTION`: an unknown as :func:`label` names it (both fractions the
        same), a row as ``group[i]``."""
        if count <= 0:
            return []
        found = [(left, left, f"{label(self.nlp, i, self.unknown_names)}"
                  f"{' (lower)' if sign > 0 else ' (upper)'}")
                 for left, i, sign in _fractions_left(x0, x1, self.lbx, self.ubx)]
        if self.jacobian is not None:
            g0, g1 = g0[self.rows], g1[self.rows]
            linear = g0 + self.jacobian(x0).sparse() @ (x1 - x0)
            for left, i, sign in _fractions_left(g0, linear, self.lower, self.upper):
                bound = self.lower[i] if sign > 0 else self.upper[i]
                real = (g1[i] - bound) / (g0[i] - bound)
                found.append((left, float(real), self.names.get(
                    int(self.rows[i]), f"g[{int(self.rows[i])}]")))
        found.sort(key=lambda f: f[0])
        return [(name, lin, real) for lin, real, name in found[:count]]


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


def held_config(run: Path, holds: dict[str, list[float]], log: Path,  # noqa: ANN201
                sets: dict[str, object] | None = None):
    """RUN's config with the declared ranges ``holds`` (deg), the config keys ``sets``
    (dotted, :func:`predyn.config.overrides.apply_overrides`) and IPOPT's detailed log
    written to ``log`` (:func:`predyn.solve.stats.log_options`)."""
    data = read_yaml(run / CONFIG_COPY)
    if holds:
        data["joint_ranges"] = {**(data.get("joint_ranges") or {}), **holds}
    if sets:
        data = apply_overrides(data, sets, str(run / CONFIG_COPY))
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
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a config key for the re-solve, section.key=VALUE (VALUE as YAML; "
                         "repeatable)")
    ap.add_argument("--limits", type=int, default=0, metavar="N",
                    help="name the N bounds (of unknowns, of inequality rows by their linear "
                         "model) the step came closest to")
    ap.add_argument("--json", type=Path, help="also write the JSON line to this file")
    args = ap.parse_args(argv)
    coarse_dir = args.run / "out" / walk.COARSE_DIR
    if not (args.run / CONFIG_COPY).is_file() or not (coarse_dir / "solution.npz").is_file():
        ap.error(f"{args.run}: expected {CONFIG_COPY} and out/{walk.COARSE_DIR}/solution.npz "
                 "(a refined walk kept by bench_walk.py --keep)")
    def pairs(items: list[str], parse, option: str, form: str) -> dict:  # noqa: ANN001
        out = {}
        for item in items:
            parsed = parse(item)
            if parsed is None:
                ap.error(f"{option}: expected {form}, got {item!r}")
            out[parsed[0]] = parsed[1]
        return out

    holds = pairs(args.hold, parse_hold, "--hold", "DOF=LO,HI in degrees")
    sets = pairs(args.set, parse_assignment, "--set", "KEY=VALUE")
    out = args.run / "steps"
    ipopt_log = args.run / "steps_ipopt.txt"
    coarse = Solution.load(coarse_dir)
    names = {"dof": coarse.dof_names, "tau": coarse.tau_names}
    t0 = time.perf_counter()
    try:  # (a --set value the schema or IPOPT refuses: one line naming the key)
        cfg = held_config(args.run, holds, ipopt_log, sets)
        with ipopt.recording_iterates() as solves:
            sol = walk.refine(cfg, coarse, out, None, t0, plots=False)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    fine = solves[-1]  # (the fine solve's last NLP)
    nlp, iterates, values = fine.nlp, fine.x, fine.g
    # (the log of the last solve: each solve of the refinement writes it anew)
    text = ipopt_log.read_text(errors="replace")
    counts, alpha_max = parse_ipopt_log(text), line_search_starts(text)
    limits = RowLimits(nlp, names) if args.limits > 0 else None
    steps = []
    for k in range(1, len(iterates)):
        d = iterates[k] - iterates[k - 1]
        top = np.argsort(-np.abs(d))[:args.top]
        named = [(label(nlp, int(i), names), float(d[i])) for i in top]
        step = {"iteration": k, "max": float(np.abs(d).max()), "top": named,
                "alpha_max": alpha_max.get(k - 1)}
        line = (f"{k:3d}  |dx|inf {step['max']:9.3e}  alpha_max "
                + ("   -   " if step["alpha_max"] is None else f"{step['alpha_max']:7.3g}")
                + "  " + "  ".join(f"{n} {v:+.2e}" for n, v in named))
        if limits is not None:
            step["limits"] = limits.closest(iterates[k - 1], iterates[k], values[k - 1],
                                            values[k], args.limits)
            line += "".join(f"  | {n} {lin:.2g} ({real:.2g})" for n, lin, real in step["limits"])
        steps.append(step)
        print(line, flush=True)
    result = {"run": str(args.run), "holds": args.hold, "sets": args.set,
              "iterations": sol.iterations,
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
