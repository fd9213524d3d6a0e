"""The walk (``task: walk``, one symmetric step) and the stride (``task: stride``) tasks.

``schema`` (the config), ``schedule`` (the gait's contact schedule), ``run`` (build, solve,
post-process, write, report), ``guess`` (starts), ``summary`` (gait figures), ``library``
(the solved gaits a walk starts from).
"""
