"""The contract of every registered term (Crocoddyl's unit tests of each cost and
constraint model, here over ``MEASURES``, ``CONSTRAINTS`` and ``FORCE_ELEMENTS``).

Each registered kind is built with ``from_config`` from its ``Config`` on the pendulum,
transcribed with Hermite-Simpson at a few nodes from a non-trivial guess (the default guess
plus a 0.5 rad bump), and checked:

- its expression (a measure: the objective; a constraint: its rows of g; a force element:
  the equations of motion it enters) is finite at the start and at a perturbed point;
- its scaled nominal (a measure: ``nominal(traj)``; a force element: its unknowns' scales)
  is finite and > 0;
- its gradient (Jacobian) with respect to the NLP's unknowns matches central differences
  to a relative 1e-5;
- the optimum of a small problem with it is the same, within the solver's tolerance, when
  its scaling is switched off (a measure: its nominal set to 1; a constraint or a force
  element: the transcription's scaling off): scaling changes how IPOPT sees the problem,
  never the problem.

A new registration is tested by the parametrization alone; a ``Config`` with required keys
needs one line in :data:`EXAMPLES` (a test says so).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from pydantic import ValidationError

from predyn.config.base import kind_of
from predyn.solve import IpoptSolver
from predyn.task import (
    CONSTRAINTS,
    FORCE_ELEMENTS,
    MEASURES,
    BoundaryCondition,
    BuildContext,
    Horizon,
    Problem,
    TorqueSquare,
)
from predyn.task.constraints import ConstraintConfig
from predyn.task.forces import ForceElementConfig
from predyn.task.guess import interpolated_guess, perturbed_guess
from predyn.task.measures import MeasureConfig
from predyn.transcription import HermiteSimpson

T = 1.0  # s
NODES = 6
#: The optimum compared with and without scaling: IPOPT's tolerance, and the agreement asked
TOLERANCE = 1e-10
AGREEMENT = 1e-6
#: Central differences on the scaled unknowns (all O(1)): truncation ~STEP^2, round-off
#: ~1e-16 / STEP, both far below the relative 1e-5 asked.
STEP = 1e-5
GRADIENT_RTOL = 1e-5

#: Config sections of the kinds whose ``Config`` has required keys.
EXAMPLES: dict[str, dict] = {
    "boundary-condition": {"at": "end", "q": [0.6], "v": "reference"},
    "state-response": {"time": 0.4, "q": {"pivot": 0.3}},
}

REGISTRIES = {"measure": (MEASURES, MeasureConfig), "constraint": (CONSTRAINTS, ConstraintConfig),
              "force element": (FORCE_ELEMENTS, ForceElementConfig)}
TERMS = [pytest.param(what, kind, id=f"{what}:{kind}")
         for what, (registry, _) in REGISTRIES.items() for kind in registry]


def _context(skeleton) -> BuildContext:
    def known(t: float) -> tuple[np.ndarray, np.ndarray]:  # a made-up "reference" motion
        return np.array([0.6 * np.sin(t)]), np.array([0.6 * np.cos(t)])

    return BuildContext(dof_names=skeleton.dof_names, file="contract.yaml", key="term",
                        final_time=T, actuated=np.arange(skeleton.nv), skeleton=skeleton,
                        known_state=known)


def _config(what: str, kind: str):
    registry, _ = REGISTRIES[what]
    return registry[kind].Config.model_validate({"kind": kind, **EXAMPLES.get(kind, {})})


def _problem(skeleton, what: str, kind: str) -> Problem:
    """The pendulum from rest at 0 to 0.6 rad at rest, torque-square, with the term."""
    term = REGISTRIES[what][0][kind].from_config(_config(what, kind), _context(skeleton))
    start = BoundaryCondition("start", q=[0.0], v=[0.0])
    end = BoundaryCondition("end", q=[0.6], v=[0.0])
    if what == "measure":
        horizon = Horizon.free(0.3, 2.0, T) if term.needs_free_time else Horizon.fixed(T)
        return Problem(skeleton, horizon, term, [start, end])
    if what == "constraint":
        return Problem(skeleton, Horizon.fixed(T), TorqueSquare(), [start, term])
    return Problem(skeleton, Horizon.fixed(T), TorqueSquare(), [start, end], forces=[term])


def _guess(problem: Problem):
    return perturbed_guess(problem, interpolated_guess(problem), 1)


def _nlp(problem: Problem, scaling: bool = True):
    return HermiteSimpson(NODES, scaling=scaling).transcribe(problem, _guess(problem))


def _expression(what: str, problem: Problem, nlp) -> ca.MX:
    """What the term adds to the NLP: the objective, its constraint rows, or the EOM rows."""
    if what == "measure":
        return nlp.f
    if what == "force element":
        return nlp.g[_rows(nlp, ["dynamics"])]
    without = _nlp(Problem(problem.skeleton, problem.horizon, problem.measure,
                           problem.constraints[:-1]))
    return nlp.g[_rows(nlp, [g for g in nlp.constraint_groups
                             if g not in without.constraint_groups])]


def _rows(nlp, groups: list[str]) -> list[int]:
    rows = [i for g in groups for i in range(nlp.constraint_groups[g].start,
                                             nlp.constraint_groups[g].stop)]
    assert rows, f"no constraint rows in groups {groups}"
    return rows


def _perturbed(nlp) -> np.ndarray:
    rng = np.random.default_rng(14)
    x = nlp.x0 + 0.05 * rng.standard_normal(nlp.x0.size)
    return np.clip(x, nlp.lbx, nlp.ubx)


@pytest.fixture(scope="module")
def skeleton(pendulum):
    return pendulum


# -- the registries -------------------------------------------------------------------------
@pytest.mark.parametrize("what,kind", TERMS)
def test_registered_under_its_config_kind(what, kind):
    registry, base = REGISTRIES[what]
    cls = registry[kind]
    assert issubclass(cls.Config, base) and kind_of(cls.Config) == kind
    assert "from_config" in vars(cls) or what == "measure", \
        f"{cls.__name__} must define from_config"


@pytest.mark.parametrize("what,kind", TERMS)
def test_a_config_needs_at_most_its_example(what, kind):
    registry, _ = REGISTRIES[what]
    try:
        registry[kind].Config.model_validate({"kind": kind})
    except ValidationError:
        assert kind in EXAMPLES, f"{kind}: required keys; give an example in EXAMPLES"


def test_every_measure_is_a_trajectory_measure():
    """The schema's union is built from MEASURES: each kind, as a name and in a list."""
    from predyn.tasks.trajectory.schema import TrajectoryConfig

    base = {"task": "trajectory", "model": "m.urdf", "horizon": {"final_time": 1.0}}
    for kind in MEASURES:
        cfg = TrajectoryConfig.model_validate({**base, "measure": kind})
        assert [m.kind for m in cfg.measures()] == [kind]
        cfg = TrajectoryConfig.model_validate({**base, "measure": [{"kind": kind,
                                                                    "weight": 0.5}]})
        assert cfg.measures()[0].weight == 0.5
    for kind in FORCE_ELEMENTS:
        cfg = TrajectoryConfig.model_validate({**base, "forces": [{"kind": kind}]})
        assert cfg.forces[0].kind == kind


# -- the contract ---------------------------------------------------------------------------
@pytest.mark.parametrize("what,kind", TERMS)
def test_expression_is_finite(skeleton, what, kind):
    problem = _problem(skeleton, what, kind)
    nlp = _nlp(problem)
    f = ca.Function("term", [nlp.x], [_expression(what, problem, nlp)])
    for x in (nlp.x0, _perturbed(nlp)):
        value = np.asarray(f(x))
        assert value.size and np.all(np.isfinite(value)), (kind, value)


@pytest.mark.parametrize("what,kind", TERMS)
def test_scaled_nominal_is_positive(skeleton, what, kind):
    problem = _problem(skeleton, what, kind)
    if what == "constraint":
        pytest.skip("a constraint has no nominal (its rows are scaled by the state scales)")
    if what == "measure":
        nominal = _nlp(problem).info["objective_nominal"]
        assert np.isfinite(nominal) and nominal > 0, nominal
        return
    element = problem.forces[0]
    if element.n_controls == 0:
        pytest.skip(f"{element.name} has no unknowns of its own to scale")
    scale = np.asarray(element.control_scale(), dtype=float)
    assert scale.shape == (element.n_controls,)
    assert np.all(np.isfinite(scale)) and np.all(scale > 0), scale


@pytest.mark.parametrize("what,kind", TERMS)
def test_gradient_matches_central_differences(skeleton, what, kind):
    problem = _problem(skeleton, what, kind)
    nlp = _nlp(problem)
    expr = _expression(what, problem, nlp)
    f = ca.Function("term", [nlp.x], [expr])
    jac = ca.Function("term_jacobian", [nlp.x], [ca.jacobian(expr, nlp.x)])
    err = gradient_error(f, jac, _perturbed(nlp))
    assert err < GRADIENT_RTOL, f"{kind}: relative gradient error {err:.2e}"


def gradient_error(f: ca.Function, jac: ca.Function, x: np.ndarray) -> float:
    """||J(x) - J_fd(x)|| / ||J(x)|| with J_fd by central differences of f (a zero J, the
    constant measure's, must then have a zero J_fd)."""
    J = np.asarray(jac(x))
    fd = np.empty_like(J)
    for i in range(x.size):
        e = np.zeros(x.size)
        e[i] = STEP
        fd[:, i] = (np.asarray(f(x + e)) - np.asarray(f(x - e))).reshape(-1) / (2 * STEP)
    return float(np.linalg.norm(J - fd) / max(np.linalg.norm(J), 1e-12))


def _optimum(nlp) -> tuple[float, np.ndarray]:
    result = IpoptSolver(tolerance=TOLERANCE, max_iterations=500, progress_every=0).solve(nlp)
    assert result.success, result.reason
    return nlp.measure_value(result.x, result.objective), nlp.unpack(result.x)["q"]


@pytest.mark.parametrize("what,kind", TERMS)
def test_optimum_does_not_depend_on_scaling(skeleton, what, kind, monkeypatch):
    problem = _problem(skeleton, what, kind)
    if what == "measure" and kind == "constant":
        pytest.skip("J is constant: every feasible point is optimal, there is no one optimum")
    scaled, q_scaled = _optimum(_nlp(problem))
    if what == "measure":
        monkeypatch.setattr(problem.measure, "nominal", lambda traj: 1.0)
        plain, q_plain = _optimum(_nlp(problem))
    else:
        plain, q_plain = _optimum(_nlp(problem, scaling=False))
    assert plain == pytest.approx(scaled, rel=AGREEMENT, abs=1e-12)
    if kind != "min-max":  # the peak is unique, the motion under it need not be
        np.testing.assert_allclose(q_plain, q_scaled, atol=1e-5)


def test_the_contract_can_fail(skeleton):
    """The gradient check sees a wrong derivative: one 1 % off (what a hand-written
    Jacobian of a new term could be) fails it, the true one passes."""
    problem = _problem(skeleton, "measure", "torque-square")
    nlp = _nlp(problem)
    f = ca.Function("f", [nlp.x], [nlp.f])
    wrong = ca.Function("wrong", [nlp.x], [ca.jacobian(1.01 * nlp.f, nlp.x)])
    right = ca.Function("right", [nlp.x], [ca.jacobian(nlp.f, nlp.x)])
    x = _perturbed(nlp)
    assert gradient_error(f, right, x) < GRADIENT_RTOL < gradient_error(f, wrong, x)
