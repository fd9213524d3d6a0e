"""Figures drawn on the machine's other core while the run goes on.

A walk's gait figures take ~1 s to draw and its comparison with the norms and its figure
~1.2 s (the README command, 2-core AMD EPYC: ~5.4 s wall with both in place, 0.1 s of it
IPOPT's; docs/walking.md, Speed). Inside :func:`drawing`, :func:`draw` runs
its function in a forked child process and returns at once, so that the caller's next work
(the comparison with the norms and its figure, the playback file) runs beside it; leaving
the block waits for every child and raises when one failed. Outside the block, and where
``fork`` does not exist, :func:`draw` runs the function in place, so a caller of the Python
API finds its files written when the call returns.

The child starts from a copy of the parent at the call, so the figures are of exactly the
data the parent held; it writes its files as the function does (atomically), ignores SIGINT
(an interrupted run still ends with its figures complete) and leaves without the
parent's exit handlers.
"""

from __future__ import annotations

import multiprocessing
import signal
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager

#: the children started inside the current :func:`drawing` block (None: outside one)
_pending: list[tuple[str, multiprocessing.Process]] | None = None


def _child(fn: Callable[..., object], args: tuple, kwargs: dict) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    fn(*args, **kwargs)


def draw(fn: Callable[..., object], *args: object, **kwargs: object) -> None:
    """``fn(*args, **kwargs)`` in a child process inside :func:`drawing`, else in place."""
    if _pending is None or "fork" not in multiprocessing.get_all_start_methods():
        fn(*args, **kwargs)
        return
    # (what the parent printed and has not flushed would be flushed by the child too)
    sys.stdout.flush()
    sys.stderr.flush()
    child = multiprocessing.get_context("fork").Process(target=_child, args=(fn, args, kwargs),
                                                        daemon=True)
    child.start()
    _pending.append((getattr(fn, "__name__", repr(fn)), child))


@contextmanager
def drawing() -> Iterator[None]:
    """A block whose :func:`draw` calls run in child processes; its end waits for them and
    raises RuntimeError naming those that failed (their tracebacks are on stderr)."""
    global _pending
    outer, _pending = _pending, []
    children = _pending
    try:
        yield
    finally:
        _pending = outer
        failed = []
        for name, child in children:
            child.join()
            if child.exitcode != 0:
                failed.append(f"{name} (exit code {child.exitcode})")
    if failed:
        raise RuntimeError("drawing figures failed: " + ", ".join(failed))
