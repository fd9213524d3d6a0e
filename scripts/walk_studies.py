"""The walk's ablation and mesh studies (docs/walking.md): each row a real prediction.

    python scripts/walk_studies.py ablation configs/walk_sagittal.yaml [--out DIR]
    python scripts/walk_studies.py mesh configs/walk_sagittal.yaml --nodes 12 24 36 48
    python scripts/walk_studies.py mesh configs/walk.yaml --nodes 12 24 36 48 --first-nodes 12
    python scripts/walk_studies.py mesh configs/walk.yaml --nodes 64 --from DIR
    python scripts/walk_studies.py weights configs/walk_sagittal.yaml

ablation: effort only -> + passive joint moments -> + actuator dynamics -> + foot distance
-> + the passive moments' cost -> + the accelerations' cost (the shipped physiology) -> + a
mesh twice as fine. mesh: the shipped config at several mesh sizes (``--first-nodes N``:
each mesh finer than N refined from N intervals, ``transcription.first_nodes``; ``--from
DIR``: each mesh solved warm from the walk folder DIR, as a refinement's fine mesh is). Every
row is ``predyn predict --cold`` of the config with the row's keys changed (printed), its folder
kept under DIR, and its gait validated against the packaged normative data (``predyn
compare``). The solver's progress goes to stderr; prints a table and ends with one JSON line.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from predyn.config.loader import CONFIG_COPY, config_from_data, read_yaml, write_config_copy
from predyn.config.overrides import apply_overrides
from predyn.tasks.walk import run as walk

#: Cumulative rows of the ablation: (label, keys set on top of the previous row).
ABLATION = (
    ("effort only", {"passive_moments.scale": 0.0, "actuators.time_constant": 0.0,
                     "contact.min_foot_distance": 0.0, "measure.passive_weight": 0.0,
                     "measure.acceleration_weight": 0.0}),
    ("+ passive moments", {"passive_moments.scale": 1.0}),
    ("+ actuator dynamics", {"actuators.time_constant": 0.035}),
    ("+ foot distance", {"contact.min_foot_distance": 0.05}),
    ("+ passive-moment cost", {"measure.passive_weight": 3.0}),
    ("+ acceleration cost", {"measure.acceleration_weight": 0.01}),
    ("+ mesh x2", {"transcription.nodes": "x2"}),
)

#: The weights study's grid: measure.passive_weight x measure.acceleration_weight.
WEIGHTS = ((0.0, 1.0, 3.0), (0.0, 0.01, 0.03))


def with_keys(data: dict, keys: dict[str, object], file: str) -> dict:
    """A copy of a config dict with dotted keys set ("x2" doubles the current value)."""
    given = data.get("transcription", {}).get("nodes", 20)
    keys = {k: (2 * int(given) if v == "x2" else v) for k, v in keys.items()}
    return apply_overrides(data, keys, file)


def mesh_row(nodes: int, first_nodes: int | None) -> tuple[str, dict[str, object]]:
    """The mesh study's row of ``nodes`` intervals, refined from ``first_nodes`` when that
    is coarser, else solved on its mesh directly (whatever the config's own refinement)."""
    if first_nodes is None or nodes <= first_nodes:
        return f"{nodes} intervals", {"transcription.nodes": nodes,
                                      "transcription.first_nodes": None}
    return (f"{nodes} from {first_nodes}", {"transcription.nodes": nodes,
                                           "transcription.first_nodes": first_nodes})


def predict(config: Path, data: dict, out: Path,
            start: Path | None = None) -> dict[str, object]:
    """Run one walk cold from a config dict (paths relative to ``config``), or warm from the
    walk folder ``start`` (``walk.refine``: its NLP scaled from that solution); summary and
    validation figures."""
    from predyn.solution import Solution

    cfg = config_from_data(data, config)
    t0 = time.perf_counter()
    # the solver's progress on stderr (a 55-DOF row runs for minutes); the table on stdout
    sol = (walk.run(cfg, out, log=sys.stderr, cold=True) if start is None
           else walk.refine(cfg, Solution.load(start), out, sys.stderr, t0))
    # (``walk_probes.py`` builds the walk of a study's folder again from its config copy,
    # as from a ``predyn predict`` folder's summary)
    write_config_copy(data, config, out / CONFIG_COPY)
    row: dict[str, object] = {"converged": sol.converged, "iterations": sol.iterations,
                              "wall_s": round(time.perf_counter() - t0, 1),
                              "effort": sol.summary.get("effort"),
                              "nodes": sol.summary.get("nodes")}
    row.update(validation_figures(out))
    return row


def validation_figures(out: Path) -> dict[str, object]:
    """The headline figures of ``predyn compare`` on a result folder."""
    from predyn.validation import compare_folder

    result = compare_folder(out)
    summary = result["summary"]
    r = summary["curve_r"][summary["primary_set"]]
    return {"within_2sd": summary["fraction_within_2sd"],
            "judged": summary["features_judged"],
            "correlation": {k: round(r[k], 3) for k in (
                "hip_flexion", "knee_flexion", "ankle_dorsiflexion", "vgrf_bw") if k in r},
            "features": {f["name"]: f["value"] for f in result["features"] if f["available"]},
            "outside_2sd": summary["outside_2sd"]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study", choices=("ablation", "mesh", "weights"))
    ap.add_argument("config", type=Path)
    ap.add_argument("--nodes", type=int, nargs="+", default=[12, 24, 36, 48])
    ap.add_argument("--first-nodes", type=int, default=None, metavar="N",
                    help="mesh: solve each mesh finer than N from a solve on N intervals "
                         "(transcription.first_nodes)")
    ap.add_argument("--from", type=Path, default=None, dest="start", metavar="DIR",
                    help="mesh: solve each mesh warm from this walk folder instead of cold")
    ap.add_argument("--out", type=Path, default=Path("out/walk_studies"))
    args = ap.parse_args(argv)
    base = read_yaml(args.config)
    rows: list[tuple[str, dict]] = []
    if args.study == "ablation":
        keys: dict[str, object] = {}
        for label, change in ABLATION:
            keys = {**keys, **change}
            rows.append((label, dict(keys)))
    elif args.study == "weights":
        rows = [(f"passive {p:g}, accel. {a:g}", {"measure.passive_weight": p,
                                                  "measure.acceleration_weight": a})
                for p in WEIGHTS[0] for a in WEIGHTS[1]]
    else:
        rows = [mesh_row(n, args.first_nodes) for n in args.nodes]
    results = []
    print(f"{args.study} of {args.config}", flush=True)
    for k, (label, keys) in enumerate(rows):
        out = args.out / f"{args.study}_{k}"
        row = predict(args.config, with_keys(base, keys, str(args.config)), out,
                      args.start if args.study == "mesh" else None)
        row.update({"row": label, "keys": keys, "folder": str(out)})
        results.append(row)
        corr = row["correlation"]
        print(f"{label:22s} {'ok ' if row['converged'] else 'NOT'} it {row['iterations']:4d} "
              f"{row['wall_s']:7.1f} s  effort {row['effort']:.4f}  within 2 SD "
              f"{100 * row['within_2sd']:5.1f} %  r " + " ".join(
                  f"{n} {v:.2f}" for n, v in corr.items())
              + "  pelvis tilt / hip range, ankle max (deg) " + " / ".join(
                  f"{row['features'].get(n, float('nan')):.1f}" for n in (
                      "pelvic_tilt_range", "hip_flexion_range", "ankle_stance_dorsiflexion")),
              flush=True)
    print(json.dumps({"study": args.study, "config": str(args.config), "rows": results}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
