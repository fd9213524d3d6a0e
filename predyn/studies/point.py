"""One prediction from any task config, optionally warm-started from a nearby solution.

What ``predyn predict`` does for one config (the task's runner), plus a start: the solution of
a nearby problem (another measure weight, the neighbouring speed of a sweep), stretched to this
problem's horizon (``Solution.resampled_guess``) and solved with ``Study.solve(...,
warm_start=True)``. Sweeps and the identification of a performance measure are made of these.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from pydantic import BaseModel

from predyn.simulation import ReferenceMotion
from predyn.solution import Solution
from predyn.tasks import point_of


@dataclass
class Predicted:
    """The prediction of one config.

    ``solution``: the predicted motion (for a walk: the step); ``cycle``: the full gait
    cycle of a walk (None otherwise); ``reference``: the true motion a trajectory config
    names in its ``reference:`` section (None otherwise).
    """

    solution: Solution
    cycle: Solution | None = None
    reference: ReferenceMotion | None = None


def predict(cfg: BaseModel, out: Path | None = None, start: Solution | None = None,
            log: TextIO | None = None) -> Predicted:
    """Solve ``cfg`` (a validated task config); write the normal result folder to ``out``.

    Without ``start`` this is ``predyn predict``'s run (a walk with ``initial_guess:
    sagittal`` and no ``out`` starts from the kinematic pattern: the stage needs a folder);
    with it the solve starts from ``start`` stretched to this problem's horizon, with IPOPT's
    warm-start options and ``start.multipliers`` when it carries them (a solution solved in
    this or a worker's process, or a sweep point's read back with the multipliers its solve
    saved beside it; ``Solution.load`` alone reads none) and they fit the NLP
    (docs/walking.md, Speed: a sweep of seven walking speeds in 25 % fewer iterations). The
    task's point predictor (``predyn.tasks.TASKS``) does the work; a task whose files are
    not predictions (``identify``) is a :class:`ConfigError` at ``task``.
    """
    from predyn.config.loader import config_path

    return point_of(cfg.task, str(config_path(cfg)))(cfg, out, start, log)
