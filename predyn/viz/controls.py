"""predyn's own controls in a meshcat page: follow the pelvis, the gait-cycle readout, and the
time slider usable before play.

meshcat's page offers play, pause, reset, a time slider and the speed; its slider moves the
clip only once play has been pressed (the clip's actions are started by play). This script,
added to the page (standalone HTML and the live viewer), starts the actions paused as soon as
a clip is loaded, so the slider scrubs at once, and adds a "predyn" folder to the controls:

- ``follow pelvis`` (on by default): every frame, the orbit target and the camera shift along
  the walking direction (x) to the pelvis, so the walker stays in view; off, the camera stays
  where it is and the walker leaves it;
- ``gait cycle %``: the clip's time as a percentage of its duration (the full gait cycle from
  heel strike of the leading foot).

The pelvis is the skeleton's visual whose name starts with ``pelvis`` (the first one
otherwise), looked up once when the skeleton arrives and kept while it stays in the scene.
``window.predynControls`` exposes the state for tests.
"""

from __future__ import annotations

CONTROLS_JS = r"""
(function () {
  const anim = viewer.animator;
  const state = {"follow pelvis": true, "gait cycle %": "0.0"};
  const folder = viewer.gui.addFolder("predyn");
  folder.add(state, "follow pelvis").onChange(() => viewer.set_dirty());
  folder.add(state, "gait cycle %").listen();
  folder.open();
  window.predynControls = state;
  const load = anim.load.bind(anim);
  anim.load = function (animations, options) {
    load(animations, options);
    // start the actions (paused by not advancing the mixer): the time slider acts at once
    for (const a of anim.actions) a.play();
    anim.mixer.update(0);
    viewer.set_dirty();
  };
  const p = new MeshCat.THREE.Vector3();
  // The pelvis node is searched for once, when the skeleton has arrived (after this script
  // runs), not every frame; again only when it has left the scene (a new scene replaced it).
  let pelvisNode = null;
  function inScene(obj) {
    while (obj && obj !== viewer.scene) obj = obj.parent;
    return obj === viewer.scene;
  }
  function findPelvis() {
    const root = viewer.scene_tree.children["meshcat"];
    const predyn = root && root.children["predyn"];
    const skeleton = predyn && predyn.children["skeleton"];
    if (!skeleton) return null;
    const names = Object.keys(skeleton.children);
    const name = names.find((n) => n.startsWith("pelvis")) || names[0];
    return name ? skeleton.children[name].object : null;
  }
  function pelvis() {
    if (!pelvisNode || !inScene(pelvisNode)) pelvisNode = findPelvis();
    return pelvisNode;
  }
  function tick() {
    if (anim.duration > 0 && anim.actions.length) {
      const t = anim.actions.reduce((m, a) => Math.max(m, a.time), 0);
      const percent = (100 * t / anim.duration).toFixed(1);
      if (percent !== state["gait cycle %"]) state["gait cycle %"] = percent;
    }
    const node = pelvis();
    if (node && state["follow pelvis"] && viewer.controls) {
      node.getWorldPosition(p);
      const dx = p.x - viewer.controls.target.x;
      if (Math.abs(dx) > 1e-6) {
        viewer.controls.target.x += dx;
        viewer.camera.position.x += dx;
        viewer.controls.update();
        viewer.set_dirty();
      }
    }
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);
})();
"""

VIEWER_LINE = 'var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));'


def with_controls(html: str) -> str:
    """``html`` (a meshcat page) with the controls' script right after the viewer is made,
    before the scene's commands (whose clip the slider patch must see loading)."""
    at = html.find(VIEWER_LINE)
    if at < 0:
        raise ValueError("not a meshcat page: no viewer is created in it")
    end = at + len(VIEWER_LINE)
    script = f"\n</script>\n<script>{CONTROLS_JS}</script>\n<script>\n"
    return html[:end] + script + html[end:]
