"""The viewer's pieces without a browser: frames, shapes, arrows, the clip and the scene log."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

from predyn.solution import Solution
from predyn.viz.arrows import ArrowStyle, arrow_track
from predyn.viz.clip import Clip
from predyn.viz.frames import frame_times, sample_frames
from predyn.viz.ground import ground_grid
from predyn.viz.playback import ROOT, Playback
from predyn.viz.recorder import RecordingWindow
from predyn.viz.scene import SkeletonScene, stick_figure
from predyn.viz.shapes import Y_TO_Z, PlacedMesh, capsule_mesh, geometry_object, material
from tests.conftest import PENDULUM


def pendulum_solution(final_time: float = 0.5, intervals: int = 10) -> Solution:
    """q(t) = -t (rad): the bar swings down at 1 rad/s, on 2N+1 uniform points."""
    t = np.linspace(0.0, final_time, 2 * intervals + 1)
    q = -t[None, :]
    return Solution(t=t, q=q, v=-np.ones_like(q), a=np.zeros_like(q), tau=np.zeros_like(q),
                    dof_names=["pivot"], tau_names=["pivot"], model_path=str(PENDULUM))


def test_frame_times_cover_both_ends_at_about_the_rate():
    t = frame_times(0.0, 0.43, 60)
    assert t[0] == 0.0 and t[-1] == 0.43
    assert t.size == 27
    assert np.allclose(np.diff(t), 0.43 / 26)
    assert frame_times(0.0, 1.1, 60).size == 67  # 1.1 s at exactly 60 fps


def test_sample_frames_follows_the_solution_interpolant():
    sol = pendulum_solution()
    model = pin.buildModelFromUrdf(str(PENDULUM))
    frames = sample_frames(sol, model, fps=60)
    assert frames.count == 31 and frames.fps == pytest.approx(60.0)
    assert np.allclose(frames.q[0], -frames.times, atol=1e-12)
    assert frames.clip_time(30) == pytest.approx(0.5)


def test_sample_frames_interpolates_a_quaternion_root_on_the_manifold():
    model = pin.buildSampleModelHumanoid()
    q0, q1 = pin.neutral(model), pin.randomConfiguration(model)
    q1[:3] = [0.5, 0.0, 1.0]
    t = np.array([0.0, 0.5, 1.0])
    qs = np.column_stack([q0, pin.interpolate(model, q0, q1, 0.5), q1])
    sol = Solution(t=t, q=qs, v=np.zeros((model.nv, 3)), a=np.zeros((model.nv, 3)),
                   tau=np.zeros((0, 3)), dof_names=[f"d{i}" for i in range(model.nv)],
                   tau_names=[], root="free-flyer")
    frames = sample_frames(sol, model, fps=10)
    assert frames.q.shape == (model.nq, 11)
    assert np.allclose(np.linalg.norm(frames.q[3:7], axis=0), 1.0)
    assert np.allclose(frames.q[:, 5], qs[:, 1], atol=1e-9)


def test_sample_frames_takes_forces_with_their_centre_of_pressure():
    sol = pendulum_solution()
    m = sol.t.size
    sol.extras = {"grf_left": np.tile([[0.0], [0.0], [100.0]], (1, m)),
                  "cop_left": np.zeros((3, m)), "grf_right": np.ones((3, m))}  # no cop_right
    frames = sample_frames(sol, pin.buildModelFromUrdf(str(PENDULUM)), fps=30)
    assert list(frames.forces) == ["left"]
    assert np.allclose(frames.forces["left"][0][2], 100.0)


def test_sample_frames_refuses_a_solution_of_another_model():
    sol = pendulum_solution()
    sol.q = np.zeros((2, sol.t.size))
    with pytest.raises(Exception, match="nq = 1"):
        sample_frames(sol, pin.buildModelFromUrdf(str(PENDULUM)))


def test_cylinder_axis_turns_from_threejs_y_to_pinocchio_z():
    model = pin.buildModelFromUrdf(str(PENDULUM))
    visuals = pin.buildGeomFromUrdf(model, str(PENDULUM), pin.GeometryType.VISUAL)
    obj = geometry_object(visuals.geometryObjects[0])
    assert isinstance(obj, PlacedMesh)
    data = obj.lower()
    assert data["geometries"][0]["type"] == "CylinderGeometry"
    assert data["geometries"][0]["height"] == pytest.approx(0.4)
    # three.js reads the matrix column-major
    matrix = np.array(data["object"]["matrix"]).reshape(4, 4).T
    assert np.allclose(matrix, Y_TO_Z)
    assert np.allclose(matrix[:3, :3] @ [0, 1, 0], [0, 0, 1])
    assert data["materials"][0]["color"] == (217 << 16) | (115 << 8) | 38


def test_capsule_mesh_spans_its_length_plus_two_radii():
    geom = capsule_mesh(0.05, 0.3)
    assert np.allclose(geom.vertices.min(axis=0), [-0.05, -0.05, -0.2], atol=1e-3)
    assert np.allclose(geom.vertices.max(axis=0), [0.05, 0.05, 0.2], atol=1e-3)
    assert geom.faces.max() < len(geom.vertices)


def test_mesh_files_are_drawn_with_their_scale(tmp_path):
    stl = tmp_path / "tri.stl"
    stl.write_text("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                   "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
    import coal

    geom = pin.GeometryObject("tri", 0, pin.SE3.Identity(), coal.Sphere(0.1))
    geom.geometry = coal.Box(1, 1, 1)
    box = geometry_object(geom)
    assert box is not None and box.lower()["geometries"][0]["type"] == "BoxGeometry"
    mesh = pin.GeometryObject("tri", 0, pin.SE3.Identity(), coal.Sphere(0.1))
    loader = coal.MeshLoader()
    mesh.geometry = loader.load(str(stl))
    mesh.meshPath = str(stl)
    mesh.meshScale = np.array([2.0, 3.0, 4.0])
    obj = geometry_object(mesh)
    assert obj is not None
    data = obj.lower()
    assert data["geometries"][0]["format"] == "stl"
    assert np.allclose(np.array(data["object"]["matrix"]).reshape(4, 4).T,
                       np.diag([2.0, 3.0, 4.0, 1.0]))


def test_material_keeps_colour_and_transparency():
    m = material((1.0, 0.5, 0.0, 0.5)).lower({})
    assert m["color"] == 0xFF8000 and m["transparent"] and m["opacity"] == 0.5


def test_stick_figure_for_a_model_without_visuals():
    model = pin.buildSampleModelHumanoid()
    sticks = stick_figure(model)
    kinds = {type(g.geometry).__name__ for g in sticks.geometryObjects}
    assert kinds == {"Sphere", "Capsule"}
    assert sticks.ngeoms > model.njoints - 1


def test_scene_placements_are_pinocchio_geometry_placements():
    from predyn.skeleton import Skeleton

    sk = Skeleton.from_urdf(PENDULUM)
    scene = SkeletonScene(sk)
    assert scene.names == ["bar_0"]
    q = np.array([[0.0, -np.pi / 2]])
    pl = scene.placements(q)
    # q = 0: bar centre 0.2 m along +x from the pivot at z = 0.5; q = -pi/2: straight down
    assert np.allclose(pl.positions["bar_0"][0], [0.2, 0.0, 0.5])
    assert np.allclose(pl.positions["bar_0"][1], [0.0, 0.0, 0.3], atol=1e-12)


def test_arrow_is_one_body_weight_per_metre_and_hidden_without_force():
    weight = 700.0
    force = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [700.0, 350.0, 0.0]])
    force[0, 1] = 350.0  # frame 1: 45 degrees forward, |F| = W / sqrt(2)
    point = np.array([[0.1, 0.2, 0.3], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    tr = arrow_track(force, point, weight, ArrowStyle(metres_per_weight=1.0, head_length=0.1))
    assert list(tr.visible) == [True, True, False]
    assert np.allclose(tr.shaft_position, point.T)
    assert tr.shaft_scale[0, 2] == pytest.approx(0.9)  # 1 m minus the 0.1 m head
    assert np.allclose(tr.head_position[0], [0.1, 0.0, 0.9])
    length = np.hypot(350, 350) / 700
    tip = tr.head_position[1] + (tr.head_scale[1, 2] * 0.1) * np.array([1, 0, 1]) / np.sqrt(2)
    assert np.allclose(tip, [0.2, 0, 0] + length * np.array([1, 0, 1]) / np.sqrt(2))
    rot = pin.Quaternion(*tr.quaternion[1][[3, 0, 1, 2]]).matrix()
    assert np.allclose(rot @ [0, 0, 1], np.array([1, 0, 1]) / np.sqrt(2))


def test_ground_grid_lines_lie_on_z0_at_the_spacing():
    grid = ground_grid(np.array([0.1, -0.1]), np.array([0.9, 0.1]), spacing=0.5, margin=0.0)
    pos = grid.geometry.position
    assert np.all(pos[2] == 0.0)
    assert np.allclose(np.unique(np.round(pos[0], 6)), [0.0, 0.5, 1.0])


def test_clip_tracks_have_one_key_per_frame():
    clip = Clip(fps=50.0, count=3)
    clip.set_poses("/meshcat/a", np.zeros((3, 3)), np.tile([0, 0, 0, 1.0], (3, 1)))
    clip.set_visible("/meshcat/a", [True, False, True])
    with pytest.raises(ValueError, match="2 keys for 3 frames"):
        clip.set_scales("/meshcat/a", np.ones((2, 3)))
    lowered = clip.animation.lower()
    assert lowered[0]["path"] == "/meshcat/a"
    tracks = {t["name"]: t for t in lowered[0]["clip"]["tracks"]}
    assert set(tracks) == {".position", ".quaternion", ".visible"}
    assert [k["time"] for k in tracks[".visible"]["keys"]] == [0, 1, 2]
    assert lowered[0]["clip"]["fps"] == 50.0
    assert clip.duration == pytest.approx(0.04)


def test_scene_log_keeps_the_last_state_and_puts_animations_last():
    import meshcat  # after predyn.viz, which silences meshcat's import-time warning

    window = RecordingWindow()
    vis = meshcat.Visualizer(window=window)
    clip = Clip(fps=10, count=2)
    clip.set_positions("/meshcat/x", np.zeros((2, 3)))
    vis.set_animation(clip.animation)
    vis["x"].set_object(meshcat.geometry.Box([1, 1, 1]))
    vis["x"].set_object(meshcat.geometry.Sphere(1.0))
    vis["y"].set_object(meshcat.geometry.Box([1, 1, 1]))
    vis["y"].delete()
    commands = [umsgpack.unpackb(c) for c in window.log.commands()]
    kinds = [c["type"] for c in commands]
    assert kinds == ["set_object", "set_animation"]
    assert commands[0]["object"]["geometries"][0]["type"] == "SphereGeometry"
    page = vis.static_html()
    assert "new MeshCat.Viewer" in page and "predynSceneLoaded" in page


def test_playback_lays_out_the_scene_under_one_root():
    import meshcat

    sol = pendulum_solution()
    m = sol.t.size
    sol.extras = {"grf_left": np.tile([[0.0], [0.0], [5.0]], (1, m)),
                  "cop_left": np.zeros((3, m))}
    pb = Playback.from_solution(sol, fps=20, com_trail=True)
    window = RecordingWindow()
    pb.load(meshcat.Visualizer(window=window), play=False)
    paths = {umsgpack.unpackb(c)["path"] for c in window.log.commands()}
    for p in ("ground", "skeleton/bar_0", "grf/left/shaft", "grf/left/head", "com/trail",
              "com/marker"):
        assert f"{ROOT}/{p}" in paths
    animated = {a["path"] for a in pb.clip.animation.lower()}
    assert animated == {f"{ROOT}/skeleton/bar_0", f"{ROOT}/grf/left/shaft",
                        f"{ROOT}/grf/left/head", f"{ROOT}/com/marker"}
    assert pb.clip.duration == pytest.approx(0.5)


def test_floating_base_model_without_visuals_plays_as_a_stick_figure():
    from predyn.viz.demo import demo_solution

    cmeel = Path(pin.__file__).parents[4] / "share" / "example-robot-data" / "robots"
    talos = cmeel / "talos_data" / "robots" / "talos_reduced.urdf"
    if not talos.is_file():
        pytest.skip(f"example-robot-data's talos not found at {talos}")
    sol = demo_solution(talos, root="free-flyer", duration=0.6, intervals=12)
    pb = Playback.from_solution(sol, fps=30)
    model = pb.skeleton.model
    assert model.nq == model.nv + 1 and pb.frames.count == 19
    assert any(n.endswith("_to_" + model.names[2]) for n in pb.scene.names)  # a bone
    # a node follows its joint: the ball at joint j sits at oMi[j]
    data = model.createData()
    k = 7
    pin.forwardKinematics(model, data, pb.frames.q[:, k])
    j = 5
    ball = f"{model.names[j]}_joint"
    assert np.allclose(pb.placements.positions[ball][k], data.oMi[j].translation)
    assert set(pb.frames.forces) == {"left", "right"}


@pytest.mark.parametrize("ground", [
    {"kind": "flat", "level": 0.0},
    {"kind": "incline", "angle_deg": 5.0, "level": 0.1},
    {"kind": "stairs", "rise": 0.17, "going": 0.3, "count": 3, "start": 0.05, "level": 0.0}])
def test_the_viewer_draws_the_ground_the_contact_used(ground):
    """The viewer's surface (from the summary's description) is the contact element's."""
    from predyn.task.contact import ground_from_description
    from predyn.viz.ground import surface_height

    x = np.linspace(-1.0, 2.0, 601)
    np.testing.assert_allclose(surface_height(ground)(x),
                               ground_from_description(ground).height(x, 0.0 * x), atol=1e-12)
    grid = ground_grid(np.array([0.0, -0.2]), np.array([1.0, 0.2]), margin=0.0, ground=ground)
    pts = np.asarray(grid.geometry.position, float)  # (3, n), float32 in the scene
    away = np.ones(pts.shape[1], bool)  # off the risers, where float32 x rounds either way
    if ground["kind"] == "stairs":
        for xk in ground["start"] + ground["going"] * np.arange(ground["count"]):
            away &= np.abs(pts[0] - xk) > 1e-5
    np.testing.assert_allclose(pts[2][away], surface_height(ground)(pts[0][away]), atol=1e-6)
    if ground["kind"] == "stairs":  # the risers are drawn: the lines climb every step
        assert pts[2].max() == pytest.approx(3 * 0.17, abs=1e-6)
