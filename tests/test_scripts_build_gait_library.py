"""scripts/build_gait_library.py: the build's iteration limit reaches every solve's config."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import load_script

ROOT = Path(__file__).resolve().parents[1]


def test_max_iterations_sets_every_solve_s_limit_and_only_that() -> None:
    build = load_script("build_gait_library")
    config = ROOT / "configs" / "walk.yaml"
    plain = build.ConfigFile(config).data()
    limited = build.ConfigFile(config, max_iterations=250).data()
    assert limited["solver"]["max_iterations"] == 250
    assert plain["solver"]["max_iterations"] == 3000  # the config's own
    # the rest of the solver section (and of the config) as the file has it
    assert {k: v for k, v in limited["solver"].items() if k != "max_iterations"} == {
        k: v for k, v in plain["solver"].items() if k != "max_iterations"}
    assert {k: v for k, v in limited.items() if k != "solver"} == {
        k: v for k, v in plain.items() if k != "solver"}


def test_a_limit_below_one_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    build = load_script("build_gait_library")
    with pytest.raises(SystemExit) as exit_info:
        build.main(["--max-iterations", "0"])
    assert exit_info.value.code == 2
    assert "--max-iterations: expected a whole number >= 1, got 0" in capsys.readouterr().err
