"""predyn.studies.point: a warm start carries its start's IPOPT multipliers into the NLP."""

from __future__ import annotations

import pytest

from predyn.config.loader import load_config
from predyn.studies.point import predict
from predyn.study import WARM_START_OPTIONS
from tests.conftest import CONFIGS


def test_a_warm_start_takes_the_start_s_multipliers_to_the_same_optimum() -> None:
    """Pendulum case 2 at 1.05 T warm from its solution at T: with the start's multipliers
    (a sweep's neighbour's) IPOPT starts from them and needs no more iterations than from
    its motion alone, to the same optimum; a start without them is started as before."""
    cfg = load_config(CONFIGS / "pendulum" / "case2.yaml")
    base = predict(cfg).solution
    assert base.converged and base.multipliers is not None
    nearby = _longer(cfg, 1.05)
    warm = predict(nearby, start=base).solution
    kept, base.multipliers = base.multipliers, None
    plain = predict(nearby, start=base).solution
    base.multipliers = kept
    assert warm.converged and plain.converged
    assert warm.summary["multipliers_warm_start"] is True
    assert plain.summary["multipliers_warm_start"] is False
    assert warm.iterations <= plain.iterations
    assert warm.objective == pytest.approx(plain.objective, rel=1e-6)


def test_a_warm_start_without_multipliers_starts_its_bound_multipliers_at_its_barrier() -> None:
    """Without the start's multipliers a warm start sets z = mu / (distance to the bound)
    (``bound_mult_init_method: mu-based`` in ``WARM_START_OPTIONS``), on the central path of
    its mu = 1e-6, where z = 1 (IPOPT's default, meant for mu = 0.1) took 8 iterations
    instead of 5 to the same optimum on pendulum case 2 at 1.05 T."""
    assert WARM_START_OPTIONS["bound_mult_init_method"] == "mu-based"
    cfg = load_config(CONFIGS / "pendulum" / "case2.yaml")
    base = predict(cfg).solution
    base.multipliers = None
    nearby = _longer(cfg, 1.05)
    central = predict(nearby, start=base).solution
    unit = predict(nearby.model_copy(update={"solver": nearby.solver.model_copy(
        update={"ipopt": {"bound_mult_init_method": "constant"}})}), start=base).solution
    assert central.converged and unit.converged
    assert central.iterations < unit.iterations
    assert central.objective == pytest.approx(unit.objective, rel=1e-6)


def _longer(cfg, factor: float):  # noqa: ANN001, ANN202 - a pendulum config
    h = cfg.horizon
    return cfg.model_copy(update={"horizon": h.model_copy(
        update={"final_time": factor * h.final_time})})
