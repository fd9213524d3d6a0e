"""Hermite-Simpson collocation: interpolants, mesh refinement, state responses."""

import numpy as np
import pytest

from predyn.solve import IpoptSolver
from predyn.study import Study
from predyn.task import BoundaryCondition, Horizon, Problem, StateResponse, TorqueSquare
from predyn.task.guess import interpolated_guess
from predyn.transcription import HermiteSimpson
from predyn.transcription.hermite_simpson import interpolate, interpolate_quadratic


def test_interpolants_are_exact_for_cubic_motion():
    t_pts = np.linspace(0, 1.3, 2 * 7 + 1)
    q = lambda t: 0.3 - 2 * t + 1.5 * t**2 - 0.7 * t**3  # noqa: E731
    v = lambda t: -2 + 3 * t - 2.1 * t**2  # noqa: E731
    a = lambda t: 3 - 4.2 * t  # noqa: E731
    t = np.linspace(0, 1.3, 97)
    assert np.allclose(interpolate(t, t_pts, q(t_pts)[None], v(t_pts)[None])[0], q(t), atol=1e-12)
    assert np.allclose(interpolate_quadratic(t, t_pts, a(t_pts)[None])[0], a(t), atol=1e-12)


def _pendulum_problem(pendulum, true_motion, T, responses=()):
    q, v = true_motion.state(np.array([T]))
    cons = [BoundaryCondition("start", [0.0], [0.0]), BoundaryCondition("end", q[:, 0], v[:, 0])]
    for tj in responses:
        cons.append(StateResponse(tj, true_motion.state(np.array([tj]))[0][:, 0]))
    return Problem(pendulum, Horizon.fixed(T), TorqueSquare(), cons)


@pytest.mark.parametrize("T,nodes,responses", [(0.43, 40, ()), (1.79, 60, (0.76, 1.30))])
def test_mesh_refinement_changes_the_objective_by_less_than_0_1_percent(
        pendulum, true_motion, T, nodes, responses):
    problem = _pendulum_problem(pendulum, true_motion, T, responses)
    j = [Study(problem, HermiteSimpson(n), IpoptSolver(), log=None).solve().objective
         for n in (nodes, 2 * nodes)]
    assert abs(j[1] - j[0]) / abs(j[1]) < 1e-3


def test_state_response_off_grid_holds_in_the_interpolant(pendulum, true_motion):
    tj = 0.7631  # not a multiple of the step 1.79/60
    problem = _pendulum_problem(pendulum, true_motion, 1.79, (tj,))
    sol = Study(problem, HermiteSimpson(60), IpoptSolver(), log=None).solve()
    assert sol.converged
    q_true = true_motion.state(np.array([tj]))[0][0, 0]
    assert sol.sample(np.array([tj]))["q"][0, 0] == pytest.approx(q_true, abs=1e-8)


def test_equations_of_motion_hold_at_all_points_and_between_them(pendulum, true_motion):
    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    sol = Study(problem, HermiteSimpson(40), IpoptSolver(), log=None).solve()
    assert sol.summary["dynamics_residual"] < 1e-8
    g = pendulum.gravity_magnitude
    resid = 0.0267 * sol.a[0] + 0.5 * g * 0.2 * np.cos(sol.q[0]) - sol.tau[0]
    assert np.max(np.abs(resid)) < 1e-8
    # Between the points the interpolated motion stays physical to the scheme's accuracy.
    t = np.linspace(0, 0.43, 1001)
    s = sol.sample(t)
    fine = 0.0267 * s["a"][0] + 0.5 * g * 0.2 * np.cos(s["q"][0]) - s["tau"][0]
    assert np.max(np.abs(fine)) < 1e-3 * np.max(np.abs(sol.tau))


def test_scaling_brings_the_unknowns_to_order_one(pendulum, true_motion):
    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    nlp = HermiteSimpson(20).transcribe(problem, interpolated_guess(problem))
    assert 0.05 < np.max(np.abs(nlp.x0)) <= 1.0 + 1e-12


def test_scaling_changes_neither_the_feasible_set_nor_the_optimum(pendulum, true_motion):
    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    on = Study(problem, HermiteSimpson(30), IpoptSolver(), log=None).solve()
    off = Study(problem, HermiteSimpson(30, scaling=False), IpoptSolver(), log=None).solve()
    assert on.converged and off.converged
    assert off.objective == pytest.approx(on.objective, rel=1e-6)
    assert np.allclose(off.q, on.q, atol=1e-6)


def test_midpoint_smoothing_is_reported_apart_from_the_measure(pendulum, true_motion):
    """The smoothing term pulls midpoint torques toward their nodes' mean; the solution's
    objective is the measure alone, recomputed here from the torques by Simpson's rule."""
    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    plain = Study(problem, HermiteSimpson(20), IpoptSolver(), log=None).solve()
    smooth = Study(problem, HermiteSimpson(20, midpoint_smoothing=10.0), IpoptSolver(),
                   log=None).solve()
    assert plain.converged and smooth.converged
    assert "midpoint_smoothing" not in plain.summary
    assert smooth.summary["midpoint_smoothing"] > 0.0
    # the nominal the NLP divided the measure by, reported beside the smoothing's value
    nlp = HermiteSimpson(20).transcribe(problem, interpolated_guess(problem))
    assert smooth.summary["objective_nominal"] == pytest.approx(
        nlp.info["objective_nominal"], rel=1e-12) and nlp.info["objective_nominal"] > 0

    def simpson(sol):
        y = sol.tau[0] ** 2
        h = np.diff(sol.t[::2])
        return float(np.sum(h / 6 * (y[0:-1:2] + 4 * y[1::2] + y[2::2])))

    def deviation(sol):
        tau = sol.tau[0]
        return np.max(np.abs(tau[1::2] - (tau[0:-1:2] + tau[2::2]) / 2))

    assert smooth.objective == pytest.approx(simpson(smooth), rel=1e-8)
    assert plain.objective == pytest.approx(simpson(plain), rel=1e-8)
    # a smoother torque costs a little more effort, and deviates less from the node means
    assert smooth.objective >= plain.objective * (1 - 1e-9)
    assert deviation(smooth) < deviation(plain)
    with pytest.raises(ValueError, match="midpoint_smoothing"):
        HermiteSimpson(20, midpoint_smoothing=-1.0)


def test_weight_guess_fixes_the_objective_whatever_the_scales(pendulum, true_motion):
    """With ``weight_guess`` the objective's nominal and the smoothing's torque scales come
    from that guess: NLPs scaled from two different guesses give the same physical point the
    same f. Without it they follow the scales, and the two NLPs weigh the point differently."""
    import casadi as ca

    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    guess = interpolated_guess(problem)

    def heavier(times):
        g = dict(guess(times))
        g["tau"] = 3.0 * g["tau"] + 1.0
        return g

    def f_and_nominal(**kw):
        nlp = HermiteSimpson(20, midpoint_smoothing=1.0, **kw).transcribe(problem, guess)
        return (float(ca.Function("f", [nlp.x], [nlp.f])(nlp.x0)),
                float(nlp.info["objective_nominal"]))

    fixed = [f_and_nominal(weight_guess=guess, scale_guess=sg) for sg in (None, heavier)]
    assert fixed[1][0] == pytest.approx(fixed[0][0], rel=1e-12)
    assert fixed[1][1] == pytest.approx(fixed[0][1], rel=1e-12)
    free = [f_and_nominal(scale_guess=sg) for sg in (None, heavier)]
    assert free[1][1] != pytest.approx(free[0][1], rel=1e-3)
    assert free[1][0] != pytest.approx(free[0][0], rel=1e-3)


def test_unactuated_scale_floor_is_the_mass_matrix_entry_times_the_models_g(pendulum):
    """An unactuated row the guess leaves almost unloaded is scaled by M_ii |g|, |g| the
    problem's model's: with g doubled, the floor doubles."""
    from predyn.transcription.hermite_simpson import _Builder
    from tests.conftest import with_gravity

    floors = []
    for skeleton in (pendulum, with_gravity(pendulum, 2.0 * pendulum.gravity)):
        problem = Problem(skeleton, Horizon.fixed(1.0), TorqueSquare(), actuated=np.array([], int))
        hs = HermiteSimpson(6)
        mesh = hs.mesh(problem)
        t = mesh[0] + mesh[1]
        # nearly hanging (cos q ~ 1e-4): the inverse-dynamics torque is far below M_ii |g|
        guess = {"q": np.pi / 2 - 1e-4 + 0 * t[None], "v": 0 * t[None], "a": 0 * t[None],
                 "tau": np.zeros((0, t.size))}
        traj = _Builder(problem, 6, guess, mesh)
        floors.append(float(HermiteSimpson._eom_scale(problem, traj)[0]))
        assert floors[-1] == pytest.approx(0.0267 * skeleton.gravity_magnitude, rel=1e-9)
    assert floors[1] == pytest.approx(2.0 * floors[0], rel=1e-12)


def test_torque_scale_floor_and_control_quadrature(pendulum):
    """An unloaded torque is scaled by the floor x its limit; the quadrature is exact."""
    import casadi as ca

    from predyn.transcription.hermite_simpson import _Builder

    problem = Problem(pendulum, Horizon.fixed(1.0), TorqueSquare())
    limit = float(problem.tau_limits[0])
    hs = HermiteSimpson(6)
    mesh = hs.mesh(problem)
    t = mesh[0] + mesh[1]
    # a torque the guess leaves nearly unloaded (a hanging arm)
    guess = {"q": 0 * t[None], "v": 0 * t[None], "a": 0 * t[None], "tau": 1e-6 + 0 * t[None]}
    assert _Builder(problem, 6, guess, mesh).tau_scale[0] == pytest.approx(1e-3 * limit)
    traj = _Builder(problem, 6, guess, mesh, torque_scale_floor=0.1)
    assert traj.tau_scale[0] == pytest.approx(0.1 * limit)
    with pytest.raises(ValueError, match="torque_scale_floor"):
        HermiteSimpson(6, torque_scale_floor=2.0)
    # the quadrature of a control's interpolant and of its rate is exact for a quadratic
    u = ca.DM((2.0 + 3.0 * t - t**2)[None])
    vals, rates, w = (np.asarray(ca.evalf(x)) for x in traj.control_quadrature(u))
    assert float(w.sum()) == pytest.approx(1.0)
    assert float((vals**2 * w).sum()) == pytest.approx(
        4 + 6 + (9 - 4) / 3 - 6 / 4 + 1 / 5, rel=1e-12)  # int (2 + 3t - t^2)^2
    assert float((rates**2 * w).sum()) == pytest.approx(9 - 6 + 4 / 3, rel=1e-12)


def test_compile_derivatives_takes_a_policy():
    assert HermiteSimpson(4, compile_derivatives="auto").compile_derivatives == "auto"
    with pytest.raises(ValueError, match="compile_derivatives must be one of"):
        HermiteSimpson(4, compile_derivatives="yes")


@pytest.mark.parametrize("responses", [(), (0.76, 1.30)])
def test_compressed_form_solves_the_same_problem_with_fewer_unknowns(
        pendulum, true_motion, responses):
    problem = _pendulum_problem(pendulum, true_motion, 1.79, responses)
    nodes, nv = 30, pendulum.nv
    full = HermiteSimpson(nodes)
    comp = HermiteSimpson(nodes, compressed=True)
    guess = interpolated_guess(problem)
    n_full, n_comp = (t.transcribe(problem, guess) for t in (full, comp))
    # the midpoint q and v are no unknowns, their Hermite rows no constraints
    assert n_full.x.shape[0] - n_comp.x.shape[0] == 2 * nv * nodes
    assert n_full.g.shape[0] - n_comp.g.shape[0] == 2 * nv * nodes
    assert "midpoint_q" in n_full.constraint_groups
    assert "midpoint_q" not in n_comp.constraint_groups
    sols = [Study(problem, t, IpoptSolver(), log=None).solve() for t in (full, comp)]
    assert all(s.converged for s in sols)
    assert sols[1].objective == pytest.approx(sols[0].objective, rel=1e-6)
    assert np.allclose(sols[1].q, sols[0].q, atol=1e-6)
    # the unpacked midpoints are the Hermite condition's, and the motion is physical there
    q, v, a = sols[1].q, sols[1].v, sols[1].a
    h = 1.79 / nodes
    qm = (q[:, 0:-1:2] + q[:, 2::2]) / 2 + h / 8 * (v[:, 0:-1:2] - v[:, 2::2])
    vm = (v[:, 0:-1:2] + v[:, 2::2]) / 2 + h / 8 * (a[:, 0:-1:2] - a[:, 2::2])
    assert np.allclose(q[:, 1::2], qm, atol=1e-12) and np.allclose(v[:, 1::2], vm, atol=1e-12)
    assert sols[1].summary["dynamics_residual"] < 1e-8


def test_compressed_form_needs_a_fixed_horizon(pendulum, true_motion):
    problem = _pendulum_problem(pendulum, true_motion, 0.43)
    free = Problem(problem.skeleton, Horizon.free(0.3, 0.6, 0.43), problem.measure,
                   problem.constraints)
    with pytest.raises(ValueError, match="fixed horizon"):
        HermiteSimpson(10, compressed=True).transcribe(free, interpolated_guess(free))


@pytest.mark.parametrize("compressed", [False, True])
def test_eliminated_torques_solve_the_same_problem_with_fewer_unknowns(
        pendulum, true_motion, compressed):
    problem = _pendulum_problem(pendulum, true_motion, 1.79, (0.76, 1.30))
    nodes, n_tau = 30, len(problem.actuated)
    full = HermiteSimpson(nodes)
    elim = HermiteSimpson(nodes, eliminate_torques=True, compressed=compressed)
    guess = interpolated_guess(problem)
    n_full, n_elim = (t.transcribe(problem, guess) for t in (full, elim))
    points = 2 * nodes + 1
    fewer = n_tau * points + (2 * pendulum.nv * nodes if compressed else 0)
    assert n_full.x.shape[0] - n_elim.x.shape[0] == fewer
    assert n_full.g.shape[0] - n_elim.g.shape[0] == fewer
    sols = [Study(problem, t, IpoptSolver(), log=None).solve() for t in (full, elim)]
    assert all(s.converged for s in sols)
    assert sols[1].objective == pytest.approx(sols[0].objective, rel=1e-6)
    assert np.allclose(sols[1].tau, sols[0].tau, atol=1e-5 * np.max(np.abs(sols[0].tau)))
    # the reported torques are the inverse dynamics' (the pendulum: all of its rows)
    g = pendulum.gravity_magnitude
    s = sols[1]
    assert np.allclose(s.tau[0], 0.0267 * s.a[0] + 0.5 * g * 0.2 * np.cos(s.q[0]), atol=1e-9)
    assert s.summary["torque_limit_excess"] == 0.0
    assert "torque_limit_excess" not in sols[0].summary
