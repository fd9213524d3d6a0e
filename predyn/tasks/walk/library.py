"""Solved gaits shipped with predyn: the start a walk gets without asking.

A cold 55-DOF walk spends most of its iterations finding a gait at all; a nearby task starts
far better from a solved one. ``predyn/data/gaits/<name>/`` holds the step of a walk solved
cold by its shipped config (``solution.npz``, ``summary.json``, as ``Solution.save`` writes
them; ``scripts/build_gait_library.py`` makes them). A walk whose config says
``solver.initial_guess: library`` starts from the nearest entry that matches its task:

- the same DOF (by name), contact points and leading foot;
- the task's condition (``WalkConfig.condition``: a stride, carried loads, declared joint
  ranges, a stride's torque capacities), when the entry records one: an entry solved under
  a condition starts only tasks of that very condition, and is preferred to the plain steps
  for them; a plain step (no condition) starts any task, a stride from the step and its
  mirror image;
- speed within ``MAX_SPEED_GAP`` (m/s), step length within ``MAX_STEP_GAP`` (m), subject
  stature and mass within ``MAX_SUBJECT_RATIO`` of the entry's;
- the ground (``summary.ground``; flat when the entry does not say): a stair task needs a
  stair entry whose rise is within ``MAX_RISE_GAP`` (m), since a level gait is too far from a
  stair climb to start it (docs/tasks.md); any other task starts from an entry on the same
  kind of ground (a slope within ``MAX_ANGLE_GAP`` deg) or on flat ground;

the entry's motion stretched to the new step (or stride) time (``Solution.resampled_guess``)
and IPOPT warm-started from it (``Study.solve(warm_start=True)``). With no match, or
``predyn predict --cold``, the walk starts as ``initial_guess: sagittal`` does. From a plain
step, carried loads, joint ranges, joint weights and the physiology settings may differ: the
entry is only a start.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from predyn.solution import Solution
from predyn.solve.multipliers import load as load_multipliers
from predyn.task.contact import same_ground
from predyn.tasks.walk.schema import ContactConfig

if TYPE_CHECKING:
    from predyn.tasks.walk.run import WalkPrediction

LIBRARY = Path(__file__).resolve().parents[2] / "data" / "gaits"
MAX_SPEED_GAP = 0.3  # m/s
MAX_STEP_GAP = 0.15  # m
MAX_SUBJECT_RATIO = 0.15
MAX_RISE_GAP = 0.05  # m
MAX_ANGLE_GAP = 5.0  # deg


@dataclass(frozen=True)
class LibraryGait:
    """One solved step of the library and what it was solved for."""

    folder: Path
    speed: float
    step_length: float
    stature: float
    mass: float
    dof_names: tuple[str, ...]
    contact_frames: tuple[str, ...]
    leading: str
    #: the ground it was solved on (``Ground.describe()``)
    ground: dict = field(compare=False)
    #: the condition it was solved under (``WalkConfig.condition``; {}: a plain step, as an
    #: entry that does not record one was)
    condition: dict = field(compare=False)
    #: the solved step itself (read once with the entry)
    solution: Solution = field(repr=False, compare=False)

    @classmethod
    def read(cls, folder: Path) -> LibraryGait:
        sol = Solution.load(folder)
        s = sol.summary
        return cls(folder, float(s["speed_m_s"]), float(s["step_length_m"]),
                   float(s["subject"]["stature"]), float(s["subject"]["mass"]),
                   tuple(sol.dof_names), tuple(s["contact_frames"]), str(s["leading_foot"]),
                   dict(s.get("ground") or {"kind": "flat"}), dict(s.get("condition") or {}),
                   sol)

    @property
    def is_stride(self) -> bool:
        """Whether the entry is a stride (a full gait cycle) rather than a step."""
        return self.condition.get("task") == "stride"

    def ground_gap(self, task: dict) -> float | None:
        """How far the task's ground is from the entry's (dimensionless), None if the entry
        cannot start it."""
        mine, theirs = self.ground.get("kind", "flat"), task.get("kind", "flat")
        if theirs == "stairs":
            if mine != "stairs":
                return None
            return abs(float(task["rise"]) - float(self.ground["rise"])) / MAX_RISE_GAP
        if mine == "flat":
            return 0.0
        if mine == theirs == "incline":
            return abs(float(task["angle_deg"]) - float(self.ground["angle_deg"])) / MAX_ANGLE_GAP
        return None

    def same_nlp(self, pred: WalkPrediction) -> bool:
        """Whether the task's NLP is the entry's up to the task's numbers (speed, step,
        subject): a step from a step entry or a stride from a stride entry, on the entry's
        very ground (a stair's position is the guess's). Then the entry's scales apply, and
        the entry's ground is kept."""
        return (pred.is_stride == self.is_stride
                and same_ground(self.ground, pred.contact.ground.describe()))

    def distance(self, pred: WalkPrediction) -> float | None:
        """How far the task is from this entry (dimensionless), None if it does not match."""
        subject = pred.config.subject
        if (tuple(pred.skeleton.dof_names) != self.dof_names
                or tuple(p.frame for p in pred.contact.points) != self.contact_frames
                or pred.config.leading != self.leading
                or (self.condition and self.condition != pred.config.condition())):
            return None
        ground = self.ground_gap(pred.contact.ground.describe())
        if ground is None:
            return None
        gaps = (ground, abs(pred.speed - self.speed) / MAX_SPEED_GAP,
                abs(pred.step_length - self.step_length) / MAX_STEP_GAP,
                abs(subject.stature / self.stature - 1) / MAX_SUBJECT_RATIO,
                abs(subject.mass / self.mass - 1) / MAX_SUBJECT_RATIO)
        # (a task exactly at a limit, 1.6 m/s from 1.3 m/s, matches despite rounding)
        return sum(g * g for g in gaps) ** 0.5 if max(gaps) <= 1.0 + 1e-9 else None

    def multipliers_apply(self, pred: WalkPrediction) -> bool:
        """Whether the entry's IPOPT multipliers belong to the task's NLP: :meth:`same_nlp`
        under the same measure, its terms and their weights by name and its per-DOF
        ``joint_weights`` (other weights make another optimum, whose multipliers these are
        not; an entry that does not record its joint weights counts as unweighted), and its
        foot separation rows (another kind makes other rows of the same name)."""
        weights = self.solution.summary.get("joint_weights") or {}
        # (an entry that does not record its separation was built with the lateral rows,
        # 5 cm, from the start: the schema's defaults then)
        separation = (self.solution.summary.get("foot_separation")
                      or ContactConfig().separation_record())
        return (self.same_nlp(pred)
                and self.solution.summary.get("measure") == pred.problem.measure.name
                and weights == pred.config.joint_weights()
                and separation == pred.config.contact.separation_record())


def entries(library: Path = LIBRARY) -> list[LibraryGait]:
    """Every gait of the library (folders with a ``solution.npz``), sorted by name."""
    if not library.is_dir():
        return []
    return [LibraryGait.read(f) for f in sorted(library.iterdir())
            if (f / "solution.npz").is_file() and (f / "summary.json").is_file()]


def nearest(pred: WalkPrediction, library: Path = LIBRARY) -> LibraryGait | None:
    """The matching entry nearest to the walk's task, or None: one of the task's own
    condition first (a backpack walk starts from the backpack entry, not from the plain
    step at the same speed), else a plain step; among those, one of the task's NLP first
    (:meth:`LibraryGait.same_nlp`: the 5 deg ramp starts from the ramp's entry, not from
    the level one, whose ground gap to any ramp is 0), then the nearest."""
    condition = pred.config.condition()
    scored = [(g.condition != condition, not g.same_nlp(pred), d, g.folder.name, g)
              for g in entries(library) if (d := g.distance(pred)) is not None]
    return min(scored, key=lambda p: p[:4])[4] if scored else None


def library_guess(pred: WalkPrediction, gait: LibraryGait):  # noqa: ANN201 - GuessProvider
    """The entry's step (or stride) stretched to the walk's (a warm start)."""
    return gait.solution.resampled_guess(pred.horizon_time)


#: folder of the solution the entry's NLP took its scales from (with its multipliers)
SCALES = "scales"


def library_scale_guess(pred: WalkPrediction, gait: LibraryGait):  # noqa: ANN201
    """The guess the entry's last NLP took its scales from, stretched like the entry, or None.

    With it a walk of the same task builds exactly the NLP the entry and its multipliers
    belong to (``HermiteSimpson.scale_guess``).
    """
    folder = gait.folder / SCALES
    if not (folder / "solution.npz").is_file():
        return None
    return Solution.load(folder).resampled_guess(pred.horizon_time)


def library_multipliers(gait: LibraryGait) -> dict[str, np.ndarray] | None:
    """The entry's IPOPT multipliers (``multipliers.npz``), if it has them.

    They belong to the NLP the entry was last solved in, scaled from the entry itself; a
    walk of the same task (same mesh) started from the entry builds the same NLP and starts
    IPOPT from them too (``Study.solve`` ignores them for an NLP of another shape).
    """
    return load_multipliers(gait.folder)
