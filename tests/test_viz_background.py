"""Figures drawn in a child process inside a drawing block, in place outside one."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from predyn.viz import background


def _write(path: Path, text: str) -> None:
    path.write_text(f"{text} {os.getpid()}")


def _fail() -> None:
    raise ValueError("no figure")


def test_outside_a_block_the_function_runs_in_place(tmp_path: Path) -> None:
    background.draw(_write, tmp_path / "a.txt", "x")
    assert (tmp_path / "a.txt").read_text() == f"x {os.getpid()}"


def test_inside_a_block_a_child_draws_and_the_block_waits(tmp_path: Path) -> None:
    with background.drawing():
        background.draw(_write, tmp_path / "b.txt", "y")
        background.draw(_write, tmp_path / "c.txt", "z")
    # both written by children (another process), both there once the block has ended
    for name, text in (("b.txt", "y"), ("c.txt", "z")):
        word, pid = (tmp_path / name).read_text().split()
        assert word == text and int(pid) != os.getpid()
    # the block is over: in place again
    background.draw(_write, tmp_path / "d.txt", "w")
    assert (tmp_path / "d.txt").read_text() == f"w {os.getpid()}"


def test_a_failing_child_fails_the_block_by_name(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError, match=r"_fail \(exit code 1\)"):
        with background.drawing():
            background.draw(_fail)
            background.draw(_write, tmp_path / "e.txt", "v")
    assert (tmp_path / "e.txt").is_file()  # the others still finished


def test_an_error_in_the_block_still_waits_for_the_children(tmp_path: Path) -> None:
    with pytest.raises(KeyError):
        with background.drawing():
            background.draw(_write, tmp_path / "f.txt", "u")
            raise KeyError("the caller's own error")
    assert (tmp_path / "f.txt").is_file()
