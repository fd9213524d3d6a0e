"""What a running solve shows: stage, measure, the objective as the summary reports it, elapsed
time and an estimate of what is left.

On a terminal a ``tqdm`` bar (one line, redrawn); elsewhere (a log file, a pipe, CI) plain
lines every ``every`` iterations. IPOPT does not know in advance how many iterations it needs,
so the estimate of the remaining time comes from the last solve of the same title (stage,
start and measure) and NLP size on this machine (its iteration count is kept in
``$PREDYN_CACHE_DIR/iterations.json``): the remaining time is (expected - done) iterations
at the mean time per iteration so far. Without such a record the display says so ("?")
rather than guess.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from predyn.atomic import atomic_write_text
from predyn.dynamics.codegen import default_cache_dir

HISTORY_FILE = "iterations.json"


def _history_path() -> Path:
    return default_cache_dir() / HISTORY_FILE


def expected_iterations(key: str) -> int | None:
    """Iterations of the last solve recorded under ``key``, or None."""
    try:
        return int(json.loads(_history_path().read_text())[key])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def record_iterations(key: str, iterations: int) -> None:
    """Remember ``iterations`` under ``key`` (best effort: a read-only cache is no error)."""
    path = _history_path()
    try:
        data = json.loads(path.read_text()) if path.is_file() else {}
        data[key] = int(iterations)
        atomic_write_text(path, json.dumps(data, indent=1, sort_keys=True) + "\n")
    except (OSError, ValueError):
        pass


def _seconds(s: float) -> str:
    return f"{s:.0f}s" if s < 120 else f"{s / 60:.1f}min"


class Progress:
    """The display of one solve (see the module docstring).

    ``title`` names the stage and the measure (``"sagittal stage · effort"``), ``key`` the
    NLP's size for the iteration record.
    """

    def __init__(self, stream: TextIO, every: int, title: str, key: str):
        self.stream, self.every, self.title, self.key = stream, every, title, key
        self.expected = expected_iterations(key)
        self.t0 = time.perf_counter()
        self.bar = None
        self.last: tuple[int, object, object] | None = None
        if _is_terminal(stream):
            try:
                from tqdm import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=self.expected, desc=title, unit="it", file=stream,
                                dynamic_ncols=True, leave=True)

    def remaining(self, iteration: int) -> float | None:
        """Estimated seconds left, or None without a record (or when past it)."""
        if self.expected is None or iteration <= 0 or iteration >= self.expected:
            return None
        return (time.perf_counter() - self.t0) / iteration * (self.expected - iteration)

    def update(self, iteration: int, objective: float | Callable[[], float],
               violation: float | Callable[[], float]) -> None:
        """One IPOPT iteration: ``objective`` in the measure's units, scaled ``violation``.

        Either may be a function that computes it: it is called only when the figure is
        shown (every iteration on a terminal, every ``every``-th in a log, and at the end),
        so a solve that prints one line in ten does not evaluate the other nine.
        """
        self.last = (iteration, objective, violation)
        if self.bar is not None:
            objective, violation = _value(objective), _value(violation)
            if self.bar.total is not None and iteration >= self.bar.total:
                self.bar.total = iteration + 1
            self.bar.set_postfix_str(f"objective {objective:.6g}, constr. viol. "
                                     f"{violation:.1e}", refresh=False)
            self.bar.update(iteration + 1 - self.bar.n)
            return
        if self.every > 0 and iteration % self.every == 0:
            self._line(iteration, _value(objective), _value(violation))

    def _line(self, iteration: int, objective: float, violation: float) -> None:
        if iteration == 0:
            print(f"[{self.title}] expected iterations: "
                  f"{self.expected if self.expected is not None else '? (no earlier solve)'}",
                  file=self.stream)
            print(f"{'iter':>6} {'objective':>14} {'constr. viol.':>14} {'elapsed':>9} "
                  f"{'remaining':>10}", file=self.stream)
        left = self.remaining(iteration)
        print(f"{iteration:6d} {objective:14.6e} {violation:14.3e} "
              f"{time.perf_counter() - self.t0:8.2f}s "
              f"{'~' + _seconds(left) if left is not None else '?':>10}",
              file=self.stream, flush=True)

    def close(self, iterations: int, success: bool) -> None:
        """End of the solve: close the bar (or print the last iterate's line, whose objective is
        the one ``summary.json`` reports); a converged solve's count becomes the record."""
        if self.bar is not None:
            self.bar.close()
        elif self.last is not None and self.every and self.last[0] % self.every:
            iteration, objective, violation = self.last
            self._line(iteration, _value(objective), _value(violation))
        if success:
            record_iterations(self.key, iterations)


def _value(x: float | Callable[[], float]) -> float:
    return float(x()) if callable(x) else float(x)


def _is_terminal(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False
