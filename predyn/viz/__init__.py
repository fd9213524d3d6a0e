"""Views of predicted motions: browser playback in meshcat, and PNG plots (:mod:`.plots`).

- :func:`show` serves a solution in a meshcat server and returns the page's URL;
  :func:`serve` does the same and returns a :class:`~predyn.viz.live.LiveViewer` to close.
- :func:`export_html` writes a standalone page that plays it from ``file://``.

The viewer knows nothing of the task: it reads a :class:`~predyn.solution.Solution` (q(t), the
model path and, by convention, ``grf_<side>``/``cop_<side>`` extras) and nothing else.
Submodules load lazily, so importing this package (e.g. for the plots) costs nothing.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from predyn.viz.export import export_html, static_html
    from predyn.viz.live import LiveViewer, serve, show
    from predyn.viz.playback import Playback

_LAZY = {
    "show": "predyn.viz.live",
    "serve": "predyn.viz.live",
    "LiveViewer": "predyn.viz.live",
    "export_html": "predyn.viz.export",
    "static_html": "predyn.viz.export",
    "Playback": "predyn.viz.playback",
}

__all__ = ["LiveViewer", "Playback", "export_html", "serve", "show", "static_html"]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'predyn.viz' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
