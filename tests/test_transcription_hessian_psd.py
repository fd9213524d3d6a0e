"""HermiteSimpson(hessian_psd=...): per-point Hessian blocks projected on the PSD matrices.

The projection only adds the negative part of each block back, so the handed Hessian minus
the exact one is positive semidefinite, and without the option the Hessian is the exact one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from predyn.config import load_config
from predyn.studies import walk
from predyn.transcription import HermiteSimpson

ROOT = Path(__file__).resolve().parents[1]


def _full(nlp, x, lam):  # noqa: ANN001, ANN202
    T = nlp.info["hess_lag"](x, np.zeros(0), 0.7, lam).full()
    return T + T.T - np.diag(np.diag(T))


@pytest.fixture(scope="module")
def pred(tmp_path_factory: pytest.TempPathFactory):
    tmp = tmp_path_factory.mktemp("psd")
    data = yaml.safe_load((ROOT / "configs" / "walk_sagittal.yaml").read_text())
    data["model"] = str(ROOT / "models" / "sagittal.urdf")
    data["transcription"] = {"nodes": 4}
    path = tmp / "walk.yaml"
    path.write_text(yaml.safe_dump(data))
    return walk.build(load_config(path), tmp / "out", log=None)


@pytest.mark.parametrize("psd", [("rnea",), ("kinematics",), ("rnea", "kinematics")])
def test_the_projection_adds_a_psd_matrix(pred, psd) -> None:
    guess = walk.kinematic_guess(pred)
    exact = HermiteSimpson(4, block_hessian=True).transcribe(pred.problem, guess)
    made = HermiteSimpson(4, block_hessian=True, hessian_psd=psd).transcribe(pred.problem,
                                                                           guess)
    rng = np.random.default_rng(1)
    x = exact.x0 + 0.01 * rng.normal(size=exact.x0.size)
    lam = rng.normal(size=exact.g.shape[0])
    A, B = _full(exact, x, lam), _full(made, x, lam)
    ev = np.linalg.eigvalsh(B - A)
    assert ev[-1] > 1e-6 * np.abs(A).max()  # it changed something
    assert ev[0] >= -1e-9 * np.abs(A).max()  # and only added curvature


def test_no_projection_is_the_exact_hessian(pred) -> None:
    guess = walk.kinematic_guess(pred)
    a = HermiteSimpson(4, block_hessian=True).transcribe(pred.problem, guess)
    b = HermiteSimpson(4, block_hessian=True, hessian_psd=()).transcribe(pred.problem, guess)
    lam = np.linspace(-1, 1, a.g.shape[0])
    assert np.array_equal(_full(a, a.x0, lam), _full(b, b.x0, lam))
    with pytest.raises(ValueError, match="hessian_psd"):
        HermiteSimpson(4, hessian_psd=("objective",))
