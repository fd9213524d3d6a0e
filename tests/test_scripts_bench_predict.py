"""scripts/bench_predict.py: the in-place reference draws nothing in the background, and the
shipped drawing block is restored after every run."""

from __future__ import annotations

import contextlib
from pathlib import Path

import pytest

from predyn.viz import background
from tests.conftest import load_script


def test_each_way_runs_with_its_block_and_the_block_is_restored(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bench = load_script("bench_predict")
    shipped = background.drawing
    seen: list[tuple[object, list[str]]] = []

    def fake_main(argv: list[str]) -> int:
        seen.append((background.drawing, argv))
        return 0

    monkeypatch.setattr(bench.cli, "main", fake_main)
    for way in bench.WAYS:
        assert bench.predict(Path("c.yaml"), tmp_path, way, cold=True) >= 0
        assert background.drawing is shipped
    (block_bg, argv), (block_ip, _) = seen
    assert block_bg is shipped and block_ip is contextlib.nullcontext
    assert argv == ["predict", "c.yaml", "--out", str(tmp_path), "--quiet", "--cold"]


def test_a_failed_run_and_a_bad_repeat_are_errors(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    bench = load_script("bench_predict")
    monkeypatch.setattr(bench.cli, "main", lambda argv: 1)
    with pytest.raises(SystemExit, match="exited with 1"):
        bench.predict(Path("c.yaml"), tmp_path, "in place", cold=False)
    assert background.drawing is not contextlib.nullcontext
    with pytest.raises(SystemExit) as exc:
        bench.main(["--repeat", "0"])
    assert exc.value.code == 2
