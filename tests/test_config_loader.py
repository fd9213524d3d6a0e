"""The config reader: every bad file is one ConfigError line naming file (and key); a fuzz of
every shipped config proves it (hypothesis, derandomized: the same examples on every run)."""

from __future__ import annotations

import copy
import math
import os
import re
import subprocess
import sys
import typing
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from predyn.config import load_config
from predyn.config.loader import MAX_CONFIG_BYTES
from predyn.errors import ConfigError, InputError
from tests.conftest import CONFIGS, MODELS

SHIPPED = sorted(CONFIGS.rglob("*.yaml"))
CASE1 = (CONFIGS / "pendulum" / "case1.yaml").read_text()
#: What pydantic puts into error locations that is not in the user's file.
BRANCH = re.compile(r"\[|\b(str|int|float|bool|list|dict|tuple|none)\b|\b[A-Z][A-Za-z]+\b")


def _case1(tmp_path: Path, text: str = CASE1) -> Path:
    path = tmp_path / "task.yaml"
    path.write_text(text.replace("../../models/", f"{MODELS}/"))
    return path


def _error(path: Path) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert "\n" not in str(info.value)
    assert str(info.value).startswith(str(path))
    return info.value


# -- the file itself ---------------------------------------------------------------------------
def test_not_utf8_names_the_byte_and_line(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_bytes(b"task: walk\nname: caf\xe9\n")
    assert "byte 0xe9 at line 2" in str(_error(path))


def test_a_bom_is_fine(tmp_path):
    path = _case1(tmp_path)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert load_config(path).task == "trajectory"


@pytest.mark.parametrize("name", ["[" * 500 + "]" * 500, "- " * 600 + "x", "[" * 5000])
def test_deep_nesting_is_refused_without_recursion_error(tmp_path, name):
    path = tmp_path / "deep.yaml"
    path.write_text(f"task: trajectory\nname: {name}\n")
    err = _error(path)
    assert "nested" in str(err) or "not valid YAML" in str(err)


LAUGHS = "".join(f"_{c}: &{c} [{', '.join([f'*{p}'] * 9)}]\n"
                 for p, c in zip("abcdefgh", "bcdefghi", strict=True))


def test_a_billion_laughs_is_refused(tmp_path):
    """9^9 strings by aliases from a 1 kB file, in five places. Nothing may walk the expanded
    graph: run in a subprocess, so that a regression is a timeout here, not a hung suite."""
    paths = []
    for i, where in enumerate(["name: *i", "boundary_conditions: *i", "measure: *i",
                               "bounds: {q: {pivot: *i}}", "x: *i"]):
        text = "_a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + LAUGHS + where
        path = tmp_path / f"bomb{i}.yaml"
        path.write_text(text + "\n" + CASE1.replace("name: pendulum case 1\n", "").replace(
            "../../models/", f"{MODELS}/"))
        paths.append(str(path))
    script = ("import sys\nfrom predyn.config import load_config\nfrom predyn.errors import "
              "ConfigError\nfor p in sys.argv[1:]:\n    try:\n        load_config(p)\n"
              "    except ConfigError as e:\n        print(e)\n")
    done = subprocess.run([sys.executable, "-c", script, *paths], capture_output=True,
                          text=True, timeout=60)
    lines = done.stdout.splitlines()
    assert done.returncode == 0 and len(lines) == 5, done.stderr
    assert all(line.startswith(p) for line, p in zip(lines, paths, strict=True))


def test_a_cyclic_alias_is_too_deep(tmp_path):
    assert "nested at most" in str(_error(_case1(tmp_path, CASE1 + "a: &a [1, *a]\n")))


def test_a_path_part_over_255_bytes(tmp_path):
    assert "path too long" in str(_error(tmp_path / ("x" * 300 + ".yaml")))


def test_a_fifo_is_not_read(tmp_path):
    path = tmp_path / "fifo.yaml"
    os.mkfifo(path)
    assert "FIFO" in str(_error(path))  # returns at once: a read would block


def test_a_folder_and_a_missing_file(tmp_path):
    assert "got a folder" in str(_error(tmp_path))
    assert "not found" in str(_error(tmp_path / "nope.yaml"))


def test_an_unreadable_file(tmp_path, monkeypatch):
    path = _case1(tmp_path)
    real_open = open

    def denied(file, *args, **kwargs):  # root reads anything: refuse like a plain user's open
        if Path(file) == path:
            raise PermissionError(13, "Permission denied", str(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr("builtins.open", denied)
    assert "permission denied" in str(_error(path))


def test_a_big_file_is_refused_by_its_size_at_once(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("task: walk\nx: [" + ",".join(["1.5"] * (MAX_CONFIG_BYTES // 3)) + "]\n")
    assert "at most 256 kB" in str(_error(path))


def test_a_key_given_twice(tmp_path):
    path = _case1(tmp_path, CASE1 + "measure: min-max\n")
    assert "key 'measure' given twice" in str(_error(path))


# -- values ------------------------------------------------------------------------------------
@pytest.mark.parametrize("old,new,key,expected", [
    ("final_time: 0.43", "final_time: .inf", "horizon.final_time", "finite"),
    ("final_time: 0.43", "final_time: 1e6", "horizon.final_time", "less than or equal to 20"),
    ("amplitude: 0.1", "amplitude: .nan", "reference.torque.amplitude", "finite"),
    ("frequency: 5.0", "frequency: .inf", "reference.torque.frequency", "finite"),
    ("q0: [0.0]", "q0: [.inf]", "reference.q0.0", "finite"),
    ("q: [0.0], v: [0.0]", "q: [.nan], v: [0.0]", "boundary_conditions.0.q.0", "finite"),
    ("measure: torque-square", "measure: []", "measure", "at least 1 item"),
    ("measure: torque-square", "measure: [{kind: torque-square, weight: .inf}]",
     "measure.0.weight", "finite"),
    ("measure: torque-square", "measure: [{kind: torque-square, weight: -1}]",
     "measure.0.weight", "greater than or equal to 0"),
    ("model: ../../models/pendulum.urdf", "model: {kind: human55}", "model", "string"),
    ("transcription: {nodes: 40}", "transcription: {nodes: yes}", "transcription.nodes",
     "boolean"),
    ("transcription: {nodes: 40}", "transcription: {nodes: 40}\nsolver: {max_iterations: "
     "1000000000000}", "solver.max_iterations", "less than or equal to 100000"),
    ("transcription: {nodes: 40}", "transcription: {nodes: 40}\nsolver: {tolerance: .inf}",
     "solver.tolerance", "finite"),
    ("transcription: {nodes: 40}", "transcription: {nodes: 40}\nsolver: {ipopt: {tol: .nan}}",
     "solver.ipopt.tol", "finite"),
    ("transcription: {nodes: 40}", "transcription: {nodes: 40}\nbounds: {tau: {pivot: "
     "[.nan, 1]}}", "bounds.tau.pivot.0", "finite"),
    ("horizon: {final_time: 0.43}", "horizon: {final_time: 0.43, free: true, upper: 0.2}",
     "horizon", "lower <= final_time <= upper"),
])
def test_values_the_schema_refuses(tmp_path, old, new, key, expected):
    assert old in CASE1
    err = _error(_case1(tmp_path, CASE1.replace(old, new)))
    assert err.key == key and expected in str(err)


@pytest.mark.parametrize("old,new,key,expected", [
    ("speed: 1.3", "speed: yes", "speed", "boolean"),
    ("mass: 75.0", "mass: .nan", "subject.mass", "finite"),
    ("clearance: 0.015", "clearance: 0.015\n  force_regularization: .inf",
     "contact.force_regularization", "finite"),
    ("transcription: {nodes: 20}",
     "transcription: {nodes: 20}\nloads: [{segment: torso, mass: .nan}]", "loads.0.mass", "finite"),
    ("model: ../models/sagittal.urdf", "model: 5", "model", "string"),
    ("model: ../models/sagittal.urdf", "model: {kind: human}", "model.kind", "'human55'"),
    # keys a walk would otherwise ignore without a word
    ("passive_moments: {scale: 1.0,", "passive_moments: {scale: 0.0,",
     "measure.passive_weight", "passive_moments.scale > 0"),
    ("transcription: {nodes: 20}", "transcription: {nodes: 20, first_nodes: 20}",
     "transcription.first_nodes", "fewer intervals than nodes (20)"),
    ("legs: riener-edrich}", "legs: riener-edrich, mtp: stiff}", "passive_moments.mtp",
     "'dhondt2024' or 'falisse2022'"),
])
def test_walk_values_the_schema_refuses(tmp_path, old, new, key, expected):
    text = (CONFIGS / "walk_sagittal.yaml").read_text()
    assert old in text
    path = tmp_path / "walk.yaml"
    path.write_text(text.replace(old, new))
    err = _error(path)
    assert err.key == key and expected in str(err)


@pytest.mark.parametrize("key,value", [("stature", 1.75), ("mass", 75.0)])
def test_subject_ranges_are_the_model_generators(tmp_path, key, value):
    """The schema accepts the generator's bounds and refuses just past them, naming the key:
    a range re-typed in the schema (and then changed in one place) makes this fail."""
    from predyn.skeleton.anthropometry import MASS_RANGE, STATURE_RANGE, check_subject

    lo, hi = STATURE_RANGE if key == "stature" else MASS_RANGE
    text = (CONFIGS / "walk_sagittal.yaml").read_text()
    assert f"{key}: {value}" in text
    for bound, inside in ((lo, True), (hi, True), (lo * (1 - 1e-9), False),
                          (hi * (1 + 1e-9), False)):
        path = tmp_path / "walk.yaml"
        path.write_text(text.replace(f"{key}: {value}", f"{key}: {bound!r}"))
        if inside:
            assert getattr(load_config(path).subject, key) == bound
            continue
        assert _error(path).key == f"subject.{key}"
        with pytest.raises(InputError, match="implausible"):
            check_subject(**{"stature": 1.75, "mass": 75.0, key: bound})


def test_exponents_without_a_dot_are_numbers(tmp_path):
    cfg = load_config(_case1(tmp_path, CASE1.replace("final_time: 0.43", "final_time: 43e-2")))
    assert cfg.horizon.final_time == pytest.approx(0.43)


# -- the fuzz ----------------------------------------------------------------------------------
SPECIALS = [None, True, False, "yes", "", " ", "\u00e9\u4e2d\U0001f600", "\x00", -1, 0, 1,
            10**30, -(10**30), 0.5, -0.0, 1e308, -1e308, 5e-324, math.inf, -math.inf, math.nan,
            [], {}, [[[[[[1]]]]]], {"a": {"b": {"c": [1, {"d": None}]}}}, "reference",
            "torque-square", "walk", "trajectory", "../models/missing.urdf",
            {"kind": "torque-square", "joint_weights": {"pivot": 2.0, "nosuch": 1.0}},
            {"kind": "min-max", "joint_weights": {"pivot": 1.0}}, {"kind": "sagittal"}]
VALUES = st.one_of(
    st.sampled_from(SPECIALS),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**20), max_value=10**20),
    st.text(max_size=12),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.dictionaries(st.text(max_size=6), st.integers(-5, 5), max_size=3),
)


def _nodes(data, where=()):
    yield where
    children = data.items() if isinstance(data, dict) else enumerate(data) \
        if isinstance(data, list) else ()
    for k, v in children:
        yield from _nodes(v, (*where, k))


def _get(data, where):
    for k in where:
        data = data[k]
    return data


@st.composite
def mutated(draw, original: dict):
    """1-3 edits of the parsed config: delete, insert an unknown key, replace a value (by a
    special number, odd text, another type, the value wrapped in a list or a mapping)."""
    data = copy.deepcopy(original)
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from([w for w in _nodes(data) if w]))
        parent, key = _get(data, where[:-1]), where[-1]
        op = draw(st.sampled_from(["delete", "insert", "replace", "replace", "wrap"]))
        if op == "delete":
            del parent[key]
        elif op == "insert":
            target = parent if isinstance(parent, dict) else data
            target[draw(st.text(min_size=1, max_size=8))] = copy.deepcopy(draw(VALUES))
        elif op == "replace":  # a copy: SPECIALS must not change under later edits
            parent[key] = copy.deepcopy(draw(VALUES))
        else:
            old = parent[key]
            parent[key] = draw(st.sampled_from([[old], {"value": old}, str(old)]))
    return data


@st.composite
def odd_text(draw, text: str):
    """The file's text with odd characters or bytes spliced in, or a part cut out."""
    raw = text.encode()
    at = draw(st.integers(0, len(raw)))
    op = draw(st.sampled_from(["chars", "bytes", "cut", "nest"]))
    if op == "chars":
        insert = draw(st.text(min_size=1, max_size=8)).encode("utf-8", "surrogatepass")
    elif op == "bytes":
        insert = draw(st.binary(min_size=1, max_size=4))
    elif op == "cut":
        return raw[:at] + raw[at + draw(st.integers(1, 40)):]
    else:
        insert = b"\nname: " + b"[" * draw(st.integers(30, 2000)) + b"\n"
    return raw[:at] + insert + raw[at:]


def _names_what_was_written(key: str, data: dict) -> bool:
    """Whether ``key`` walks ``data`` (keys and list indices), except for a last part that
    the file lacks (a required key, or a default the check refers to)."""
    parts, node = key.split("."), data
    for i, part in enumerate(parts):
        if isinstance(node, dict) and part in {str(k) for k in node}:
            node = next(v for k, v in node.items() if str(k) == part)
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return i == len(parts) - 1 and not BRANCH.search(part)
    return True


def _check(path: Path, tmp_path: Path, data: dict | None) -> None:
    """The property: a one-line ConfigError naming the file (and, for a schema error, a key
    as written in the file), or a config that builds."""
    from predyn.tasks.trajectory.build import build
    from predyn.tasks.walk import run as walk

    try:
        cfg = load_config(path)
        if cfg.task == "trajectory":
            build(cfg, log=None)
        elif cfg.task == "walk" and cfg.model == "../models/sagittal.urdf":  # 55 DOF: 0.3 s
            walk.build(cfg, tmp_path, log=None)
    except ConfigError as exc:
        message = str(exc)
        assert "\n" not in message and message.startswith(str(path)), message
        if data is not None:  # valid YAML with a mapping on top: a key is named, as written
            assert exc.key, message
            dotted = any("." in str(k) for w in _nodes(data) for k in w)
            assert dotted or exc.key == "(top level)" or _names_what_was_written(exc.key, data), \
                message


FUZZ = settings(max_examples=30, derandomize=True, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module")
def fuzz_tree(tmp_path_factory):
    """A copy of configs/ beside a link to models/, so relative model paths resolve."""
    import shutil

    root = tmp_path_factory.mktemp("fuzz")
    (root / "models").symlink_to(MODELS)
    # every shipped config, so that one config's reference to another resolves
    shutil.copytree(CONFIGS, root / "configs")
    return root


@pytest.mark.parametrize("config", SHIPPED, ids=lambda p: p.relative_to(CONFIGS).as_posix())
def test_fuzz_mutated_configs(fuzz_tree, config):
    original = yaml.safe_load(config.read_text())
    path = fuzz_tree / "configs" / config.relative_to(CONFIGS)

    @FUZZ
    @given(data=mutated(original))
    def structure(data):
        path.write_text(yaml.safe_dump(data, allow_unicode=True))
        _check(path, fuzz_tree, data)

    @FUZZ
    @given(raw=odd_text(config.read_text()))
    def text(raw):
        path.write_bytes(raw)
        _check(path, fuzz_tree, None)

    structure()
    text()


# -- the schema-wide rule ------------------------------------------------------------------------
def _bare_numbers(tp, meta=()) -> list:
    """float/int/bool inside an annotation without pydantic's Strict (lax: yes -> 1.0)."""
    from pydantic import BaseModel
    from pydantic.types import Strict as StrictMeta

    if typing.get_origin(tp) is typing.Annotated:
        base, *more = typing.get_args(tp)
        return _bare_numbers(base, (*meta, *more))
    if tp in (float, int, bool):
        return [] if any(isinstance(m, StrictMeta) and m.strict for m in meta) else [tp]
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return []
    return [b for arg in typing.get_args(tp) for b in _bare_numbers(arg)]


def _schema_models():
    from pydantic import BaseModel

    from predyn.tasks import TASKS, schema_of

    seen, todo = [], [schema_of(name) for name in TASKS]
    while todo:
        cls = todo.pop()
        if cls in seen:
            continue
        seen.append(cls)
        for field in cls.model_fields.values():
            stack = [field.annotation]
            while stack:
                tp = stack.pop()
                if isinstance(tp, type) and issubclass(tp, BaseModel):
                    todo.append(tp)
                else:
                    stack.extend(typing.get_args(tp))
    return seen


def test_every_number_of_every_schema_is_strict_and_finite():
    """A field added later as a plain ``float`` would take ``yes`` as 1.0: caught here."""
    from predyn.config.base import Strict

    models = _schema_models()
    assert len(models) > 15
    for cls in models:
        assert issubclass(cls, Strict) and cls.model_config["allow_inf_nan"] is False, cls
        for name, field in cls.model_fields.items():
            assert not _bare_numbers(field.annotation, tuple(field.metadata)), \
                f"{cls.__name__}.{name}: use Real/Count/Flag of predyn.config.base"


def test_a_config_copy_loads_from_elsewhere_as_its_source_does(tmp_path):
    """write_config_copy: the model path made absolute, the rest as given, so the copy in
    another folder loads to the same config."""
    from predyn.config.loader import CONFIG_COPY, read_yaml, write_config_copy

    source = CONFIGS / "walk_sagittal.yaml"
    data = read_yaml(source)
    assert not Path(data["model"]).is_absolute()
    copy_path = write_config_copy(data, source, tmp_path / "run" / CONFIG_COPY)
    copied = read_yaml(copy_path)
    assert Path(copied["model"]).is_absolute()
    assert Path(copied["model"]) == (source.parent / data["model"]).resolve()
    assert {k: v for k, v in copied.items() if k != "model"} == {
        k: v for k, v in data.items() if k != "model"}
    dump = lambda path: {k: v for k, v in load_config(path).model_dump().items()  # noqa: E731
                         if k != "model"}
    assert dump(copy_path) == dump(source)
    assert data["model"] == read_yaml(source)["model"]  # (the caller's mapping untouched)
    assert [p.name for p in copy_path.parent.iterdir()] == [CONFIG_COPY]  # (no temporary)
