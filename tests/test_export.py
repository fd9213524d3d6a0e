"""Exports for other tools, checked against predyn's own numbers and by the tools themselves.

OpenSim runs in a separate process (tests/opensim_tool.py: its wheel bundles a CasADi that
clashes with predyn's); those tests and the C3D read-back skip when the packages are missing
(``pip install -e '.[opensim]'``; CI installs them).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from predyn.cli import main
from predyn.errors import InputError
from predyn.export.folder import export
from predyn.export.markers import marker_positions, virtual_markers
from predyn.export.opensim_frame import to_opensim
from predyn.export.sampling import even_samples
from predyn.export.storage import read_storage
from predyn.skeleton import Skeleton
from predyn.solution import Solution
from predyn.solution.solution import PASSIVE_EXTRA
from tests.conftest import HUMAN55, WALK_SAGITTAL_CONFIG

TOOL = Path(__file__).with_name("opensim_tool.py")
HAS_OPENSIM = importlib.util.find_spec("opensim") is not None
HAS_EZC3D = importlib.util.find_spec("ezc3d") is not None
# CI sets PREDYN_REQUIRE_OPENSIM=1: there a missing package is a failure, not a skip.
if os.environ.get("PREDYN_REQUIRE_OPENSIM") == "1" and not (HAS_OPENSIM and HAS_EZC3D):
    raise RuntimeError("PREDYN_REQUIRE_OPENSIM=1 but opensim/ezc3d are missing: "
                       "pip install -e '.[opensim]'")
needs_opensim = pytest.mark.skipif(not HAS_OPENSIM, reason="opensim not installed "
                                   "(pip install -e '.[opensim]')")
needs_ezc3d = pytest.mark.skipif(not HAS_EZC3D, reason="ezc3d not installed "
                                 "(pip install -e '.[opensim]')")
#: samples per collocation-point spacing (the default of ``export``)
REFINE = 2


@pytest.fixture(scope="module")
def walk(tmp_path_factory: pytest.TempPathFactory):
    """The sagittal walk as a user runs it, then ``predyn export DIR --format all``."""
    out = tmp_path_factory.mktemp("export") / "walk2d"
    assert main(["predict", str(WALK_SAGITTAL_CONFIG), "--out", str(out),
                 "--quiet", "--no-html"]) == 0
    formats = ["osim", "mot", "trc"] + (["c3d"] if HAS_EZC3D else [])
    args = ["export", str(out)] + [a for f in formats for a in ("--format", f)]
    assert main(args) == 0
    cycle = Solution.load(out / "cycle")
    return out, out / "export", cycle, Skeleton.from_urdf(cycle.model_path)


def _opensim(folder: Path, samples, dof_names: list[str]) -> dict:  # noqa: ANN001
    """Run tests/opensim_tool.py on ``folder`` with ``samples`` as the states to check."""
    np.savez(folder / "states.npz", t=samples.t, q=samples.q, v=samples.v, a=samples.a,
             names=np.array(dof_names))
    run = subprocess.run([sys.executable, str(TOOL), str(folder)], capture_output=True,
                         text=True, timeout=300, cwd=folder)
    lines = [line for line in run.stdout.splitlines() if line.startswith("RESULT ")]
    assert run.returncode == 0 and lines, run.stderr[-2000:]
    return json.loads(lines[-1][len("RESULT "):])


def _column(path: Path, label: str) -> np.ndarray:
    labels, table = read_storage(path)
    return table[:, labels.index(label)]


def test_coordinates_mot_is_degrees_over_the_full_cycle(walk) -> None:
    _, exp, cycle, sk = walk
    text = (exp / "coordinates.mot").read_text()
    assert "inDegrees=yes" in text.split("endheader")[0]
    labels, table = read_storage(exp / "coordinates.mot")
    assert labels == ["time", *cycle.dof_names]
    # every collocation point of the cycle is a row, and the rows span the whole cycle
    np.testing.assert_allclose(table[::REFINE, 0], cycle.t, atol=1e-9)
    knee = cycle.dof_names.index("left_knee_flexion")
    np.testing.assert_allclose(table[::REFINE, 1 + knee], np.degrees(cycle.q[knee]), atol=1e-7)
    tx = cycle.dof_names.index("pelvis_tx")  # translations stay in metres
    np.testing.assert_allclose(table[::REFINE, 1 + tx], cycle.q[tx], atol=1e-9)


def test_torques_and_grf_equal_predyns(walk) -> None:
    out, exp, cycle, _ = walk
    passive = cycle.extras[PASSIVE_EXTRA]  # the walk's model has passive joint moments
    assert np.abs(passive).max() > 1.0
    for k, name in enumerate(cycle.tau_names):
        i = cycle.actuated[k]
        # torques.sto: the net joint moment (what inverse dynamics gives); active: tau alone
        np.testing.assert_allclose(_column(exp / "torques.sto", f"{name}_moment")[::REFINE],
                                   cycle.tau[k] + passive[i], atol=1e-6)
        np.testing.assert_allclose(
            _column(exp / "active_torques.sto", f"{name}_moment")[::REFINE], cycle.tau[k],
            atol=1e-6)
    for side in ("left", "right"):
        # OpenSim's y is up: the vertical force is the _vy column
        vy = _column(exp / "grf.mot", f"{side}_foot_force_vy")[::REFINE]
        np.testing.assert_allclose(vy, cycle.extras[f"grf_{side}"][2], atol=1e-6)
        px = _column(exp / "grf.mot", f"{side}_foot_force_px")[::REFINE]
        loaded = cycle.extras[f"grf_{side}"][2] > 1.0
        np.testing.assert_allclose(px[loaded], cycle.extras[f"cop_{side}"][0, loaded],
                                   atol=1e-9)
    xml = (exp / "external_loads.xml").read_text()
    assert "<applied_to_body>left_foot</applied_to_body>" in xml
    assert "<datafile>grf.mot</datafile>" in xml


def test_trc_markers_are_the_model_frames_in_mm_y_up(walk) -> None:
    """Checked against Pinocchio's frame placements and OpenSim's axes written out here, not
    against the writer's own marker_positions/to_opensim (a bug there would pass both)."""
    _, exp, cycle, sk = walk
    lines = (exp / "markers.trc").read_text().splitlines()
    assert lines[2].split("\t")[4] == "mm"
    names = [n for n in lines[3].split("\t")[2:] if n]
    markers = virtual_markers(sk)
    assert names == [m.name for m in markers]
    assert {"left_heel", "left_met1", "left_knee_jc", "right_hip_jc"} <= set(names)
    rows = np.array([[float(x) for x in line.split("\t")] for line in lines[6:]])
    got = rows[::REFINE, 2:].reshape(cycle.t.size, len(names), 3)  # (M, K, 3) mm, y up
    # a landmark is its frame; a joint centre the origin of the segment the joint carries
    frame_of = {m.name: m.name for m in markers if not m.name.endswith(("_jc", "_origin"))}
    frame_of.update({"left_knee_jc": "left_shank", "right_hip_jc": "right_thigh"})
    model, data = sk.model, sk.model.createData()
    for j in range(cycle.t.size):
        pin.framesForwardKinematics(model, data, cycle.q[:, j])
        for k, name in enumerate(names):
            if name not in frame_of:
                continue
            x, y, z = data.oMf[model.getFrameId(frame_of[name])].translation
            # OpenSim: x forward, y up, z to the right (= -y left of predyn's world)
            np.testing.assert_allclose(got[j, k], [1e3 * x, 1e3 * z, -1e3 * y], atol=1e-5)
    # the heel touches the ground (y = 0 in OpenSim) during stance, never goes below it
    heel = got[:, names.index("left_heel"), 1]
    assert heel.min() == pytest.approx(0.0, abs=1.0) and heel.max() > 20.0  # mm


def test_contact_points_are_evaluated_once_for_mot_and_c3d(tmp_path: Path, walk,
                                                           monkeypatch) -> None:
    """grf.mot (per segment) and motion.c3d (per foot) reduce the same point forces: their
    kinematics is evaluated once, and the two reductions agree on the total force."""
    import predyn.export.folder as folder_module

    calls = []
    real = folder_module.contact_forces

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(folder_module, "contact_forces", counted)
    formats = ["mot"] + (["c3d"] if HAS_EZC3D else [])
    written = export(walk[0], formats, tmp_path / "x")
    assert len(calls) == 1
    assert tmp_path / "x" / "grf.mot" in written
    vy = sum(_column(tmp_path / "x" / "grf.mot", f"{side}_foot_force_vy")
             for side in ("left", "right"))
    np.testing.assert_allclose(vy[::REFINE], sum(walk[2].extras[f"grf_{side}"][2]
                                                 for side in ("left", "right")), atol=1e-6)


@needs_ezc3d
def test_c3d_reads_back_markers_and_force_platforms(walk) -> None:
    import ezc3d

    _, exp, cycle, sk = walk
    c3d = ezc3d.c3d(str(exp / "motion.c3d"), extract_forceplat_data=True)
    markers = virtual_markers(sk)
    assert list(c3d["parameters"]["POINT"]["LABELS"]["value"]) == [m.name for m in markers]
    points = c3d["data"]["points"][:3, :, ::REFINE]  # mm, lab frame (z up)
    expected = marker_positions(sk, markers, cycle.q).transpose(0, 2, 1) * 1000.0
    # C3D stores float32: 1e-4 mm over a walkway of metres
    np.testing.assert_allclose(points, expected, atol=1e-3)
    plates = c3d["data"]["platform"]
    assert len(plates) == 2
    for plate, side in zip(plates, ("left", "right"), strict=True):
        grf = cycle.extras[f"grf_{side}"]
        np.testing.assert_allclose(plate["force"][:, ::REFINE], grf, atol=1e-3)
        loaded = grf[2] > 50.0  # ezc3d's CoP divides by Fz
        cop = plate["center_of_pressure"][:, ::REFINE] / 1000.0
        np.testing.assert_allclose(cop[:2, loaded], cycle.extras[f"cop_{side}"][:2, loaded],
                                   atol=1e-3)


@needs_opensim
def test_opensim_loads_model_and_agrees_on_kinematics_and_dynamics(walk) -> None:
    out, exp, cycle, sk = walk
    samples = even_samples(cycle, REFINE)
    res = _opensim(exp, samples, cycle.dof_names)
    assert res["version"].startswith("4.")
    assert sorted(res["coordinates"]) == sorted(cycle.dof_names)
    assert res["mass"] == pytest.approx(sk.total_mass, rel=1e-12)
    # forward kinematics: OpenSim's markers at the .mot poses vs Pinocchio's frames
    markers = virtual_markers(sk)
    assert res["markers"] == [m.name for m in markers]
    ours = to_opensim(marker_positions(sk, markers, samples.q)).transpose(1, 2, 0)
    fk_error = np.abs(np.array(res["marker_positions"]) - ours).max()
    assert fk_error < 1e-6  # m (the issue asks < 1 mm; it is round-off)
    # OpenSim's InverseDynamicsSolver at predyn's q, v, a with the exported external loads:
    # predyn's net tau (active + passive) up to predyn's own EOM residual, at every
    # collocation point but the step junction, where the GRF jumps (heel strike) and
    # OpenSim's spline of the loads cannot follow
    exact = np.array(res["exact_tau"])
    order = [cycle.dof_names.index(n) for n in res["coordinates"]]
    error = np.abs(exact - samples.net_tau[order].T)
    points = np.arange(0, samples.t.size, REFINE)
    junction = (samples.t.size - 1) // 2
    points = points[np.abs(points - junction) > REFINE]
    residual = json.loads((out / "summary.json").read_text())["dynamics_residual"]
    assert error[points].max() < residual + 1e-3  # N m, N
    # The InverseDynamicsTool on the .mot and the external loads (no filter): it fits GCV
    # splines to the coordinates and to the loads and differentiates them, so its
    # accelerations are not the collocation's, and the splines round off the ground reaction
    # where it changes fast (contact events: foot flat, heel off, toe off). Away from the
    # cycle's ends and the step junction (heel strike), per joint: median < 1 N m, 95th
    # percentile < 10 % of the joint's peak + 1 N m, largest < 25 % of the peak + 1 N m.
    assert res["id_ok"]
    tool = exp / "opensim_id.sto"
    far = points[(points > 3 * REFINE) & (points < samples.t.size - 1 - 3 * REFINE)
                 & (np.abs(points - junction) > 3 * REFINE)]
    for k, name in enumerate(cycle.tau_names):
        net = samples.net_tau[cycle.actuated[k]]
        err = np.abs(_column(tool, f"{name}_moment") - net)
        peak = np.abs(net).max()
        assert np.median(err[points]) < 1.0, name
        assert np.percentile(err[far], 95) < 0.10 * peak + 1.0, (name, peak)
        assert err[far].max() < 0.25 * peak + 1.0, (name, err[far].max(), peak)


@needs_opensim
def test_opensim_human55_at_static_poses(tmp_path: Path) -> None:
    """The 55-DOF model: FK and OpenSim's inverse dynamics (gravity only) at static poses."""
    sk = Skeleton.from_urdf(HUMAN55)
    lo, hi = sk.position_limits
    rng = np.random.default_rng(3)
    poses = rng.uniform(np.maximum(lo, -0.8), np.minimum(hi, 0.8), size=(4, sk.nq)).T
    # 4 Hermite-Simpson intervals held still (v = 0): each interval keeps its first pose
    q = poses[:, [0, 0, 1, 1, 2, 2, 3, 3, 3]]
    n = q.shape[1]
    tau = np.column_stack([pin.rnea(sk.model, sk.model.createData(), q[:, j],
                                    np.zeros(sk.nv), np.zeros(sk.nv)) for j in range(n)])
    zeros = np.zeros_like(q)
    sol = Solution(t=np.linspace(0, 1, n), q=q, v=zeros, a=zeros, tau=tau,
                   dof_names=sk.dof_names, tau_names=sk.dof_names,
                   translations=sk.translations, model_path=str(sk.path), converged=True)
    sol.save(tmp_path / "poses")
    export(tmp_path / "poses", ["osim", "mot"], tmp_path / "exp", refine=1)
    samples = even_samples(sol, 1)
    res = _opensim(tmp_path / "exp", samples, sk.dof_names)
    assert len(res["coordinates"]) == 55 and res["bodies"] == 23
    assert res["mass"] == pytest.approx(sk.total_mass, rel=1e-12)
    markers = virtual_markers(sk)
    ours = to_opensim(marker_positions(sk, markers, q)).transpose(1, 2, 0)
    assert np.abs(np.array(res["marker_positions"]) - ours).max() < 1e-6
    order = [sk.dof_names.index(name) for name in res["coordinates"]]
    np.testing.assert_allclose(np.array(res["exact_tau"]), tau[order].T, atol=1e-6)


def test_export_errors_name_the_key(tmp_path: Path, walk) -> None:
    out = walk[0]
    with pytest.raises(InputError, match="--format: expected one of"):
        export(out, ["fbx"], tmp_path / "x")
    assert not (tmp_path / "x").exists()
    with pytest.raises(InputError, match="not a predyn output folder"):
        export(tmp_path, ["mot"])


def test_c3d_without_ezc3d_writes_nothing(tmp_path: Path, walk, monkeypatch) -> None:
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "ezc3d" else real(name, *a))
    with pytest.raises(InputError, match="--format: the c3d format needs the ezc3d package"):
        export(walk[0], ["all"], tmp_path / "x")
    assert not (tmp_path / "x").exists()
