"""IPOPT statistics: how many factorizations of the KKT system a solve took, and where its
time went.

Neither CasADi's ``nlpsol.stats()`` nor IPOPT's timing statistics count factorizations:
``stats()`` has, per NLP function (``nlp_f``, ``nlp_g``, ``nlp_grad_f``, ``nlp_jac_g``,
``nlp_hess_l``), the number of calls ``n_call_*`` and the times ``t_proc_*`` (CPU) and
``t_wall_*``, and per iteration the Hessian perturbation δ_w (``iterations
["regularization_size"]``); IPOPT's ``print_timing_statistics`` gives the total time of
``LinearSystemFactorization`` and the other tasks, not how often they ran. The count comes
from IPOPT's own log written to a file at ``file_print_level`` 7 (:func:`log_options`):
IPOPT's MUMPS interface writes "Calling MUMPS-2 for numerical factorization" before every
numerical factorization (the restoration phase's and the least-squares multiplier
estimate's included), and the primal-dual solver "Number of trial factorizations performed:
n" after each search direction (n − 1 of them were retries with a larger δ_w or δ_c: the
inertia correction). :func:`parse_ipopt_log` counts both and reads the timing table.
"""

from __future__ import annotations

import re
from pathlib import Path

#: CasADi's NLP functions whose calls and times ``stats()`` reports.
FUNCTIONS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")

_NUMERIC = "Calling MUMPS-2 for numerical factorization"
_SYMBOLIC = "Calling MUMPS-1 for symbolic factorization"
_TRIALS = re.compile(r"Number of trial factorizations performed:\s*(\d+)")
_FACTOR_SIZE = re.compile(r"Number of doubles for MUMPS to hold factorization \(INFO\(9\)\)"
                          r"\s*=\s*(\d+)")
_LINE_SEARCH = re.compile(r"--> Starting line search in iteration (\d+) <--")
_FIRST_TRIAL = re.compile(r"Starting checks for alpha \(primal\) = (\S+)")
_TIMING = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9 ]*?)\.*:\s*([0-9.eE+-]+)\s*"
                     r"\(sys:\s*([0-9.eE+-]+)\s*wall:\s*([0-9.eE+-]+)\)")


def log_options(path: str | Path) -> dict[str, object]:
    """IPOPT options that write its detailed log (counted by :func:`parse_ipopt_log`) and its
    timing statistics into ``path``; the console output is left as it was."""
    return {"output_file": str(path), "file_print_level": 7,
            "print_timing_statistics": "yes"}


def parse_ipopt_log(text: str) -> dict[str, object]:
    """Counts and times from an IPOPT log written with :func:`log_options`.

    Returns ``numeric_factorizations`` and ``symbolic_factorizations`` (MUMPS calls),
    ``search_directions`` (solves of the primal-dual system), ``trial_factorizations`` (their
    factorizations, retries included: the sum of IPOPT's per-direction counts) and
    ``timing``: ``{task: {"cpu": s, "wall": s}}`` from the timing statistics (empty if the
    log has none) and ``factor_doubles``, the largest factor MUMPS reported (its INFO(9),
    entries; None if the log has none).
    """
    sizes = [int(m) for m in _FACTOR_SIZE.findall(text)]
    trials = [int(m) for m in _TRIALS.findall(text)]
    timing: dict[str, dict[str, float]] = {}
    if "Timing Statistics:" in text:
        for line in text.split("Timing Statistics:", 1)[1].splitlines():
            m = _TIMING.match(line)
            if m:
                timing[m.group(1)] = {"cpu": float(m.group(2)), "wall": float(m.group(4))}
    return {"numeric_factorizations": text.count(_NUMERIC),
            "symbolic_factorizations": text.count(_SYMBOLIC),
            "search_directions": len(trials), "trial_factorizations": sum(trials),
            "timing": timing, "factor_doubles": max(sizes) if sizes else None}


def line_search_starts(text: str) -> dict[int, float]:
    """``{k: alpha}``: the first trial step of the line search in iteration k of an IPOPT log
    written with :func:`log_options`, the largest step the fraction-to-the-boundary rule
    allows (1 when no bound, slack or multiplier cuts the step). The step that made
    iterate k + 1 is that trial or a shorter one (the log's ``ls`` column counts them)."""
    out: dict[int, float] = {}
    parts = _LINE_SEARCH.split(text)
    for k, body in zip(parts[1::2], parts[2::2], strict=True):
        m = _FIRST_TRIAL.search(body)
        if m is not None and int(k) not in out:
            out[int(k)] = float(m.group(1))
    return out


def function_stats(stats: dict) -> dict[str, dict[str, float]]:
    """``{function: {"calls", "cpu_s", "wall_s"}}`` of :data:`FUNCTIONS` from CasADi's
    ``nlpsol.stats()``."""
    out = {}
    for name in FUNCTIONS:
        out[name] = {"calls": int(stats.get(f"n_call_{name}", 0)),
                     "cpu_s": float(stats.get(f"t_proc_{name}", 0.0)),
                     "wall_s": float(stats.get(f"t_wall_{name}", 0.0))}
    return out


def perturbed_iterations(stats: dict) -> int:
    """Iterations whose Hessian IPOPT perturbed (δ_w > 0), from CasADi's ``stats()``."""
    sizes = (stats.get("iterations") or {}).get("regularization_size") or []
    return sum(1 for s in sizes if s > 0)


def factorization_wall(timing: dict[str, dict[str, float]]) -> float | None:
    """Wall time (s) of the numerical factorizations from IPOPT's timing statistics.

    IPOPT 3.14 with MUMPS leaves ``LinearSystemFactorization`` at 0 (its MUMPS interface
    does not run that timer); then it is what ``StdAugSystemSolverMultiSolve`` (every solve
    of the augmented system: factorization and back solves) spent outside the back solves
    (``LinearSystemBackSolve``) and the symbolic factorization.
    """
    fact = timing.get("LinearSystemFactorization", {}).get("wall")
    if fact:
        return fact
    total = timing.get("StdAugSystemSolverMultiSolve", {}).get("wall")
    if total is None:
        return None
    rest = sum(timing.get(k, {}).get("wall", 0.0) for k in
               ("LinearSystemBackSolve", "LinearSystemSymbolicFactorization"))
    return max(total - rest, 0.0)


def summarize(log_text: str | None, stats: dict, iterations: int) -> dict[str, object]:
    """Per solve: factorizations in all and per iteration, time per factorization, function
    evaluation times, iterations with δ_w > 0 (``log_text`` None: the counts are None)."""
    parsed = parse_ipopt_log(log_text) if log_text is not None else None
    funcs = function_stats(stats)
    out: dict[str, object] = {
        "iterations": iterations,
        "perturbed_iterations": perturbed_iterations(stats),
        "functions": funcs,
        "function_wall_s": sum(f["wall_s"] for f in funcs.values()),
    }
    if parsed is not None:
        n = parsed["numeric_factorizations"]
        fact = factorization_wall(parsed["timing"])
        out.update({
            "numeric_factorizations": n,
            "trial_factorizations": parsed["trial_factorizations"],
            "search_directions": parsed["search_directions"],
            "factorizations_per_iteration": n / iterations if iterations else None,
            "factorization_wall_s": fact,
            "s_per_factorization": fact / n if fact is not None and n else None,
            "backsolve_wall_s": parsed["timing"].get("LinearSystemBackSolve", {}).get("wall"),
            "ipopt_wall_s": parsed["timing"].get("OverallAlgorithm", {}).get("wall"),
            "factor_doubles": parsed["factor_doubles"],
        })
    return out
