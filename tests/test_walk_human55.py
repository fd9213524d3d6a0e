"""The 55-DOF walk: the NLP is well posed (fast); the full solve only with PREDYN_SLOW=1.

The full 55-DOF solve takes minutes on 2 cores (see docs/walking.md), so CI checks the
structure of its NLP instead: dimensions, a guess that respects the schedule, and an equality
Jacobian of full row rank (a rank-deficient one stops IPOPT with "error in step computation").
"""

from __future__ import annotations

import os
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml

from predyn.config import load_config
from predyn.studies import walk

ROOT = Path(__file__).resolve().parents[1]
HUMAN55 = ROOT / "models" / "human55.urdf"

pytestmark = pytest.mark.skipif(not HUMAN55.is_file(), reason="models/human55.urdf missing")


def _prediction(tmp: Path, nodes: int, **solver: object) -> walk.WalkPrediction:
    data = yaml.safe_load((ROOT / "configs" / "walk.yaml").read_text())
    data["model"] = str(HUMAN55)
    data["transcription"] = {"nodes": nodes}
    data["solver"] = {**data.get("solver", {}), "progress_every": 0, **solver}
    path = tmp / "walk55.yaml"
    path.write_text(yaml.safe_dump(data))
    return walk.build(load_config(path), tmp / "out", log=None)


def test_nlp_is_well_posed(tmp_path: Path) -> None:
    pred = _prediction(tmp_path, nodes=4)
    assert pred.skeleton.nv == 55
    assert len(pred.problem.actuated) == 49  # the 6 pelvis DOF are unactuated
    guess = walk.kinematic_guess(pred)
    nlp = pred.study.transcription.transcribe(pred.problem, guess)
    # the guess: unloaded points carry no force, loaded points carry the body weight
    g0 = guess(np.linspace(0, pred.step_time, 9))
    F = g0[pred.contact.name]
    loaded = pred.contact.loaded(9)
    assert np.all(F[np.repeat(~loaded, 3, axis=0)] == 0)
    np.testing.assert_allclose(F[2::3].sum(axis=0), pred.skeleton.total_mass * 9.81)
    # the equality constraints have a Jacobian of full row rank at a generic point
    eq = np.flatnonzero(nlp.lbg == nlp.ubg)
    free = np.flatnonzero(nlp.lbx < nlp.ubx)
    J = ca.Function("J", [nlp.x], [ca.jacobian(nlp.g, nlp.x)])
    x = nlp.x0 + 0.01 * np.random.default_rng(0).normal(size=nlp.x0.size)
    A = np.asarray(J(x).full())[eq][:, free]
    sv = np.linalg.svd(A, compute_uv=False)
    assert sv[-1] > 1e-9 * sv[0]


@pytest.mark.skipif(not os.environ.get("PREDYN_SLOW"), reason="minutes; set PREDYN_SLOW=1")
def test_solve_converges(tmp_path: Path) -> None:
    pred = _prediction(tmp_path, nodes=12, max_iterations=3000)
    step = pred.study.solve(walk.kinematic_guess(pred))
    assert step.converged, step.status
    assert step.summary["dynamics_residual"] < 1e-6
