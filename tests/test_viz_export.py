"""Standalone pages, the live server and ``predyn view`` (no browser needed)."""

from __future__ import annotations

import shutil
import socket
import time
from pathlib import Path

import numpy as np
import pytest

from predyn.cli import main
from predyn.errors import InputError
from predyn.solution import Solution
from predyn.viz import export_html, serve, show
from predyn.viz.demo import demo_solution
from predyn.viz.server import PortInUse, first_free_port, port_is_free
from tests.conftest import HUMAN55, ROOT


@pytest.fixture(scope="module")
def pendulum_dir(tmp_path_factory) -> Path:
    """A real prediction: pendulum case 1 (about a second)."""
    out = tmp_path_factory.mktemp("pendulum") / "case1"
    assert main(["predict", str(ROOT / "configs" / "pendulum" / "case1.yaml"), "--out",
                 str(out), "--quiet"]) == 0
    return out


def test_export_html_writes_a_standalone_page(pendulum_dir, tmp_path):
    sol = Solution.load(pendulum_dir)
    path = export_html(sol, tmp_path / "motion.html")
    text = path.read_text()
    assert path == tmp_path / "motion.html"
    assert "new MeshCat.Viewer" in text and "<title>predyn: pendulum</title>" in text
    assert "http://" not in text.split("<script>")[0]  # nothing to fetch before the viewer
    assert 0.5e6 < path.stat().st_size < 2e6
    assert [p.name for p in tmp_path.iterdir()] == ["motion.html"]  # no temporary left


def test_export_html_leaves_the_old_page_when_the_model_is_missing(pendulum_dir, tmp_path):
    sol = Solution.load(pendulum_dir)
    page = tmp_path / "motion.html"
    page.write_text("old")
    sol.model_path = str(tmp_path / "gone.urdf")
    with pytest.raises(InputError, match="model file not found"):
        export_html(sol, page)
    assert page.read_text() == "old"
    sol.model_path = None
    with pytest.raises(InputError, match="names no model"):
        export_html(sol, page)


@pytest.mark.skipif(not HUMAN55.is_file(), reason="models/human55.urdf not built yet "
                    "(predyn model build --out models/human55.urdf)")
def test_export_of_a_55_dof_cycle_takes_well_under_five_seconds(tmp_path):
    sol = demo_solution(HUMAN55, duration=1.1, intervals=50)
    assert len(sol.dof_names) == 55
    start = time.perf_counter()
    path = export_html(sol, tmp_path / "motion.html", fps=90)  # 100 frames
    elapsed = time.perf_counter() - start
    size = path.stat().st_size / 1e6
    print(f"human55, 100 frames: {size:.2f} MB in {elapsed:.2f} s")
    assert elapsed < 5.0
    assert size < 5.0


# -- predyn view --------------------------------------------------------------------------------

def test_view_html_prints_size_and_time(pendulum_dir, tmp_path, capsys):
    out = tmp_path / "page.html"
    assert main(["view", str(pendulum_dir), "--html", str(out), "--com-trail"]) == 0
    line = capsys.readouterr().out
    assert out.is_file()
    assert f"wrote {out}" in line and " MB in " in line and "T = 0.43 s" in line


def test_view_plays_the_cycle_unless_step(pendulum_dir, tmp_path, capsys):
    walk = tmp_path / "walk"
    shutil.copytree(pendulum_dir, walk)
    cycle = Solution.load(pendulum_dir)
    cycle.t = cycle.t * 2.0
    cycle.v, cycle.a = cycle.v / 2.0, cycle.a / 4.0
    cycle.save(walk / "cycle")
    assert main(["view", str(walk), "--html", str(tmp_path / "a.html")]) == 0
    assert "gait cycle" in capsys.readouterr().out  # T = 0.86 s
    assert main(["view", str(walk), "--html", str(tmp_path / "b.html"), "--step"]) == 0
    assert "T = 0.43 s" in capsys.readouterr().out


def test_view_errors_are_one_line_and_exit_2(pendulum_dir, tmp_path, capsys):
    assert main(["view", str(tmp_path), "--html", str(tmp_path / "x.html")]) == 2
    assert "not a predyn output folder (no solution.npz)" in capsys.readouterr().err
    assert main(["view", str(tmp_path / "nowhere")]) == 2
    assert "no such folder" in capsys.readouterr().err
    sol = Solution.load(pendulum_dir)
    sol.model_path = str(tmp_path / "missing.urdf")
    sol.save(tmp_path / "moved")
    assert main(["view", str(tmp_path / "moved"), "--html", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert "missing.urdf: model file not found" in err and err.count("\n") == 1


def test_view_reports_a_taken_port(pendulum_dir, capsys):
    port = first_free_port(7400)
    with socket.socket() as s:
        s.bind(("0.0.0.0", port))
        s.listen()
        assert not port_is_free(port)
        assert main(["view", str(pendulum_dir), "--port", str(port), "--no-wait"]) == 2
    err = capsys.readouterr().err
    assert f"port {port} is already in use" in err and "--port N" in err


def test_view_serves_and_returns_with_no_wait(pendulum_dir, capsys):
    port = first_free_port(7420)
    assert main(["view", str(pendulum_dir), "--port", str(port), "--no-wait"]) == 0
    out = capsys.readouterr().out
    assert f"at http://127.0.0.1:{port}/static/" in out
    assert port_is_free(port)  # the server stopped with the command


# -- the live server ------------------------------------------------------------------------------

def test_live_server_holds_the_scene_and_stops(pendulum_dir):
    sol = Solution.load(pendulum_dir)
    port = first_free_port(7440)
    with serve(sol, port=port) as viewer:
        assert viewer.url == f"http://127.0.0.1:{port}/static/" and viewer.alive
        assert not port_is_free(port)
        with pytest.raises(PortInUse, match=f"port {port}"):
            serve(sol, port=port)
        page = viewer.window.get_scene()  # the server's own static page of what it holds
        assert "MeshCat.Viewer" in page and page.count("handle_command_bytearray") > 3
    assert not viewer.alive


def test_show_returns_the_url_and_keeps_serving(pendulum_dir):
    from predyn.viz import live

    url = show(Solution.load(pendulum_dir), port=first_free_port(7460))
    try:
        assert url.startswith("http://127.0.0.1:") and url.endswith("/static/")
        assert live._OPEN[-1].alive
    finally:
        live._OPEN.pop().close()


def test_demo_solution_has_the_shape_of_a_prediction():
    sol = demo_solution(ROOT / "models" / "pendulum.urdf", duration=0.5, intervals=5,
                        forces=False)
    assert sol.q.shape == (1, 11) and sol.tau_names == ["pivot"]
    s = sol.sample(np.array([0.1]))
    assert s["q"].shape == (1, 1)
