"""predyn.studies.point: a warm start carries its start's IPOPT multipliers into the NLP."""

from __future__ import annotations

import pytest

from predyn.config.loader import load_config
from predyn.studies.point import predict
from tests.conftest import CONFIGS


def test_a_warm_start_takes_the_start_s_multipliers_and_needs_fewer_iterations() -> None:
    """Pendulum case 2 at 1.05 T warm from its solution at T: with the start's multipliers
    (a sweep's neighbour's) IPOPT needs fewer iterations than from its motion alone, to the
    same optimum; a start without them is started as before."""
    cfg = load_config(CONFIGS / "pendulum" / "case2.yaml")
    base = predict(cfg).solution
    assert base.converged and base.multipliers is not None
    h = cfg.horizon
    nearby = cfg.model_copy(update={"horizon": h.model_copy(
        update={"final_time": 1.05 * h.final_time})})
    warm = predict(nearby, start=base).solution
    kept, base.multipliers = base.multipliers, None
    plain = predict(nearby, start=base).solution
    base.multipliers = kept
    assert warm.converged and plain.converged
    assert warm.summary["multipliers_warm_start"] is True
    assert plain.summary["multipliers_warm_start"] is False
    assert warm.iterations < plain.iterations
    assert warm.objective == pytest.approx(plain.objective, rel=1e-6)
