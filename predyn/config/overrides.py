"""Config overrides by dotted keys (``speed=1.3``, ``loads.0.mass=10``), applied to the YAML
mapping of a task file before it is validated, so that every overridden config is checked
exactly like a file (an unknown key or a value of the wrong type is a ConfigError naming it).

Value lists of a sweep: ``0,10,20`` (each item read as YAML: numbers, booleans, words) or
``START:STOP:COUNT`` (COUNT evenly spaced numbers, both ends included).
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import yaml

from predyn.errors import ConfigError, InputError


def set_dotted(data: dict[str, Any], key: str, value: Any, file: str) -> dict[str, Any]:
    """A deep copy of ``data`` with ``key`` (``a.b.0.c``) set to ``value``.

    Missing mappings on the way are created (the schema then judges the key); a list index
    must exist. Raises :class:`ConfigError` naming the key when the path cannot be followed.
    """
    out = copy.deepcopy(data)
    parts = key.split(".")
    if not key or any(not p for p in parts):
        raise ConfigError("expected a dotted key like speed or loads.0.mass", file=file,
                          key=key or "(empty)")
    node: Any = out
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        here = ".".join(parts[:depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"expected a list index below {len(node)}, got {part!r}",
                                  file=file, key=here)
            idx: Any = int(part)
        elif isinstance(node, dict):
            idx = part
            if not last and not isinstance(node.get(idx), (dict, list)):
                if idx in node and node[idx] is not None and not isinstance(node[idx], str):
                    raise ConfigError("expected a mapping or a list to descend into",
                                      file=file, key=here)
                # A shorthand string (measure: effort) or an absent section: start a mapping.
                node[idx] = {} if not isinstance(node.get(idx), str) else {"kind": node[idx]}
        else:
            raise ConfigError("expected a mapping or a list to descend into", file=file,
                              key=".".join(parts[:depth]))
        if last:
            node[idx] = value
        else:
            node = node[idx]
    return out


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any],
                    file: str) -> dict[str, Any]:
    """``data`` with every ``key: value`` of ``overrides`` set (see :func:`set_dotted`)."""
    for key, value in overrides.items():
        data = set_dotted(data, key, value, file)
    return data


def parse_assignment(item: str) -> tuple[str, Any] | None:
    """``KEY=VALUE`` (a script's ``--set``) as (KEY, VALUE read as YAML, where a float needs
    its point: ``1e-4`` is the string, ``1.0e-4`` the number), None when it is not of that
    form."""
    key, eq, value = item.partition("=")
    if not eq or not key.strip():
        return None
    return key.strip(), yaml.safe_load(value)


def parse_values(spec: str, key: str) -> list[Any]:
    """The values of one ``--vary KEY=VALUES``: ``a,b,c`` or ``start:stop:count``."""
    where = f"--vary {key}"
    if not spec.strip():
        raise InputError("expected values after '=' (a,b,c or start:stop:count)", key=where)
    if ":" in spec and "," not in spec:
        parts = spec.split(":")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if len(parts) != 3:
                raise ValueError
        except (ValueError, IndexError):
            raise InputError(f"expected start:stop:count (numbers, an integer count), got "
                             f"{spec!r}", key=where) from None
        if count < 1:
            raise InputError(f"expected a count >= 1, got {count}", key=where)
        return [float(x) for x in np.round(np.linspace(start, stop, count), 12)]
    values = []
    for item in spec.split(","):
        try:
            values.append(yaml.safe_load(item))
        except yaml.YAMLError:
            values.append(item)
    return values


def parse_vary(arg: str) -> tuple[str, list[Any]]:
    """``KEY=VALUES`` -> (key, values)."""
    if "=" not in arg:
        raise InputError(f"expected KEY=VALUES (speed=1.0:1.6:7, loads.0.mass=0,10), got "
                         f"{arg!r}", key="--vary")
    key, spec = arg.split("=", 1)
    return key.strip(), parse_values(spec, key.strip())
