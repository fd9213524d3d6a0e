"""Each performance measure on small pendulum problems."""

import numpy as np
import pytest

from predyn.solve import IpoptSolver
from predyn.study import Study
from predyn.task import (
    BoundaryCondition,
    Constant,
    Horizon,
    MinimumTime,
    MinMax,
    Problem,
    TorqueSquare,
)
from predyn.transcription import HermiteSimpson


def _case1(pendulum, true_motion, measure, horizon=None):
    q, v = true_motion.state(np.array([0.43]))
    bcs = [BoundaryCondition("start", [0.0], [0.0]), BoundaryCondition("end", q[:, 0], v[:, 0])]
    return Problem(pendulum, horizon or Horizon.fixed(0.43), measure, bcs)


def _solve(problem, nodes=40):
    return Study(problem, HermiteSimpson(nodes), IpoptSolver(), log=None).solve()


def test_torque_square_integral_of_a_known_trajectory(pendulum):
    """J of eq. 17 on a prescribed guess equals the analytic integral."""
    import casadi as ca

    T = 0.8
    problem = Problem(pendulum, Horizon.fixed(T), TorqueSquare())
    hs = HermiteSimpson(40)

    def guess(t):
        q = np.sin(t)[None, :]
        return {"q": q, "v": np.cos(t)[None, :], "a": -np.sin(t)[None, :],
                "tau": (2.0 + np.cos(3 * t))[None, :]}

    nlp = hs.transcribe(problem, guess)
    f = float(ca.Function("f", [nlp.x], [nlp.f])(nlp.x0)) * nlp.info["objective_nominal"]
    exact = 4 * T + 4 * np.sin(3 * T) / 3 + T / 2 + np.sin(6 * T) / 12
    assert f == pytest.approx(exact, rel=1e-8)


def test_weighted_torque_square_weights_each_dof(pendulum):
    import casadi as ca

    problem = Problem(pendulum, Horizon.fixed(1.0), TorqueSquare(weights=[0.25]))
    nlp = HermiteSimpson(10).transcribe(problem, lambda t: {
        "q": 0 * t[None, :], "v": 0 * t[None, :], "a": 0 * t[None, :],
        "tau": np.full((1, t.size), 2.0)})
    f = float(ca.Function("f", [nlp.x], [nlp.f])(nlp.x0)) * nlp.info["objective_nominal"]
    assert f == pytest.approx(0.25 * 4.0 * 1.0, rel=1e-12)
    with pytest.raises(ValueError):
        TorqueSquare(weights=[-1.0])


def test_min_max_minimizes_the_peak_torque(pendulum, true_motion):
    ts = _solve(_case1(pendulum, true_motion, TorqueSquare()))
    mm = _solve(_case1(pendulum, true_motion, MinMax()))
    assert mm.converged and ts.converged
    peak = np.max(np.abs(mm.tau))
    assert mm.objective == pytest.approx(peak, rel=1e-6)  # the epigraph bound is tight
    assert peak < np.max(np.abs(ts.tau)) - 1e-3           # and lower than torque-square's
    # Min-max torque is flat at +-peak over most of the motion.
    assert np.mean(np.abs(np.abs(mm.tau) - peak) < 1e-3 * peak) > 0.8


def test_minimum_time_shortens_the_horizon_to_bang_bang(pendulum, true_motion):
    sol = _solve(_case1(pendulum, true_motion, MinimumTime(), Horizon.free(0.01, 0.43, 0.43)))
    assert sol.converged
    assert sol.final_time < 0.5 * 0.43
    assert sol.objective == pytest.approx(sol.final_time)
    assert np.mean(np.abs(sol.tau) > 9.9) > 0.8  # at the +-10 N m bounds almost throughout


def test_minimum_time_needs_a_free_final_time(pendulum, true_motion):
    with pytest.raises(ValueError, match="free final time"):
        _case1(pendulum, true_motion, MinimumTime())


def test_constant_measure_gives_a_feasible_point(pendulum, true_motion):
    sol = _solve(_case1(pendulum, true_motion, Constant()))
    assert sol.converged and sol.objective == 0.0
    assert sol.summary["constraint_violation"] < 1e-8
    q, v = true_motion.state(np.array([0.43]))
    assert sol.q[0, -1] == pytest.approx(q[0, 0], abs=1e-8)
    assert sol.v[0, -1] == pytest.approx(v[0, 0], abs=1e-8)


def test_weighted_sum_of_measures(pendulum, true_motion):
    measure = 1.0 * TorqueSquare() + 0.1 * MinimumTime()
    assert measure.needs_free_time
    sol = _solve(_case1(pendulum, true_motion, measure, Horizon.free(0.05, 0.43, 0.43)))
    ts_only = _solve(_case1(pendulum, true_motion, TorqueSquare()))
    assert sol.converged
    assert sol.final_time < 0.43 - 1e-3      # time is worth something now
    assert np.max(np.abs(sol.tau)) > np.max(np.abs(ts_only.tau))


def _measure_value(pendulum, measure, tau_of_t, T: float, nodes: int,
                   motion=None) -> float:
    """J of a measure on a prescribed pendulum trajectory: torque tau_of_t(t) (None: 0) and
    motion(t) -> (q, v, a) (None: at rest)."""
    import casadi as ca

    problem = Problem(pendulum, Horizon.fixed(T), measure)

    def guess(t):
        q, v, a = motion(t) if motion is not None else (0 * t, 0 * t, 0 * t)
        tau = tau_of_t(t) if tau_of_t is not None else np.zeros(t.size)
        return {"q": q[None, :], "v": v[None, :], "a": a[None, :], "tau": tau[None, :]}

    nlp = HermiteSimpson(nodes).transcribe(problem, guess)
    return float(ca.Function("f", [nlp.x], [nlp.f])(nlp.x0)) * nlp.info["objective_nominal"]


def test_excitation_square_of_a_first_order_step_response(pendulum):
    """The torque lags its excitation by t_a: tau = tau_max (1 - exp(-t/t_a)) needs e = 1."""
    from predyn.task import ExcitationSquare

    t_a, T = 0.035, 0.3
    tau_max = float(Problem(pendulum, Horizon.fixed(T), TorqueSquare()).tau_limits[0])
    response = lambda t: tau_max * (1 - np.exp(-t / t_a))  # noqa: E731
    J = _measure_value(pendulum, ExcitationSquare(time_constant=t_a), response, T, 200)
    assert J == pytest.approx(T, rel=1e-4)  # integral of e^2 = 1 over [0, T]
    # the same torque as effort alone costs less: it has not reached tau_max at the start
    effort = _measure_value(pendulum, TorqueSquare(normalize=True), response, T, 200)
    assert effort < 0.9 * J
    assert _measure_value(pendulum, ExcitationSquare(time_constant=0.0), response, T,
                          200) == pytest.approx(effort, rel=1e-9)
    with pytest.raises(ValueError, match="time constant"):
        ExcitationSquare(time_constant=-0.01)


def test_excitation_square_makes_node_to_midpoint_zigzag_expensive(pendulum):
    """A torque alternating between collocation points costs several times its effort."""
    from predyn.task import ExcitationSquare

    T, nodes = 0.5, 20

    def zigzag(t: np.ndarray) -> np.ndarray:
        return 10.0 + 5.0 * (-1.0) ** np.arange(t.size)

    smooth = lambda t: np.full(t.size, 10.0)  # noqa: E731
    e_zig = _measure_value(pendulum, ExcitationSquare(), zigzag, T, nodes)
    e_smooth = _measure_value(pendulum, ExcitationSquare(), smooth, T, nodes)
    t_zig = _measure_value(pendulum, TorqueSquare(normalize=True), zigzag, T, nodes)
    assert e_smooth == pytest.approx(
        _measure_value(pendulum, TorqueSquare(normalize=True), smooth, T, nodes), rel=1e-9)
    assert e_zig > 4 * t_zig  # h = 25 ms, t_a = 35 ms
    assert _measure_value(pendulum, ExcitationSquare(time_constant=0.07), zigzag, T,
                          nodes) > 3 * e_zig


def test_acceleration_square_integral_of_a_known_motion(pendulum):
    """q = A sin(w t): a = -A w^2 sin(w t), so J = (A w^2 / a_ref)^2 (T/2 - sin(2wT)/(4w))."""
    from predyn.task.measures.acceleration_square import (
        REFERENCE_ACCELERATION,
        AccelerationSquare,
    )

    A, w, T = 0.5, 6.0, 0.6
    motion = lambda t: (A * np.sin(w * t), A * w * np.cos(w * t),  # noqa: E731
                        -A * w**2 * np.sin(w * t))
    J = _measure_value(pendulum, AccelerationSquare(), None, T, 60, motion)
    exact = (A * w**2 / REFERENCE_ACCELERATION) ** 2 * (T / 2 - np.sin(2 * w * T) / (4 * w))
    assert J == pytest.approx(exact, rel=1e-5)
    assert _measure_value(pendulum, AccelerationSquare(weights=[0.0]), None, T, 60,
                          motion) == 0.0
    with pytest.raises(ValueError, match=">= 0"):
        AccelerationSquare(weights=[-1.0])


def test_passive_moment_square_counts_the_stretched_joint_not_its_damping():
    """At a range end the elastic passive moment costs (tau_el / tau_max)^2 per second; the
    damping (a moment of speed alone) costs nothing."""
    import casadi as ca

    from predyn.skeleton.passive import PassiveJoint, PassiveMomentModel
    from predyn.task.measures.passive_moment_square import PassiveMomentSquare

    # the ankle's published limit torque (dorsiflexion +) and PredSim's damping
    ankle = PassiveJoint("ankle", -2.03, 38.11, 0.18, -12.12, -0.74, 0.52, damping=0.1)
    model = PassiveMomentModel(["free", "ankle"], [ankle])
    measure = PassiveMomentSquare(model, [np.inf, 250.0])

    class Traj:  # the two things the measure reads, on 3 points of a 1 s horizon
        n_points, v = 3, ca.DM.zeros(2, 3)
        q = ca.DM([[0.0, 0.0, 0.0], [0.6, 0.6, 0.6]])

        @staticmethod
        def integrate(row):
            return ca.sum2(row) / 3.0

    tau = float(ankle.moment(0.6, 0.0))
    assert tau < -2.03  # past theta2 = 0.52 rad the limit torque plantarflexes (restores)
    assert float(measure.expression(Traj)) == pytest.approx((tau / 250.0) ** 2, rel=1e-12)
    Traj.v = ca.DM([[5.0] * 3, [10.0] * 3])  # speed changes the damping moment only
    assert float(measure.expression(Traj)) == pytest.approx((tau / 250.0) ** 2, rel=1e-12)
    Traj.q = ca.DM.zeros(2, 3)  # mid-range: the exponentials are near zero
    assert float(measure.expression(Traj)) < 1e-4 * (tau / 250.0) ** 2
    with pytest.raises(ValueError, match="torque limits"):
        PassiveMomentSquare(model, [250.0])


def test_power_square_integral_of_a_known_motion(pendulum):
    """q = A sin(w t) under a constant torque c: the power is c A w cos(w t), so
    J = (c A w / P_ref)^2 (T/2 + sin(2wT)/(4w)); at rest or without torque it is 0."""
    from predyn.task.measures.power_square import REFERENCE_POWER, PowerSquare

    A, w, T, c = 0.5, 6.0, 0.6, 5.0  # (within the pendulum's torque limit)
    motion = lambda t: (A * np.sin(w * t), A * w * np.cos(w * t),  # noqa: E731
                        -A * w**2 * np.sin(w * t))
    torque = lambda t: np.full(t.size, c)  # noqa: E731
    J = _measure_value(pendulum, PowerSquare(), torque, T, 60, motion)
    exact = (c * A * w / REFERENCE_POWER) ** 2 * (T / 2 + np.sin(2 * w * T) / (4 * w))
    assert J == pytest.approx(exact, rel=1e-5)
    assert _measure_value(pendulum, PowerSquare(), None, T, 60, motion) == 0.0
    assert _measure_value(pendulum, PowerSquare(), torque, T, 60) == 0.0
    with pytest.raises(ValueError, match="> 0"):
        PowerSquare(reference=0.0)
