"""The walk on the sagittal model (coarse mesh): convergence, physics, summary, CLI errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from predyn.config import load_config
from predyn.errors import ConfigError
from predyn.solution import Solution
from predyn.tasks.walk import run as walk
from predyn.tasks.walk import summary as walk_summary
from tests.conftest import (
    SAGITTAL,
    SMALL_WALK_SOLVER,
    sagittal_walk_data,
    unused_free_unknowns,
    write_config,
)

NODES = 12

pytestmark = pytest.mark.skipif(not SAGITTAL.is_file(), reason="models/sagittal.urdf missing")


def _config(tmp: Path, **overrides: object) -> Path:
    # constr_viol_tol bounds the scaled EOM rows, whose scales are at most ~2 body weights
    solver = {**SMALL_WALK_SOLVER, "ipopt": {"constr_viol_tol": 1e-9}}
    return write_config(tmp, sagittal_walk_data(NODES, solver=solver, **overrides))


@pytest.fixture(scope="module")
def result(tmp_path_factory: pytest.TempPathFactory):
    tmp = tmp_path_factory.mktemp("walk")
    cfg = load_config(_config(tmp))
    out = tmp / "out"
    pred = walk.build(cfg, out, log=None)
    step = pred.study.solve(walk.kinematic_guess(pred), keep_failed=out)
    import time

    step, cycle = walk.postprocess(pred, step, out, time.perf_counter())
    return pred, step, cycle, out


def test_converges_with_exact_dynamics(result) -> None:
    pred, step, _, _ = result
    assert step.converged, step.status
    weight = pred.skeleton.body_weight
    assert step.summary["dynamics_residual"] < 1e-9 * 2 * weight  # N m
    assert step.summary["symmetry_residual"] < 1e-6


def test_contact_physics_at_collocation_points(result) -> None:
    pred, step, _, _ = result
    c = pred.contact
    M = step.t.size
    loaded = c.loaded(M)
    u = step.controls[c.name]
    fx, fy, fz = u[0::3], u[1::3], u[2::3]
    # no force on an unloaded point (bounds 0; IPOPT relaxes bounds by 1e-8 scaled units),
    # f_z >= 0, friction pyramid
    assert np.max(np.abs(u[np.repeat(~loaded, 3, axis=0)])) < 1e-4  # N
    assert np.all(fz >= -1e-4)
    assert np.all(np.abs(fx) <= c.mu * fz + 1e-4)
    assert np.all(np.abs(fy) <= c.mu * fz + 1e-4)
    # loaded points on the ground, every point above it
    x = c.positions_at(step.q)
    z = x[2].T  # (P, M)
    assert np.all(z >= -1e-6)
    assert np.max(np.abs(z[loaded])) < 1e-6
    # no slip: a loaded point stays where its contact began (collocation points, m), and
    # its velocity there is small (positions are imposed, velocities follow by collocation)
    for i in range(loaded.shape[0]):
        idx = np.flatnonzero(loaded[i])
        for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
            if run.size:
                assert np.ptp(x[0, run, i]) < 1e-6 and np.ptp(x[1, run, i]) < 1e-6
    xd = c.velocities_at(step.q, step.v)
    assert np.max(np.hypot(xd[0], xd[1]).T[loaded]) < 0.05


def test_motion_between_nodes(result) -> None:
    """On a grid 10x finer than the mesh: no penetration, little slip, speeds in bounds."""
    pred, step, _, _ = result
    s = step.summary
    assert s["max_penetration_m"] < 2e-3
    assert s["max_slip_m"] < 5e-3  # drift of a loaded point between collocation points
    vmax = pred.skeleton.velocity_limits[pred.skeleton.rotational_dofs].max()
    assert s["max_joint_speed_rad_s"] <= 1.05 * vmax
    tf = np.linspace(0, step.final_time, 10 * NODES + 1)
    a = step.sample(tf)["a"]
    # bounds hold at the points; the quadratic between them may overshoot a little
    assert np.max(np.abs(a)) <= 1.25 * pred.config.solver.acceleration_limit


def test_cop_inside_support(result) -> None:
    pred, step, cycle, _ = result
    assert step.summary["cop_inside_support"] is True
    for side in ("left", "right"):
        assert cycle.extras[f"grf_{side}"].shape == (3, cycle.t.size)


def test_summary_agrees_with_files(result) -> None:
    pred, step, cycle, out = result
    summary = json.loads((out / "summary.json").read_text())
    for key in ("converged", "status", "iterations", "solve_time_s", "wall_time_s",
                "objective", "dof", "nodes", "speed_m_s", "step_length_m", "step_time_s",
                "cadence_steps_min", "stance_fraction", "double_support_fraction",
                "peak_vertical_grf_bw", "dynamics_residual", "symmetry_residual",
                "max_penetration_m", "max_joint_speed_rad_s", "cop_inside_support",
                "joint_range_deg"):
        assert key in summary, key
    sol = Solution.load(out)
    T = sol.t[-1]
    assert summary["step_time_s"] == pytest.approx(T)
    assert summary["cadence_steps_min"] == pytest.approx(60.0 / T)
    assert summary["speed_m_s"] * T == pytest.approx(summary["step_length_m"])
    tx = sol.dof_names.index("pelvis_tx")
    assert sol.q[tx, -1] - sol.q[tx, 0] == pytest.approx(summary["step_length_m"], abs=1e-6)
    assert pred.symmetry.residual(sol.q, sol.v) == pytest.approx(
        summary["symmetry_residual"], abs=1e-9)
    cyc = Solution.load(out / "cycle")
    assert cyc.t[-1] == pytest.approx(2 * T)
    for name, (lo, hi) in summary["joint_range_deg"].items():
        i = cyc.dof_names.index(name)
        assert np.degrees(cyc.q[i].min()) == pytest.approx(lo)
        assert np.degrees(cyc.q[i].max()) == pytest.approx(hi)
    # the friction figure is the pyramid's ratio at the collocation points of the cycle
    u = cyc.controls[pred.contact.name]
    on = u[2::3] > 1.0
    ratio = np.maximum(np.abs(u[0::3]), np.abs(u[1::3]))[on] / u[2::3][on]
    assert summary["max_friction_ratio"] == pytest.approx(ratio.max())
    assert summary["max_friction_ratio"] <= pred.contact.mu + 1e-6
    fz = cyc.extras[f"grf_{summary['leading_foot']}"][2] / summary["body_weight_n"]
    assert max(summary["peak_vertical_grf_bw"]) == pytest.approx(fz.max(), rel=0.02)
    # the double support from the forces: both feet loaded ~ 2 x (toe_off - 0.5) of the cycle
    assert summary["double_support_fraction"] == pytest.approx(0.2, abs=0.06)
    for name in ("cycle.csv", "grf.csv", "gait_angles.png", "gait_torques.png",
                 "gait_grf.png", "gait_cop.png"):
        assert (out / name).is_file(), name


def test_forces_and_torques_are_cyclic(result) -> None:
    """tau(T) = mirror(tau(0)) and u(T) = mirror(u(0)): the cycle's forces do not jump."""
    pred, step, _, out = result
    sol = Solution.load(out)
    mirror = pred.symmetry
    assert np.allclose(sol.tau[:, -1], mirror.tau_map @ sol.tau[:, 0], atol=1e-6)
    u = sol.controls[pred.contact.name]
    P = pred.contact.mirror_matrix()
    assert np.allclose(u[:, -1], P @ u[:, 0], atol=1e-4)  # N
    # so the leading heel's load at 0 is the other heel's at T, not a jump from nothing
    fz_heel_0 = u[3 * [p.frame for p in pred.contact.points].index("right_heel") + 2, 0]
    fz_heel_T = u[3 * [p.frame for p in pred.contact.points].index("left_heel") + 2, -1]
    assert fz_heel_T == pytest.approx(fz_heel_0, abs=1e-4)


def test_effort_is_reported_unweighted(result) -> None:
    """summary.effort = int sum (tau / tau_max)^2 dt recomputed from solution.npz."""
    _, step, _, out = result
    sol = Solution.load(out)
    summary = json.loads((out / "summary.json").read_text())
    from predyn.skeleton import Skeleton

    sk = Skeleton.from_urdf(sol.model_path, visuals=False)
    tau_max = sk.effort_limits[np.isfinite(sk.effort_limits)]
    tau_max = tau_max[tau_max > 0]
    y = np.sum((sol.tau / tau_max[:, None]) ** 2, axis=0)
    h = np.diff(sol.t[::2])
    recomputed = float(np.sum(h / 6 * (y[:-1:2] + 4 * y[1::2] + y[2::2])))
    assert summary["effort"] == pytest.approx(recomputed, rel=1e-9)
    assert summary["effort"] > 0


def test_cycle_second_half_is_mirrored_step(result) -> None:
    pred, step, cycle, _ = result
    M = step.t.size
    m = pred.mirror
    np.testing.assert_allclose(cycle.q[:, M - 1:], m.mirror_q(step.q)
                               + pred.symmetry.shift(step.q.shape[0])[:, None])
    np.testing.assert_allclose(cycle.v[:, :M], step.v)


@pytest.mark.parametrize("override, key", [
    ({"speed": 10.0}, "speed"),
    ({"subject": {"mass": -5.0}}, "subject.mass"),
    ({"step_length": 3.0}, "step_length"),
    ({"bogus": 1}, "bogus"),
    ({"speed": "fast"}, "speed"),
    ({"model": "no_such_model.urdf"}, "model"),
    ({"contact": {"heel_points": ["calcaneus"]}}, "contact.heel_points"),
    ({"loads": [{"segment": "backpack_frame", "mass": 20.0}]}, "loads.0.segment"),
    ({"loads": [{"segment": "left_heel_joint", "mass": 1.0}]}, "loads.0.segment"),  # no link
    ({"loads": [{"segment": "left_heel", "mass": 1.0}]}, "model"),  # one-sided: not symmetric
    ({"transcription": {"nodes": NODES, "compile_derivatives": "sometimes"}},
     "transcription.compile_derivatives"),
    ({"contact": {"foot_separation": "sideways"}}, "contact.foot_separation"),
])
def test_bad_input_exits_2(tmp_path: Path, override: dict, key: str) -> None:
    path = _config(tmp_path, **override)
    proc = subprocess.run([sys.executable, "-m", "predyn", "predict", str(path), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert str(path) in lines[0] and key in lines[0]


@pytest.mark.parametrize("compiled", ["never", "always"])
def test_block_derivatives_equal_casadis(tmp_path: Path, compiled: str, monkeypatch) -> None:
    """The Hessian of the Lagrangian and the Jacobian of the constraints assembled from
    per-point blocks (block_hessian, block_jacobian) are CasADi's, to rounding (the
    Jacobian's pattern is the analytical RNEA derivatives', not CasADi's: compared dense),
    with the per-point derivatives in CasADi's SX machine or compiled to C."""
    import casadi as ca

    from predyn.transcription import HermiteSimpson

    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path / "cache"))  # (if not loaded yet)
    pred = walk.build(load_config(_config(tmp_path, transcription={"nodes": 4})),
                      tmp_path / "out", log=None)
    tr = HermiteSimpson(4, midpoint_controls="linear", block_hessian=True, block_jacobian=True,
                        compile_derivatives=compiled)
    nlp = tr.transcribe(pred.problem, walk.kinematic_guess(pred))
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.g.shape[0])
    ref = ca.Function("h", [nlp.x, lf, lg],
                      [ca.triu(ca.hessian(lf * nlp.f + ca.dot(lg, nlp.g), nlp.x)[0])])
    rng = np.random.default_rng(0)
    x = nlp.x0 + 0.01 * rng.normal(size=nlp.x0.size)
    lam = rng.normal(size=nlp.g.shape[0])
    A = ref(x, 0.7, lam).full()
    B = nlp.info["hess_lag"](x, np.zeros(0), 0.7, lam).full()
    assert np.max(np.abs(A - B)) <= 1e-10 * np.max(np.abs(A))
    J_ref = ca.Function("j", [nlp.x], [ca.jacobian(nlp.g, nlp.x)])(x)
    J = nlp.info["jac_g"](x, np.zeros(0))[1].full()
    assert np.max(np.abs(J - J_ref.full())) <= 1e-12 * np.max(np.abs(J_ref.full()))
    from predyn.transcription import point_blocks

    for name in ("jac_g", "hess_lag"):
        assert point_blocks.uses_compiled(nlp.info[name]) == (compiled == "always")


def test_linear_midpoints_are_node_means_except_where_bounds_fix_them(tmp_path: Path) -> None:
    """midpoint_controls: linear makes midpoints expressions of the nodes, not unknowns.

    Where an unloaded midpoint is fixed at 0 beside a loaded node, the node stays free (a
    constraint u_m = (u_k + u_{k+1}) / 2 there would pin it to 0 and break LICQ).
    """
    from predyn.transcription import HermiteSimpson

    pred = walk.build(load_config(_config(tmp_path)), tmp_path / "out", log=None)
    guess = walk.kinematic_guess(pred)
    linear = HermiteSimpson(NODES, midpoint_controls="linear").transcribe(pred.problem, guess)
    free = HermiteSimpson(NODES, midpoint_controls="free").transcribe(pred.problem, guess)
    assert linear.info["n_variables"] < free.info["n_variables"]
    assert "midpoint_tau" not in linear.constraint_groups
    x = linear.x0 + 0.1 * np.random.default_rng(1).normal(size=linear.x0.size)
    parts = linear.unpack(np.clip(x, linear.lbx, linear.ubx))
    M = 2 * NODES + 1
    lo, hi = pred.contact.control_bounds_at(parts["t"])
    fixed = lo == hi
    mean = lambda u: (u[:, 0:-1:2] + u[:, 2::2]) / 2  # noqa: E731
    np.testing.assert_allclose(parts["tau"][:, 1::2], mean(parts["tau"]), atol=1e-12)
    u = parts[pred.contact.name]
    is_linear = ~fixed[:, 1::2] & ~(fixed[:, 0:-1:2] & fixed[:, 2::2])
    np.testing.assert_allclose(u[:, 1::2][is_linear], mean(u)[is_linear], atol=1e-12)
    # a loaded node next to a fixed (unloaded) midpoint: the node is free, the midpoint 0
    edge = fixed[:, 1::2] & (~fixed[:, 0:-1:2] | ~fixed[:, 2::2])
    assert edge.any()
    assert np.all(u[:, 1::2][edge] == 0.0)
    k_free = np.where(~fixed[:, 0:-1:2], u[:, 0:-1:2], u[:, 2::2])[edge]
    assert np.any(np.abs(k_free) > 1e-3)
    assert u.shape == (pred.contact.n_controls, M)


def test_peaks_and_valley_of_a_double_hump() -> None:
    t = np.linspace(0.0, 1.0, 201)
    stance = t < 0.6
    s = t / 0.6
    fz = np.where(stance, 1.1 * np.exp(-((s - 0.25) / 0.1) ** 2)
                  + 1.05 * np.exp(-((s - 0.75) / 0.1) ** 2) + 0.3 * np.sin(np.pi * s), 0.0)
    fig = walk_summary.peaks_and_valley(fz, fz > 0.01)
    assert fig["loading_peak"] == pytest.approx(fz[t < 0.3].max())
    assert fig["push_off_peak"] == pytest.approx(fz[(t >= 0.3) & stance].max())
    assert fig["valley"] == pytest.approx(fz[np.argmin(np.abs(s - 0.5))], abs=0.02)
    assert fig["valley"] < min(fig["loading_peak"], fig["push_off_peak"])


def test_compare_on_the_walk(result, capsys) -> None:
    """`predyn compare` on a solved walk: events from the forces agree with the schedule."""
    from predyn.cli import main

    pred, step, _, out = result
    assert main(["compare", str(out), "--no-figure"]) == 0
    assert "validation:" in capsys.readouterr().out
    res = json.loads((out / "validation.json").read_text())
    rows = {f["name"]: f for f in res["features"]}
    assert res["side"] == step.summary["leading_foot"]
    # 2 % BW (validation) and 1 % BW (summary) thresholds: within a collocation interval
    assert rows["stance_pct"]["value"] == pytest.approx(
        100 * step.summary["stance_fraction"], abs=100 / (2 * NODES))
    assert max(rows["vgrf_first_peak"]["value"], rows["vgrf_second_peak"]["value"]) \
        == pytest.approx(max(step.summary["peak_vertical_grf_bw"]), abs=0.02)
    assert not rows["shoulder_abduction_max"]["available"]
    assert "no DOF" in rows["shoulder_abduction_max"]["reason"]
    assert res["summary"]["features_judged"] >= 20


def test_mesh_refinement_solves_the_fine_mesh_s_own_nlp(tmp_path: Path) -> None:
    """``first_nodes``: the coarse mesh first, then the config's mesh warm from it; the same
    optimum as the fine mesh solved directly (the fine NLP scaled from the coarse solution,
    the direct one from the pattern, the objective's weights from the pattern in both), in
    fewer iterations on the fine mesh, and the coarse solution kept beside the result
    (without figures)."""
    def cfg(name: str, **transcription: object):
        data = sagittal_walk_data(16, solver=SMALL_WALK_SOLVER)
        data["transcription"] = {"nodes": 16, **transcription}
        return load_config(write_config(tmp_path, data, f"{name}.yaml"))

    direct = walk.run(cfg("direct"), tmp_path / "direct", log=None)
    refined = walk.run(cfg("refined", first_nodes=8), tmp_path / "refined", log=None)
    assert direct.converged and refined.converged
    assert refined.summary["start"] == "refined from 8 intervals"
    assert json.loads((tmp_path / "refined" / "summary.json").read_text())["start"] == (
        "refined from 8 intervals")
    assert refined.summary["nodes"] == 16
    coarse = Solution.load(tmp_path / "refined" / walk.COARSE_DIR)
    assert coarse.summary["nodes"] == 8 and coarse.converged
    # the figures are the fine mesh's only (drawing the coarse ones cost 2 s of 5)
    assert list((tmp_path / "refined").glob("gait_*.png"))
    assert not list((tmp_path / "refined" / walk.COARSE_DIR).glob("*.png"))
    assert refined.objective == pytest.approx(direct.objective, rel=1e-3)
    assert refined.iterations < direct.iterations
    # the report counts both solves, the coarse one on record in the summary
    assert "earlier_solves" not in direct.summary
    [record] = refined.summary["earlier_solves"]
    assert record["stage"] == "8 intervals" and record["iterations"] == coarse.iterations
    line = walk.report(refined)
    total = coarse.iterations + refined.iterations
    assert (f"{total} iterations in 2 solves (8 intervals {coarse.iterations}, the last "
            f"{refined.iterations})") in line


def test_a_warm_solve_is_scaled_from_the_pattern_or_from_its_start(monkeypatch) -> None:
    """``solve_warm_from``: the NLP scaled from the kinematic pattern by default, from the
    start itself with ``scales_from_start`` (a refinement's fine mesh); the ground placed
    under the start either way (the last ``ground_start``), which the solve begins from,
    with the start's multipliers (``Study.solve`` keeps them where they fit)."""
    from types import SimpleNamespace

    placed: list[object] = []
    solved: list[object] = []
    monkeypatch.setattr(walk, "kinematic_guess", lambda pred: "pattern")
    monkeypatch.setattr(walk, "ground_start",
                        lambda pred, guess: placed.append(guess) or ("on ground", guess))
    monkeypatch.setattr(walk, "with_scales_of",
                        lambda study, guess: SimpleNamespace(scaled_from=guess, solve=lambda g,
                                                             **kw: solved.append((g, kw))
                                                             or "step"))
    monkeypatch.setattr(walk, "postprocess", lambda pred, step, out, t0, plots: (step, None))

    built: list[SimpleNamespace] = []

    def build(cfg, out, log):  # noqa: ANN001, ANN202
        built.append(SimpleNamespace(skeleton=SimpleNamespace(nv=12), horizon_time=0.5,
                                     study=SimpleNamespace(name=None)))
        return built[-1]

    monkeypatch.setattr(walk, "build", build)
    cfg = SimpleNamespace(transcription=SimpleNamespace(nodes=16))
    start = SimpleNamespace(resampled_guess=lambda t: ("coarse", t), multipliers="lam")
    for from_start, scales in ((False, ("on ground", "pattern")),
                               (True, ("on ground", ("coarse", 0.5)))):
        placed.clear()
        assert walk.solve_warm_from(cfg, start, None, None, 0.0,
                                    scales_from_start=from_start) == ("step", None)
        assert built[-1].study.scaled_from == scales
        assert placed[-1] == ("coarse", 0.5)
        assert solved[-1][0] == ("on ground", ("coarse", 0.5))
        assert solved[-1][1]["multipliers"] == "lam" and solved[-1][1]["warm_start"]


def test_the_walk_s_objective_does_not_follow_the_start(result) -> None:
    """The same physical trajectory has the same scaled objective (measure over its nominal,
    plus the midpoint smoothing) in a walk's NLP whichever guess its scales come from: the
    weights come from the kinematic pattern. Scaled from the start instead (a transcription
    without ``weight_guess``), the two NLPs weigh the same point differently."""
    import copy

    import casadi as ca

    pred = result[0]
    guess = walk.kinematic_guess(pred)

    def heavier(times: np.ndarray) -> dict[str, np.ndarray]:
        g = dict(guess(times))
        g["tau"] = 3.0 * g["tau"]  # other torque scales, unclipped by the limits
        return g

    def objective(transcription) -> tuple[float, float]:  # noqa: ANN001
        nlp = transcription.transcribe(pred.problem, guess)
        return float(ca.Function("f", [nlp.x], [nlp.f])(nlp.x0)), float(
            nlp.info["objective_nominal"])

    tr = pred.study.transcription
    assert tr.weight_guess is not None and tr.midpoint_smoothing > 0
    other = copy.copy(tr)
    other.scale_guess = heavier
    (f0, n0), (f1, n1) = objective(tr), objective(other)
    assert f1 == pytest.approx(f0, rel=1e-12) and n1 == n0
    own = tr.weight_guess
    tr.weight_guess = other.weight_guess = None
    try:
        (g0, m0), (g1, m1) = objective(tr), objective(other)
    finally:
        tr.weight_guess = own  # (the module's walk is shared by the other tests)
    assert m1 != pytest.approx(m0, rel=1e-3) and g1 != pytest.approx(g0, rel=1e-3)


def test_every_free_unknown_enters_the_nlp(tmp_path: Path) -> None:
    """A point of the planar model cannot move sideways: its anchor's y is fixed, not left a
    free unknown that enters nothing (IPOPT then perturbed the Hessian in every iteration)."""
    cfg = load_config(_config(tmp_path))
    pred = walk.build(cfg, tmp_path / "out", log=None)
    nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
    assert unused_free_unknowns(nlp) == []
    # the check can fail: with the fixed unknowns set free (the anchors' y among them, as
    # before), some of them enter nothing
    fixed = np.flatnonzero(np.asarray(nlp.lbx) == np.asarray(nlp.ubx))
    nlp.lbx, nlp.ubx = np.array(nlp.lbx, float), np.array(nlp.ubx, float)
    nlp.lbx[fixed], nlp.ubx[fixed] = -np.inf, np.inf
    unused = unused_free_unknowns(nlp)
    assert unused and set(unused) <= set(fixed.tolist())


def test_walk_ipopt_options_under_the_config_s_own(tmp_path: Path) -> None:
    """Every walk solves with WALK_IPOPT_OPTIONS (MUMPS's ordering, pivot tolerance and no
    matching-based permutation); a config's ``solver.ipopt`` entry wins over them."""
    pred = walk.build(load_config(_config(tmp_path)), tmp_path / "out", log=None)
    options = pred.study.solver.options
    assert {k: options[k] for k in walk.WALK_IPOPT_OPTIONS} == walk.WALK_IPOPT_OPTIONS
    assert options["mumps_permuting_scaling"] == 0
    (tmp_path / "own").mkdir()
    own = write_config(tmp_path / "own", sagittal_walk_data(NODES, solver={
        **SMALL_WALK_SOLVER, "ipopt": {"mumps_permuting_scaling": 7}}))
    mine = walk.build(load_config(own), tmp_path / "own_out", log=None).study.solver.options
    assert mine["mumps_permuting_scaling"] == 7
    assert mine["mumps_pivtol"] == walk.WALK_IPOPT_OPTIONS["mumps_pivtol"]


def test_a_limited_memory_walk_builds_no_hessian(tmp_path: Path) -> None:
    """hessian: limited-memory uses no Hessian of the Lagrangian: the transcription builds
    none (nor compiles its per-point blocks), the Jacobian stays assembled."""
    path = write_config(tmp_path, sagittal_walk_data(
        NODES, solver={**SMALL_WALK_SOLVER, "hessian": "limited-memory"}))
    pred = walk.build(load_config(path), tmp_path / "out", log=None)
    nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
    assert nlp.info["hess_lag"] is None and nlp.info["jac_g"] is not None
    assert walk.build(load_config(_config(tmp_path)), tmp_path / "o2",
                      log=None).study.transcription.block_hessian  # (the exact Hessian's)


def test_fewer_unknowns_per_point_from_the_config(tmp_path: Path) -> None:
    """``transcription.eliminate_torques`` and ``compressed`` reach the transcription: the
    walk's NLP loses n_tau unknowns and rows per point (only the pelvis's rows of the
    equations of motion stay) and 2 nv per interval (the midpoint states)."""
    base = {"nodes": NODES}
    shipped = load_config(_config(tmp_path, transcription=base))
    reduced = load_config(write_config(tmp_path, sagittal_walk_data(
        NODES, transcription={**base, "eliminate_torques": True, "compressed": True}),
        "reduced.yaml"))
    nlps = []
    for cfg in (shipped, reduced):
        pred = walk.build(cfg, None, log=None)
        nlps.append(pred.study.transcription.transcribe(pred.problem,
                                                        walk.kinematic_guess(pred)))
    n_tau, nv, points = len(pred.problem.actuated), pred.problem.nv, 2 * NODES + 1
    fewer = n_tau * points + 2 * nv * NODES
    assert nlps[0].x.shape[0] - nlps[1].x.shape[0] == fewer
    assert nlps[0].g.shape[0] - nlps[1].g.shape[0] == fewer
    dyn = nlps[1].constraint_groups["dynamics"]
    assert dyn.stop - dyn.start == (nv - n_tau) * points


def test_eliminated_torques_with_linear_midpoints_is_a_config_error(tmp_path: Path) -> None:
    path = write_config(tmp_path, sagittal_walk_data(NODES, transcription={
        "nodes": NODES, "eliminate_torques": True, "midpoint_controls": "linear"}))
    with pytest.raises(ConfigError, match="midpoint_controls: free") as err:
        load_config(path)
    assert str(path) in str(err.value) and "transcription" in str(err.value)


def test_a_hessian_regularization_without_the_block_hessian_is_an_error(tmp_path: Path) -> None:
    """The term is added to the block Hessian: without it the key would do nothing."""
    from predyn.transcription import HermiteSimpson

    path = write_config(tmp_path, sagittal_walk_data(NODES, transcription={
        "nodes": NODES, "block_hessian": False, "hessian_regularization": 1e-6}))
    with pytest.raises(ConfigError, match="needs block_hessian: true") as err:
        load_config(path)
    assert str(path) in str(err.value) and "transcription" in str(err.value)
    with pytest.raises(ValueError, match="needs block_hessian=True"):
        HermiteSimpson(NODES, hessian_regularization=1e-6)
    assert HermiteSimpson(NODES, block_hessian=True,
                          hessian_regularization=1e-6).hessian_regularization == 1e-6


@pytest.mark.parametrize("smoothing", [1.0, 0.0])
def test_eliminated_torques_take_the_smoothing_s_gauss_newton_hessian(
        tmp_path: Path, smoothing: float) -> None:
    """With eliminated torques the midpoint smoothing squares differences of the inverse
    dynamics, and the assembled Hessian leaves out their curvature through the dynamics
    (docs/walking.md, Speed): it then differs from CasADi's exact Hessian; without the
    smoothing it is the exact one."""
    cfg = load_config(write_config(tmp_path, sagittal_walk_data(6, transcription={
        "nodes": 6, "eliminate_torques": True, "midpoint_smoothing": smoothing})))
    pred = walk.build(cfg, None, log=None)
    nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
    rng = np.random.default_rng(0)
    x = np.asarray(nlp.x0, float) + 0.01 * rng.standard_normal(nlp.x.shape[0])
    lam = rng.standard_normal(nlp.g.shape[0])
    got = ca.densify(nlp.info["hess_lag"](x, ca.DM(0, 1), 1.0, lam)).full()
    lagrangian = nlp.f + ca.dot(ca.DM(lam), nlp.g)
    exact = ca.densify(ca.Function("h", [nlp.x], [ca.triu(ca.hessian(lagrangian, nlp.x)[0])])(
        x)).full()
    off = np.max(np.abs(got - exact)) / np.max(np.abs(exact))
    assert (off > 1e-6) if smoothing else (off < 1e-10)
