"""The gait library: which task matches an entry, and a warm start from it."""

from __future__ import annotations

import dataclasses
import io
import shutil
from pathlib import Path

import pytest

from predyn.config import load_config
from predyn.config.loader import config_from_data
from predyn.task.contact import same_ground
from predyn.tasks.walk import library as gait_library
from predyn.tasks.walk import run as walk
from tests.conftest import SMALL_WALK_SOLVER, config_data, sagittal_walk_data, write_config


def _config(tmp: Path, name: str, **changes: object) -> Path:
    solver = {**SMALL_WALK_SOLVER, "initial_guess": "library"}
    return write_config(tmp, sagittal_walk_data(12, solver=solver, **changes), f"{name}.yaml")


@pytest.fixture(scope="module")
def library(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, int]:
    """A library of one sagittal gait solved cold at 1.3 m/s; its iteration count."""
    tmp = tmp_path_factory.mktemp("lib")
    step = walk.run(load_config(_config(tmp, "base")), tmp / "out", log=None, cold=True)
    assert step.converged, step.status
    lib = tmp / "gaits"
    (lib / "sagittal_1.3").mkdir(parents=True)
    for f in ("solution.npz", "summary.json"):
        shutil.copy2(tmp / "out" / f, lib / "sagittal_1.3" / f)
    return lib, step.iterations


def test_nearby_tasks_match_and_far_ones_do_not(library, tmp_path: Path) -> None:
    lib, _ = library
    (entry,) = gait_library.entries(lib)
    assert entry.speed == pytest.approx(1.3) and entry.dof_names[0] == "pelvis_tx"
    for changes, matches in (({"speed": 1.4}, True), ({"speed": 1.8}, False),
                             ({"leading": "left"}, False),
                             ({"subject": {"stature": 1.75, "mass": 80.0}}, True),
                             ({"subject": {"stature": 1.75, "mass": 95.0}}, False),
                             ({"ground": {"kind": "incline", "angle": 5.0}}, True)):
        pred = walk.build(load_config(_config(tmp_path, "t", **changes)), tmp_path / "o",
                          log=None)
        assert (gait_library.nearest(pred, lib) is not None) is matches, changes
    assert gait_library.entries(tmp_path / "nothing") == []


def test_a_nearby_task_starts_from_the_library(library, tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    lib, _ = library
    monkeypatch.setattr(gait_library.nearest, "__defaults__", (lib,))
    # (progress lines on, so that each solve prints its title)
    solver = {**SMALL_WALK_SOLVER, "initial_guess": "library", "progress_every": 1000}
    cfg = load_config(write_config(tmp_path, sagittal_walk_data(12, solver=solver,
                                                                speed=1.35), "near.yaml"))
    warm_log, cold_log = io.StringIO(), io.StringIO()
    step = walk.run(cfg, tmp_path / "warm", log=warm_log)
    assert step.converged, step.status
    assert step.summary["start"] == "library:sagittal_1.3"
    cold = walk.run(cfg, tmp_path / "cold", log=cold_log, cold=True)
    assert cold.converged and cold.summary.get("start") != "library:sagittal_1.3"
    # the solve's title names its start, so that the progress's iteration estimate of the
    # cold solve is not taken from the warm one (the history is kept by title)
    assert "[10-DOF model from sagittal_1.3 · " in warm_log.getvalue()
    assert "from sagittal_1.3" not in cold_log.getvalue()
    assert step.iterations < cold.iterations
    assert step.summary["effort"] == pytest.approx(cold.summary["effort"], rel=0.05)


def test_a_stair_starts_only_from_a_stair_of_a_near_rise(library) -> None:
    """A level gait is too far from a stair climb to start it; a stair entry starts stairs
    of a near rise, and only those; an entry's own ground is the same NLP wherever the
    stair's first nosing lies."""
    lib, _ = library
    (level,) = gait_library.entries(lib)
    assert level.ground == {"kind": "flat", "level": 0.0}
    stair = {"kind": "stairs", "rise": 0.17, "going": 0.3, "count": 3, "start": 0.1,
             "level": 0.0}
    assert level.ground_gap(stair) is None
    assert level.ground_gap({"kind": "incline", "angle_deg": -5.0, "level": 0.0}) == 0.0
    entry = dataclasses.replace(level, ground=stair)
    assert entry.ground_gap(stair | {"rise": 0.19}) == pytest.approx(0.02 / 0.05)
    assert entry.ground_gap(stair | {"rise": 0.25}) > 1.0  # beyond the gap: no match
    assert entry.ground_gap({"kind": "flat", "level": 0.0}) is None
    assert same_ground(entry.ground, stair | {"start": 0.4})
    assert not same_ground(entry.ground, stair | {"rise": 0.19})
    assert same_ground(level.ground, {"kind": "flat", "level": 0.0})


def test_the_shipped_configs_find_their_shipped_entries() -> None:
    """The README walk starts from the level entry, the fast walk from the fast entry, the
    stair config from the stair entry, each 5 deg ramp from its own entry (the -5 deg one's
    the first entry of a downhill ground), the backpack walk and the three strides from their
    own entries (of their conditions), each the same NLP; a task between the two speeds from
    the nearer; a ramp of another angle from the level entry."""
    root = Path(__file__).resolve().parents[1] / "configs"
    found = {}
    for name in ("walk", "walk_fast", "stair_step", "walk_slope", "walk_slope_down",
                 "walk_backpack", "stride", "stride_knee_brace", "stride_weak_ankle"):
        pred = walk.build(load_config(root / f"{name}.yaml"), None, log=None)
        gait = gait_library.nearest(pred)
        found[name] = (gait.folder.name, gait.same_nlp(pred))
    assert found == {"walk": ("human55_walk_1.3", True),
                     "walk_fast": ("human55_walk_1.6", True),
                     "stair_step": ("human55_stair_0.17", True),
                     "walk_slope": ("human55_slope_5", True),
                     "walk_slope_down": ("human55_slope_down_5", True),
                     "walk_backpack": ("human55_backpack_1.3", True),
                     "stride": ("human55_stride_1.3", True),
                     "stride_knee_brace": ("human55_stride_brace_1.3", True),
                     "stride_weak_ankle": ("human55_stride_weak_ankle_1.3", True)}
    data = config_data(root / "walk.yaml")
    data["model"] = str(root.parent / "models" / "human55.urdf")
    for speed, entry in ((1.4, "human55_walk_1.3"), (1.55, "human55_walk_1.6")):
        data["speed"] = speed
        pred = walk.build(config_from_data(data, root / "walk.yaml"), None, log=None)
        assert gait_library.nearest(pred).folder.name == entry, speed
    # another ramp: the level entry (a ground gap of 0 to any ramp) before a ramp's entry
    # 2 deg away; the ramp's own entry only for its very ground (its NLP), whatever the names
    data["speed"] = 1.3
    for angle, entry in ((-3.0, "human55_walk_1.3"), (-5.0, "human55_slope_down_5")):
        data["ground"] = {"kind": "incline", "angle": angle}
        pred = walk.build(config_from_data(data, root / "walk.yaml"), None, log=None)
        assert gait_library.nearest(pred).folder.name == entry, angle


def test_the_shipped_entries_name_their_model_relative_to_their_own_folder() -> None:
    """Every shipped entry (and the solution its scales come from) finds the checkout's own
    models/human55.urdf from where it lies, not by the path of the machine that made it."""
    import json

    import numpy as np

    root = Path(__file__).resolve().parents[1]
    folders = [f for e in gait_library.entries() for f in (e.folder, e.folder / "scales")
               if (f / "solution.npz").is_file()]
    assert len(folders) >= 3
    for folder in folders:
        with np.load(folder / "solution.npz") as data:
            meta = json.loads(str(data["metadata"]))
        assert (folder / meta["model_relpath"]).resolve() == root / "models" / "human55.urdf"


def test_an_entry_s_multipliers_apply_only_under_its_own_measure(library,
                                                                 tmp_path: Path) -> None:
    """Its multipliers go to tasks of its NLP (its own, a nearby speed), not to the same task
    under other measure weights or other per-DOF joint weights (another optimum, whose
    multipliers these are not), nor to another ground or other foot separation rows."""
    lib, _ = library
    (entry,) = gait_library.entries(lib)
    base_measure = sagittal_walk_data(12)["measure"]
    base_contact = sagittal_walk_data(12).get("contact", {})
    for changes, applies in (({}, True), ({"speed": 1.35}, True),
                             ({"measure": {"kind": "effort", "passive_weight": 1.0,
                                           "acceleration_weight": 0.01}}, False),
                             ({"measure": {**base_measure,
                                           "joint_weights": {"l5s1_flexion": 0.5}}}, False),
                             ({"ground": {"kind": "incline", "angle": 5.0}}, False),
                             # other separation rows (of the same name) or imposed last
                             ({"contact": {**base_contact, "foot_separation": "distance"}},
                              False),
                             ({"contact": {**base_contact, "foot_separation_last": True}},
                              False)):
        pred = walk.build(load_config(_config(tmp_path, "t", **changes)), tmp_path / "o",
                          log=None)
        assert entry.multipliers_apply(pred) is applies, changes


def test_a_walk_whose_measure_is_named_by_its_kind_records_no_joint_weights(
        library, tmp_path: Path) -> None:
    """``measure: effort`` (the kind alone, the schema's default form) is summarized, with no
    per-DOF weights, and the entry's multipliers do not go to it (another measure)."""
    lib, _ = library
    (entry,) = gait_library.entries(lib)
    cfg = load_config(_config(tmp_path, "kind", measure="effort"))
    pred = walk.build(cfg, tmp_path / "p", log=None)
    assert entry.multipliers_apply(pred) is False
    step = walk.run(cfg, tmp_path / "out", log=None, cold=True, plots=False)
    assert step.converged, step.status
    assert step.summary["joint_weights"] == {}


def _conditioned_copy(entry_folder: Path, dest: Path, condition: dict) -> None:
    """A copy of a library entry whose summary records ``condition``."""
    from predyn.solution import Solution

    entry = Solution.load(entry_folder)
    entry.summary["condition"] = condition
    entry.save(dest)


def test_a_config_s_condition_is_what_it_declares_beyond_its_numbers(tmp_path: Path) -> None:
    """A plain step declares nothing; loads, joint ranges, a stride and a stride's torque
    capacities are recorded, as JSON values that compare equal once written and read."""
    import json

    plain = load_config(_config(tmp_path, "plain"))
    assert plain.condition() == {}
    loads = [{"segment": "torso", "mass": 10, "offset": [0, 0, 0.1]}]
    loaded = load_config(_config(tmp_path, "loaded", loads=loads,
                                 joint_ranges={"right_knee_flexion": [0, 20]}))
    assert loaded.condition() == {
        "loads": [{"segment": "torso", "mass": 10.0, "offset": [0.0, 0.0, 0.1]}],
        "joint_ranges": {"right_knee_flexion": [0.0, 20.0]}}
    assert json.loads(json.dumps(loaded.condition())) == loaded.condition()
    stride = load_config(_config(tmp_path, "stride", task="stride",
                                 torque_capacity={"right_ankle_flexion": 0.4}))
    assert stride.condition() == {"task": "stride",
                                  "torque_capacity": {"right_ankle_flexion": 0.4}}


def test_an_entry_of_a_condition_starts_only_its_condition_and_first(library,
                                                                     tmp_path: Path) -> None:
    """An entry solved under a condition (here a carried load) is the start of tasks of that
    very condition, before a plain step of the same numbers (which sorts after it); it starts
    no other task: a plain one or another load starts from the plain step."""
    lib, _ = library
    (plain,) = gait_library.entries(lib)
    both = tmp_path / "gaits"
    shutil.copytree(plain.folder, both / plain.folder.name)
    load = {"segment": "torso", "mass": 10.0, "offset": [0.0, 0.0, 0.1]}
    _conditioned_copy(plain.folder, both / "a_loaded_1.3", {"loads": [load]})
    for name, changes in (("a_loaded_1.3", {"loads": [load]}),
                          ("a_loaded_1.3", {"loads": [load], "speed": 1.4}),
                          ("sagittal_1.3", {}),
                          ("sagittal_1.3", {"loads": [{**load, "mass": 12.0}]})):
        pred = walk.build(load_config(_config(tmp_path, "t", **changes)), tmp_path / "o",
                          log=None)
        assert gait_library.nearest(pred, both).folder.name == name, changes


def test_a_stride_entry_starts_strides_as_a_stride(library, tmp_path: Path) -> None:
    """A stride entry is the same NLP as a stride task's (its scales and ground apply), not a
    step's, and it starts the stride with its own motion over the whole stride time; a
    plain step entry is a start for a stride only (its step and mirror image)."""
    lib, _ = library
    (plain,) = gait_library.entries(lib)
    _conditioned_copy(plain.folder, tmp_path / "gaits" / "stride_1.3", {"task": "stride"})
    (entry,) = gait_library.entries(tmp_path / "gaits")
    assert entry.is_stride and not plain.is_stride
    stride = walk.build(load_config(_config(tmp_path, "s", task="stride",
                                            transcription={"nodes": 24})),
                        tmp_path / "o", log=None)
    step = walk.build(load_config(_config(tmp_path, "t")), tmp_path / "p", log=None)
    assert entry.same_nlp(stride) and not entry.same_nlp(step)
    assert plain.same_nlp(step) and not plain.same_nlp(stride)
    assert entry.distance(step) is None and plain.distance(stride) is not None
    # (the entry, a step relabelled here, stretched to the stride's time: its last point
    # at the stride's end)
    end = gait_library.library_guess(stride, entry)([stride.horizon_time])["q"][:, 0]
    assert end == pytest.approx(entry.solution.q[:, -1])
