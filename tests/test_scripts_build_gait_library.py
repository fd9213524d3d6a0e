"""scripts/build_gait_library.py: the build's iteration limit and tolerance reach every solve's
config."""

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


def test_tolerance_sets_every_solve_s_tolerance_and_only_that(
        capsys: pytest.CaptureFixture[str]) -> None:
    """--tolerance (the shipped entries' polish at 1e-7) reaches the solver section alone,
    with the iteration limit beside it; outside (0, 1) it is a usage error."""
    build = load_script("build_gait_library")
    config = ROOT / "configs" / "walk.yaml"
    plain = build.ConfigFile(config).data()
    tight = build.ConfigFile(config, max_iterations=250, tolerance=1e-7).data()
    assert tight["solver"]["tolerance"] == 1e-7 and tight["solver"]["max_iterations"] == 250
    assert plain["solver"]["tolerance"] == 1e-4  # the config's own
    assert {k: v for k, v in tight["solver"].items()
            if k not in ("tolerance", "max_iterations")} == {
        k: v for k, v in plain["solver"].items() if k not in ("tolerance", "max_iterations")}
    assert {k: v for k, v in tight.items() if k != "solver"} == {
        k: v for k, v in plain.items() if k != "solver"}
    with pytest.raises(SystemExit) as exit_info:
        build.main(["--tolerance", "0"])
    assert exit_info.value.code == 2
    assert "--tolerance: expected a number in (0, 1), got 0.0" in capsys.readouterr().err


def test_the_polish_solves_at_the_polish_tolerance_unless_the_build_names_one(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """The polish re-solves the entry at POLISH_TOLERANCE (1e-7) when the build names no
    --tolerance, at the build's when it does; the rest of the config as the build's."""
    build = load_script("build_gait_library")
    seen = []

    class Stop(Exception):
        pass

    def warm(config, start, out, **kwargs):  # noqa: ANN001, ANN202
        seen.append(config)
        raise Stop

    monkeypatch.setattr(build, "warm", warm)
    monkeypatch.setattr(build.Solution, "load", staticmethod(lambda folder: None))
    config = ROOT / "configs" / "walk.yaml"
    for given, used in ((None, build.POLISH_TOLERANCE), (1e-6, 1e-6)):
        with pytest.raises(Stop):
            build.polish("x", build.ConfigFile(config, 250, given), tmp_path)
        assert seen[-1].data()["solver"]["tolerance"] == used
        assert seen[-1].max_iterations == 250
