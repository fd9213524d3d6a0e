"""Benchmark of the NLP's derivative functions: what IPOPT's Jacobian and Hessian calls cost.

Usage::

    OMP_NUM_THREADS=1 python scripts/bench_nlp_functions.py [CONFIG] [--nodes N] [--cold]
        [--repeat R] [--compile] [--per-point] [--all-O1]

Builds the walk of CONFIG (default ``configs/walk_sagittal.yaml``; ``--nodes`` changes its
mesh) as ``predyn predict`` would, up to the first NLP handed to IPOPT (a 55-DOF config
without ``--cold``: the library start's NLP; with it, the sagittal stage's), and instead of
solving it times, at the NLP's start x0, CasADi's functions of that NLP as IPOPT gets them
(``nlpsol(...).get_function``):

* ``mx`` (the reference): f and g kept MX (their mapped per-point functions SX); CasADi
  builds the Jacobian of g by forward sweeps over the MX graph (its operations and the
  forward directions of each function it calls are reported) and the Hessian of the
  Lagrangian by its own colouring of the graph;
* ``sx``: the same NLP with ``expand: True``: f and g expanded to SX before CasADi builds
  both;
* ``blocks`` (``transcription: {block_jacobian, block_hessian}``, as predyn solves with
  ``compile_derivatives: never``): both assembled from the per-point derivatives of the
  mapped functions (:mod:`predyn.transcription.point_blocks`), those in CasADi's SX machine;
* ``blocks-c``: the same with the per-point derivatives compiled (``compile_derivatives:
  always``; as predyn solves the sagittal walk by default). Its set-up counts loading the
  libraries from predyn's cache, or compiling them when the cache has none (the sagittal
  model's ~3 s, human55's ~35 s, once per machine);
* ``compiled`` (``--compile``, slow: minutes): the SX Jacobian of g generated as C and
  compiled with gcc ``-O1`` (``predyn.dynamics.codegen``'s flags), loaded back.

Per variant: the set-up time (``nlpsol`` construction, i.e. what building the functions
costs; for ``blocks`` also building the two assembled functions, which the transcription
does; for ``compiled`` the C generation and the compiler), the wall time per call of
``nlp_jac_g`` and ``nlp_hess_l`` (mean of ``--repeat`` calls after one warm-up call), with
the ratio against ``mx``, and the largest difference of each matrix from ``mx``'s. Prints a
table and, last, one JSON line. ``--per-point`` adds a table of each per-point derivative
function mapped over the NLP's points, in the SX machine against compiled (ms per call), with
the time its library took to load, or to compile when predyn's cache lacked it (run with an
empty ``$PREDYN_CACHE_DIR`` for the compiler's times; ``blocks-c``'s set-up then only loads
them); ``--all-O1`` compiles all of them at
gcc -O1 (predyn compiles those above ``COMPILE_O1_MAX_INSTRUCTIONS`` at -O0).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parents[1]


class _Captured(Exception):
    """Raised by the patched solver once it holds the first NLP (stops the run there)."""


def first_nlp(config: Path, nodes: int | None, cold: bool):  # noqa: ANN201 - (nlp, solver)
    """The first NLP (and the IpoptSolver) the walk of ``config`` hands to IPOPT."""
    from predyn.config.loader import config_from_data, read_yaml
    from predyn.config.overrides import apply_overrides
    from predyn.solve.ipopt import IpoptSolver
    from predyn.tasks.walk import run as walk

    keys = {"transcription.nodes": nodes, "transcription.first_nodes": None} if nodes else {}
    cfg = config_from_data(apply_overrides(read_yaml(config), keys, str(config)), config)
    held: dict[str, object] = {}

    def capture(self, nlp, lam_x0=None, lam_g0=None):  # noqa: ANN001, ANN202
        held["nlp"], held["solver"] = nlp, self
        raise _Captured

    plain = IpoptSolver.solve
    IpoptSolver.solve = capture
    try:
        with tempfile.TemporaryDirectory() as tmp:
            walk.run(cfg, Path(tmp) / "out", log=None, cold=cold, plots=False)
    except _Captured:
        pass
    finally:
        IpoptSolver.solve = plain
    if "nlp" not in held:
        raise SystemExit(f"{config}: the walk solved no NLP")
    return held["nlp"], held["solver"]


def per_call(f: ca.Function, args: list, repeat: int) -> float:
    """Mean wall time of one call (s), after a warm-up call."""
    f(*args)
    t0 = time.perf_counter()
    for _ in range(repeat):
        f(*args)
    return (time.perf_counter() - t0) / repeat


def nlpsol_of(nlp, solver, expand: bool) -> tuple[ca.Function, float]:  # noqa: ANN001
    """The nlpsol predyn builds for ``nlp`` (``IpoptSolver.nlpsol``, with ``expand``), and
    its construction time."""
    t0 = time.perf_counter()
    s = dataclasses.replace(solver, expand=expand).nlpsol(nlp, {"print_level": 0, "sb": "yes"})
    return s, time.perf_counter() - t0


def sweep_of(jac_g: ca.Function) -> dict[str, object]:
    """How CasADi evaluates an MX Jacobian: its operations, and per function it calls, the
    forward directions of the call (``fwd<N>_<name>``: N at once)."""
    calls = {}
    for k in range(jac_g.n_instructions()):
        if jac_g.instruction_id(k) == ca.OP_CALL:
            name = jac_g.instruction_MX(k).which_function().name()
            head, _, rest = name.partition("_")
            if head.startswith("fwd") and head[3:].isdigit():
                calls[rest] = int(head[3:])
    return {"operations": jac_g.n_instructions(), "forward_directions": calls}


def compiled(jac_g: ca.Function, folder: Path) -> tuple[ca.Function, float]:
    """``jac_g`` compiled by ``predyn.dynamics.codegen`` (gcc -O1, cached in ``folder``) and
    loaded back; the time the C generation and the compiler took."""
    from predyn.dynamics.codegen import compile_function

    t0 = time.perf_counter()
    ext = compile_function(jac_g, cache_dir=folder, opt_level="-O1", derivative_order=0)
    return ext, time.perf_counter() - t0


def per_point_table(nlp, repeat: int) -> list[dict[str, object]]:  # noqa: ANN001 - an NLP
    """Per distinct per-point derivative function of the NLP's assembled derivatives, mapped
    over its points: the wall time of a call in the SX machine and compiled (s), at a random
    point, and the largest difference of the two outputs."""
    from predyn.transcription import point_blocks

    lifted = point_blocks._lift(nlp.x, [nlp.f, nlp.g])
    rows, seen = [], set()
    rng = np.random.default_rng(0)
    for call in lifted.calls:
        for kind, pp in point_blocks._per_points([call], True):
            if (kind, hash(pp.base)) in seen:
                continue
            seen.add((kind, hash(pp.base)))
            t0 = time.perf_counter()
            compiled = point_blocks._per_point_function(kind, pp, True, None)
            load_s = time.perf_counter() - t0  # (the compiler's time when the cache lacked it)
            sx, c = pp.function.map(call.points), compiled.map(call.points)
            args = [rng.normal(size=(pp.function.size1_in(i), call.points))
                    for i in range(pp.function.n_in())]
            rows.append({"function": pp.function.name(), "points": call.points,
                         "instructions": pp.function.n_instructions(), "load_s": load_s,
                         "compiled": compiled.class_name() == "External",
                         "sx_s": per_call(sx, args, repeat), "c_s": per_call(c, args, repeat),
                         "max_abs_diff": float(np.max(np.abs(
                             ca.DM(sx(*args)).full() - ca.DM(c(*args)).full())))})
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config", nargs="?", type=Path,
                    default=ROOT / "configs" / "walk_sagittal.yaml")
    ap.add_argument("--nodes", type=int, help="intervals of the mesh (default: the config's)")
    ap.add_argument("--cold", action="store_true", help="a 55-DOF config: the sagittal stage")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--compile", action="store_true", help="also the compiled Jacobian (slow)")
    ap.add_argument("--per-point", action="store_true",
                    help="also each per-point derivative, SX against compiled")
    ap.add_argument("--all-O1", action="store_true",
                    help="compile every per-point function at gcc -O1 (predyn compiles the "
                    "largest at -O0; point_blocks.COMPILE_O1_MAX_INSTRUCTIONS)")
    args = ap.parse_args(argv)
    from predyn.transcription import point_blocks

    if args.all_O1:
        point_blocks.COMPILE_O1_MAX_INSTRUCTIONS = sys.maxsize
    nlp, solver = first_nlp(args.config, args.nodes, args.cold)
    x0 = np.asarray(nlp.x0, float)
    lam_g = np.linspace(-1.0, 1.0, nlp.g.shape[0])  # (one sign would hide a sign error)
    rows: dict[str, dict[str, float]] = {}
    jacobians: dict[str, ca.DM] = {}
    hessians: dict[str, ca.DM] = {}
    jac_sx = None
    casadis = dataclasses.replace(nlp, info={**nlp.info, "jac_g": None, "hess_lag": None})
    # (first: on an empty cache its load column is each function's compile time)
    points = per_point_table(nlp, args.repeat) if args.per_point else []
    blocks = {}
    for name, policy in (("blocks", "never"), ("blocks-c", "always")):
        # built with the NLP: their set-up is the transcription's
        t0 = time.perf_counter()
        jac_g, hess_lag = point_blocks.derivative_functions(nlp.x, nlp.f, nlp.g,
                                                            compiled=policy)
        blocks[name] = (dataclasses.replace(nlp, info={**nlp.info, "jac_g": jac_g,
                                                      "hess_lag": hess_lag}),
                        time.perf_counter() - t0)
    for name, variant, expand in (("mx", casadis, False), ("sx", casadis, True),
                                  ("blocks", None, False), ("blocks-c", None, False)):
        extra = 0.0
        if variant is None:
            variant, extra = blocks[name]
        s, setup = nlpsol_of(variant, solver, expand)
        setup += extra
        jac, hess = s.get_function("nlp_jac_g"), s.get_function("nlp_hess_l")
        rows[name] = {"setup_s": setup, "jac_g_s": per_call(jac, [x0, []], args.repeat),
                      "hess_l_s": per_call(hess, [x0, [], 1.0, lam_g], args.repeat)}
        jacobians[name] = ca.DM(jac(x0, [])[1])  # (outputs: g, then its Jacobian)
        hessians[name] = ca.DM(hess(x0, [], 1.0, lam_g))
        if name == "sx":
            jac_sx = jac
        elif name == "mx":
            sweep = sweep_of(jac)
    if args.compile:
        with tempfile.TemporaryDirectory() as tmp:
            ext, setup = compiled(jac_sx, Path(tmp))
            rows["compiled"] = {"setup_s": setup,
                                "jac_g_s": per_call(ext, [x0, []], args.repeat),
                                "hess_l_s": float("nan")}
            jacobians["compiled"] = ca.DM(ext(x0, [])[1])
    # every variant computes the same matrices (to rounding)
    for name, r in rows.items():
        r["jac_g_max_abs_diff_vs_mx"] = float(ca.mmax(ca.fabs(jacobians[name]
                                                              - jacobians["mx"])))
        if name in hessians:
            r["hess_l_max_abs_diff_vs_mx"] = float(ca.mmax(ca.fabs(hessians[name]
                                                                   - hessians["mx"])))
    ref = rows["mx"]
    print(f"{args.config.name}: {nlp.x.shape[0]} variables, {nlp.g.shape[0]} constraints; "
          f"the MX Jacobian: {sweep['operations']} operations, forward directions "
          + ", ".join(f"{n} {d}" for n, d in sweep["forward_directions"].items()))
    print(f"{'variant':10s} {'setup s':>9s} {'jac_g ms':>9s} {'ratio':>6s} {'hess_l ms':>10s} "
          f"{'ratio':>6s}")
    for name, r in rows.items():
        print(f"{name:10s} {r['setup_s']:9.2f} {1e3 * r['jac_g_s']:9.2f} "
              f"{r['jac_g_s'] / ref['jac_g_s']:6.3f} {1e3 * r['hess_l_s']:10.2f} "
              f"{r['hess_l_s'] / ref['hess_l_s']:6.3f}")
    if points:
        print(f"{'per-point function':34s} {'points':>6s} {'SX instr':>9s} {'SX ms':>8s} "
              f"{'C ms':>8s} {'ratio':>6s} {'load s':>7s}")
        for r in points:
            print(f"{r['function']:34s} {r['points']:6d} {r['instructions']:9d} "
                  f"{1e3 * r['sx_s']:8.3f} {1e3 * r['c_s']:8.3f} {r['c_s'] / r['sx_s']:6.3f} "
                  f"{r['load_s']:7.2f}")
    print(json.dumps({"config": str(args.config), "nodes": args.nodes, "cold": args.cold,
                      "n_variables": int(nlp.x.shape[0]), "n_constraints": int(nlp.g.shape[0]),
                      "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
                      "variants": {k: {m: (None if np.isnan(v) else v) for m, v in r.items()}
                                   for k, r in rows.items()},
                      "ratios_vs_mx": {k: {"jac_g": r["jac_g_s"] / ref["jac_g_s"],
                                           "hess_l": (None if np.isnan(r["hess_l_s"])
                                                      else r["hess_l_s"] / ref["hess_l_s"])}
                                       for k, r in rows.items()},
                      "mx_jacobian": sweep, "per_point": points}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
