"""Benchmark of the walk prediction: iterations, factorizations, where the time goes.

Usage::

    OMP_NUM_THREADS=1 python scripts/bench_walk.py [--configs configs/walk.yaml ...]
        [--meshes default,2x,50] [--starts cold,library,multipliers,suite] [--nearby-speed 1.4]
        [--max-iter N] [--timeout S] [--ipopt NAME=VALUE ...] [--set KEY=VALUE ...]
        [--probe NAME[=VALUE] ...] [--repeat N] [--reference KEY=VALUE ...] [--keep DIR]
        [--no-log]

Each run is a fresh process (``--child``), one at a time. Per config, mesh and start:

* ``cold``: ``predyn predict CONFIG --cold`` (``predyn.tasks.walk.run.run``, the output
  folder written without its figures): a 55-DOF config first solves the sagittal stage and
  starts from its motion (the stage's iterations are reported apart), a config without a
  library start (the sagittal one) starts from the kinematic pattern, and a config with
  ``transcription.first_nodes`` solves that coarser mesh first (reported apart too);
* ``library``: as ``predyn predict CONFIG``: the nearest shipped library gait, its
  multipliers (ignored by an NLP of another shape, e.g. another mesh) and its NLP's scales
  (the library branch of ``predyn.tasks.walk.run.run``, without writing the output folder);
* ``multipliers``: a nearby task (the config at ``--nearby-speed``, step length kept) from
  the library gait, scaled from the entry's ``scales/``, twice: with the entry's multipliers
  (``+mult``) and without them (``-mult``), the second being the reference of the first
  (``--starts +mult`` or ``-mult``: only one of them);
* ``suite``: the nearby tasks of ``NEARBY_SUITE`` (1.2, 1.4 and 1.5 m/s, the subject's mass
  82.5 kg, its stature 1.6 m), each from the library gait with the entry's multipliers, and
  their totals (iterations and factorizations of every solve, process wall): the solver's
  path through the walk's flat valley is chaotic, so an option is judged over a suite, not
  by one task (docs/walking.md, Speed);

a start the config has no library entry for is reported as not run. Meshes: ``default``
(the config's intervals), ``2x`` (twice as many) or a number of intervals.

Figures per run (of the last solve of the run; the sagittal stage of a cold 55-DOF run is
reported apart): IPOPT iterations; numerical factorizations of the KKT system in all and
per iteration, counted in IPOPT's own log written at ``file_print_level`` 7 ("Calling
MUMPS-2 for numerical factorization", every numerical factorization, the least-squares
multiplier estimate and a restoration phase included; ``predyn.solve.stats``); iterations
whose Hessian IPOPT perturbed (δ_w > 0, from CasADi's ``stats()["iterations"]``); the
factorization wall time per factorization (IPOPT's timing statistics: IPOPT 3.14 leaves
``LinearSystemFactorization`` at 0 with MUMPS, so it is ``StdAugSystemSolverMultiSolve``
less the back solves and the symbolic factorization,
``predyn.solve.stats.factorization_wall``); the wall time of the NLP functions (CasADi's
``t_wall_nlp_*``); IPOPT's solve time; the process's wall time (interpreter start to exit:
imports, model, transcription, solve, post-processing) and its peak resident set
(``ru_maxrss`` of the child itself); whether the NLP's derivatives called compiled per-point
functions (``compiled_derivatives``, "(compiled derivatives)" in the table) and how many
libraries the run had to compile (``libraries_compiled``: 0 once predyn's cache has them;
the wall includes the compiler then). ``--keep DIR`` keeps each run's folder: its config,
IPOPT logs and the step's solution (``out/step``).

``--repeat N`` runs each N times in turn and reports the run of the median process wall
time, with every run's wall (``process_wall_s_runs``; "walls a-b s over N" in the table):
the machine's speed varies by up to 1.6x within a day (docs/walking.md, Speed), so one run
is no figure for a target a few tenths of a second away.

``--reference KEY=VALUE`` (``ipopt.NAME=VALUE`` for an IPOPT option, else a config key
``section.key=VALUE``; repeatable) runs every run a second time with those changes, in turn
with the first (with ``--repeat``: this, reference, this, reference, ...), and reports this
run against it as ratios: the way to measure a change against the previous version in the
same session (e.g. ``--reference ipopt.mumps_permuting_scaling=7``).

``--ipopt NAME=VALUE`` adds an IPOPT option to every run (``solver.ipopt``; e.g.
``mumps_permuting_scaling=7``, the previous version's MUMPS permutation and scaling,
or ``mumps_pivtol=1e-6``, the pivot tolerance of the version before). ``--set
section.key=VALUE`` (or a top-level ``key=VALUE``, e.g. ``speed=0.9``) changes a config key
of every run (VALUE as YAML; e.g.
``transcription.compile_derivatives=never``, the previous version's per-point derivatives in
CasADi's SX machine). ``--probe``
changes every run's solves the way a probe of docs/walking.md (Speed, tried and not kept)
did: ``degenerate-hessian`` adds one free variable that enters nothing, so that the KKT
matrix is singular at δ_w = 0 and IPOPT's degeneracy test keeps the Hessian perturbed from
iteration to iteration ("Dh"); ``stretched-multipliers=P`` multiplies the library entry's
multipliers by (T_task / T_entry)^P; ``fine-multipliers`` solves a warm start without
multipliers (the fine mesh of a refinement) twice from the same start, the second time with
the first's own multipliers at its optimum: the best a transfer of the coarse mesh's
multipliers could do (the last solve is the one reported); ``free-anchors`` is the previous
version's contact anchors: a coordinate a point cannot move along (sideways on a planar
model) is a free unknown again, entering nothing (run the same configs with and without it
for the ratio); ``distal-stiffness=K`` gives the forearm, wrist and head DOF
(``DISTAL_DOFS``, damping only) a linear spring of K N m/rad about 0; ``expand`` solves
with f and g expanded to SX (``IpoptSolver(expand=True)``; predyn keeps them MX with the
block Hessian, which stays MX here too): cheaper Jacobian calls against a longer set-up
(``scripts/bench_nlp_functions.py`` times the two apart); ``casadi-jacobian`` is the previous
version's Jacobian of the constraints, CasADi's sweep of the MX graph instead of the one
assembled from per-point Jacobians (``transcription.block_jacobian``); ``unheld-arms`` solves
a 55-DOF walk not started from its own gait (``--starts cold``) directly, without the held
arms of ``walk.solve_arms_held_first``; ``held-at-own-price`` holds them at the config's own
arm weights instead of ``walk.HELD_ARM_PRICE`` (docs/walking.md, Initial guess);
``held-price=P`` holds them at P instead; ``held-at-config-price=DOF,...`` names the left
arm DOF the held solve leaves at the config's price instead of
``walk.HELD_AT_CONFIG_PRICE`` (``held-at-config-price=``, none: the previous version;
docs/walking.md, Speed); ``held-warm`` starts the held solve as a warm start
(``walk.run(held_warm=True)``, the library build's ``held-warm`` start; docs/walking.md,
Results);
``kinematic-scales`` builds a library start's NLP scaled from the task's kinematic guess, as a
sweep's point is (``predyn.studies.point``), without the entry's multipliers: the same
optimum as the entry's NLP (the objective's weights come from the pattern), other scales
(docs/walking.md, Speed);
``in-order-rows`` is the previous version's choice of stance rows (each loaded set's rows
in their order, kept when independent of those before) and ``pivot-only-rows`` the pivoted
choice without the rows of the set before kept first (docs/walking.md, Contact and Speed);
``pattern-scales`` is the previous version's fine NLP of a mesh refinement, scaled from
the kinematic pattern instead of from the coarse solution it starts from
(``walk.solve_warm_from(scales_from_start=)``; docs/walking.md, Speed);
``coarse-tolerance=T`` solves the coarse mesh of a refinement to IPOPT's tolerance T
(``walk.COARSE_TOLERANCE``, 1e-4) at least;
``released-coarse`` is the previous version's refinement of a cold 55-DOF walk: the arms
released on the coarse mesh too, not on the fine mesh alone
(``walk.ARMS_RELEASED_ON_FINE_MESH``; ``--set transcription.nodes=24 --set
transcription.first_nodes=12 --probe released-coarse``; docs/walking.md, Speed).
With ``transcription.eliminate_torques`` (docs/walking.md, Speed, "Fewer unknowns per
point"): ``exact-smoothing`` gives IPOPT the midpoint smoothing's exact Hessian instead of
its Gauss-Newton model (the first form); ``gauss-newton-objective`` takes the Gauss-Newton
model of the whole objective (its curvature through the dynamics left out);
``tau-prox=C`` adds C J_tau' J_tau to the Hessian only (J_tau the scaled torques' Jacobian:
the Gauss-Newton model of C/2 sum (tau/s)^2, which neither f nor its gradient has).

Ratios against a reference of the same run: ``library`` / ``cold`` and ``+mult`` / ``-mult``
(iterations and wall). Prints a table and, last, one JSON line with every figure.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402

from predyn.config.loader import CONFIG_COPY, write_config_copy  # noqa: E402
from predyn.config.overrides import parse_assignment  # noqa: E402

STARTS = ("cold", "library", "multipliers", "+mult", "-mult", "suite")
#: ``--starts suite``: (label, speed in m/s or None for the config's, config keys) of each
#: nearby task, started from the library with the entry's multipliers
NEARBY_SUITE: tuple[tuple[str, float | None, dict[str, object]], ...] = (
    ("1.2 m/s", 1.2, {}), ("1.4 m/s", 1.4, {}), ("1.5 m/s", 1.5, {}),
    ("mass 82.5 kg", None, {"subject.mass": 82.5}),
    ("stature 1.6 m", None, {"subject.stature": 1.6}))


def mesh_nodes(token: str, default: int) -> int:
    """Intervals of a ``--meshes`` token: ``default``, ``<k>x`` (k times the default) or a
    number."""
    token = token.strip()
    if token == "default":
        return default
    if token.endswith("x"):
        return int(round(float(token[:-1]) * default))
    return int(token)


def write_config(base: Path, path: Path, **changes: object) -> Path:
    """``base`` with ``section.field`` entries replaced (model path made absolute), silent."""
    data = yaml.safe_load(base.read_text())
    for key, value in changes.items():
        section, _, name = key.partition(".")
        if name:
            data.setdefault(section, {})[name] = value
        else:
            data[section] = value
    data.setdefault("solver", {})["progress_every"] = 0
    return write_config_copy(data, base, path)


# -- the child: one run -------------------------------------------------------------------
def child(spec: dict) -> dict:
    """One run in this process (see the module docstring); returns its figures."""
    from predyn.config import load_config
    from predyn.dynamics.codegen import default_cache_dir
    from predyn.solve import IpoptSolver
    from predyn.solve.stats import log_options, summarize
    from predyn.tasks.walk import library as gait_library
    from predyn.tasks.walk import run as walk
    from predyn.transcription import point_blocks

    def libraries() -> set[Path]:  # (the ones this run compiles are new ones)
        return set(default_cache_dir().glob("*.so"))

    cached = libraries()
    t0 = time.perf_counter()
    logdir = Path(spec["logdir"])
    records: list[dict] = []
    cfg = load_config(Path(spec["config"]))
    for probe in spec.get("probe") or []:
        apply_probe(probe, IpoptSolver, gait_library, step_time=cfg.gait()[2])
    plain_solve = IpoptSolver.solve

    def solve(self, nlp, lam_x0=None, lam_g0=None):  # noqa: ANN001, ANN202
        path = logdir / f"ipopt_{len(records)}.txt"
        extra = log_options(path) if spec.get("log", True) else {}
        logged = dataclasses.replace(self, options={**self.options, **extra})
        res = plain_solve(logged, nlp, lam_x0, lam_g0)
        text = path.read_text(errors="replace") if path.is_file() else None
        rec = summarize(text, res.stats, res.iterations)
        rec.update(compiled_derivatives=point_blocks.uses_compiled(nlp.info.get("jac_g"),
                                                                   nlp.info.get("hess_lag")),
                   n_variables=int(nlp.x.shape[0]), n_constraints=int(nlp.g.shape[0]),
                   status=res.status, success=res.success, solve_s=res.solve_time_s,
                   multipliers=lam_x0 is not None)
        records.append(rec)
        return res

    IpoptSolver.solve = solve
    out = Path(spec["out"])
    start = spec["start"]
    result: dict[str, object] = {}
    if start == "cold":  # walk.run(cold=True), as predyn predict --cold, without figures
        sol = walk.run(cfg, out, log=None, cold=True, plots=False)
    else:
        pred = walk.build(cfg, out, log=None)
        gait = gait_library.nearest(pred)
        if gait is None:
            return {"not_run": "no library entry matches the task"}
        result["library_entry"] = gait.folder.name
        # the library branch of walk.run (the output folder is not written), with or
        # without the entry's multipliers
        sol = walk.solve_from_library(pred, gait, None, multipliers=start != "-mult")
        sol, _ = walk.postprocess(pred, sol, None, t0)
    sol.save(out / "step")  # the step's solution, to compare the gaits of two runs
    main = records[-1] if records else {}
    result.update(main)
    result.update(converged=bool(sol.converged), status=sol.status,
                  objective=float(sol.objective), total_iterations=int(sol.iterations),
                  start_used=str(sol.summary.get("start")),
                  multipliers_warm_start=sol.summary.get("multipliers_warm_start"),
                  in_process_wall_s=time.perf_counter() - t0, solves=len(records),
                  libraries_compiled=len(libraries() - cached),
                  peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
    if len(records) > 1:  # the sagittal stage (and restarts) before the last solve
        # (no factorization count under --no-log)
        result["earlier_solves"] = [{k: r.get(k) for k in ("iterations", "n_variables",
                                                            "solve_s", "numeric_factorizations")}
                                    for r in records[:-1]]
    return result


#: ``--probe`` names (docs/walking.md, Speed: tried and not kept)
PROBES = ("degenerate-hessian", "stretched-multipliers", "fine-multipliers", "free-anchors",
          "distal-stiffness", "expand", "casadi-jacobian", "unheld-arms", "held-at-own-price",
          "kinematic-scales", "in-order-rows", "pivot-only-rows", "released-coarse",
          "exact-smoothing", "gauss-newton-objective", "tau-prox", "pattern-scales",
          "coarse-tolerance", "held-price", "held-at-config-price", "held-warm")
#: ``distal-stiffness``'s DOF: the nearly flat directions of the reduced Hessian at the
#: library entry (``scripts/curvature_walk.py --at library``): forearm, wrist and head,
#: which have damping only
DISTAL_DOFS = ("elbow_pronation", "wrist_flexion", "wrist_deviation", "head_flexion",
               "head_rotation")


def in_order_rows(J, tol: float = 1e-8, classes=None) -> list[int]:  # noqa: ANN001
    """The previous version's stance-row choice: every row, in its order, kept when it is
    independent of those kept before it (no pivoting, the classes' preference ignored)."""
    import numpy as np

    chosen: list[int] = []
    scale = max(1.0, float(np.max(np.abs(J)))) if J.size else 1.0
    for i in range(J.shape[0]):
        if np.linalg.norm(J[i]) > tol * scale and np.linalg.matrix_rank(
                J[[*chosen, i]], tol=tol * scale) == len(chosen) + 1:
            chosen.append(i)
    return chosen


def pivot_only_rows(shipped):  # noqa: ANN001, ANN201 - element.independent_rows
    """The pivoted choice without the rows of the set before first: ``shipped`` on the
    normal rows, then on every horizontal row as one class."""
    def choose(J, tol: float = 1e-8, classes=None) -> list[int]:  # noqa: ANN001
        normal, *horizontal = classes
        return shipped(J, tol, [normal, sorted(i for c in horizontal for i in c)])

    return choose


def casadi_jacobian(nlp):  # noqa: ANN001, ANN201 - an NLP
    """``nlp`` without its assembled Jacobian of g: IPOPT gets CasADi's own."""
    return dataclasses.replace(nlp, info={**nlp.info, "jac_g": None})


def apply_probe(probe: str | None, solver_cls, gait_library,  # noqa: ANN001
                step_time: float) -> None:
    """Change this process's solves for a ``--probe`` (see the module docstring); the task's
    step time (s) stretches the multipliers."""
    if probe is None:
        return
    name, _, value = probe.partition("=")
    if name == "distal-stiffness":
        from dataclasses import replace

        from predyn.skeleton import passive
        from predyn.task import passive as passive_task
        from predyn.tasks.walk import run as walk_run

        stiffness = float(value or 1.0)
        plain_joints = passive.human55_passive_joints

        def stiffer(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
            return [replace(p, stiffness=stiffness) if p.dof.endswith(DISTAL_DOFS) else p
                    for p in plain_joints(*args, **kwargs)]

        # where the walk and the force element call it (each imported it by name)
        for module in (passive_task, walk_run):
            module.human55_passive_joints = stiffer
    elif name == "free-anchors":
        import numpy as np

        from predyn.transcription import hermite_simpson

        builder = hermite_simpson._Builder
        plain_add = builder.add_variable

        def add_variable(self, name, n, *, lower, upper, guess, scale=1.0):  # noqa: ANN001, ANN202
            if name.startswith("anchor_"):
                # the fixed coordinates are those a point cannot move along (an anchor's x
                # is bounded by its tread, never fixed)
                lower, upper = np.array(lower, float), np.array(upper, float)
                still = lower == upper
                lower[still], upper[still] = -np.inf, np.inf
            return plain_add(self, name, n, lower=lower, upper=upper, guess=guess, scale=scale)

        builder.add_variable = add_variable
    elif name == "degenerate-hessian":
        import casadi as ca
        import numpy as np

        plain = solver_cls.solve

        def solve(self, nlp, lam_x0=None, lam_g0=None):  # noqa: ANN001, ANN202
            free = ca.MX.sym("free", 1)  # enters nothing: the KKT matrix is singular at dw = 0
            info = casadi_jacobian(nlp).info  # jac_g is of the narrower x
            hess = info.get("hess_lag")
            if hess is not None:
                x = ca.MX.sym("x", nlp.x.shape[0] + 1)
                lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", nlp.g.shape[0])
                h = ca.diagcat(hess(x[:-1], ca.MX.sym("p", 0), lam_f, lam_g), ca.MX(1, 1))
                info["hess_lag"] = ca.Function("hess_lag", [x, ca.MX.sym("p", 0), lam_f, lam_g],
                                               [ca.triu(h)], ["x", "p", "lam_f", "lam_g"],
                                               ["hess_gamma_x_x"])
            wider = dataclasses.replace(nlp, x=ca.vertcat(nlp.x, free), info=info,
                                        lbx=np.r_[nlp.lbx, -np.inf], ubx=np.r_[nlp.ubx, np.inf],
                                        x0=np.r_[nlp.x0, 0.0])
            res = plain(self, wider, None if lam_x0 is None else np.r_[lam_x0, 0.0], lam_g0)
            return dataclasses.replace(res, x=res.x[:-1], lam_x=res.lam_x[:-1])

        solver_cls.solve = solve
    elif name == "stretched-multipliers":
        power = float(value or 1.0)
        plain_multipliers = gait_library.library_multipliers

        def stretched(gait):  # noqa: ANN001, ANN202
            lam = plain_multipliers(gait)
            if lam is None:
                return None
            r = (step_time / gait.solution.final_time) ** power
            return {k: v * r for k, v in lam.items()}

        gait_library.library_multipliers = stretched
    elif name == "fine-multipliers":
        from predyn.study import Study

        plain_study_solve = Study.solve

        def oracle(self, guess=None, keep_failed=None, raise_on_failure=False,  # noqa: ANN001, ANN202
                   warm_start=False, multipliers=None):
            # a warm solve without multipliers (the fine mesh of a refinement) again from the
            # same start, now with its own optimum's multipliers: what a perfect transfer of
            # the coarse mesh's multipliers could at best give
            sol = plain_study_solve(self, guess, keep_failed, raise_on_failure, warm_start,
                                    multipliers)
            if warm_start and multipliers is None and sol.converged and sol.multipliers:
                return plain_study_solve(self, guess, keep_failed, raise_on_failure,
                                         warm_start, sol.multipliers)
            return sol

        Study.solve = oracle
    elif name == "unheld-arms":
        from predyn.tasks.walk import run as walk_run

        def unheld(pred, guess, out, log, release=True, warm=False):  # noqa: ANN001, ANN202
            # the walk solved from the guess directly, as before solve_arms_held_first
            return pred.study.solve(walk_run.ground_start(pred, guess), keep_failed=out)

        walk_run.solve_arms_held_first = unheld  # (solve_from looks it up when it runs)
    elif name == "held-warm":
        from predyn.tasks.walk import run as walk_run

        held_first = walk_run.solve_arms_held_first

        def held_warm(pred, guess, out, log, release=True, warm=False):  # noqa: ANN001, ANN202
            # the held solve warm from the sagittal stage (or any guess: the pattern's too)
            return held_first(pred, guess, out, log, release=release, warm=True)

        walk_run.solve_arms_held_first = held_warm
    elif name == "pattern-scales":
        from predyn.tasks.walk import run as walk_run

        plain_warm_from = walk_run.solve_warm_from

        def pattern_scaled(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
            # the fine NLP of a refinement scaled from the kinematic pattern
            return plain_warm_from(*args, **{**kwargs, "scales_from_start": False})

        walk_run.solve_warm_from = pattern_scaled  # (refine looks it up when it runs)
    elif name == "coarse-tolerance":
        from predyn.tasks.walk import run as walk_run

        walk_run.COARSE_TOLERANCE = float(value)  # (run reads it when it runs)
    elif name == "released-coarse":
        from predyn.tasks.walk import run as walk_run

        walk_run.ARMS_RELEASED_ON_FINE_MESH = False  # (run reads it when it runs)
    elif name == "held-at-own-price":
        from predyn.tasks.walk import run as walk_run

        walk_run.HELD_ARM_PRICE = 0.0  # the held solve keeps the config's arm weights
    elif name == "held-price":
        from predyn.tasks.walk import run as walk_run

        walk_run.HELD_ARM_PRICE = float(value)  # (arms_held_config reads it when it runs)
    elif name == "held-at-config-price":
        from predyn.tasks.walk import run as walk_run

        # the left arm DOF the held solve leaves at the config's price (none: the previous
        # version, every arm DOF below the girdle priced dear)
        walk_run.HELD_AT_CONFIG_PRICE = tuple(d for d in value.split(",") if d)
    elif name == "kinematic-scales":
        from predyn.tasks.walk import run as walk_run

        # a library start scaled as a sweep's point is (predyn.studies.point: the problem's
        # default guess): the same optimum as the entry's NLP (the objective's weights come
        # from the pattern either way), other scales, so the entry's multipliers do not
        # belong to it
        gait_library.library_scale_guess = lambda pred, gait: walk_run.kinematic_guess(pred)
        gait_library.library_multipliers = lambda gait: None
    elif name in ("in-order-rows", "pivot-only-rows"):
        from predyn.task.contact import element

        # (PointContact.loaded_set_rows looks the function up in its module when it runs)
        element.independent_rows = (in_order_rows if name == "in-order-rows"
                                    else pivot_only_rows(element.independent_rows))
    elif name in ("expand", "casadi-jacobian"):
        plain_solve = solver_cls.solve
        expand = name == "expand"

        def with_casadi_jacobian(self, nlp, lam_x0=None, lam_g0=None):  # noqa: ANN001, ANN202
            # CasADi's Jacobian of g (the previous version's), of f and g as SX with
            # ``expand``; the block Hessian stays MX
            solver = dataclasses.replace(self, expand=True) if expand else self
            return plain_solve(solver, casadi_jacobian(nlp), lam_x0, lam_g0)

        solver_cls.solve = with_casadi_jacobian
    elif name in ("exact-smoothing", "gauss-newton-objective", "tau-prox"):
        import casadi as ca
        import numpy as np

        from predyn.transcription import hermite_simpson, point_blocks

        plain_derivatives = point_blocks.derivative_functions
        plain_smoothing = hermite_simpson.HermiteSimpson._smoothing
        built: dict[str, object] = {}

        def smoothing(problem, traj):  # noqa: ANN001, ANN202 - keeps the trajectory
            built["traj"] = traj
            return plain_smoothing(problem, traj)

        def derivative_functions(x, f, g, **kw):  # noqa: ANN001, ANN003, ANN202
            traj = built.get("traj")
            if traj is None or not traj.eliminate_torques:
                return plain_derivatives(x, f, g, **kw)
            if name == "exact-smoothing":
                kw["gauss_newton"] = None
            elif name == "gauss-newton-objective":
                kw["gauss_newton"] = f
            else:
                scale = np.repeat(np.asarray(traj.tau_scale, float)[:, None],
                                  traj.n_points, axis=1)
                extra = 0.5 * float(value) * ca.sumsqr(traj.tau / ca.DM(scale))
                gn = kw.get("gauss_newton")
                kw["gauss_newton"] = extra if gn is None else gn + extra
                f = f + extra  # (in the Hessian only: the NLP's f is the transcription's)
            return plain_derivatives(x, f, g, **kw)

        hermite_simpson.HermiteSimpson._smoothing = staticmethod(smoothing)
        point_blocks.derivative_functions = derivative_functions
    else:
        raise ValueError(f"--probe: expected one of {PROBES}, got {probe!r}")


def median_run(runs: list[dict]) -> dict:
    """The run of the median process wall time (the lower of the middle two), with every
    run's wall; the first failed run if any failed."""
    failed = [r for r in runs if "not_run" in r]
    if failed:
        return failed[0]
    ordered = sorted(runs, key=lambda r: r["process_wall_s"])
    out = dict(ordered[(len(ordered) - 1) // 2])
    if len(runs) > 1:
        out["process_wall_s_runs"] = [r["process_wall_s"] for r in runs]
    return out


def run_child(spec: dict, timeout: float) -> dict:
    """``spec`` in a fresh process: its figures plus the process's wall time."""
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child",
                               json.dumps(spec)], capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"not_run": f"timeout after {timeout:.0f} s", "process_wall_s": timeout}
    wall = time.perf_counter() - t0
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
    if proc.returncode != 0 or not lines:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
        return {"not_run": f"exit {proc.returncode}: {' | '.join(tail)}",
                "process_wall_s": wall}
    out = json.loads(lines[-1])
    out["process_wall_s"] = wall
    return out


# -- the parent: the table ----------------------------------------------------------------
def _f(x: object, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def table(rows: list[dict]) -> str:
    head = (f"{'config':20s} {'N':>3s} {'start':10s} {'iter':>5s} {'fact':>5s} {'f/it':>5s} "
            f"{'dw>0':>5s} {'s/fact':>7s} {'fun s':>6s} {'ipopt s':>8s} {'wall s':>7s} "
            f"{'RSS MB':>7s}  status")
    lines = [head]
    for r in rows:
        lines.append(
            f"{r['config']:20s} {r['nodes']:>3d} "
            f"{(r['start'] + (' ref' if r.get('reference') else '')):10s} "
            f"{_f(r.get('iterations'), 'd'):>5s} {_f(r.get('numeric_factorizations'), 'd'):>5s} "
            f"{_f(r.get('factorizations_per_iteration'), '.2f'):>5s} "
            f"{_f(r.get('perturbed_iterations'), 'd'):>5s} "
            f"{_f(r.get('s_per_factorization'), '.3f'):>7s} "
            f"{_f(r.get('function_wall_s'), '.2f'):>6s} {_f(r.get('solve_s'), '.1f'):>8s} "
            f"{_f(r.get('process_wall_s'), '.1f'):>7s} {_f(r.get('peak_rss_mb'), '.0f'):>7s}  "
            + (f"[{r['task']}] " if r.get("task") else "")
            + (r["not_run"] if "not_run" in r else
               f"{r.get('status')} obj {r.get('objective', float('nan')):.5g}"
               + (" (compiled derivatives)" if r.get("compiled_derivatives") else "")
               + (f"; walls {min(r['process_wall_s_runs']):.2f}-"
                  f"{max(r['process_wall_s_runs']):.2f} s over {len(r['process_wall_s_runs'])}"
                  if r.get("process_wall_s_runs") else "")))
        for e in r.get("earlier_solves", []):
            lines.append(f"{'':20s} {'':>3s} {'  stage':10s} {e['iterations']:>5d} "
                         f"{_f(e.get('numeric_factorizations'), 'd'):>5s} {'':>5s} {'':>5s} "
                         f"{'':>7s} {'':>6s} {e['solve_s']:>8.1f}   ({e['n_variables']} "
                         "variables)")
    return "\n".join(lines)


def _ratio(r: dict, base: dict, reference: str) -> dict:
    """Run ``r`` against the run ``base`` it is measured against."""
    def of(key: str) -> float | None:
        return r[key] / base[key] if base.get(key) and r.get(key) is not None else None

    return {"config": r["config"], "nodes": r["nodes"], "run": r["start"],
            "task": r.get("task"), "reference": reference, "iterations_ratio": of("iterations"),
            "wall_ratio": r["process_wall_s"] / base["process_wall_s"],
            "solve_ratio": of("solve_s"), "function_ratio": of("function_wall_s")}


def ratios(rows: list[dict]) -> list[dict]:
    """Each run against its ``--reference`` run; library / cold and +mult / -mult of the
    same config and mesh."""
    ok = [r for r in rows if "not_run" not in r]
    refs = {(r["config"], r["nodes"], r["start"], r.get("task")): r for r in ok
            if r.get("reference")}
    runs = {(r["config"], r["nodes"], r["start"], r.get("task")): r for r in ok
            if not r.get("reference")}
    out = [_ratio(r, refs[k], "--reference") for k, r in runs.items() if k in refs]
    for (cfg, n, start, task), r in runs.items():
        ref = {"library": "cold", "+mult": "-mult"}.get(start)
        if ref and task is None and (cfg, n, ref, None) in runs:
            out.append(_ratio(r, runs[(cfg, n, ref, None)], ref))
    return out


def suite_totals(rows: list[dict]) -> list[dict]:
    """Per config, mesh and variant (this, ``--reference``), the ``suite`` tasks' totals:
    iterations and factorizations of every solve of each run (its earlier solves
    included), process wall; a task that did not run makes its variant's totals None."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        if r.get("task") is not None:
            groups.setdefault((r["config"], r["nodes"], bool(r.get("reference"))), []).append(r)
    def total(rs: list[dict], key: str) -> float | None:
        vals = [r.get(key) for r in rs] + [e.get(key) for r in rs
                                           for e in r.get("earlier_solves", [])]
        return None if any(v is None for v in vals) else sum(vals)

    out = []
    for (cfg, n, is_ref), rs in groups.items():
        failed = any("not_run" in r for r in rs)
        out.append({"config": cfg, "nodes": n, "reference": is_ref, "tasks": len(rs),
                    "iterations": None if failed else total(rs, "iterations"),
                    "numeric_factorizations": None if failed else total(
                        rs, "numeric_factorizations"),
                    "process_wall_s": None if failed else sum(r["process_wall_s"]
                                                               for r in rs)})
    return out


def assignments(items: list[str], option: str, dotted: bool,
                ap: argparse.ArgumentParser) -> dict[str, object]:
    """``KEY=VALUE`` items as {KEY: VALUE parsed as YAML}; KEY of the form ``a.b`` when
    ``dotted``; a usage error naming ``option`` otherwise."""
    out: dict[str, object] = {}
    for item in items:
        parsed = parse_assignment(item)
        if parsed is None or (dotted and "." not in parsed[0]):
            ap.error(f"{option}: expected {'section.key' if dotted else 'NAME'}=VALUE, got "
                     f"{item!r}")
        out[parsed[0]] = parsed[1]
    return out


def run_spec(base: Path, data: dict, root: Path, nodes: int, start: str, speed: float | None,
             ipopt: dict, sets: dict, is_reference: bool, args: argparse.Namespace,
             label: str | None = None) -> dict:
    """The child's spec of one run (``speed``: the task's, None for the config's; ``label``:
    a suite task's name), its config written into its folder under ``root``."""
    tag = "" if label is None else "_" + "".join(ch if ch.isalnum() or ch == "." else "-"
                                                 for ch in label)
    folder = root / (f"{base.stem}_n{nodes}_{start}{tag}" + "".join(
        f"_{k}-{v}" for k, v in [*ipopt.items(), *sets.items()])
        + ("_reference" if is_reference else ""))
    folder.mkdir(parents=True, exist_ok=True)
    changes: dict[str, object] = {"transcription.nodes": nodes,
                                  "solver.max_iterations": args.max_iter}
    if start != "cold":
        changes["solver.initial_guess"] = "library"
    if speed is not None:
        changes["speed"] = speed
    if ipopt:
        changes["solver.ipopt"] = {**(data.get("solver") or {}).get("ipopt", {}), **ipopt}
    changes.update(sets)
    path = write_config(base, folder / CONFIG_COPY, **changes)
    return {"config": str(path), "start": start, "out": str(folder / "out"),
            "logdir": str(folder), "log": not args.no_log, "probe": args.probe}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--configs", nargs="*", default=["configs/walk.yaml"])
    ap.add_argument("--meshes", default="default",
                    help="comma-separated: default, 2x, or a number of intervals")
    ap.add_argument("--starts", default="library,multipliers",
                    help=f"comma-separated, of {', '.join(STARTS)} (cold 55-DOF: minutes)")
    ap.add_argument("--nearby-speed", type=float, default=1.4)
    ap.add_argument("--max-iter", type=int, default=3000)
    ap.add_argument("--timeout", type=float, default=1800.0, help="per run (s)")
    ap.add_argument("--keep", type=Path, help="keep the runs' folders (IPOPT logs, the step's "
                    "solution in <run>/out/step) here")
    ap.add_argument("--ipopt", action="append", default=[], metavar="NAME=VALUE",
                    help="a further IPOPT option for every run (solver.ipopt)")
    ap.add_argument("--reference", action="append", default=[], metavar="KEY=VALUE",
                    help="run each also with this change (ipopt.NAME=VALUE or "
                    "section.key=VALUE) and report the ratios")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each, in turn; the median's figures are reported")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="sets",
                    help="a config key of every run, section.key=VALUE or a top-level "
                    "key=VALUE such as speed=0.9 (VALUE as YAML)")
    ap.add_argument("--probe", action="append", metavar="NAME[=VALUE]",
                    help="a change that was tried and not kept, or the previous version, for "
                    "every run (repeatable: the changes together): degenerate-hessian, "
                    "stretched-multipliers=POWER, fine-multipliers, free-anchors, ... "
                    "(module docstring)")
    ap.add_argument("--no-log", action="store_true",
                    help="no IPOPT log (no factorization counts), to see what it costs")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return 0
    starts = [s.strip() for s in args.starts.split(",") if s.strip()]
    ipopt = assignments(args.ipopt, "--ipopt", False, ap)
    sets = assignments(args.sets, "--set", False, ap)
    reference = assignments(args.reference, "--reference", True, ap)
    ref_ipopt = {k.partition(".")[2]: v for k, v in reference.items() if k.startswith("ipopt.")}
    ref_sets = {k: v for k, v in reference.items() if not k.startswith("ipopt.")}
    if args.repeat < 1:
        ap.error(f"--repeat: expected a whole number >= 1, got {args.repeat}")
    for probe in args.probe or []:
        if probe.partition("=")[0] not in PROBES:
            ap.error(f"--probe: expected one of {PROBES}, got {probe!r}")
    bad = [s for s in starts if s not in STARTS]
    if bad:
        ap.error(f"--starts: unknown {bad}; expected some of {STARTS}")
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = args.keep or Path(tmpdir)
        for c in args.configs:
            base = (ROOT / c) if not Path(c).is_absolute() else Path(c)
            data = yaml.safe_load(base.read_text())
            default = int((data.get("transcription") or {}).get("nodes", 20))
            for token in args.meshes.split(","):
                n = mesh_nodes(token, default)
                # (start, the task's speed or None, its config keys, a suite task's label)
                runs: list[tuple[str, float | None, dict, str | None]] = []
                for s in starts:
                    if s == "suite":
                        runs += [("+mult", v, dict(keys), label)
                                 for label, v, keys in NEARBY_SUITE]
                    elif s == "multipliers":
                        runs += [("+mult", args.nearby_speed, {}, None),
                                 ("-mult", args.nearby_speed, {}, None)]
                    else:
                        runs.append((s, args.nearby_speed if s in ("+mult", "-mult") else None,
                                     {}, None))
                for name, speed, task_sets, label in runs:
                    variants = [(False, ipopt, {**task_sets, **sets})]
                    if reference:
                        variants.append((True, {**ipopt, **ref_ipopt},
                                         {**task_sets, **sets, **ref_sets}))
                    specs = [run_spec(base, data, tmp, n, name, speed, v_ipopt, v_sets,
                                      is_ref, args, label)
                             for is_ref, v_ipopt, v_sets in variants]
                    done: list[list[dict]] = [[] for _ in specs]
                    for _ in range(args.repeat):  # in turn, so that both see the same machine
                        for k, spec in enumerate(specs):
                            done[k].append(run_child(spec, args.timeout))
                    for (is_ref, v_ipopt, v_sets), results in zip(variants, done, strict=True):
                        r = median_run(results)
                        r.update(config=base.name, nodes=n, start=name, reference=is_ref,
                                 ipopt=v_ipopt or None, sets=v_sets or None, probe=args.probe,
                                 speed=speed if speed is not None else v_sets.get(
                                     "speed", data.get("speed")),
                                 task=label)
                        rows.append(r)
                        print(table([r]).splitlines()[-1], file=sys.stderr, flush=True)
    print(table(rows))
    rel = ratios(rows)
    for q in rel:
        print(f"{q['config']} N={q['nodes']}: {q['run']}"
              + (f" [{q['task']}]" if q.get("task") else "")
              + f" / {q['reference']}: iterations "
              f"{_f(q['iterations_ratio'], '.2f')}, wall {q['wall_ratio']:.2f}, solve "
              f"{_f(q['solve_ratio'], '.2f')}, functions {_f(q['function_ratio'], '.2f')}")
    totals = suite_totals(rows)
    for s in totals:
        print(f"{s['config']} N={s['nodes']}: suite of {s['tasks']} tasks"
              + (" (--reference)" if s["reference"] else "")
              + f": iterations {_f(s['iterations'], 'd')}, factorizations "
              f"{_f(s['numeric_factorizations'], 'd')}, wall {_f(s['process_wall_s'], '.1f')} s")
    print(json.dumps({"omp_num_threads": os.environ.get("OMP_NUM_THREADS"), "runs": rows,
                      "ratios": rel, "suite": totals}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
