"""A sweep: one prediction per point of a grid over config keys (``predyn sweep``).

Each ``--vary KEY=VALUES`` is one axis; the grid is their product. Every point is the base
config with the point's values set by dotted key (:mod:`predyn.config.overrides`) and is
validated like a task file before anything runs. Each point's prediction is a normal result
folder ``DIR/points/<name>``; the table ``DIR/sweep.csv`` (and ``sweep.parquet``) has the
varied keys and every scalar figure of the points' ``summary.json``; ``DIR/sweep.png`` plots
chosen figures against the first varied key.

Continuation: along one axis (the first by default) each point starts from the solution of its
neighbour before it (``Study.solve(..., warm_start=True)``); a line is cut into as many
chains as there are workers so that the workers have work from the start. Resumable: a point
whose folder holds ``sweep_point.json`` of the same point (same values, same config) and a
converged solution is skipped. Points run on a Dask cluster (:mod:`predyn.cluster`); the
workers write the point folders (the output folder must be shared with them) and return the
row and the solution; the client writes the table, the markers and the plot.
"""

from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from predyn.atomic import atomic_write, atomic_write_text
from predyn.config.loader import config_from_data, read_yaml
from predyn.config.overrides import apply_overrides
from predyn.errors import InputError
from predyn.solution import Solution
from predyn.solve.multipliers import load as load_multipliers
from predyn.solve.multipliers import save as save_multipliers
from predyn.tasks import prediction_task

POINTS_DIR = "points"
MARKER_FILE = "sweep_point.json"
TABLE_FILE = "sweep.csv"
PARQUET_FILE = "sweep.parquet"
PLOT_FILE = "sweep.png"
#: Figures plotted when none are chosen.
DEFAULT_FIGURES = ("objective", "iterations")


@dataclass
class SweepPoint:
    """One grid point: its values by key, its overridden config data, its folder."""

    index: int
    values: dict[str, Any]
    data: dict[str, Any]
    folder: Path
    #: index of the point it warm-starts from (None: cold start)
    previous: int | None = None

    @property
    def digest(self) -> str:
        return hashlib.sha256(json.dumps(self.data, sort_keys=True, default=str)
                              .encode()).hexdigest()[:16]


@dataclass
class SweepResult:
    rows: list[dict[str, Any]]
    keys: list[str]
    out: Path
    wall_time_s: float
    skipped: int = 0
    failed: list[int] = field(default_factory=list)


def point_name(index: int, values: dict[str, Any]) -> str:
    """Folder name of a point: its index and values, file-system safe."""
    text = "_".join(f"{k}={v}" for k, v in values.items())
    return f"{index:03d}_" + re.sub(r"[^A-Za-z0-9.=_+-]", "-", text)


def plan(config: str | Path, vary: list[tuple[str, list[Any]]], out: str | Path,
         continuation: str | None = "first", chains: int = 1) -> list[SweepPoint]:
    """The grid's points, each validated; raises :class:`InputError` before anything runs.

    ``continuation``: the key along which points warm-start ("first": the first varied key,
    None: every point starts cold); ``chains``: pieces each line along that key is cut into.
    """
    config = Path(config)
    file = str(config)
    if not vary:
        raise InputError("expected at least one --vary KEY=VALUES", key="--vary")
    keys = [k for k, _ in vary]
    if len(set(keys)) != len(keys):
        raise InputError("expected each key once", key="--vary")
    base = read_yaml(config)
    points = []
    for index, combo in enumerate(itertools.product(*(v for _, v in vary))):
        values = dict(zip(keys, combo, strict=True))
        data = apply_overrides(base, values, file)
        # each point is checked like a task file, and must be a prediction
        prediction_task(config_from_data(data, config).task, file)
        points.append(SweepPoint(index, values, data,
                                 Path(out) / POINTS_DIR / point_name(index, values)))
    if continuation is not None:
        axis = keys[0] if continuation == "first" else continuation
        if axis not in keys:
            raise InputError(f"expected one of the varied keys {keys}, got {axis!r}",
                             key="--continuation")
        others = [k for k in keys if k != axis]
        lines: dict[tuple, list[SweepPoint]] = {}
        for p in points:
            lines.setdefault(tuple(str(p.values[k]) for k in others), []).append(p)
        for line in lines.values():
            size = math.ceil(len(line) / max(1, min(chains, len(line))))
            for j in range(1, len(line)):
                if j % size:
                    line[j].previous = line[j - 1].index
    return points


def _solve_point(data: dict[str, Any], source: str, folder: str,
                 start: Solution | None) -> dict[str, Any]:
    """Worker task: predict one point into its folder; return its row and its solution."""
    from predyn.studies.point import predict

    cfg = config_from_data(data, source)
    t0, c0 = time.perf_counter(), time.process_time()
    sol = predict(cfg, Path(folder), start=start).solution
    # (beside the point's solution, so that a resumed sweep's next point starts from them
    # too, as from a neighbour solved in this run)
    save_multipliers(folder, sol.multipliers if sol.converged else None)
    row = summary_row(sol)
    row["wall_time_s"] = time.perf_counter() - t0
    # CPU time of the worker process: on a shared machine wall time says how busy it was
    row["cpu_time_s"] = time.process_time() - c0
    row["warm_start"] = start is not None
    return {"row": row, "solution": sol}


def summary_row(sol: Solution) -> dict[str, Any]:
    """The scalar figures of a solution and its summary (lists and mappings left out)."""
    row: dict[str, Any] = {"converged": sol.converged, "status": sol.status,
                           "iterations": sol.iterations, "solve_time_s": sol.solve_time_s,
                           "objective": sol.objective, "final_time": sol.final_time}
    for k, v in sol.summary.items():
        if isinstance(v, (bool, int, float, str)) and k not in row and k != "name":
            row[k] = v
    return row


def _finished(point: SweepPoint) -> dict[str, Any] | None:
    marker = point.folder / MARKER_FILE
    if not marker.is_file():
        return None
    try:
        done = json.loads(marker.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if done.get("digest") != point.digest or not done.get("row", {}).get("converged"):
        return None
    return done["row"]


def run_sweep(config: str | Path, vary: list[tuple[str, list[Any]]], out: str | Path,
              client: Any, continuation: str | None = "first", resume: bool = True,
              figures: tuple[str, ...] = DEFAULT_FIGURES,
              progress: Callable[[int, int, dict[str, Any]], None] | None = None,
              points: list[SweepPoint] | None = None) -> SweepResult:
    """Run every point of the grid on ``client`` (a ``distributed.Client``); write the table.

    ``progress(done, total, row)`` is called as each point finishes. A point whose task
    fails (its worker died more often than Dask retries, or an error) is recorded with its
    error and the sweep goes on; points warm-starting from it start cold.
    """
    from distributed import as_completed

    t0 = time.perf_counter()
    config = Path(config).resolve()
    out = Path(out)
    if points is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        points = plan(config, vary, out, continuation, chains=workers)
    keys = [k for k, _ in vary]
    successors: dict[int, list[SweepPoint]] = {}
    for p in points:
        if p.previous is not None:
            successors.setdefault(p.previous, []).append(p)
    rows: dict[int, dict[str, Any]] = {}
    solutions: dict[int, Solution | None] = {}
    skipped = 0
    futures = {}
    ac = as_completed()

    def submit(p: SweepPoint, start: Solution | None) -> None:
        fut = client.submit(_solve_point, p.data, str(config), str(p.folder), start,
                            key=f"sweep-{p.digest}-{p.index}-{start is not None}", pure=False)
        futures[fut.key] = p
        ac.add(fut)

    def finish(p: SweepPoint, row: dict[str, Any], sol: Solution | None) -> None:
        rows[p.index] = {"point": p.index, **p.values, **row,
                         "folder": str(p.folder.relative_to(out))}
        solutions[p.index] = sol if sol is not None and sol.converged else None
        if progress is not None:
            progress(len(rows), len(points), rows[p.index])
        for nxt in successors.get(p.index, []):
            start_now(nxt)

    def start_now(p: SweepPoint) -> None:
        nonlocal skipped
        done = _finished(p) if resume else None
        if done is not None:
            skipped += 1
            finish(p, {**done, "skipped": True}, _load(p.folder) if p.index in successors
                   else None)
            return
        prev = solutions.get(p.previous) if p.previous is not None else None
        submit(p, prev)

    for p in points:
        if p.previous is None:
            start_now(p)
    failed = []
    for fut in ac:
        p = futures.pop(fut.key)
        try:
            result = fut.result()
        except Exception as exc:  # noqa: BLE001 - a failed point is recorded, not fatal
            failed.append(p.index)
            finish(p, {"converged": False, "status": "task failed",
                       "error": f"{type(exc).__name__}: {exc}"[:300]}, None)
            continue
        finally:
            fut.release()
        row = result["row"]
        atomic_write_text(p.folder / MARKER_FILE, json.dumps(
            {"values": p.values, "digest": p.digest, "row": row}, indent=2, default=str) + "\n")
        finish(p, {**row, "skipped": False}, result["solution"])
    table = [rows[i] for i in sorted(rows)]
    write_table(table, keys, out)
    plot_sweep(table, keys, figures, out / PLOT_FILE)
    return SweepResult(table, keys, out, time.perf_counter() - t0, skipped, failed)


def _load(folder: Path) -> Solution | None:
    """A finished point's solution, with the multipliers its solve left beside it."""
    try:
        sol = Solution.load(folder)
    except InputError:
        return None
    sol.multipliers = load_multipliers(folder)
    return sol


def columns(rows: list[dict[str, Any]], keys: list[str]) -> list[str]:
    """The table's columns: point, the varied keys, then every figure in first-seen order."""
    cols = ["point", *keys]
    for r in rows:
        cols += [c for c in r if c not in cols]
    return cols


def table_csv(rows: list[dict[str, Any]], keys: list[str]) -> str:
    cols = columns(rows, keys)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({c: _cell(r.get(c)) for c in cols})
    return buf.getvalue()


def _cell(x: Any) -> Any:
    if isinstance(x, float):
        return f"{x:.10g}"
    return "" if x is None else x


def write_table(rows: list[dict[str, Any]], keys: list[str], out: Path) -> None:
    """``sweep.csv`` and ``sweep.parquet`` (one row per point)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    atomic_write_text(out / TABLE_FILE, table_csv(rows, keys))
    cols = columns(rows, keys)
    data = {}
    for c in cols:
        vals = [r.get(c) for r in rows]
        kinds = {type(v) for v in vals if v is not None}
        if len(kinds) > 1:  # mixed (e.g. 10 and 10.5): numbers as floats, else text
            numeric = kinds <= {int, float, bool}
            vals = [None if v is None else (float(v) if numeric else str(v)) for v in vals]
        data[c] = vals
    table = pa.table(data)
    atomic_write(out / PARQUET_FILE, lambda fh: pq.write_table(table, fh), mode="wb")


def plot_sweep(rows: list[dict[str, Any]], keys: list[str], figures: tuple[str, ...],
               path: Path) -> Path | None:
    """Each chosen figure against the first varied key, one line per value of the others."""
    from predyn.viz.plots import plt, save_png

    figures = tuple(f for f in figures if any(isinstance(r.get(f), (int, float))
                                              for r in rows))
    if not figures or not rows:
        return None
    x_key, others = keys[0], keys[1:]
    fig, axes = plt.subplots(len(figures), 1, figsize=(6.4, 2.6 * len(figures)), squeeze=False)
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        label = ", ".join(f"{k}={r[k]}" for k in others)
        groups.setdefault(label, []).append(r)
    for ax, fig_name in zip(axes[:, 0], figures, strict=True):
        for label, rs in groups.items():
            pts = [(r[x_key], r.get(fig_name)) for r in rs
                   if isinstance(r.get(fig_name), (int, float))]
            if pts:
                xs, ys = zip(*pts, strict=True)
                ax.plot(xs, ys, "o-", label=label or None)
        ax.set_ylabel(fig_name)
        ax.grid(alpha=0.3)
        if others:
            ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel(x_key)
    fig.tight_layout()
    return save_png(fig, path)
