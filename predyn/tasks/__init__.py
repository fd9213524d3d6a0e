"""The task table: every kind of task file, its schema and how it is run.

A task file's ``task`` key names one row of ``TASKS``. The row names its schema (the pydantic
class the loader validates the file with), its runner (what ``predyn predict`` calls) and its
point predictor (what sweeps and identifications call, optionally warm-started), all as
strings imported only when asked for: reading this table imports nothing else of predyn, so
the config reader (``predyn.config.loader``) and every layer may read it without pulling the
tasks' code in (``tests/test_architecture.py`` checks that this module stays a leaf).

A runner module has ``run(cfg, out, log=..., cold=...) -> Solution`` (build, solve and write
the result folder ``out``; ``cold``: do not start from a shipped solution) and
``report(solution) -> str`` (the line ``predyn predict`` prints). A point predictor is
``predict(cfg, out=None, start=None, log=None) -> predyn.studies.point.Predicted``.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import cache
from types import ModuleType
from typing import Any

from predyn.errors import ConfigError


@dataclass(frozen=True)
class Task:
    """One kind of task file.

    Attributes:
        name: the value of the file's ``task`` key.
        schema: ``"module:Class"`` of its pydantic schema.
        runner: module with ``run`` and ``report`` (None: ``predyn predict`` does not run it).
        point: ``"module:function"`` predicting one config, optionally warm-started (None:
            a file of this task is not a prediction).
        command: the sub-command that runs its files.
        validated: ``predyn predict`` compares its result with normative gait.
    """

    name: str
    schema: str
    runner: str | None = None
    point: str | None = None
    command: str = "predict"
    validated: bool = False


TASKS: dict[str, Task] = {t.name: t for t in (
    Task("trajectory", "predyn.tasks.trajectory.schema:TrajectoryConfig",
         runner="predyn.tasks.trajectory.run", point="predyn.tasks.trajectory.run:predict"),
    Task("walk", "predyn.tasks.walk.schema:WalkConfig", runner="predyn.tasks.walk.run",
         point="predyn.tasks.walk.run:predict", validated=True),
    Task("stride", "predyn.tasks.stride.schema:StrideConfig", runner="predyn.tasks.walk.run",
         point="predyn.tasks.walk.run:predict", validated=True),
    Task("identify", "predyn.identification.config:IdentifyConfig", command="identify"),
)}


def _attribute(spec: str) -> Any:
    module, _, name = spec.partition(":")
    return getattr(importlib.import_module(module), name)


@cache
def schema_of(name: str) -> Any:
    """The schema class of task ``name`` (a pydantic model; KeyError for an unknown task)."""
    return _attribute(TASKS[name].schema)


def prediction_task(name: str, file: str | None = None) -> Task:
    """The row of task ``name`` if its files are predictions, else a :class:`ConfigError` at
    ``task`` naming ``file`` and the command that runs them (``predyn identify``)."""
    task = TASKS[name]
    if task.runner is None or task.point is None:
        raise ConfigError(f"expected a prediction ({', '.join(predictions())}), got {name!r} "
                          f"(its files are run by `predyn {task.command}`)", file=file,
                          key="task")
    return task


def runner_of(name: str, file: str | None = None) -> ModuleType:
    """The runner module of task ``name``; a :class:`ConfigError` at ``task`` (naming
    ``file``) when its files are not predictions."""
    return importlib.import_module(prediction_task(name, file).runner)  # type: ignore[arg-type]


def point_of(name: str, file: str | None = None) -> Any:
    """The point predictor of task ``name`` (see the module docstring); errors as
    :func:`runner_of`."""
    return _attribute(prediction_task(name, file).point)  # type: ignore[arg-type]


def predictions() -> list[str]:
    """The tasks whose files ``predyn predict`` runs."""
    return [t.name for t in TASKS.values() if t.runner is not None]
