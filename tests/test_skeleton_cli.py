"""``predyn model build`` and ``predyn model info``."""

from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from predyn.cli import main
from predyn.skeleton import build_human55, build_sagittal
from predyn.skeleton.info import model_info
from tests.conftest import HUMAN55, SAGITTAL

ERD = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
HUMAN = ERD / "human_description/robots/human.urdf"
TALOS = ERD / "talos_data/robots/talos_reduced.urdf"
needs_erd = pytest.mark.skipif(not (HUMAN.is_file() and TALOS.is_file()),
                               reason="example-robot-data not installed")


def test_build_writes_the_generator_output(tmp_path, capsys):
    out = tmp_path / "h.urdf"
    assert main(["model", "build", "--stature", "1.8", "--mass", "80", "--out", str(out)]) == 0
    assert out.read_text() == build_human55(1.8, 80.0)
    assert "55 DOF" in capsys.readouterr().out
    sag = tmp_path / "s.urdf"
    assert main(["model", "build", "--kind", "sagittal", "--out", str(sag)]) == 0
    assert sag.read_text() == build_sagittal()
    arms = tmp_path / "a.urdf"
    assert main(["model", "build", "--kind", "sagittal-arms", "--out", str(arms)]) == 0
    assert arms.read_text() == build_sagittal(arms=True)


def test_info_on_human55(capsys):
    assert main(["model", "info", str(HUMAN55)]) == 0
    out = capsys.readouterr().out
    assert "nq 55, nv 55" in out
    assert "pelvis_tx" in out and "right_toe_flexion" in out
    assert "total mass: 75.000 kg" in out
    assert "left_thigh" in out and "14.16" in out
    row = next(ln for ln in out.splitlines() if " left_knee_flexion " in ln).split()
    assert row[2] == "revolute" and row[3:6] == ["+0.000", "+1.000", "+0.000"]
    assert row[6:9] == ["-5.0", "135.0", "deg"]
    info = model_info(HUMAN55)
    assert len(info.dofs) == 55 and info.nframes > 55
    assert [r.joint for r in info.dofs[:3]] == ["pelvis_tx", "pelvis_ty", "pelvis_tz"]


@needs_erd
@pytest.mark.parametrize("path,root,nv", [(HUMAN, "fixed", 36), (TALOS, "fixed", 32),
                                          (TALOS, "free-flyer", 38)])
def test_info_on_third_party_models(path, root, nv, capsys):
    # their meshes are not resolvable from here: info must not need them
    assert main(["model", "info", str(path), "--root", root]) == 0
    out = capsys.readouterr().out
    assert f"nv {nv}" in out and "total mass:" in out and "frames:" in out
    assert len(model_info(path, root).dofs) == nv


def test_info_as_a_subprocess():
    r = subprocess.run([sys.executable, "-m", "predyn", "model", "info",
                        str(SAGITTAL)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "nq 10, nv 10" in r.stdout and "l5s1_flexion" in r.stdout


def _one_line_error(capfd) -> str:
    err = capfd.readouterr().err.strip()
    assert err.startswith("predyn: error:") and "\n" not in err, err
    return err


@pytest.mark.parametrize("args,word", [
    (["--stature", "0"], "stature"), (["--stature", "-1.7"], "stature"),
    (["--stature", "abc"], "stature"), (["--mass", "0"], "mass"),
    (["--mass", "2000"], "mass"), (["--stature", "9"], "stature"),
])
def test_build_bad_subject_exits_2_with_one_line(tmp_path, capfd, args, word):
    out = tmp_path / "x.urdf"
    assert main(["model", "build", *args, "--out", str(out)]) == 2
    assert word in _one_line_error(capfd)
    assert not out.exists()


def test_build_unwritable_destination_exits_2(tmp_path, capfd):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["model", "build", "--out", str(blocker / "x.urdf")]) == 2
    _one_line_error(capfd)


@pytest.mark.parametrize("content", [None, "<robot", "<foo/>",
                                     '<robot name="r"><link name="a"/><joint name="j" '
                                     'type="revolute"><parent link="a"/><child link="b"/>'
                                     "</joint></robot>"])
def test_info_missing_or_invalid_file_exits_2_with_one_line(tmp_path, capfd, content):
    path = tmp_path / "m.urdf"
    if content is not None:
        path.write_text(content)
    assert main(["model", "info", str(path)]) == 2
    assert str(path) in _one_line_error(capfd)


def test_compile_fills_the_cache_once_and_refuses_a_non_walk(tmp_path, monkeypatch,
                                                            capsys) -> None:
    """``predyn model compile CONFIG``: the walk's per-point derivatives compiled into an
    empty cache without a solve; a second time nothing is made; another task is exit 2; a
    cache that cannot be written is exit 1 with the reason."""
    from predyn.built_once import BuiltOnce
    from predyn.transcription import point_blocks
    from tests.conftest import sagittal_walk_data, write_config

    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path / "cache"))
    # (a fresh process, as the command is: nothing loaded from another test's cache)
    monkeypatch.setattr(point_blocks, "_LOADED", BuiltOnce(32))
    config = write_config(tmp_path, sagittal_walk_data(4), "w.yaml")
    assert main(["model", "compile", str(config)]) == 0
    made = sorted(p.name for p in (tmp_path / "cache").glob("*.so"))
    assert {n.split("_")[0] for n in made} == {"jac", "hess"}
    assert f"compiled {len(made)} per-point" in capsys.readouterr().out
    assert main(["model", "compile", str(config)]) == 0
    assert "compiled 0 per-point" in capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "cache").glob("*.so")) == made
    pendulum = Path(__file__).resolve().parents[1] / "configs" / "pendulum" / "case1.yaml"
    assert main(["model", "compile", str(pendulum)]) == 2
    assert "expected a walk or stride config" in capsys.readouterr().err
    # a cache that cannot be written: told, exit 1, not "the cache had them all"
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("PREDYN_CACHE_DIR", str(blocked))
    monkeypatch.setattr(point_blocks, "_LOADED", BuiltOnce(32))
    assert main(["model", "compile", str(config)]) == 1
    err = capsys.readouterr().err
    assert "not compiled" in err and str(blocked) in err.splitlines()[-1]
