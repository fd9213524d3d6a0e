"""Imports every schema module so that each registers its ``task`` name."""

import predyn.config.stride  # noqa: F401
import predyn.config.trajectory  # noqa: F401
import predyn.config.walk  # noqa: F401
