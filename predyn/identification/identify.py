"""``predyn identify``: find the measure's parameters p whose prediction is closest to a
reference motion (the paper's inner optimization, eq. 7), and write what was found.

Outputs in DIR: ``identify.json`` (every inner solve: p, eps and its angle/torque parts,
inner status and iterations, wall time; p and eps per outer iteration; the best p),
``best/`` (the best p's prediction as a normal result folder), ``convergence.png``.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from predyn.atomic import atomic_write_text
from predyn.config.loader import config_from_data, read_yaml
from predyn.config.overrides import apply_overrides
from predyn.errors import ConfigError, InputError
from predyn.identification import reference as refs
from predyn.identification.config import IdentifyConfig, load_identify_config
from predyn.identification.evaluate import Evaluation, Evaluator
from predyn.identification.outer import METHODS
from predyn.identification.parameters import MeasureParameters
from predyn.jsonable import jsonable
from predyn.tasks import prediction_task

JSON_FILE = "identify.json"
BEST_DIR = "best"
PLOT_FILE = "convergence.png"


@dataclass
class Identification:
    """What an identification found (``identify.json`` holds the same)."""

    names: list[str]
    best_p: np.ndarray
    best_eps: float
    record: dict[str, Any]
    out: Path


@dataclass
class Setup:
    """A checked identification: base config, parameters, reference; nothing solved yet."""

    config: IdentifyConfig
    base: Any
    parameters: MeasureParameters
    reference: refs.ReferenceCurves | None


def prepare(config: str | Path | IdentifyConfig) -> Setup:
    """Read and check everything an identification needs (bad input: :class:`InputError`)."""
    cfg = config if isinstance(config, IdentifyConfig) else load_identify_config(config)
    file = str(cfg._source)
    here = Path(cfg._source).parent
    base_path = (here / cfg.predict).resolve()
    base = config_from_data(apply_overrides(read_yaml(base_path), cfg.set, str(base_path)),
                            base_path)
    prediction_task(base.task, str(base_path))  # an identify file cannot be the base
    parameters = MeasureParameters.from_config(cfg.parameters)
    parameters.check(file)
    names = model_dof_names(base)
    if cfg.parameters.kind == "joint-groups" and names is not None:
        for g, dofs in cfg.parameters.groups.items():
            for d in dofs:
                if d not in names:
                    raise ConfigError(f"model has no DOF {d!r}", file=file,
                                      key=f"parameters.groups.{g}")
    parameters.apply(base, parameters.initial())  # the measure is valid for this task
    r = cfg.reference
    path = str((here / r.path).resolve()) if r.path else None
    if r.kind == "task":
        if getattr(base, "reference", None) is None:
            raise ConfigError("the base config has no reference: section (forward dynamics)",
                              file=file, key="reference.kind")
        ref = None
    elif r.kind == "result":
        ref = refs.from_result(path, list(r.dofs) if isinstance(r.dofs, list) else None)
    elif r.kind == "csv":
        ref = refs.from_csv(path, list(r.dofs) if isinstance(r.dofs, list) else None,
                            r.angle_unit)
    else:
        if path is None:  # the curves packaged for validation (predyn compare)
            from predyn.validation.norms import NORMS_FILE

            path = str(NORMS_FILE)
        ref = refs.from_normative(path, r.curves, r.dofs)
    if ref is not None and names is not None:
        for d in list(ref.q) + list(ref.tau):
            if d not in names:
                raise InputError(f"the model of {base_path.name} has no DOF {d!r}",
                                 file=file, key="reference.dofs")
    if ref is not None and ref.axis == "percent" and base.task != "walk":
        raise ConfigError("percent-of-cycle references compare walks", file=file,
                          key="reference")
    return Setup(cfg, base, parameters, ref)


def model_dof_names(base: Any) -> list[str] | None:
    """DOF names of the base config's model file (None for a generated model)."""
    from predyn.config.loader import config_path
    from predyn.skeleton import Skeleton

    if not isinstance(base.model, str):
        return None
    return list(Skeleton.from_urdf((config_path(base).parent / base.model).resolve())
                .dof_names)


def identify(config: str | Path | IdentifyConfig, out: str | Path, client: Any = None,
             scheduler: str | None = None, workers: int | None = None,
             log: TextIO | None = sys.stdout) -> Identification:
    """Run an identification (see the module docstring); ``client``: a ``distributed.Client``
    (default: one on ``scheduler`` or on a new LocalCluster of ``workers`` processes)."""
    setup = prepare(config)
    if client is None:
        from predyn.cluster import open_client

        with open_client(scheduler, workers) as c:
            return run_prepared(setup, Path(out), c, log)
    return run_prepared(setup, Path(out), client, log)


def run_prepared(setup: Setup, out: Path, client: Any, log: TextIO | None) -> Identification:
    from predyn.studies.point import predict

    t0 = time.perf_counter()
    cfg, par = setup.config, setup.parameters
    ev = Evaluator(client, setup.base, par, setup.reference,
                   (cfg.error.angle_weight, cfg.error.torque_weight), cfg.failure_penalty, log)
    p0 = par.initial()
    if cfg.baselines:
        ev.evaluate([np.eye(par.n)[i] for i in range(par.n)], "baseline", warm_from=None)
    ev.evaluate([p0], "initial", warm_from=None)
    iterations = METHODS[cfg.method.kind](ev, cfg.method, p0)
    searched = ev.best(("initial", "outer", "gradient"))
    # the best p's prediction as a normal result folder, from its own solution
    best_cfg = par.apply(setup.base, searched.p)
    start = ev.solutions.get(searched.index)
    final = predict(best_cfg, out / BEST_DIR, start=start)
    initial = next(e for e in ev.evaluations if e.stage == "initial")
    record: dict[str, Any] = {
        "name": cfg.name, "config": str(cfg._source), "predict": str(setup.base._source),
        "parameters": list(par.names), "kind": cfg.parameters.kind,
        "lower": par.lower.tolist(), "upper": par.upper.tolist(),
        "method": cfg.method.model_dump(), "reference": cfg.reference.model_dump(),
        "error_weights": cfg.error.model_dump(),
        "workers": len(client.scheduler_info().get("workers", {})),
        "initial": _summary(initial, par.names),
        "best": {**_summary(searched, par.names), "folder": BEST_DIR,
                 "folder_converged": final.solution.converged},
        "baselines": [_summary(e, par.names) for e in ev.evaluations
                      if e.stage == "baseline"],
        "truth": None if par.truth() is None else dict(zip(par.names, par.truth().tolist(),
                                                           strict=True)),
        "evaluations": [e.record() for e in ev.evaluations],
        "iterations": iterations,
        "inner_solves": len(ev.evaluations),
        "failed_inner_solves": sum(e.penalized for e in ev.evaluations),
        "wall_time_s": time.perf_counter() - t0,
    }
    if par.truth() is not None:
        record["best"]["max_abs_p_error"] = float(np.max(np.abs(searched.p - par.truth())))
    if setup.reference is not None and setup.reference.axis == "percent":
        record["features"] = {
            "reference": refs.gait_features(initial.comparison.x, initial.comparison.q_ref)
            if initial.comparison else None,
            "initial": refs.gait_features(initial.comparison.x, initial.comparison.q_pred)
            if initial.comparison else None,
            "best": refs.gait_features(searched.comparison.x, searched.comparison.q_pred)
            if searched.comparison else None}
    out.mkdir(parents=True, exist_ok=True)
    plot_convergence(record, out / PLOT_FILE)
    # NaN (a part of eps with nothing to compare, a failed solve) is written as null
    text = json.dumps(jsonable(record), indent=2, allow_nan=False, default=str)
    atomic_write_text(out / JSON_FILE, text + "\n")
    return Identification(list(par.names), searched.p, searched.eps, record, out)


def _summary(e: Evaluation, names: tuple[str, ...]) -> dict[str, Any]:
    return {"p": dict(zip(names, e.p.tolist(), strict=True)), "eps": e.eps,
            "angle_error": e.angle, "torque_error": e.torque, "converged": e.converged,
            "evaluation": e.index}


def plot_convergence(record: dict[str, Any], path: Path) -> Path:
    """eps of every inner solve and the best so far (log scale), and p of the best so far."""
    from predyn.viz.plots import plt, save_png

    evs = record["evaluations"]
    idx = np.arange(len(evs))
    eps = np.array([e["eps"] for e in evs])
    best = np.minimum.accumulate(eps)
    best_p = []
    cur = None
    for e in evs:
        if cur is None or e["eps"] <= cur["eps"]:
            cur = e
        best_p.append(cur["p"])
    best_p = np.array(best_p)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    colors = {"baseline": "0.6", "initial": "k", "outer": "C0", "gradient": "C1"}
    for stage, c in colors.items():
        m = np.array([e["stage"] == stage for e in evs])
        if m.any():
            a1.semilogy(idx[m], 100 * eps[m], "o", ms=3, color=c, label=stage)
    a1.semilogy(idx, 100 * best, "-", color="C3", label="best so far")
    a1.set_ylabel("eps (%)")
    a1.grid(alpha=0.3, which="both")
    a1.legend(fontsize=7)
    a1.set_title(f"{record.get('name') or 'identify'}: {record['method']['kind']}")
    for i, n in enumerate(record["parameters"]):
        a2.plot(idx, best_p[:, i], "-", color=f"C{i}", label=n)
        if record.get("truth"):
            a2.axhline(record["truth"][n], color=f"C{i}", ls="--", lw=0.8)
    a2.set_ylabel("p of the best so far" + (" (dashed: truth)" if record.get("truth")
                                            else ""))
    a2.set_xlabel("inner solve")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)
