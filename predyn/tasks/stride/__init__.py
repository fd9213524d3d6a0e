"""The stride (``task: stride``): its schema; it is built and run by the walk's
``predyn.tasks.walk.run`` (the same physics over two steps, periodic instead of mirrored)."""
