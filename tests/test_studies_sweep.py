"""``predyn sweep``: a 3-point sweep on a LocalCluster and its table, continuation, resume,
a killed worker's task retried, bad input (exit 2, nothing written)."""

from __future__ import annotations

import csv
import os
import signal

import numpy as np
import pytest

from predyn.cli import main
from predyn.solution import SOLUTION_FILE, Solution
from predyn.studies.sweep import plan, run_sweep
from tests.conftest import CONFIGS

CASE1 = CONFIGS / "pendulum" / "case1.yaml"


def _rows(path):
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_three_point_sweep_table_continuation_and_resume(tmp_path, capsys):
    out = tmp_path / "sw"
    args = ["sweep", str(CASE1), "--vary", "horizon.final_time=0.40:0.46:3", "--out", str(out),
            "--workers", "2", "--plot", "objective,eps"]
    assert main(args) == 0
    rows = _rows(out / "sweep.csv")
    assert [float(r["horizon.final_time"]) for r in rows] == [0.40, 0.43, 0.46]
    assert all(r["converged"] == "True" for r in rows)
    # the final time is the varied key; the objective grows with it
    assert [float(r["final_time"]) for r in rows] == [0.40, 0.43, 0.46]
    obj = [float(r["objective"]) for r in rows]
    assert obj[0] < obj[1] < obj[2]
    assert float(rows[1]["objective"]) == pytest.approx(0.002605, rel=1e-3)  # docs/pendulum.md
    # two chains on two workers: point 0 and 2 start cold, point 1 from point 0
    assert [r["warm_start"] for r in rows] == ["False", "True", "False"]
    # and point 1 from point 0's multipliers too (carried with its solution to the worker)
    assert [r["multipliers_warm_start"] for r in rows] == ["False", "True", "False"]
    # each row is its own folder's motion: recomputed from the saved torques (Simpson's rule
    # of tau^2, the measure's quadrature), not copied from the summary the row was made from
    solved = {}
    for r in rows:
        sol = Solution.load(out / r["folder"])
        assert sol.final_time == pytest.approx(float(r["horizon.final_time"]), rel=1e-12)
        y, h = sol.tau[0] ** 2, np.diff(sol.t[::2])
        simpson = float(np.sum(h / 6 * (y[0:-1:2] + 4 * y[1::2] + y[2::2])))
        assert simpson == pytest.approx(float(r["objective"]), rel=1e-8)
        solved[r["folder"]] = (out / r["folder"] / SOLUTION_FILE).stat().st_mtime_ns
    import pyarrow.parquet as pq

    table = pq.read_table(out / "sweep.parquet")
    assert table.num_rows == 3 and table.column("objective").to_pylist() == pytest.approx(obj)
    assert (out / "sweep.png").stat().st_size > 10_000
    err = capsys.readouterr().err
    assert "3/3" in err and "[####################]" in err
    # resumable: a second run skips every finished point
    assert main(args) == 0
    again = _rows(out / "sweep.csv")
    assert all(r["skipped"] == "True" for r in again)
    # nothing was solved again: every solution file is the first run's, untouched
    assert {r["folder"]: (out / r["folder"] / SOLUTION_FILE).stat().st_mtime_ns
            for r in again} == solved
    assert [r["objective"] for r in again] == [r["objective"] for r in rows]
    # each point's multipliers lie beside its solution, so a resumed sweep's next point
    # starts from them as it did in the first run: point 1 solved again, warm from point 0
    # read back from its folder (a skipped point)
    from predyn.solve.multipliers import MULTIPLIERS_FILE
    from predyn.studies.sweep import MARKER_FILE

    assert all((out / r["folder"] / MULTIPLIERS_FILE).is_file() for r in rows)
    (out / rows[1]["folder"] / MARKER_FILE).unlink()
    assert main(args) == 0
    resumed = _rows(out / "sweep.csv")
    assert [r["skipped"] for r in resumed] == ["True", "False", "True"]
    assert resumed[1]["warm_start"] == "True" and resumed[1]["multipliers_warm_start"] == "True"
    assert float(resumed[1]["objective"]) == pytest.approx(obj[1], rel=1e-6)


def test_a_killed_worker_s_task_is_retried_and_the_sweep_finishes(tmp_path):
    from predyn.cluster import open_client

    killed = []
    with open_client(workers=2) as client:
        pids = client.run(os.getpid)

        def kill_a_busy_worker(done, total, row):
            if killed:
                return
            for addr, keys in client.processing().items():
                if keys and addr in pids:
                    os.kill(pids[addr], signal.SIGKILL)
                    killed.append((addr, list(keys)))
                    return

        vary = [("horizon.final_time", [0.40, 0.41, 0.42, 0.43, 0.44, 0.45])]
        points = plan(CASE1, vary, tmp_path, continuation=None)
        result = run_sweep(CASE1, vary, tmp_path, client, continuation=None,
                           progress=kill_a_busy_worker, points=points)
    assert killed, "no worker was busy when the first point finished"
    assert len(result.rows) == 6 and not result.failed
    assert all(r["converged"] for r in result.rows)


@pytest.mark.parametrize("vary,extra,key,expected", [
    ("sped=1,2", [], "sped", "unknown key"),
    ("horizon.final_time=soon", [], "horizon.final_time", "valid number"),
    ("boundary_conditions.5.q=0", [], "boundary_conditions.5", "list index"),
    ("horizon.final_time=0.4,0.5", ["--scheduler", "tcp://127.0.0.1:9"], "--scheduler",
     "cannot reach"),
    ("horizon.final_time", [], "--vary", "KEY=VALUES"),
])
def test_sweep_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, vary, extra, key,
                                                        expected):
    out = tmp_path / "sw"
    assert main(["sweep", str(CASE1), "--vary", vary, "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err and expected in err
    assert not out.exists()
