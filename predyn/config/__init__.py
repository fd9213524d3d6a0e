"""Task files (YAML) and their schemas."""

from predyn.config.loader import SCHEMAS, config_path, load_config, read_yaml, register_schema

__all__ = ["SCHEMAS", "config_path", "load_config", "read_yaml", "register_schema"]
