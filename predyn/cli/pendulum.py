"""``predyn pendulum``: the paper's 16 pendulum predictions in one command."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from predyn.errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    from predyn.studies.pendulum import CASES, MEASURE_NAMES

    p = sub.add_parser("pendulum", help="run the pendulum study (4 cases x 4 measures)",
                       description="Run the single-pendulum study of Xiang et al. 2010 "
                                   "(sec. 6) and write DIR/summary.json and PNG figures.")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--case", type=int, action="append", choices=CASES,
                   help="run only this case (repeatable)")
    p.add_argument("--measure", action="append", choices=MEASURE_NAMES,
                   help="run only this measure (repeatable)")
    p.add_argument("--configs", type=Path, default=None,
                   help="folder with case1.yaml .. case4.yaml (default: configs/pendulum)")
    p.add_argument("--multistart", type=int, default=None,
                   help="extra deterministic starts per prediction (overrides the configs)")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from predyn.studies.pendulum import CASES, HEADER, MEASURE_NAMES, run_study

    if args.multistart is not None and args.multistart < 0:
        raise InputError("expected a number >= 0", key="--multistart")
    print(HEADER)
    records = run_study(args.out, tuple(args.case or CASES), tuple(args.measure or MEASURE_NAMES),
                        config_dir=args.configs, multistart=args.multistart, log=sys.stdout)
    ok = sum(r.converged for r in records)
    print(f"{ok}/{len(records)} predictions converged; summary in {args.out / 'summary.json'}")
    return 0
