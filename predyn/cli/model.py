"""``predyn model``: build the generated human models, or print a summary of any URDF.

    predyn model build [--stature M] [--mass KG] [--kind human55|sagittal|sagittal-arms] --out PATH
    predyn model info PATH [--root fixed|free-flyer]
    predyn model compile CONFIG
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from predyn.errors import InputError
from predyn.skeleton.human55 import DEFAULT_MASS, DEFAULT_STATURE, write_human55, write_sagittal
from predyn.skeleton.info import format_model_info, model_info

KINDS = ("human55", "sagittal", "sagittal-arms")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("model", help="build the generated human models or inspect a URDF",
                              description="Build predyn's human models or summarise a URDF.")
    sub = p.add_subparsers(dest="model_command", metavar="ACTION")
    sub.required = True

    b = sub.add_parser("build", help="write a generated model (URDF) for a subject",
                       description="Write the 55-DOF human (or its sagittal reduction) for a "
                                   "subject of given stature and body mass.")
    # Numbers are validated by the generator, so that a bad value gives one line and exit 2.
    b.add_argument("--stature", default=str(DEFAULT_STATURE), metavar="M",
                   help=f"stature in m (default {DEFAULT_STATURE})")
    b.add_argument("--mass", default=str(DEFAULT_MASS), metavar="KG",
                   help=f"body mass in kg (default {DEFAULT_MASS:g})")
    b.add_argument("--kind", choices=KINDS, default="human55",
                   help="human55 (55 DOF), sagittal (10 DOF) or sagittal-arms (12 DOF)")
    b.add_argument("--out", required=True, metavar="PATH", help="URDF file to write")
    b.set_defaults(func=_build)

    i = sub.add_parser("info", help="print DOF table, limits and masses of a URDF",
                       description="Summarise any URDF: DOF table (limits in deg or m), "
                                   "total and segment masses, frame count.")
    i.add_argument("path", help="URDF file")
    i.add_argument("--root", choices=("fixed", "free-flyer"), default="fixed",
                   help="root joint added by Pinocchio (default fixed)")
    i.set_defaults(func=_info)

    c = sub.add_parser("compile", help="compile a walk's per-point derivatives (once per "
                       "machine)",
                       description="Compile the per-point derivatives of a walk or stride "
                                   "config's NLP (its model's inverse dynamics, contact, "
                                   "passive moments) to C into predyn's cache, without "
                                   "solving; every later walk of that model loads them "
                                   "(transcription.compile_derivatives: auto). human55: "
                                   "~40 s of gcc once, then 3-4x cheaper derivatives.")
    c.add_argument("config", type=Path, help="walk or stride task file (YAML)")
    c.set_defaults(func=_compile)


def _build(args: argparse.Namespace) -> int:
    try:
        if args.kind == "human55":
            path = write_human55(args.out, args.stature, args.mass)
            ndof = 55
        else:
            arms = args.kind == "sagittal-arms"
            path = write_sagittal(args.out, args.stature, args.mass, arms=arms)
            ndof = 12 if arms else 10
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror or exc}", file=args.out) from exc
    print(f"wrote {path} ({args.kind}, {ndof} DOF, stature {float(args.stature):g} m, "
          f"mass {float(args.mass):g} kg)")
    return 0


def _info(args: argparse.Namespace) -> int:
    print(format_model_info(model_info(args.path, root=args.root)))
    return 0


def _compile(args: argparse.Namespace) -> int:
    from predyn.config import load_config
    from predyn.dynamics.codegen import default_cache_dir
    from predyn.errors import ConfigError
    from predyn.tasks import runner_of

    cfg = load_config(args.config)
    runner = runner_of(cfg.task, str(args.config))  # (a task whose files are not predictions)
    if not hasattr(runner, "compile_derivatives"):
        raise ConfigError(f"expected a walk or stride config, got task {cfg.task!r}",
                          file=str(args.config), key="task")
    t0 = time.perf_counter()
    made, in_use = runner.compile_derivatives(cfg, log=sys.stderr)  # (gcc's progress, failures)
    if not in_use:
        raise OSError(0, "the per-point derivatives were not compiled (the reason is the "
                         "[compile] line above)", str(default_cache_dir()))
    print(f"compiled {len(made)} per-point derivative libraries into {default_cache_dir()} "
          f"in {time.perf_counter() - t0:.1f} s" + ("" if made else
                                                      " (the cache had them all)"))
    return 0
