"""A meshcat window without a server: it records the scene and writes a standalone page.

``meshcat.Visualizer(window=RecordingWindow())`` accepts the same calls as a visualizer that
talks to a meshcat server (``set_object``, ``set_transform``, ``set_property``,
``set_animation``), and its ``static_html()`` returns what the server's would: one HTML page
with meshcat's three.js viewer (the ``main.min.js`` bundled in the meshcat wheel) inlined and
the scene as embedded commands, which plays from ``file://`` with no network. Recording in
process saves starting a server (and finding it free ports) for every exported file.

The commands are replayed synchronously in the order they were sent (meshcat's own page
decodes them with asynchronous ``fetch`` calls, whose order is not guaranteed).
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import umsgpack

from predyn.viz._meshcat import meshcat, tree

#: meshcat's viewer bundle, shipped in the wheel.
VIEWER_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"


def packb(data: dict) -> bytes:
    """A lowered meshcat command as the viewer reads it: msgpack, floats in single precision
    (three.js keeps them in Float32Arrays anyway; this halves the page's scene data)."""
    return umsgpack.packb(data, force_float_precision="single")


class SceneLog:
    """meshcat's scene tree: the last object, transform, properties and animation per path,
    exactly as its server keeps them to send to each browser that connects."""

    def __init__(self) -> None:
        self.tree = tree.SceneTree()

    def record(self, data: dict, packed: bytes) -> None:
        kind = data["type"]
        path = [p for p in str(data.get("path", "")).split("/") if p]
        if kind == "delete":
            if path:
                parent = tree.find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = tree.SceneTree()
            return
        node = tree.find_node(self.tree, path)
        if kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed

    def commands(self) -> list[bytes]:
        """All commands that rebuild the scene: objects, properties and transforms first (in
        tree order), animations last."""
        out: list[bytes] = []
        animations: list[bytes] = []
        for node in tree.walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                animations.append(node.animation)
        return out + animations


class RecordingWindow:
    """Stands in for ``meshcat.visualizer.ViewerWindow``: records, never connects."""

    def __init__(self, title: str = "predyn") -> None:
        self.title = title
        self.log = SceneLog()
        self.web_url = None

    def send(self, command) -> None:
        data = command.lower()
        self.log.record(data, packb(data))

    def get_scene(self) -> str:
        """The standalone page (what ``Visualizer.static_html()`` returns)."""
        return standalone_page(self.log.commands(), title=self.title)

    def wait(self) -> str:
        return "ok"


def standalone_page(commands: list[bytes], title: str = "predyn") -> str:
    """An HTML page with meshcat's viewer that replays ``commands`` (packed meshcat commands)
    on load."""
    script = VIEWER_JS.read_text(encoding="utf-8")
    blobs = ",\n".join(f'"{base64.b64encode(c).decode("ascii")}"' for c in commands)
    return _PAGE.format(title=html.escape(title), viewer_js=script, commands=blobs)


_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
  body {{ margin: 0; }}
  #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  var commands = [
{commands}
  ];
  for (var i = 0; i < commands.length; i++) {{
    var s = atob(commands[i]);
    var bytes = new Uint8Array(s.length);
    for (var j = 0; j < s.length; j++) bytes[j] = s.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
  window.predynSceneLoaded = true;
}})();
</script>
</body>
</html>
"""
