"""Task files (YAML) and their schemas' shared parts (``predyn.config.base``); which schema
a file has is ``predyn.tasks.TASKS``'s business."""

from predyn.config.loader import config_from_data, config_path, load_config, read_yaml

__all__ = ["config_from_data", "config_path", "load_config", "read_yaml"]
