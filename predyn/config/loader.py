"""Reading task files: bytes -> text -> YAML -> a validated config, or one clear line of error.

Every task file has a ``task`` key that selects its schema (a row of ``predyn.tasks.TASKS``,
a table of names that imports nothing else, so reading it keeps this layer below the tasks).
Relative paths in
a config are relative to the config file's folder. This is the only reader of task files:
whatever goes wrong on the way (a missing, unreadable or special file, text that is not UTF-8,
YAML that does not parse or nests too deeply, a value the schema refuses) ends as one
:class:`~predyn.errors.ConfigError` naming the file and, where there is one, the key as the
user wrote it (``measure.0.weight``, never pydantic's branch names).
"""

from __future__ import annotations

import errno
import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from predyn.atomic import atomic_write_text
from predyn.errors import ConfigError
from predyn.tasks import TASKS, schema_of

#: Largest task file read (bytes). Shipped configs are 0.4-1.5 kB; a file this big is not a
#: task file, and refusing it by its size keeps the error instant.
MAX_CONFIG_BYTES = 256 * 1024
#: Deepest nesting of lists and mappings accepted (shipped configs nest 3 levels).
MAX_NESTING = 32


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader (libyaml's parser when PyYAML has it: ~10x faster than pure Python)
    that also reads ``1e-8`` and ``1e6`` as numbers, as YAML 1.2 does (YAML 1.1, PyYAML's
    default, needs a dot: ``1.0e-8``; without one the exponent form is text), and refuses a
    key given twice in one mapping (YAML would keep the last one silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set[str] = set()
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.tag != "tag:yaml.org,2002:merge":
                if key_node.value in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"key {key_node.value!r} given twice",
                        key_node.start_mark)
                seen.add(key_node.value)
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def read_yaml(path: str | Path) -> dict[str, Any]:
    """The top-level mapping of a YAML task file; any failure is a :class:`ConfigError`."""
    path = Path(path)
    text = _read_text(path)
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 (a safe loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        problem = str(getattr(exc, "problem", None) or exc).splitlines()[0]
        raise ConfigError(f"not valid YAML{where}: {problem}", file=str(path)) from None
    except RecursionError:
        raise ConfigError(f"expected lists and mappings nested at most {MAX_NESTING} deep",
                          file=str(path)) from None
    if not isinstance(data, dict):
        raise ConfigError("expected a mapping of keys at the top level", file=str(path))
    deep = _too_deep(data, MAX_NESTING)
    if deep is not None:
        raise ConfigError(f"expected lists and mappings nested at most {MAX_NESTING} deep",
                          file=str(path), key=deep)
    return data


def _read_text(path: Path) -> str:
    """The file's text (UTF-8, optional BOM); refuses what is not a small regular file."""
    file = str(path)
    if not file or file == ".":
        raise ConfigError("expected the path of a task file (YAML), got an empty path")
    try:
        st = path.stat()
    except OSError as exc:
        raise ConfigError(_os_reason(exc, "config file"), file=file) from None
    except ValueError:  # a NUL byte in the path
        raise ConfigError("expected a path without NUL bytes", file=file) from None
    if stat.S_ISDIR(st.st_mode):
        raise ConfigError("expected a task file (YAML), got a folder", file=file)
    if not stat.S_ISREG(st.st_mode):
        # A FIFO or a device would block or never end; neither is a task file.
        raise ConfigError(f"expected a regular file, got a {_file_kind(st.st_mode)}", file=file)
    if st.st_size > MAX_CONFIG_BYTES:
        raise ConfigError(f"expected a task file of at most {MAX_CONFIG_BYTES // 1024} kB, got "
                          f"{st.st_size / 1024:.0f} kB", file=file)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise ConfigError(_os_reason(exc, "config file"), file=file) from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise ConfigError(f"expected UTF-8 text, got byte 0x{raw[exc.start]:02x} at line {line}",
                          file=file) from None


def _os_reason(exc: OSError, what: str) -> str:
    """An OSError in words, without the path (the caller names the file)."""
    if exc.errno == errno.ENOENT:
        return f"{what} not found"
    if exc.errno in (errno.EACCES, errno.EPERM):
        return f"cannot read the {what} (permission denied)"
    if exc.errno == errno.ENAMETOOLONG:
        return "path too long (a part over 255 bytes or the whole over 4096)"
    if exc.errno == errno.ENOTDIR:
        return f"{what} not found (a part of the path is not a folder)"
    if exc.errno == errno.ELOOP:
        return "too many levels of symbolic links"
    return f"cannot read the {what}: {exc.strerror or exc}"


def _file_kind(mode: int) -> str:
    for test, name in ((stat.S_ISFIFO, "FIFO (named pipe)"), (stat.S_ISCHR, "character device"),
                       (stat.S_ISBLK, "block device"), (stat.S_ISSOCK, "socket")):
        if test(mode):
            return name
    return "special file"


def _too_deep(data: Any, limit: int) -> str | None:
    """The key path to a value nested deeper than ``limit``, or None.

    YAML aliases make the document a graph that can be exponentially larger than the file (a
    "billion laughs") or cyclic (``&a [*a]``): heights are memoized per object, a cycle counts
    as too deep, and recursion never goes deeper than ``limit`` + 1.
    """
    exact: dict[int, int] = {}  # id -> height (levels of containers below, inclusive)

    def height(node: Any, budget: int, active: set[int]) -> int:
        """The node's height, or any number > budget once it exceeds the budget."""
        if not isinstance(node, (dict, list)):
            return 0
        key = id(node)
        if key in exact:
            return exact[key]
        if key in active or budget <= 0:
            return budget + 1
        active.add(key)
        best = 0
        for child in (node.values() if isinstance(node, dict) else node):
            best = max(best, 1 + height(child, budget - 1, active))
            if best > budget:
                break
        active.discard(key)
        if best <= budget:
            exact[key] = best
        return best

    if height(data, limit, set()) <= limit:
        return None
    where: list[Any] = []
    node, budget = data, limit
    while isinstance(node, (dict, list)) and len(where) < 3:
        items = node.items() if isinstance(node, dict) else enumerate(node)
        k, node = max(items, key=lambda kv: height(kv[1], budget - 1, set()))
        where.append(k)
        budget -= 1
    return ".".join(str(p) for p in where) + "..."


def validate(data: dict[str, Any], schema: type[BaseModel], file: str) -> BaseModel:
    """``schema.model_validate(data)`` with the most specific error as a :class:`ConfigError`.

    Among the errors of a union (``measure`` is a name, a mapping or a list of mappings) the
    one deepest in what the user wrote wins: for a list of measures with a negative weight
    that is ``measure.0.weight``, not "expected a string" at ``measure``.
    """
    try:
        return schema.model_validate(data, context={"file": file})
    except ValidationError as exc:
        errors = [(user_key(data, err["loc"]), err) for err in exc.errors()]
        # First of the deepest; at equal depth a refused value ("not finite", "greater
        # than") says more than a branch's "expected a string".
        key, err = max(errors, key=lambda e: (len(e[0]), not _wrong_kind(e[1])))
        raise ConfigError(_explain(err), file=file, key=".".join(map(str, key)) or
                          "(top level)") from None
    except RecursionError:
        raise ConfigError(f"expected lists and mappings nested at most {MAX_NESTING} deep",
                          file=file) from None


def user_key(data: Any, loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """The part of a pydantic error location that names keys and indices of ``data``.

    Pydantic puts the branch of a union (``str``, ``literal['a','b']``, ``list[X]``,
    ``function-after[...]``, a class name) into the location; those are not in the user's
    file, so they are dropped by walking ``data`` along the location.
    """
    node, out = data, []
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
            out.append(part)
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
            out.append(part)
        elif _is_branch(part):
            continue
        elif isinstance(node, dict):
            # A key the file lacks (a required key is missing): name it, then stop.
            out.append(part)
            break
    return tuple(out)


def _wrong_kind(err: dict[str, Any]) -> bool:
    """An error that says "not this branch of a union" rather than "this value is refused"."""
    return err["type"].endswith("_type") or err["type"] == "literal_error"


def _is_branch(part: Any) -> bool:
    """Whether a location part is a pydantic union branch tag rather than a key."""
    if not isinstance(part, str):
        return False
    return ("[" in part or part in {"str", "int", "float", "bool", "list", "dict", "tuple",
                                    "none", "is-instance"}
            or part[:1].isupper())


def load_config(path: str | Path) -> BaseModel:
    """Read and validate a task file; the schema is chosen by its ``task`` key."""
    path = Path(path)
    return config_from_data(read_yaml(path), path)


def config_from_data(data: dict[str, Any], path: str | Path) -> BaseModel:
    """Validate the mapping of a task file read from ``path`` (e.g. after overrides); the
    schema is ``TASKS[data["task"]]``'s."""
    path = Path(path)
    task = data.get("task")
    if not isinstance(task, str) or task not in TASKS:
        raise ConfigError(f"expected one of {sorted(TASKS)}, got {task!r}", file=str(path),
                          key="task")
    cfg = validate(data, schema_of(task), str(path))
    check = getattr(cfg, "semantic_errors", None)
    if check is not None:
        for key, message in check():
            raise ConfigError(message, file=str(path), key=key)
    try:
        cfg._source = path.resolve()
    except OSError:  # an unreachable cwd; the path as given still anchors relative paths
        cfg._source = Path(os.path.abspath(path))
    return cfg


#: A config's copy in a result folder (written by :func:`write_config_copy`: scripts' run
#: and study folders keep the config each was solved from beside it).
CONFIG_COPY = "config.yaml"


def write_config_copy(data: dict[str, Any], source: str | Path, path: str | Path) -> Path:
    """Write the mapping of a task file read from ``source`` (e.g. after overrides) to
    ``path`` as YAML, its ``model`` path made absolute so that the copy stands where it
    lies (the model is a task file's only path). Written whole or not at all."""
    model = data.get("model")
    if isinstance(model, str) and not Path(model).is_absolute():
        data = {**data, "model": str((Path(source).parent / model).resolve())}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(path, yaml.safe_dump(data, sort_keys=False))


def config_path(cfg: BaseModel) -> Path:
    """The file a config was read from (its folder anchors relative paths)."""
    return getattr(cfg, "_source", None) or Path.cwd() / "config.yaml"


def _explain(err: dict[str, Any]) -> str:
    kind, msg = err["type"], err["msg"]
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required key is missing"
    ctx = err.get("ctx") or {}
    if kind in ("too_short", "too_long"):
        bound = ctx.get("min_length" if kind == "too_short" else "max_length")
        return (f"expected at {'least' if kind == 'too_short' else 'most'} {bound} "
                f"item{'s' if bound != 1 else ''}, got {ctx.get('actual_length')}")
    what = msg.removeprefix("Input should be ").removeprefix("Value error, ")
    what = re.sub(r" or instance of \w+", "", what)  # a schema class is not the user's word
    if kind == "finite_number":
        what = "a finite number (no .inf or .nan)"
    got = err.get("input")
    if isinstance(got, (dict, list)) or got is None:
        return f"expected {what}"
    return f"expected {what}, got {_shown(got)}"


def _shown(value: Any) -> str:
    """A value as the user typed it in YAML (``yes`` is a boolean there), kept short."""
    if isinstance(value, bool):
        return f"{value!r} (YAML reads yes/no/on/off as the booleans true/false)"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
