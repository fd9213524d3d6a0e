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


def test_a_suite_is_totalled_per_variant_and_its_tasks_are_not_confused() -> None:
    """--starts suite: each task against its own --reference run; totals over every solve
    of the tasks (earlier solves included), apart for this and the reference; a task that
    did not run leaves no total."""
    bench = _bench()
    assert [label for label, _, _ in bench.NEARBY_SUITE][:3] == ["1.2 m/s", "1.4 m/s", "1.5 m/s"]

    def row(task, it, ref=False, wall=1.0, earlier=()):  # noqa: ANN001, ANN202
        return {"config": "walk.yaml", "nodes": 12, "start": "+mult", "task": task,
                "reference": ref, "iterations": it, "numeric_factorizations": 2 * it,
                "process_wall_s": wall, "solve_s": wall / 2, "function_wall_s": 0.1,
                "earlier_solves": [{"iterations": e, "numeric_factorizations": e}
                                   for e in earlier]}

    rows = [row("a", 6), row("a", 20, ref=True), row("b", 10, wall=3.0, earlier=(4,)),
            row("b", 5, ref=True)]
    q = bench.ratios(rows)
    assert sorted(r["iterations_ratio"] for r in q) == [0.3, 2.0]
    totals = {t["reference"]: t for t in bench.suite_totals(rows)}
    assert (totals[False]["iterations"], totals[False]["numeric_factorizations"],
            totals[False]["process_wall_s"]) == (20, 36, 4.0)
    assert (totals[True]["iterations"], totals[True]["tasks"]) == (25, 2)
    failed = bench.suite_totals([row("a", 6), {**row("b", 1), "not_run": "timeout"}])
    assert failed[0]["iterations"] is None and failed[0]["process_wall_s"] is None
    # runs that are no suite's have no totals, and +mult / -mult still pair up
    plain = [{**row(None, 6), "start": "+mult"}, {**row(None, 12), "start": "-mult"}]
    assert bench.suite_totals(plain) == []
    assert [r["reference"] for r in bench.ratios(plain)] == ["-mult"]


def test_the_arm_hold_probes_take_the_hold_or_its_price_away(tmp_path, monkeypatch) -> None:
    """--probe held-at-own-price: the held solve keeps the config's arm weights;
    --probe unheld-arms: a walk not started from its own gait is solved from its guess at
    once, with no held solve before."""
    from types import SimpleNamespace

    from predyn.config import load_config
    from predyn.tasks.walk import run as walk_run
    from tests.conftest import human55_walk_data, write_config

    bench = _bench()
    for name in ("HELD_ARM_PRICE", "solve_arms_held_first", "ground_start"):
        monkeypatch.setattr(walk_run, name, getattr(walk_run, name))  # restored afterwards
    cfg = load_config(write_config(tmp_path, human55_walk_data(4), "w.yaml"))
    own = cfg.joint_weights()["left_shoulder_flexion"]
    assert own < 1000.0
    assert walk_run.arms_held_config(cfg).joint_weights()["left_shoulder_flexion"] == 1000.0
    bench.apply_probe("held-at-own-price", None, None, 0.5)
    assert walk_run.arms_held_config(cfg).joint_weights()["left_shoulder_flexion"] == own

    solves: list[object] = []
    study = SimpleNamespace(solve=lambda guess, keep_failed=None: solves.append(guess) or "step")
    monkeypatch.setattr(walk_run, "ground_start", lambda pred, guess: guess)
    monkeypatch.setattr(walk_run, "build", lambda *a, **k: (_ for _ in ()).throw(
        AssertionError("a held walk was built")))
    bench.apply_probe("unheld-arms", None, None, 0.5)
    assert walk_run.solve_arms_held_first(SimpleNamespace(study=study), "guess", None,
                                          None) == "step"
    assert solves == ["guess"]


def test_the_held_price_probes_set_the_price_and_which_dof_keep_the_config_s(
        tmp_path, monkeypatch) -> None:
    """--probe held-price=P: the held arms priced P; --probe held-at-config-price= (none):
    the long-axis rotations priced dear too, as in the previous version."""
    from predyn.config import load_config
    from predyn.tasks.walk import run as walk_run
    from tests.conftest import human55_walk_data, write_config

    for name in ("HELD_ARM_PRICE", "HELD_AT_CONFIG_PRICE"):
        monkeypatch.setattr(walk_run, name, getattr(walk_run, name))  # restored afterwards
    cfg = load_config(write_config(tmp_path, human55_walk_data(4), "w.yaml"))
    own = cfg.joint_weights()["left_elbow_pronation"]
    assert walk_run.arms_held_config(cfg).joint_weights()["left_elbow_pronation"] == own
    _bench().apply_probe("held-price=600", None, None, 0.5)
    weights = walk_run.arms_held_config(cfg).joint_weights()
    assert weights["left_elbow_flexion"] == 600.0 and weights["left_elbow_pronation"] == own
    _bench().apply_probe("held-at-config-price=", None, None, 0.5)
    weights = walk_run.arms_held_config(cfg).joint_weights()
    assert weights["left_elbow_pronation"] == weights["left_shoulder_rotation"] == 600.0
    _bench().apply_probe("held-at-config-price=left_elbow_pronation,left_wrist_flexion",
                         None, None, 0.5)
    weights = walk_run.arms_held_config(cfg).joint_weights()
    assert weights["left_wrist_flexion"] == cfg.joint_weights()["left_wrist_flexion"]
    assert weights["left_shoulder_rotation"] == 600.0


def test_the_held_warm_probe_starts_every_held_solve_warm(monkeypatch) -> None:
    """--probe held-warm: solve_arms_held_first is asked for a warm held solve whatever the
    cold path passes (the library build's held-warm start, as a bench run)."""
    from predyn.tasks.walk import run as walk_run

    seen: list[tuple[bool, bool]] = []
    monkeypatch.setattr(walk_run, "solve_arms_held_first",  # restored afterwards
                        lambda pred, guess, out, log, release=True, warm=False:
                        seen.append((release, warm)) or "step")
    _bench().apply_probe("held-warm", None, None, 0.5)
    assert walk_run.solve_arms_held_first("pred", "guess", None, None, release=False) == "step"
    assert walk_run.solve_arms_held_first("pred", "guess", None, None, warm=False) == "step"
    assert seen == [(False, True), (True, True)]


def test_the_released_coarse_probe_releases_the_arms_on_the_coarse_mesh_too(
        monkeypatch) -> None:
    """--probe released-coarse: a refinement's coarse mesh is no longer ended at its held
    solve (the previous version)."""
    from predyn.tasks.walk import run as walk_run

    monkeypatch.setattr(walk_run, "ARMS_RELEASED_ON_FINE_MESH", True)  # restored afterwards
    _bench().apply_probe("released-coarse", None, None, 0.5)
    assert walk_run.ARMS_RELEASED_ON_FINE_MESH is False


def test_the_coarse_tolerance_probe_sets_the_coarse_mesh_s_tolerance(monkeypatch) -> None:
    from predyn.tasks.walk import run as walk_run

    monkeypatch.setattr(walk_run, "COARSE_TOLERANCE", walk_run.COARSE_TOLERANCE)
    _bench().apply_probe("coarse-tolerance=1e-3", None, None, 0.5)
    assert walk_run.COARSE_TOLERANCE == 1e-3


def test_the_kinematic_scales_probe_scales_a_library_start_from_the_task_s_own_guess(
        monkeypatch) -> None:
    """--probe kinematic-scales: a library start's NLP is scaled from the task's kinematic
    guess, and the entry's multipliers (of the entry's NLP) are not passed."""
    from types import SimpleNamespace

    from predyn.tasks.walk import library as gait_library
    from predyn.tasks.walk import run as walk_run

    for name in ("library_scale_guess", "library_multipliers"):
        monkeypatch.setattr(gait_library, name, getattr(gait_library, name))  # restored after
    monkeypatch.setattr(walk_run, "kinematic_guess", lambda pred: ("kinematic", pred))
    _bench().apply_probe("kinematic-scales", None, gait_library, 0.5)
    pred, gait = SimpleNamespace(), SimpleNamespace()
    assert gait_library.library_scale_guess(pred, gait) == ("kinematic", pred)
    assert gait_library.library_multipliers(gait) is None


def test_the_stance_row_probes_are_the_previous_rules() -> None:
    """--probe in-order-rows: each row in its order, kept when independent of those before
    (the preferred class ignored); --probe pivot-only-rows: the shipped pivoting with every
    horizontal row in one class."""
    import numpy as np

    from predyn.task.contact import independent_rows

    bench = _bench()
    # heel x, heel y, toe x (3 cm sideways), toe y (0.2 m ahead) of a foot moving in x, y, yaw
    J = np.array([[1.0, 0, 0], [0, 1.0, 0], [1.0, 0, -0.03], [0, 1.0, 0.2]])
    assert bench.in_order_rows(J, classes=[[], [3], [0, 1, 2]]) == [0, 1, 2]
    pivot_only = bench.pivot_only_rows(independent_rows)
    assert pivot_only(J, classes=[[], [2], [0, 1, 3]]) == independent_rows(J, classes=[[],
                                                                                 [0, 1, 2, 3]])
    assert 2 in independent_rows(J, classes=[[], [2], [0, 1, 3]])  # the preferred row kept


def test_the_pattern_scales_probe_scales_a_refinement_s_fine_nlp_from_the_pattern(
        monkeypatch) -> None:
    """--probe pattern-scales: refine's warm solve is asked for the kinematic pattern's
    scales instead of its start's; every other argument passes through."""
    from predyn.tasks.walk import run as walk_run

    calls: list[tuple[tuple, dict]] = []
    monkeypatch.setattr(walk_run, "solve_warm_from",
                        lambda *args, **kwargs: calls.append((args, kwargs)) or "solved")
    _bench().apply_probe("pattern-scales", None, None, 0.5)
    assert walk_run.solve_warm_from("cfg", "start", label="x", scales_from_start=True) == (
        "solved")
    assert calls == [(("cfg", "start"), {"label": "x", "scales_from_start": False})]


def test_the_reduced_nlp_probes_change_only_the_eliminated_nlp_s_hessian_model(
        monkeypatch) -> None:
    """--probe exact-smoothing / gauss-newton-objective / tau-prox=C: the derivative
    functions of an NLP with eliminated torques get no Gauss-Newton term, the whole
    objective as one, or C/2 sum (tau/s)^2 added to f and to the Gauss-Newton terms; an
    NLP with torques as unknowns is passed through unchanged."""
    from types import SimpleNamespace

    import casadi as ca

    from predyn.transcription import hermite_simpson, point_blocks

    seen: list[tuple[object, dict]] = []

    def plain_derivatives(x, f, g, **kw):  # noqa: ANN001, ANN003, ANN202
        seen.append((f, kw))
        return "derivatives"

    plain_smoothing = staticmethod(lambda problem, traj: "smoothing")
    tau = ca.MX.sym("tau", 2, 3)
    eliminated = SimpleNamespace(eliminate_torques=True, tau=tau, tau_scale=[2.0, 4.0],
                                 n_points=3)
    for probe, expected in (("exact-smoothing", None), ("gauss-newton-objective", "f")):
        monkeypatch.setattr(point_blocks, "derivative_functions", plain_derivatives)
        monkeypatch.setattr(hermite_simpson.HermiteSimpson, "_smoothing", plain_smoothing)
        _bench().apply_probe(probe, None, None, 0.5)
        assert hermite_simpson.HermiteSimpson._smoothing(None, eliminated) == "smoothing"
        assert point_blocks.derivative_functions("x", "f", "g", gauss_newton="gn") == (
            "derivatives")
        assert seen[-1] == ("f", {"gauss_newton": expected})
        shipped = SimpleNamespace(eliminate_torques=False)
        hermite_simpson.HermiteSimpson._smoothing(None, shipped)
        point_blocks.derivative_functions("x", "f", "g", gauss_newton="gn")
        assert seen[-1] == ("f", {"gauss_newton": "gn"})
    monkeypatch.setattr(point_blocks, "derivative_functions", plain_derivatives)
    monkeypatch.setattr(hermite_simpson.HermiteSimpson, "_smoothing", plain_smoothing)
    _bench().apply_probe("tau-prox=0.5", None, None, 0.5)
    hermite_simpson.HermiteSimpson._smoothing(None, eliminated)
    f = ca.MX.sym("f")
    point_blocks.derivative_functions("x", f, "g")
    f_used, kw = seen[-1]
    value = ca.Function("v", [f, tau], [f_used, kw["gauss_newton"]])
    t = ca.DM([[2.0, 0.0, 4.0], [4.0, 8.0, 0.0]])  # tau / s: [[1, 0, 2], [1, 2, 0]]
    total, extra = (float(v) for v in value(1.0, t))
    assert extra == 0.5 * 0.5 * 10.0 and total == 1.0 + extra
