"""The paper's pendulum study (sec. 6): 4 cases x 4 performance measures = 16 predictions.

Each case is a ``task: trajectory`` config in ``configs/pendulum/``; each measure replaces the
config's measure (minimum time also frees the final time within (0, T]). Every prediction is
compared with the true motion (forward dynamics) by eq. 3 and its angle, velocity and torque
parts.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from predyn.atomic import atomic_write_text
from predyn.config import load_config
from predyn.tasks.trajectory.schema import HorizonConfig, TrajectoryConfig

if TYPE_CHECKING:
    from predyn.solution import Solution

CASES = (1, 2, 3, 4)
MEASURE_NAMES = ("torque-square", "min-max", "min-time", "constant")
#: Minimum time may shorten the horizon down to this fraction of the case's T.
MIN_TIME_LOWER_FRACTION = 0.01


def case_config(case: int, config_dir: Path) -> TrajectoryConfig:
    return load_config(Path(config_dir) / f"case{case}.yaml")


def with_measure(cfg: TrajectoryConfig, measure: str) -> TrajectoryConfig:
    """The case's config with another measure (and a free final time for min-time)."""
    update: dict[str, object] = {"measure": measure}
    if measure == "min-time":
        T = cfg.horizon.final_time
        # The final time cannot come before the last known state response.
        t_last = max((sr.time for sr in cfg.state_responses), default=0.0)
        lower = max(MIN_TIME_LOWER_FRACTION * T, t_last + MIN_TIME_LOWER_FRACTION * T)
        update["horizon"] = HorizonConfig(final_time=T, free=True, lower=lower, upper=T)
    return cfg.model_copy(update=update)


@dataclass
class Record:
    case: int
    measure: str
    eps: float
    angle_error: float
    velocity_error: float
    torque_error: float
    objective: float
    final_time: float
    converged: bool
    iterations: int
    solve_time_s: float


def run_study(out: Path, cases: tuple[int, ...] = CASES,
              measures: tuple[str, ...] = MEASURE_NAMES, config_dir: Path | None = None,
              multistart: int | None = None, log: TextIO | None = sys.stdout) -> list[Record]:
    """Run the selected predictions, write ``out/summary.json`` and the figures."""
    # Here, not at the top: the command line reads CASES and MEASURE_NAMES without CasADi.
    from predyn.solve.stop import STOP
    from predyn.tasks.trajectory.build import build
    from predyn.viz.plots import plot_comparison

    config_dir = Path(config_dir) if config_dir else default_config_dir()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    records: list[Record] = []
    for case in cases:
        base = case_config(case, config_dir)
        entries: list[tuple[str, Solution]] = []
        reference = None
        for measure in measures:
            cfg = with_measure(base, measure)
            if multistart is not None:
                cfg = cfg.model_copy(update={"solver": cfg.solver.model_copy(
                    update={"multistart": multistart})})
            t0 = time.perf_counter()
            prediction = build(cfg, log=None)
            reference = prediction.reference
            sol = prediction.run()
            s = sol.summary
            rec = Record(case=case, measure=measure, eps=s["eps"], angle_error=s["angle_error"],
                         velocity_error=s["velocity_error"], torque_error=s["torque_error"],
                         objective=sol.objective, final_time=sol.final_time,
                         converged=sol.converged, iterations=sol.iterations,
                         solve_time_s=time.perf_counter() - t0)
            records.append(rec)
            entries.append((measure, sol))
            sol.save(out / f"case{case}_{measure}")
            if log is not None:
                print(format_row(rec), file=log, flush=True)
            if STOP.requested:
                break
        plot_comparison(entries, reference, dof=0, title=f"pendulum case {case}",
                        prefix=out / f"case{case}")
        if STOP.requested:  # interrupted: what is done so far is the study's result
            break
    atomic_write_text(out / "summary.json",
                      json.dumps([r.__dict__ for r in records], indent=2) + "\n")
    return records


HEADER = (f"{'case':>4} {'measure':<14} {'eps %':>8} {'angle %':>8} {'vel. %':>8} "
          f"{'torque %':>9} {'objective':>11} {'T (s)':>6} {'conv':>5} {'iter':>5} {'s':>6}")


def format_row(r: Record) -> str:
    return (f"{r.case:>4} {r.measure:<14} {100 * r.eps:8.2f} {100 * r.angle_error:8.2f} "
            f"{100 * r.velocity_error:8.2f} {100 * r.torque_error:9.2f} {r.objective:11.4g} "
            f"{r.final_time:6.3f} {'yes' if r.converged else 'NO':>5} {r.iterations:5d} "
            f"{r.solve_time_s:6.2f}")


def default_config_dir() -> Path:
    """``configs/pendulum`` of the source tree (where the package was installed from)."""
    return Path(__file__).resolve().parents[2] / "configs" / "pendulum"
