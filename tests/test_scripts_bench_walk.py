"""scripts/bench_walk.py: the run reported out of repeated runs."""

from __future__ import annotations

from tests.conftest import load_script


def _bench():  # noqa: ANN202 - the script as a module
    return load_script("bench_walk")


def test_the_median_run_is_reported_with_every_wall() -> None:
    bench = _bench()
    runs = [{"process_wall_s": w, "iterations": i} for w, i in ((3.1, 1), (2.5, 2), (2.8, 3),
                                                                 (4.0, 4))]
    r = bench.median_run(runs)
    assert r["iterations"] == 3 and r["process_wall_s"] == 2.8  # the lower of the middle two
    assert r["process_wall_s_runs"] == [3.1, 2.5, 2.8, 4.0]
    assert "process_wall_s_runs" not in runs[2]  # the runs themselves are left as they were
    assert "process_wall_s_runs" not in bench.median_run([{"process_wall_s": 1.0}])


def test_a_failed_run_is_what_is_reported() -> None:
    failed = {"not_run": "timeout after 10 s", "process_wall_s": 10.0}
    assert _bench().median_run([{"process_wall_s": 1.0}, failed]) == failed


def test_a_run_against_its_reference_run() -> None:
    row = {"config": "walk.yaml", "nodes": 12, "start": "cold", "iterations": 40,
           "process_wall_s": 3.0, "solve_s": 2.0, "function_wall_s": 0.5}
    ref = {**row, "reference": True, "iterations": 40, "process_wall_s": 4.0, "solve_s": 2.5,
           "function_wall_s": 1.0}
    (q,) = _bench().ratios([row, ref])
    assert q["reference"] == "--reference" and q["run"] == "cold"
    assert (q["iterations_ratio"], q["wall_ratio"], q["solve_ratio"],
            q["function_ratio"]) == (1.0, 0.75, 0.8, 0.5)
    # a reference row is no cold run for the library / cold ratio
    lib = {**row, "start": "library", "iterations": 4, "process_wall_s": 1.5}
    assert {r["run"] for r in _bench().ratios([row, ref, lib])} == {"cold", "library"}
