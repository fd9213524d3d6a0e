"""meshcat, imported once here without its import-time warning.

meshcat 0.3.2 imports ``zmq.eventloop.ioloop``, which pyzmq >= 17 flags with a
DeprecationWarning on every fresh interpreter (and in every test run). The viewer's modules
import meshcat from here so that the warning, which is not ours to fix, stays silent.
"""

from __future__ import annotations

import warnings

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", message="zmq.eventloop.ioloop is deprecated",
                            category=DeprecationWarning)
    import meshcat
    import meshcat.animation as animation
    import meshcat.geometry as geometry
    from meshcat.path import Path
    from meshcat.servers import tree, zmqserver

__all__ = ["Path", "animation", "geometry", "meshcat", "tree", "zmqserver"]
