"""``predyn predict CONFIG --out DIR``: one prediction from a task file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from predyn.cli.export import CHOICES as EXPORT_CHOICES


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("predict", help="predict a motion from a YAML task file",
                       description="Predict a motion from a task file (configs/*.yaml) and "
                                   "write summary.json, trajectories and plots to DIR. DIR "
                                   "is replaced as a whole when the run ends (success, "
                                   "solver failure or interruption); on bad input or a "
                                   "write error it is left as it was.")
    p.add_argument("config", type=Path, help="task file (YAML)")
    p.add_argument("--out", type=str, default=None,
                   help="output folder (default: out/<config name>)")
    p.add_argument("--quiet", action="store_true", help="no solver progress lines")
    p.add_argument("--cold", action="store_true",
                   help="walks: do not start from the nearest solved gait of predyn's library "
                        "(a config's `initial_guess: library` then starts as `sagittal`)")
    p.add_argument("--no-html", action="store_true",
                   help="do not write DIR/motion.html (standalone browser playback)")
    p.add_argument("--export", action="append", default=[], metavar="FORMAT",
                   choices=EXPORT_CHOICES,
                   help="also write files for other tools into DIR/export (repeatable): "
                        + ", ".join(EXPORT_CHOICES) + " (see `predyn export`)")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from predyn.cli.outdir import OutputFolder, check_out, run_stamp
    from predyn.cli.signals import exit_code, stop_on_signals
    from predyn.config import load_config
    from predyn.errors import OutputError
    from predyn.solve.stop import INTERRUPTED
    from predyn.tasks import TASKS, runner_of
    from predyn.viz.background import drawing

    cfg = load_config(args.config)
    task = TASKS[cfg.task]
    module = runner_of(task.name, str(args.config))  # identify files: `predyn identify`
    if args.export:
        from predyn.export.folder import chosen_formats

        chosen_formats(args.export, key="--export")
    given = args.out if args.out is not None else Path("out") / args.config.stem
    out = check_out(given, inputs=[args.config])  # '' is refused there, not made '.'
    shown = Path(given)
    stamp = run_stamp([args.config], f"predict {args.config} --out {shown}")
    try:
        with OutputFolder(out, stamp) as folder:
            with stop_on_signals() as stop:
                # a walk's gait figures are drawn by a child process beside the validation
                # and the playback file (the README command ~5.4 -> ~4.7 s wall;
                # docs/walking.md, Speed); the block waits for it before the folder is
                # committed
                with drawing():
                    solution = module.run(cfg, folder.work,
                                          log=None if args.quiet else sys.stdout,
                                          cold=args.cold)
                    line = module.report(solution)
                    validation = (validation_line(folder.work, shown) if task.validated
                                  else None)
                    html = (write_motion_html(folder.work, shown)
                            if not args.no_html and solution.model_path else None)
                    exported = []
                    if args.export and solution.model_path:
                        from predyn.export.folder import export

                        exported = [shown / p.relative_to(folder.work)
                                    for p in export(folder.work, args.export)]
                folder.commit()
    except OSError as exc:
        raise OutputError(exc, str(shown)) from None
    print(line)
    if validation:
        print(validation)
    if html:
        print(html)
    for path in exported:
        print(f"wrote {path}")
    if stop.requested:
        if solution.status == INTERRUPTED:
            print(f"predyn: {stop.signal_name}: stopped; last iterate kept in {shown} (marked "
                  f"converged: false, status: {INTERRUPTED})", file=sys.stderr)
        else:  # the solve had ended; the rest was quick to finish
            print(f"predyn: {stop.signal_name} after the solve; the results in {shown} are "
                  f"complete (converged: {str(solution.converged).lower()})", file=sys.stderr)
        return exit_code(stop.signum)
    if not solution.converged:
        reason = solution.summary.get("reason", solution.status)
        print(f"predyn: solver failed: {reason}; last iterate kept in {shown} "
              "(marked converged: false)", file=sys.stderr)
        return 1
    return 0


def validation_line(out: Path, shown: Path | None = None) -> str:
    """Compare a walk with normative gait (writes DIR/validation.json and .png); one line.

    Guarded: a problem of the validation never fails the prediction, it is reported.
    ``shown``: the folder's name in the message, when ``out`` is where it is being written.
    """
    try:
        from predyn.validation import compare_folder, summary_line

        return (f"{summary_line(compare_folder(out))} (tables: "
                f"`predyn compare {shown or out}`)")
    except Exception as exc:  # noqa: BLE001
        return f"validation skipped: {type(exc).__name__}: {exc}"


def write_motion_html(out: Path, shown: Path | None = None) -> str:
    """DIR/motion.html: the full gait cycle when there is one (DIR/cycle), else the motion.

    ``shown``: the folder's name in the message, when ``out`` is where it is being written.
    """
    import time

    from predyn.cli.view import playback_folder
    from predyn.solution import Solution
    from predyn.viz import export_html

    shown = shown or out
    source = playback_folder(out)
    t0 = time.perf_counter()
    path = export_html(Solution.load(source), out / "motion.html")
    return (f"wrote {shown / path.name} ({path.stat().st_size / 1e6:.2f} MB in "
            f"{time.perf_counter() - t0:.2f} s); play it in a browser or `predyn view {shown}`")
