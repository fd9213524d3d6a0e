"""Dotted-key overrides and sweep value lists (predyn.config.overrides)."""

import pytest

from predyn.config.overrides import apply_overrides, parse_vary, set_dotted
from predyn.errors import ConfigError, InputError


def test_set_dotted_is_a_copy_and_descends_lists_and_shorthands():
    data = {"speed": 1.3, "loads": [{"segment": "torso", "mass": 5.0}], "measure": "effort"}
    out = apply_overrides(data, {"loads.0.mass": 10, "measure.joint_weights": {"a": 1.0},
                                 "solver.tolerance": 1e-8}, "f.yaml")
    assert out["loads"][0]["mass"] == 10 and data["loads"][0]["mass"] == 5.0
    assert out["measure"] == {"kind": "effort", "joint_weights": {"a": 1.0}}
    assert out["solver"] == {"tolerance": 1e-8}


@pytest.mark.parametrize("key,where", [("loads.3.mass", "loads.3"), ("speed.x", "speed"),
                                       ("a..b", "a..b")])
def test_set_dotted_errors_name_the_key(key, where):
    with pytest.raises(ConfigError) as exc:
        set_dotted({"speed": 1.3, "loads": []}, key, 1, "f.yaml")
    assert str(exc.value).startswith(f"f.yaml: {where}")


def test_parse_vary_lists_and_ranges():
    assert parse_vary("speed=1.0:1.6:7") == ("speed", [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6])
    assert parse_vary("loads.0.mass=0,10,20") == ("loads.0.mass", [0, 10, 20])
    assert parse_vary("leading=left,right") == ("leading", ["left", "right"])
    for bad in ("speed", "speed=", "speed=1:2", "speed=1:2:x", "speed=1:2:0"):
        with pytest.raises(InputError):
            parse_vary(bad)


def test_an_assignment_is_read_as_yaml() -> None:
    from predyn.config.overrides import parse_assignment

    assert parse_assignment(" solver.ipopt.mu_init = 1.0e-4") == ("solver.ipopt.mu_init", 1.0e-4)
    assert parse_assignment("arm_clearance=false") == ("arm_clearance", False)
    assert parse_assignment("x=1e-4") == ("x", "1e-4")  # (YAML's float needs its point)
    assert parse_assignment("arm_clearance") is None and parse_assignment("=1") is None
