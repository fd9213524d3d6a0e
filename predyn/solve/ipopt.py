"""IPOPT through CasADi: solve an :class:`~predyn.transcription.NLP`, show progress, keep the
last iterate."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TextIO

import casadi as ca
import numpy as np

from predyn.cstreams import captured_fd
from predyn.errors import ConfigError
from predyn.solve.progress import Progress
from predyn.solve.stop import INTERRUPTED, STOP
from predyn.transcription.base import NLP

#: IPOPT return statuses that count as a solution.
SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}

#: IPOPT statuses in words, for error messages.
REASONS = {
    "Infeasible_Problem_Detected": "the constraints are infeasible (IPOPT detected a locally "
                                   "infeasible point)",
    "Maximum_Iterations_Exceeded": "iteration limit reached",
    "Maximum_CpuTime_Exceeded": "time limit reached",
    "Maximum_WallTime_Exceeded": "time limit reached",
    "Restoration_Failed": "restoration phase failed (IPOPT could not reduce the infeasibility)",
    "Error_In_Step_Computation": "error in step computation (singular or ill-conditioned KKT)",
    "Search_Direction_Becomes_Too_Small": "search direction became too small",
    "Diverging_Iterates": "iterates diverged",
    "Invalid_Number_Detected": "NaN or Inf in a function or derivative",
    "User_Requested_Stop": "stopped by request",
    INTERRUPTED: "interrupted (SIGINT or SIGTERM); the last iterate is kept",
    "Not_Enough_Degrees_Of_Freedom": "more equality constraints than unknowns",
}


#: IPOPT's integer options are C ints.
MAX_INT = 2**31 - 1
HESSIANS = ("exact", "limited-memory")


def _is_number(x: object) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def invalid_ipopt_options(options: dict[str, object]) -> list[tuple[str, str]]:
    """(name, message) of every option IPOPT refuses, each tried on a one-variable NLP."""
    x = ca.MX.sym("x")
    bad = []
    for name, value in options.items():
        try:
            with captured_fd(1):  # IPOPT prints its own complaint about a bad value
                ca.nlpsol("option_check", "ipopt", {"x": x, "f": x**2},
                          {"ipopt": {"print_level": 0, "sb": "yes", name: value},
                           "print_time": False})
        except RuntimeError as exc:
            why = "unknown option" if "No such IPOPT option" in str(exc) else \
                "a value of the wrong type or out of its range"
            bad.append((name, f"IPOPT refused {name}: {value!r} ({why})"))
    return bad


def check_ipopt_options(options: dict[str, object], file: str) -> None:
    """Raise a :class:`ConfigError` at ``solver.ipopt.<name>`` for an option IPOPT refuses."""
    bad = invalid_ipopt_options(options)
    if bad:
        name, message = bad[0]
        raise ConfigError(message, file=file, key=f"solver.ipopt.{name}")


#: IPOPT options of a start from a solution and its multipliers: keep both where they are.
MULTIPLIER_WARM_START: dict[str, object] = {
    "warm_start_init_point": "yes", "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9, "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9, "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-6}


@dataclass
class SolverResult:
    """What came out of one solve: scaled x, status in IPOPT's words, counts and times."""

    x: np.ndarray
    #: the constraint values g(x) at the solution (scaled, as the NLP states them)
    g: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    constraint_violation: float
    worst_constraints: list[tuple[str, float]] = field(default_factory=list)
    #: IPOPT's multipliers at the solution (scaled NLP): of the bounds and of the constraints
    lam_x: np.ndarray | None = None
    lam_g: np.ndarray | None = None
    #: CasADi's ``nlpsol.stats()`` of the solve (calls and times of the NLP functions, the
    #: per-iteration record; see :mod:`predyn.solve.stats`)
    stats: dict = field(default_factory=dict)

    @property
    def reason(self) -> str:
        return REASONS.get(self.status, self.status)


@dataclass(eq=False)
class RecordedSolve:
    """The iterates of one IPOPT solve as IPOPT reported them (scaled x, the constraint
    values g at them), the starting point first: what :func:`recording_iterates` keeps."""

    nlp: NLP
    x: list[np.ndarray] = field(default_factory=list)
    g: list[np.ndarray] = field(default_factory=list)


_RECORDINGS: list[list[RecordedSolve]] = []


@contextmanager
def recording_iterates() -> Iterator[list[RecordedSolve]]:
    """Every iterate of every IPOPT solve made inside the block, one :class:`RecordedSolve`
    a solve, in order (a diagnostic: ``scripts/walk_steps.py`` names what each step moved).
    Copies of x and g are kept, so a long solve of a large NLP holds them all in memory."""
    solves: list[RecordedSolve] = []
    _RECORDINGS.append(solves)
    try:
        yield solves
    finally:  # (by identity: two recordings of the same solves compare equal)
        del _RECORDINGS[next(i for i, r in enumerate(_RECORDINGS) if r is solves)]


class _Progress(ca.Callback):
    """IPOPT iteration callback: feeds the progress display and the active recordings
    (:func:`recording_iterates`)."""

    def __init__(self, nlp: NLP, display: Progress | None):
        ca.Callback.__init__(self)
        self.nlp, self.display = nlp, display
        self.nx, self.ng = nlp.x.shape[0], nlp.g.shape[0]
        self.iteration = -1
        self.recorded = [RecordedSolve(nlp) for _ in _RECORDINGS]
        for solves, solve in zip(_RECORDINGS, self.recorded, strict=True):
            solves.append(solve)
        self.construct("predyn_progress", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n == "f":
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        self.iteration += 1
        # (fresh arrays each iteration: kept as they are by the display and the recordings)
        x = np.asarray(arg[0], float).reshape(-1).copy()
        g = np.asarray(arg[2], float).reshape(-1).copy() \
            if self.recorded or self.display is not None else None
        for solve in self.recorded:
            solve.x.append(x)
            solve.g.append(g)
        if self.display is not None:
            f = float(arg[1])
            self.display.update(self.iteration, lambda: self.nlp.measure_value(x, f),
                                lambda: self.nlp.constraint_violation(g))
        return [1 if STOP.requested else 0]  # nonzero: IPOPT stops after this iteration


@dataclass
class IpoptSolver:
    """IPOPT with exact derivatives from CasADi.

    Args:
        tolerance: IPOPT ``tol`` (scaled problem).
        max_iterations: IPOPT ``max_iter``.
        hessian: ``"exact"`` or ``"limited-memory"`` (L-BFGS).
        progress_every: print a progress line every so many iterations (0: never); on a
            terminal a progress bar instead (:mod:`predyn.solve.progress`).
        title: what the progress display calls this solve (stage and measure).
        expand: expand MX to SX before solving (faster for small problems); ``None``: when the
            NLP allows it.
        options: further IPOPT options (``{"mu_strategy": "adaptive"}``, ...).
    """

    tolerance: float = 1e-8
    max_iterations: int = 3000
    hessian: str = "exact"
    progress_every: int = 0
    expand: bool | None = None
    options: dict[str, object] = field(default_factory=dict)
    stream: TextIO | None = None
    title: str = "solve"

    def __post_init__(self) -> None:
        # Checked here, not by IPOPT at solve time, where a bad value surfaces after the
        # whole transcription as a CasADi error that does not name the argument.
        if not (_is_number(self.tolerance) and 0 < self.tolerance < np.inf):
            raise ValueError(f"IpoptSolver tolerance: expected a finite number > 0, got "
                             f"{self.tolerance!r}")
        for name, lo in (("max_iterations", 1), ("progress_every", 0)):
            value = getattr(self, name)
            if not (isinstance(value, (int, np.integer)) and not isinstance(value, bool)
                    and lo <= value <= MAX_INT):
                raise ValueError(f"IpoptSolver {name}: expected a whole number in "
                                 f"[{lo}, {MAX_INT}], got {value!r}")
        if self.hessian not in HESSIANS:
            raise ValueError(f"IpoptSolver hessian: expected one of {HESSIANS}, got "
                             f"{self.hessian!r}")
        if not isinstance(self.options, dict) or not all(isinstance(k, str)
                                                         for k in self.options):
            raise ValueError("IpoptSolver options: expected a mapping of IPOPT option names "
                             f"to values, got {self.options!r}")

    def nlpsol(self, nlp: NLP, ipopt: dict[str, object],
               callback: ca.Callback | None = None) -> ca.Function:
        """CasADi's IPOPT solver of ``nlp`` with the IPOPT options ``ipopt``: f and g
        expanded to SX as :attr:`expand` says, with the NLP's own structured Jacobian of the
        constraints and (with the exact Hessian) Hessian of the Lagrangian when it has them."""
        expand = nlp.expandable if self.expand is None else self.expand
        opts: dict[str, object] = {"ipopt": ipopt, "print_time": False, "expand": expand}
        if callback is not None:
            opts["iteration_callback"] = callback
        jac_g = nlp.info.get("jac_g")
        if jac_g is not None:
            opts["jac_g"] = jac_g
        hess_lag = nlp.info.get("hess_lag")
        if hess_lag is not None and self.hessian == "exact":
            opts["hess_lag"] = hess_lag  # a structured Hessian of the Lagrangian
        return ca.nlpsol("predyn", "ipopt", {"x": nlp.x, "f": nlp.f, "g": nlp.g}, opts)

    def solve(self, nlp: NLP, lam_x0: np.ndarray | None = None,
              lam_g0: np.ndarray | None = None) -> SolverResult:
        """Solve ``nlp`` from its x0; with ``lam_x0``, ``lam_g0`` (multipliers of an earlier
        solve of an NLP of the same shape and scaling) IPOPT starts from them too
        (``warm_start_init_point``), which a start from a solution needs to stay there."""
        stream = self.stream if self.stream is not None else sys.stdout
        display = Progress(stream, self.progress_every, self.title,
                           # the title too: a warm start's few iterations are no estimate
                           # for a cold solve of the same NLP
                           key=f"{self.title} · {nlp.x.shape[0]} variables, "
                               f"{nlp.g.shape[0]} constraints") \
            if self.progress_every else None
        progress = _Progress(nlp, display)
        ipopt = {"tol": self.tolerance, "max_iter": self.max_iterations, "print_level": 0,
                 "sb": "yes", "hessian_approximation": self.hessian,
                 "acceptable_tol": max(self.tolerance * 100, 1e-6), "acceptable_iter": 15}
        warm = lam_x0 is not None and lam_g0 is not None
        if warm:
            ipopt.update(MULTIPLIER_WARM_START)
        ipopt.update(self.options)
        solver = self.nlpsol(nlp, ipopt, progress)
        t0 = time.perf_counter()
        args = {"x0": nlp.x0, "lbx": nlp.lbx, "ubx": nlp.ubx, "lbg": nlp.lbg, "ubg": nlp.ubg}
        if warm:
            args.update(lam_x0=np.asarray(lam_x0, float), lam_g0=np.asarray(lam_g0, float))
        sol = solver(**args)
        elapsed = time.perf_counter() - t0
        stats = solver.stats()
        status = str(stats.get("return_status", "unknown"))
        if STOP.requested and not stats.get("success", False):
            status = INTERRUPTED
        x = np.asarray(sol["x"], float).reshape(-1)
        g = np.asarray(sol["g"], float).reshape(-1)
        success = bool(stats.get("success", False)) or status in SUCCESS
        iterations = int(stats.get("iter_count", progress.iteration))
        if display is not None:
            display.close(iterations, success)
        return SolverResult(
            x=x, g=g, objective=float(sol["f"]), status=status,
            success=success, iterations=iterations,
            solve_time_s=elapsed, constraint_violation=nlp.constraint_violation(g),
            worst_constraints=nlp.worst_constraints(g),
            lam_x=np.asarray(sol["lam_x"], float).reshape(-1),
            lam_g=np.asarray(sol["lam_g"], float).reshape(-1), stats=dict(stats))
