"""``task: stride``: a full gait cycle without symmetry, and its per-side changes (sagittal)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from predyn.config import load_config
from predyn.task.symmetry import Periodicity
from predyn.tasks.walk import run as walk
from tests.conftest import sagittal_walk_data, write_config

NODES = 20  # per step, as the shipped sagittal walk; the stride has twice as many


def _config(tmp_path, task: str, **changes):
    data = sagittal_walk_data(nodes=2 * NODES if task == "stride" else NODES, **changes)
    data["task"] = task
    data["solver"] = {"tolerance": 1e-6, "max_iterations": 1500, "progress_every": 0}
    return load_config(write_config(tmp_path, data, f"{task}.yaml"))


def test_a_stride_is_periodic_over_two_steps(tmp_path) -> None:
    pred = walk.build(_config(tmp_path, "stride"), tmp_path, log=None)
    assert isinstance(pred.symmetry, Periodicity)
    assert pred.problem.horizon.guess == pytest.approx(2 * pred.step_time)
    shift = pred.symmetry.shift(pred.skeleton.nq)
    assert shift[pred.skeleton.dof_names.index("pelvis_tx")] == pytest.approx(
        2 * pred.step_length)
    # the other foot's heel strikes in the middle of the stride, the leading one's at the end
    L = pred.contact.loaded(4 * NODES + 1)
    frames = [p.frame for p in pred.contact.points]
    lead, other = pred.config.leading, "left" if pred.config.leading == "right" else "right"
    assert L[frames.index(f"{lead}_heel"), 0] and L[frames.index(f"{lead}_heel"), -1]
    assert L[frames.index(f"{other}_heel"), 2 * NODES]
    assert not L[frames.index(f"{other}_heel"), 2 * NODES - 1]


def test_the_symmetric_stride_reproduces_the_step_and_a_brace_holds(tmp_path) -> None:
    """Two steps of the symmetric walk are a stride: same effort and curves (the torque
    scales, which weigh the midpoint smoothing, are equal on twin joints); a knee braced to
    0-20 deg stays inside, and the stride becomes asymmetric."""
    step_dir, stride_dir, brace_dir = (tmp_path / n for n in ("step", "stride", "brace"))
    step = walk.run(_config(tmp_path, "walk"), step_dir, log=None)
    stride = walk.run(_config(tmp_path, "stride"), stride_dir, log=None)
    assert step.converged and stride.converged
    assert stride.objective == pytest.approx(2 * step.objective, rel=2e-3)
    from predyn.solution import Solution

    cycle = Solution.load(step_dir / "cycle")
    t = np.linspace(0.0, cycle.final_time, 101)
    rot = [i for i, n in enumerate(cycle.dof_names) if not n.startswith("pelvis_t")]
    gap = np.abs(cycle.sample(t)["q"][rot] - stride.sample(t)["q"][rot])
    assert np.degrees(gap.max()) < 1.0
    a = json.loads((stride_dir / "summary.json").read_text())["asymmetry"]
    assert abs(a["knee_flexion_range_deg"]["symmetry_index_pct"]) < 2.0

    # the braced walk of the same person, started from the unbraced one (from the pattern,
    # IPOPT ends at a locally infeasible point with the passive-moment and acceleration cost)
    brace = walk.predict(_config(tmp_path, "stride",
                                 joint_ranges={"right_knee_flexion": [0.0, 20.0]}), brace_dir,
                         start=stride).solution
    assert brace.converged
    knee = np.degrees(brace.q[brace.dof_names.index("right_knee_flexion")])
    assert knee.min() >= -1e-6 and knee.max() <= 20.0 + 1e-6
    other = np.degrees(brace.q[brace.dof_names.index("left_knee_flexion")])
    assert other.max() > 40.0  # the brace is one-sided
    a = json.loads((brace_dir / "summary.json").read_text())["asymmetry"]
    assert a["knee_flexion_range_deg"]["symmetry_index_pct"] < -50.0


def test_without_midpoint_smoothing_the_stride_is_exactly_two_steps(tmp_path) -> None:
    """Without the smoothing, the stride started from the step's cycle is the same optimum
    to the solver's tolerance, and IPOPT sees it at once."""
    from predyn.solution import Solution
    from predyn.studies.point import predict

    def cfg(task: str, nodes: int, ipopt: dict):
        data = sagittal_walk_data(nodes=nodes)
        data["task"] = task
        data["transcription"] = {"nodes": nodes, "midpoint_smoothing": 0.0}
        data["solver"] = {"tolerance": 1e-6, "max_iterations": 1500, "progress_every": 0,
                          "ipopt": ipopt}
        return load_config(write_config(tmp_path, data, f"{task}.yaml"))

    step = predict(cfg("walk", 8, {}), out=tmp_path / "step").solution
    cycle = Solution.load(tmp_path / "step" / "cycle")
    tight = {"mu_init": 1e-8, "bound_push": 1e-9, "bound_frac": 1e-9}
    stride = predict(cfg("stride", 16, tight), start=cycle).solution
    assert step.converged and stride.converged
    assert stride.objective == pytest.approx(2 * step.objective, rel=1e-3)
    assert stride.iterations <= 10
