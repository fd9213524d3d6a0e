"""Schema of an identification (``task: identify``): the paper's inner optimization, eq. 7.

    min_p eps(q(p), tau(p))  s.t.  h(p) <= 0,
          (q(p), tau(p)) = argmin S_J(q, tau, t | p)  s.t. EOM, available information, bounds

A file names the base prediction (any predict config, with optional dotted overrides), the
parametrized measure S_J(p) and its constraints h(p) (sum p = 1, lower <= p <= upper), the
reference motion that eps compares with, eps's weighting, and the outer method.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from predyn.config.base import Count, Flag, PositiveFloat, Real, Strict
from predyn.config.loader import config_from_data, read_yaml
from predyn.errors import ConfigError

NonNegative = Annotated[Real, Field(ge=0)]


class ParametersConfig(Strict):
    """The measure's parameters p (one per term or per joint group; sum p = 1).

    ``terms``: S_J = sum_i p_i J_i / J_i,nominal over measures of a trajectory task
    (torque-square, min-max, min-time; min-time frees the final time when its p > 0, as in
    the pendulum study). ``joint-groups``: S_J = sum_g p_g sum_{i in g} (tau_i / s_i)^2 dt
    (``effort``) or without the limits s_i (``torque-square``); joints in no group keep
    weight 1.
    """

    kind: Literal["terms", "joint-groups"]
    terms: list[Literal["torque-square", "min-max", "min-time"]] = []
    groups: dict[str, list[str]] = {}
    measure: Literal["effort", "torque-square"] = "effort"
    #: starting p by name (default: uniform 1/n)
    initial: dict[str, NonNegative] | None = None
    lower: NonNegative | dict[str, NonNegative] = 0.0
    upper: NonNegative | dict[str, NonNegative] = 1.0
    #: the p that made the reference, when known (recovery studies): reported, never used
    truth: dict[str, NonNegative] | None = None

    @model_validator(mode="after")
    def _named(self) -> ParametersConfig:
        names = self.names()
        if len(names) < 2:
            raise ValueError(f"at least two {self.kind} to weigh")
        if len(set(names)) != len(names):
            raise ValueError("each term once")
        for what, table in (("initial", self.initial), ("truth", self.truth),
                            ("lower", self.lower), ("upper", self.upper)):
            if isinstance(table, dict):
                for k in table:
                    if k not in names:
                        raise ValueError(f"{what}: one of {names}, got {k!r}")
        return self

    def names(self) -> list[str]:
        return list(self.terms) if self.kind == "terms" else list(self.groups)


class ReferenceConfig(Strict):
    """The motion eps compares with.

    ``task``: the true motion of the trajectory config's ``reference:`` section (forward
    dynamics); ``result``: a predyn result folder (time axis); ``csv``: a table whose first
    column is ``time_s`` (s) or ``percent`` (0-100 % of the gait cycle), angles as ``q_<DOF>``
    or ``<DOF>``, torques as ``tau_<DOF>``; ``normative``: a set of mean curves of a
    normative-gait JSON file (percent of cycle, degrees; default: the normative data packaged
    with ``predyn compare``), ``dofs`` mapping model DOF to curve name (a leading ``-`` flips
    the sign).
    """

    kind: Literal["task", "result", "csv", "normative"]
    path: str | None = None
    curves: str | None = None
    #: DOF compared: a list (result, csv; default: every DOF both have) or, for normative,
    #: model DOF -> curve name
    dofs: list[str] | dict[str, str] | None = None
    angle_unit: Literal["rad", "deg"] = "rad"

    @model_validator(mode="after")
    def _complete(self) -> ReferenceConfig:
        if self.kind not in ("task", "normative") and not self.path:
            raise ValueError(f"a path for a {self.kind} reference")
        if self.kind == "normative" and (not self.curves or not isinstance(self.dofs, dict)):
            raise ValueError("curves: <set name> and dofs: {model DOF: curve name}")
        return self


class ErrorConfig(Strict):
    r"""eps = (w_q \int|dq|_1 + w_tau \int|dtau|_1) / (w_q \int|q|_1 + w_tau \int|tau|_1);
    w_q = w_tau = 1 is eq. 3."""

    angle_weight: NonNegative = 1.0
    torque_weight: NonNegative = 1.0


class MethodConfig(Strict):
    """The outer method: ``nelder-mead`` or ``cma`` (derivative-free) or ``gauss-newton``
    (Levenberg-Marquardt on the residual of eps, with the inner solution's sensitivity
    dq/dp, dtau/dp by finite differences of warm-started inner solves)."""

    kind: Literal["nelder-mead", "cma", "gauss-newton"] = "nelder-mead"
    max_evaluations: Annotated[Count, Field(ge=1, le=100000)] = 60
    #: stop when eps is below this
    target: NonNegative = 0.0
    #: stop when p moves less than this (nelder-mead simplex size, gauss-newton step)
    p_tolerance: PositiveFloat = 1e-3
    #: first simplex edge / CMA-ES sigma / nothing for gauss-newton (in p units)
    initial_step: PositiveFloat = 0.15
    #: gauss-newton: finite-difference step in p
    fd_step: PositiveFloat = 1e-3
    #: cma: population size (default: CMA-ES's 4 + 3 ln n)
    popsize: Annotated[Count, Field(ge=2)] | None = None
    seed: Annotated[Count, Field(ge=1)] = 1


class IdentifyConfig(Strict):
    task: Literal["identify"]
    name: str | None = None
    #: the base prediction (a predict config, relative to this file)
    predict: str
    #: dotted overrides of the base config (``{transcription.nodes: 20}``)
    set: dict[str, Any] = {}
    parameters: ParametersConfig
    reference: ReferenceConfig
    error: ErrorConfig = ErrorConfig()
    method: MethodConfig = MethodConfig()
    #: eps given to an inner solve that failed (10 = 1000 %), so the outer method avoids it
    failure_penalty: PositiveFloat = 10.0
    #: also solve each single term (the vertices of the simplex: the trial-and-error table)
    baselines: Flag = False


def load_identify_config(path: str | Path) -> IdentifyConfig:
    """Read and validate an identify file (a :class:`ConfigError` naming the key)."""
    path = Path(path)
    data = read_yaml(path)
    if data.get("task") != "identify":
        raise ConfigError(f"expected 'identify', got {data.get('task')!r}", file=str(path),
                          key="task")
    return config_from_data(data, path)
