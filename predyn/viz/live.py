"""Live playback: a meshcat server with the solution's scene, viewed at a URL."""

from __future__ import annotations

import math
import webbrowser
from typing import TYPE_CHECKING

from predyn.viz._meshcat import meshcat
from predyn.viz.frames import DEFAULT_FPS
from predyn.viz.playback import Playback
from predyn.viz.server import MeshcatServer

if TYPE_CHECKING:
    from predyn.solution import Solution

#: Viewers started by :func:`show`, kept alive until the interpreter exits.
_OPEN: list[LiveViewer] = []


class LiveViewer:
    """A meshcat server child process showing one solution at :attr:`url`.

    Use as a context manager, or call :meth:`close`; the server also stops when this process
    exits. Every browser that opens the URL gets the whole scene and clip over a websocket.
    """

    def __init__(self, solution: Solution, *, port: int | None = None, fps: float = DEFAULT_FPS,
                 com_trail: bool = False, play: bool = True,
                 repetitions: float = math.inf):
        playback = Playback.from_solution(solution, fps=fps, com_trail=com_trail)
        self.server = MeshcatServer(port)
        try:
            self.window = self.server.window()
            self.visualizer = meshcat.Visualizer(window=self.window)
            playback.load(self.visualizer, play=play, repetitions=repetitions)
        except BaseException:
            self.server.close()
            raise
        self.playback = playback

    @property
    def url(self) -> str:
        """The viewer page, ``http://127.0.0.1:<port>/static/``."""
        return self.server.web_url

    @property
    def port(self) -> int:
        return self.server.port

    @property
    def alive(self) -> bool:
        return self.server.alive

    def close(self) -> None:
        """Stop the server (idempotent)."""
        self.window.close()
        self.server.close()

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def serve(solution: Solution, *, port: int | None = None, fps: float = DEFAULT_FPS,
          com_trail: bool = False, play: bool = True) -> LiveViewer:
    """Start a meshcat server showing ``solution``; the caller closes it.

    Raises:
        InputError: the port is taken (:class:`~predyn.viz.server.PortInUse`), or the model
            is missing or does not fit the solution.
    """
    return LiveViewer(solution, port=port, fps=fps, com_trail=com_trail, play=play)


def show(solution: Solution, *, port: int | None = None, open_browser: bool = False,
         fps: float = DEFAULT_FPS, com_trail: bool = False) -> str:
    """Serve ``solution`` in meshcat and return the page's URL.

    The server runs until this Python process exits (see :func:`serve` to stop it sooner).
    With ``open_browser`` the page opens in the default browser.
    """
    viewer = serve(solution, port=port, fps=fps, com_trail=com_trail)
    _OPEN.append(viewer)
    if open_browser:
        webbrowser.open(viewer.url, new=2)
    return viewer.url
