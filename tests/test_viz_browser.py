"""The viewer in a real browser: Debian's Chromium (headless, WebGL by SwiftShader) driven by
Playwright. Pages: the standalone HTML (file://) and the live server (http://127.0.0.1:PORT).

Each test waits for the WebGL canvas and the scene's objects, checks that a screenshot shows
the model, works the page's own animation controls (play, pause, the time slider, speed) and
compares the pose in the three.js scene with Pinocchio's forward kinematics at that time.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from predyn.solution import Solution
from predyn.viz.snapshot import CHROMIUM, INSTALL_HINT, SCENE_READY_JS
from tests.conftest import HUMAN55, ROOT

# CI sets PREDYN_REQUIRE_BROWSER=1: there a missing browser is a failure, not a skip.
if os.environ.get("PREDYN_REQUIRE_BROWSER") == "1" and not CHROMIUM.exists():
    raise RuntimeError(f"PREDYN_REQUIRE_BROWSER=1 but {CHROMIUM} is missing: {INSTALL_HINT}")

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(),
                       reason=f"Debian's chromium is not installed ({CHROMIUM}): "
                              f"{INSTALL_HINT}"),
]

LIVE_PORT = 7391  # fixed, moved up if something else holds it
TOL = 1e-3  # m

NODES_JS = """(paths) => {
    const THREE = MeshCat.THREE;
    const predyn = viewer.scene_tree.children["meshcat"].children["predyn"];
    predyn.object.updateWorldMatrix(true, false);
    const out = {};
    for (const path of paths) {
        let node = predyn;
        for (const part of path.split("/")) node = node && node.children[part];
        if (!node) { out[path] = null; continue; }
        const p = predyn.object.worldToLocal(node.object.getWorldPosition(new THREE.Vector3()));
        const s = node.object.scale;
        out[path] = {position: [p.x, p.y, p.z], visible: node.object.visible,
                     scale: [s.x, s.y, s.z]};
    }
    return out;
}"""


# -- fixtures -----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    from predyn.viz.snapshot import launch_chromium

    pw = sync_playwright().start()
    b = launch_chromium(pw)
    yield b
    b.close()
    pw.stop()


@pytest.fixture
def page(browser):
    p = browser.new_page(viewport={"width": 800, "height": 600})
    errors: list[str] = []
    p.on("pageerror", lambda exc: errors.append(str(exc)))
    yield p
    p.close()
    assert not errors, f"page errors: {errors}"


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory) -> Solution:
    from predyn.cli import main

    out = tmp_path_factory.mktemp("pendulum") / "case1"
    assert main(["predict", str(ROOT / "configs" / "pendulum" / "case1.yaml"), "--out",
                 str(out), "--quiet"]) == 0
    return Solution.load(out)


@pytest.fixture(scope="module")
def pendulum_page(pendulum, tmp_path_factory) -> Path:
    from predyn.viz import export_html

    # not playing at load: as in the brief's browser flow, play is pressed first
    return export_html(pendulum, tmp_path_factory.mktemp("html") / "motion.html", play=False)


@pytest.fixture(scope="module")
def human() -> Solution:
    if not HUMAN55.is_file():
        pytest.skip(f"{HUMAN55} not built yet (predyn model build --out {HUMAN55})")
    from predyn.viz.demo import demo_solution

    return demo_solution(HUMAN55, duration=1.1, intervals=50, amplitude=0.3, advance=0.7)


# -- helpers ------------------------------------------------------------------------------------

def wait_for_scene(page) -> None:
    page.wait_for_selector("canvas", timeout=15000)
    page.wait_for_function(SCENE_READY_JS, timeout=15000)


def pixels(page) -> np.ndarray:
    """The rendered page as (H, W, 3) floats in [0, 1]."""
    import matplotlib.image as mpimg

    img = mpimg.imread(io.BytesIO(page.screenshot()), format="png")
    return np.asarray(img)[..., :3]


def assert_not_blank(img: np.ndarray) -> None:
    assert img.std() > 0.05, "the screenshot is (nearly) uniform"


def count(mask: np.ndarray) -> int:
    return int(np.count_nonzero(mask))


def orange(img: np.ndarray) -> np.ndarray:
    """The pendulum bar's colour (0.85, 0.45, 0.15) under any lighting: red well above blue
    (the background is blue, the grid grey)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 0.35) & (r - b > 0.25) & (g < r)


def skin(img: np.ndarray) -> np.ndarray:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 0.55) & (r - b > 0.12) & (g > 0.35) & (g < r)


def red(img: np.ndarray) -> np.ndarray:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 0.45) & (g < 0.3) & (b < 0.3)


def open_controls(page) -> None:
    page.get_by_text("Open Controls").click()


def gui_button(page, name: str) -> None:
    page.locator(f"li.cr.function:has(span.property-name:text-is('{name}'))").click()


def gui_number(page, name: str, value: float) -> None:
    box = page.locator(f"li.cr.number:has(span.property-name:text-is('{name}')) input")
    box.fill(f"{value:g}")
    box.press("Enter")


def nodes(page, paths: list[str]) -> dict:
    return page.evaluate(NODES_JS, paths)


def geometry_positions(solution: Solution, time: float) -> dict[str, np.ndarray]:
    """Pinocchio's world position of each visual at ``time`` (s), by scene-node name."""
    from predyn.skeleton import Skeleton
    from predyn.viz.scene import SkeletonScene

    sk = Skeleton.from_urdf(solution.model_path, root=solution.root)
    scene = SkeletonScene(sk)
    q = solution.sample(np.array([time]))["q"]
    placements = scene.placements(q)
    return {f"skeleton/{n}": placements.positions[n][0] for n in scene.names}


def assert_pose(page, solution: Solution, clip_time: float) -> dict[str, np.ndarray]:
    expected = geometry_positions(solution, float(solution.t[0]) + clip_time)
    seen = nodes(page, list(expected))
    err = max(np.linalg.norm(np.array(seen[k]["position"]) - v) for k, v in expected.items())
    assert err < TOL, f"pose at t = {clip_time} s is {err:.2e} m off Pinocchio's"
    return {k: np.array(seen[k]["position"]) for k in expected}


# -- tests --------------------------------------------------------------------------------------

def test_standalone_page_plays_pauses_and_scrubs(page, pendulum, pendulum_page):
    page.goto(pendulum_page.as_uri())
    wait_for_scene(page)
    first = pixels(page)
    assert_not_blank(first)
    assert count(orange(first)) > 150, "the orange bar is not in the picture"
    assert_pose(page, pendulum, 0.0)  # before play: the first frame

    open_controls(page)
    gui_button(page, "play")
    page.wait_for_function("() => viewer.animator.playing && viewer.animator.time > 0.05")
    gui_button(page, "pause")
    assert page.evaluate("() => viewer.animator.playing") is False
    t_paused = page.evaluate("() => viewer.animator.time")
    page.wait_for_timeout(200)
    assert page.evaluate("() => viewer.animator.time") == t_paused

    # drag-free click on the slider bar itself at 3/4 of its width
    bar = page.locator("li.cr.number:has(span.property-name:text-is('time')) div.slider")
    box = bar.bounding_box()
    page.mouse.click(box["x"] + 0.75 * box["width"], box["y"] + box["height"] / 2)
    t_slider = page.evaluate("() => viewer.animator.time")
    assert t_slider == pytest.approx(0.75 * pendulum.final_time, abs=0.02)
    assert_pose(page, pendulum, t_slider)

    gui_number(page, "time", 0.1)
    assert page.evaluate("() => viewer.animator.time") == pytest.approx(0.1)
    early = assert_pose(page, pendulum, 0.1)
    gui_number(page, "time", 0.35)
    late = assert_pose(page, pendulum, 0.35)
    moved = np.linalg.norm(early["skeleton/bar_0"] - late["skeleton/bar_0"])
    assert moved > 0.02, "the slider did not move the bar"
    page.wait_for_timeout(200)
    after = pixels(page)
    assert_not_blank(after)
    assert np.abs(after - first).mean() > 1e-3, "the picture did not change"

    # speed and looping are the page's own settings
    gui_number(page, "timeScale", 2)
    assert page.evaluate("() => viewer.animator.mixer.timeScale") == 2
    loop = page.evaluate("() => [viewer.animator.actions[0].loop,"
                         " viewer.animator.actions[0].repetitions]")
    assert loop == [2201, math.inf]  # THREE.LoopRepeat, forever


def test_live_page_fills_in_over_the_websocket(page, pendulum):
    from predyn.viz import serve
    from predyn.viz.server import first_free_port

    with serve(pendulum, port=first_free_port(LIVE_PORT)) as viewer:
        page.goto(viewer.url)
        wait_for_scene(page)
        img = pixels(page)
        assert_not_blank(img)
        assert count(orange(img)) > 150
        open_controls(page)
        gui_button(page, "pause")  # it plays on load
        gui_number(page, "time", 0.2)
        assert_pose(page, pendulum, 0.2)
        gui_number(page, "time", 0.4)
        assert_pose(page, pendulum, 0.4)
        # the live page carries predyn's controls too (served with meshcat's page)
        assert page.evaluate("window.predynControls['follow pelvis']") is True
        expected = 100 * 0.4 / (pendulum.final_time - float(pendulum.t[0]))
        page.wait_for_timeout(100)
        percent = float(page.evaluate("window.predynControls['gait cycle %']"))
        assert percent == pytest.approx(expected, abs=0.1)


def test_human_with_forces_and_centre_of_mass(page, human, tmp_path):
    from predyn.viz import export_html

    path = export_html(human, tmp_path / "human.html", com_trail=True)
    page.goto(path.as_uri())
    wait_for_scene(page)
    open_controls(page)
    gui_button(page, "pause")
    from predyn.skeleton import Skeleton

    skeleton = Skeleton.from_urdf(HUMAN55)
    model, weight = skeleton.model, skeleton.body_weight
    arrows = ["grf/left/shaft", "grf/right/shaft", "com/marker", "com/trail"]
    for clip_time, stance, swing in ((0.9, "right", "left"), (0.25, "left", "right")):
        gui_number(page, "time", clip_time)
        assert_pose(page, human, clip_time)
        seen = nodes(page, arrows)
        assert seen[f"grf/{stance}/shaft"]["visible"] and not seen[f"grf/{swing}/shaft"]["visible"]
        cop = np.array([np.interp(clip_time, human.t, row)
                        for row in human.extras[f"cop_{stance}"]])
        assert np.allclose(seen[f"grf/{stance}/shaft"]["position"], cop, atol=TOL)
        q = human.sample(np.array([clip_time]))["q"][:, 0]
        com = pin.centerOfMass(model, model.createData(), q)
        assert np.allclose(seen["com/marker"]["position"], com, atol=TOL)
        force = np.array([np.interp(clip_time, human.t, row)
                          for row in human.extras[f"grf_{stance}"]])
        length = np.linalg.norm(force) / weight  # 1 m per body weight
        shaft = seen[f"grf/{stance}/shaft"]["scale"][2]
        assert shaft + min(0.08, length / 2) == pytest.approx(length, abs=TOL)
    page.wait_for_timeout(200)
    img = pixels(page)
    assert_not_blank(img)
    assert count(skin(img)) > 300, "no skin-coloured head or hands in the picture"
    assert count(red(img)) > 20, "no red (left) force arrow in the picture"


SCREEN_JS = """(paths) => {
    const THREE = MeshCat.THREE;
    viewer.render();
    const predyn = viewer.scene_tree.children["meshcat"].children["predyn"];
    const rect = viewer.renderer.domElement.getBoundingClientRect();
    const out = {};
    for (const path of paths) {
        let node = predyn;
        for (const part of path.split("/")) node = node && node.children[part];
        const p = node.object.getWorldPosition(new THREE.Vector3()).project(viewer.camera);
        out[path] = [rect.left + (p.x + 1) / 2 * rect.width,
                     rect.top + (1 - p.y) / 2 * rect.height];
    }
    return out;
}"""


def green(img: np.ndarray) -> np.ndarray:
    """The right foot's force arrow (0.1, 0.85, 0.15): green well above red and blue."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (g > 0.45) & (g - r > 0.3) & (g - b > 0.3)


def slider(page, value: float) -> None:
    """Move the page's time slider as a user's drag does (its onChange)."""
    page.evaluate("(t) => viewer.animator.time_scrubber.setValue(t)", value)
    page.wait_for_timeout(100)


def test_arrows_in_front_camera_follows_pelvis_gait_percent(page, human, tmp_path):
    from predyn.viz import export_html

    path = export_html(human, tmp_path / "human.html", play=False)
    page.goto(path.as_uri())
    wait_for_scene(page)
    duration = human.final_time - float(human.t[0])
    # the time slider moves the model before play was ever pressed
    slider(page, 0.9)
    assert not page.evaluate("viewer.animator.playing")
    assert_pose(page, human, 0.9)
    percent = float(page.evaluate("window.predynControls['gait cycle %']"))
    assert percent == pytest.approx(100 * 0.9 / duration, abs=0.1)
    # the right (stance) foot's arrow: green pixels on screen at its foot, drawn over the
    # shank it points through
    page.wait_for_timeout(200)
    img = pixels(page)
    mask = green(img)
    assert count(mask) > 100, "no green (right) force arrow in the picture"
    spots = page.evaluate(SCREEN_JS, ["grf/right/shaft", "skeleton/right_forefoot_0",
                                      "skeleton/pelvis_0"])
    ys, xs = np.nonzero(mask)
    for name in ("grf/right/shaft", "skeleton/right_forefoot_0"):
        x, y = spots[name]
        nearest = np.min(np.hypot(xs - x, ys - y))
        assert nearest < 40, f"the green arrow is {nearest:.0f} px from {name}"
    # the camera follows the pelvis: it stays at the same place on screen while the body
    # walks on; with "follow pelvis" off, it moves across the screen
    pelvis_0 = np.array(spots["skeleton/pelvis_0"])
    world_0 = nodes(page, ["skeleton/pelvis_0"])["skeleton/pelvis_0"]["position"][0]
    slider(page, 0.2)
    world_1 = nodes(page, ["skeleton/pelvis_0"])["skeleton/pelvis_0"]["position"][0]
    assert abs(world_1 - world_0) > 0.3  # m walked between the two times
    pelvis_1 = np.array(page.evaluate(SCREEN_JS, ["skeleton/pelvis_0"])["skeleton/pelvis_0"])
    assert np.linalg.norm(pelvis_1 - pelvis_0) < 5, "the camera did not follow the pelvis"
    page.evaluate("window.predynControls['follow pelvis'] = false")
    slider(page, 0.9)
    pelvis_2 = np.array(page.evaluate(SCREEN_JS, ["skeleton/pelvis_0"])["skeleton/pelvis_0"])
    assert np.linalg.norm(pelvis_2 - pelvis_1) > 50, "without follow the pelvis stays put"
