"""The ``task: trajectory`` task: a prediction of any skeleton from boundary conditions,
state responses, bounds, force elements and a performance measure (the paper's pendulum).

``schema`` (the file's keys), ``build`` (the config made into a study), ``run`` (the runner:
``run``, ``report``, ``predict``). Nothing is imported here: the loader imports ``schema``
alone (without CasADi's solver plugins or the plots).
"""
