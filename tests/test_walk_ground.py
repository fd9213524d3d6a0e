"""Walks on other grounds (sagittal model): a 5 deg slope and a stair of 0.17 m."""

from __future__ import annotations

import json

import numpy as np
import pytest

from predyn.config import load_config
from predyn.errors import ConfigError
from predyn.task.contact import InclinedPlane, Stairs
from predyn.tasks.walk import run as walk
from tests.conftest import sagittal_walk_data, write_config

SOLVER = {"tolerance": 1e-6, "max_iterations": 1500, "progress_every": 0}


def _config(tmp_path, **changes):
    data = sagittal_walk_data(nodes=20, solver=SOLVER, **changes)
    return load_config(write_config(tmp_path, data))


def test_up_a_slope_the_step_ends_higher_and_the_feet_stand_on_the_plane(tmp_path) -> None:
    cfg = _config(tmp_path, ground={"kind": "incline", "angle": 5.0})
    step = walk.run(cfg, tmp_path / "out", log=None)
    assert step.converged
    pred = walk.build(cfg, None, log=None)
    assert isinstance(pred.contact.ground, InclinedPlane)
    tz = step.dof_names.index("pelvis_tz")
    rise = step.q[tz, -1] - step.q[tz, 0]
    assert rise == pytest.approx(pred.step_length * np.tan(np.radians(5.0)), abs=1e-6)
    x = pred.contact.positions_at(step.q)  # (3, M, P)
    on = pred.contact.loaded(step.t.size).T  # (M, P)
    height = x[2] - np.tan(np.radians(5.0)) * x[0]
    assert np.max(np.abs(height[on])) < 1e-6  # loaded points on the plane
    assert np.min(height) > -1e-6  # no point below it
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    # between collocation points (the fine grid) the interpolant may dip a little
    assert s["ground"]["kind"] == "incline" and s["max_penetration_m"] < 1e-3


def test_up_a_stair_each_foot_stands_on_its_tread_and_clears_the_nosing(tmp_path) -> None:
    cfg = _config(tmp_path, ground={"kind": "stairs", "rise": 0.17}, speed=0.5,
                  step_length=0.30)
    step = walk.run(cfg, tmp_path / "out", log=None)
    assert step.converged
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    ground = Stairs(s["ground"]["rise"], s["ground"]["going"], s["ground"]["count"],
                    s["ground"]["start"])
    tz = step.dof_names.index("pelvis_tz")
    assert step.q[tz, -1] - step.q[tz, 0] == pytest.approx(0.17, abs=1e-6)
    assert s["nosing_clearance_m"] > 0.0  # the toes pass above every nosing they cross
    assert s["max_penetration_m"] < 1e-3
    pred = walk.build(cfg, None, log=None)
    x = pred.contact.positions_at(step.q)
    on = pred.contact.loaded(step.t.size).T
    gap = x[2] - ground.height(x[0], x[1])
    assert np.max(np.abs(gap[on])) < 1e-5  # a loaded point stands on a tread, not a riser


def test_a_stair_needs_a_step_length_that_fits_its_treads(tmp_path) -> None:
    with pytest.raises(ConfigError, match="step_length"):
        _config(tmp_path, ground={"kind": "stairs", "rise": 0.17})
    with pytest.raises(ConfigError, match="ground"):
        _config(tmp_path, ground={"kind": "incline"})
