"""Solver progress: stage and measure named, the summary's objective, elapsed / remaining."""

from __future__ import annotations

import io

import pytest

from predyn.solve import IpoptSolver
from predyn.solve.progress import Progress, expected_iterations, record_iterations
from predyn.study import Study
from predyn.task import BoundaryCondition, Horizon, Problem, StateResponse, TorqueSquare
from predyn.transcription import HermiteSimpson


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path))
    return tmp_path


def _study(pendulum, log) -> Study:
    problem = Problem(pendulum, Horizon.fixed(1.79), TorqueSquare(),
                      [BoundaryCondition("start", q=[0.0], v=[0.0]),
                       BoundaryCondition("end", q=[-2.4004], v=[2.8579]),
                       StateResponse(0.76, q=[-2.4380])])
    return Study(problem, HermiteSimpson(nodes=30), IpoptSolver(progress_every=2), log=log,
                 name="pendulum stage")


def test_plain_lines_name_the_stage_and_end_on_the_summarys_objective(pendulum, cache) -> None:
    log = io.StringIO()
    first = _study(pendulum, log).solve()
    lines = log.getvalue().splitlines()
    assert lines[0].startswith("[pendulum stage · torque-square]")
    assert "expected iterations: ? (no earlier solve)" in lines[1]
    last = lines[-1].split()
    assert int(last[0]) == first.iterations
    assert float(last[1]) == pytest.approx(first.objective, rel=1e-6)
    assert expected_iterations(f"{_nlp_key(lines[0])}") == first.iterations
    # the second solve of the same NLP estimates what is left from the first one's count
    log2 = io.StringIO()
    _study(pendulum, log2).solve()
    rows = [r.split() for r in log2.getvalue().splitlines()[3:]]
    assert f"expected iterations: {first.iterations}" in log2.getvalue()
    assert any(r[-1].startswith("~") for r in rows[1:-1] if int(r[0]) > 0)
    # another stage's solve of an NLP of the same size (a cold solve after a warm start of
    # the same walk) does not take that count for its own
    log3 = io.StringIO()
    other = _study(pendulum, log3)
    other.name = "another stage"
    other.solve()
    assert "expected iterations: ? (no earlier solve)" in log3.getvalue()


def _nlp_key(header: str) -> str:
    """'[title] 244 variables, 182 constraints' -> the record's key: the title and the
    NLP's size."""
    title, size = header[1:].split("] ", 1)
    return f"{title} · {size}"


def test_terminal_gets_a_bar_with_remaining_time(cache) -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    record_iterations("nlp", 10)
    out = Terminal()
    p = Progress(out, 5, "sagittal stage · effort", "nlp")
    for k in range(6):
        p.update(k, 0.5 / (k + 1), 1e-3)
    p.close(6, True)
    text = out.getvalue()
    assert "sagittal stage · effort" in text and "/10" in text and "objective" in text
    assert expected_iterations("nlp") == 6
