r"""Predict one step of walking (``task: walk``): build, solve, reconstruct the cycle, write.

The NLP (Xiang et al. 2010's predictive dynamics, Hermite-Simpson collocation):

    min  \int_0^T \sum_i (tau_i / tau_max,i)^2 dt  (+ a small contact-force regularization)
    over q, qdot, qddot (all DOF), tau (actuated DOF), f_p (3-D force per foot contact point)
    s.t. ID(q, qdot, qddot) = B tau + \sum_p J_p(q)^T f_p     at every collocation point
         contact schedule: ground, no slip, friction, clearance   (predyn.task.contact)
         q(T) = mirror(q(0)) + L e_x, qdot(T) = mirror(qdot(0))  (predyn.task.symmetry)
         pelvis_tx(0) = 0; joint ranges, torque, speed and acceleration bounds.

T = L / v is fixed by the declared speed v and step length L. The step starts at heel strike
of the leading foot and ends at heel strike of the other one.

Initial guess (deterministic; ``predyn.tasks.walk.guess``): a kinematic gait pattern,
torques from inverse dynamics under the scheduled share of body weight on the loaded points.
Gait figures: ``predyn.tasks.walk.summary``.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import re
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
import pinocchio as pin

from predyn.atomic import atomic_write_text
from predyn.config.loader import config_path
from predyn.dynamics.codegen import default_cache_dir
from predyn.dynamics.mirror import mirror_map
from predyn.errors import ConfigError, InputError, ModelError
from predyn.skeleton import Skeleton, human55, twin_name
from predyn.skeleton.passive import (
    PassiveMomentModel,
    human55_passive_joints,
    riener_edrich_legs,
)
from predyn.skeleton.subject import generated_model
from predyn.solution import Solution, with_earlier
from predyn.solution.cycle import CYCLE_DIR, full_cycle
from predyn.solution.solution import PASSIVE_EXTRA
from predyn.solve import IpoptSolver
from predyn.solve.ipopt import check_ipopt_options
from predyn.studies.point import Predicted
from predyn.study import RelaxedFirst, Study, with_scales_of
from predyn.task import (
    BoundaryCondition,
    Bounds,
    ExcitationSquare,
    Horizon,
    PerformanceMeasure,
    Problem,
    TorqueSquare,
    WeightedSum,
)
from predyn.task.constraints.body_clearance import BodyClearance, Clearance
from predyn.task.constraints.shank_clearance import ShankClearance
from predyn.task.contact import (
    ContactForceSquare,
    ContactPoint,
    FlatGround,
    Ground,
    InclinedPlane,
    PointContact,
    Separation,
    Stairs,
    ground_from_description,
    same_ground,
)
from predyn.task.loads import PointLoad, add_loads
from predyn.task.measures.acceleration_square import AccelerationSquare
from predyn.task.measures.passive_moment_square import PassiveMomentSquare
from predyn.task.measures.power_square import PowerSquare
from predyn.task.passive import PassiveMoments
from predyn.task.symmetry import MirrorSymmetry, Periodicity
from predyn.tasks.walk import library as gait_library
from predyn.tasks.walk.guess import (
    SIDES,
    guess_from,
    kinematic_guess,
    on_ground,
    place_stairs,
)
from predyn.tasks.walk.schedule import GaitSchedule
from predyn.tasks.walk.schema import WalkConfig
from predyn.tasks.walk.summary import asymmetry, grf_csv, summarize
from predyn.transcription import HermiteSimpson
from predyn.transcription.hermite_simpson import interpolate_quadratic

#: IPOPT options of every walk unless the config's ``solver.ipopt`` says otherwise. MUMPS
#: with METIS nested dissection: on the 55-DOF KKT system (measured with linear midpoints) its
#: factorization had ~10x fewer delayed pivots than with the default (AMF) ordering and took
#: ~0.8 s instead of ~1.2 s per iteration (docs/walking.md). MUMPS's pivot tolerance 1e-4
#: instead of IPOPT's 1e-6: with the smaller one the factors of the walks' ill-conditioned
#: KKT systems are too inaccurate for IPOPT's iterative refinement, which then refactorizes
#: with a larger tolerance and, failing again, treats the system as singular (two more
#: factorizations each time); measured in docs/walking.md (Speed). No permutation or scaling
#: from a maximum weighted matching before the analysis (``mumps_permuting_scaling`` 0,
#: MUMPS's ICNTL(6), instead of IPOPT's 7): measured, each factorization takes ~30 % less
#: time (55-DOF walk 0.40 -> 0.28 s, the sagittal walk at 50 intervals 0.039 -> 0.029 s)
#: with no more factorizations per iteration (docs/walking.md, Speed). The first Hessian
#: perturbation δ_w of a solve 1e-8 instead of IPOPT's 1e-4, which assumes curvature of
#: order one: the scaled walk's reduced Hessian lacks ~1e-7 along its flattest directions
#: (the pelvis's yaw, the upper spine, the head; scripts/curvature_walk.py), so 1e-4 froze
#: those directions for the first iterations, IPOPT lowering δ_w by only a third per
#: iteration after it (measured over five nearby tasks and the cold walk: 70 against 87
#: and 98 against 104 iterations; docs/walking.md, Speed). No least-squares estimate of the
#: constraint multipliers at the start of a solve (``constr_mult_init_max`` 0): IPOPT
#: discards an estimate larger than the option (1e3 by default), and every walk solve's was
#: (max |y_c| 1.4e3-1.9e5 in the IPOPT logs of the cold walk), so each solve paid one KKT
#: factorization for multipliers it then set to zero; keeping them (1e4, 1e6) was slower.
WALK_IPOPT_OPTIONS: dict[str, object] = {"mumps_pivot_order": 5, "mumps_pivtol": 1e-4,
                                         "mumps_permuting_scaling": 0,
                                         "first_hessian_perturbation": 1e-8,
                                         "constr_mult_init_max": 0.0}


@dataclass
class WalkPrediction:
    """A walk config made into a study, with what the post-processing needs."""

    config: WalkConfig
    skeleton: Skeleton
    problem: Problem
    study: Study
    contact: PointContact
    symmetry: MirrorSymmetry | Periodicity
    mirror: object
    speed: float
    step_length: float
    step_time: float
    body_weight: float  # N (subject with model mass, without carried loads)
    passive: PassiveMoments | None = None
    #: contact frame -> ``heel`` or ``forefoot`` (the gait schedule's kinds)
    point_kinds: dict[str, str] | None = None
    gait_schedule: GaitSchedule | None = None
    #: the arms' clearance from the trunk, imposed or only measured (None: no such arms)
    arm_check: BodyClearance | None = None

    @property
    def is_stride(self) -> bool:
        return self.config.task == "stride"

    @property
    def horizon_time(self) -> float:
        """T of the NLP (s): a step, or a stride of two steps."""
        return 2 * self.step_time if self.is_stride else self.step_time

    @property
    def shift(self) -> np.ndarray:
        """The step's displacement d (nq,) of the symmetry q(T) = mirror(q(0)) + d."""
        return self.symmetry.shift(self.skeleton.nq)


# -- building -------------------------------------------------------------------------------
def load_skeleton(cfg: WalkConfig, out: Path | None) -> Skeleton:
    """The model: a URDF file relative to the config (scaled to ``subject:`` when the config
    gives one), or regenerated for the subject."""
    file = str(config_path(cfg))
    path, text, _ = subject_body(cfg)
    if text is not None:
        # into the output folder; without one into the cache, named by its content (never
        # the working directory)
        folder = Path(out) if out is not None else default_cache_dir() / "models"
        name = path.name if out is not None else (
            f"{path.stem}-{hashlib.sha256(text.encode()).hexdigest()[:12]}.urdf")
        path = folder.resolve() / name
        if out is not None or not path.is_file():
            atomic_write_text(path, text)
    try:
        return Skeleton.from_urdf(path)
    except InputError as exc:
        raise ConfigError(f"{exc.detail} ({path})", file=file, key="model") from None


# -- one body per run: the subject applied to the model (predyn.skeleton.subject) ------------
def subject_body(cfg: WalkConfig) -> tuple[Path, str | None, tuple[float, float]]:
    """(model path, URDF text to write or None to use the file as it is, (stature m, mass kg)).

    A generated model (``model: {kind: ...}``) is built for ``subject``. A URDF file is used
    as it is unless the config gives ``subject:``; then a predyn-generated URDF is regenerated
    for that stature and mass, and any other URDF is refused (ConfigError, key ``subject``):
    the subject is never silently ignored. The stature and mass are the body's, for the
    sagittal stage (None when a URDF without ``subject:`` is not predyn's).
    """
    file = str(config_path(cfg))
    subject = (cfg.subject.stature, cfg.subject.mass)
    if not isinstance(cfg.model, str):
        build = human55.build_human55 if cfg.model.kind == "human55" else human55.build_sagittal
        return Path(f"{cfg.model.kind}.urdf"), build(*subject), subject
    path = (config_path(cfg).parent / cfg.model).resolve()
    generated = generated_model(path) if path.is_file() else None
    if "subject" not in cfg.model_fields_set:
        return path, None, (generated.stature, generated.mass) if generated else None
    if generated is None:
        raise ConfigError(f"cannot scale {path.name} to the subject: not a URDF that predyn "
                          "generated (remove subject:, or use model: {kind: human55})",
                          file=file, key="subject")
    if subject == (generated.stature, generated.mass):
        return path, None, subject
    return path, generated.text_for(*subject), subject


def build(cfg: WalkConfig, out: Path | None = None,
          log: TextIO | None = sys.stdout) -> WalkPrediction:
    """Assemble the problem and the study of a walk config (see the module docstring)."""
    file = str(config_path(cfg))
    check_ipopt_options(cfg.solver.ipopt, file)
    skeleton = load_skeleton(cfg, out)
    model = skeleton.model
    names = skeleton.dof_names
    if not skeleton.is_euclidean:
        raise ConfigError("the walk needs a model with q in R^nv (no free-flyer)", file=file,
                          key="model")
    body_weight = skeleton.body_weight
    for key in ("pelvis_tx",):
        if key not in names:
            raise ConfigError(f"model has no DOF {key!r}", file=file, key="model")

    stride = cfg.task == "stride"
    loads = []
    for i, ld in enumerate(cfg.loads):
        loads.append(PointLoad(ld.segment, ld.mass, tuple(ld.offset)))
        if not model.existFrame(ld.segment, pin.FrameType.BODY):
            raise ConfigError(f"model has no segment (link) {ld.segment!r}", file=file,
                              key=f"loads.{i}.segment")
    add_loads(skeleton, loads)

    points, kinds = [], []
    for kind, key, names_ in (("heel", "contact.heel_points", cfg.contact.heel_points),
                              ("forefoot", "contact.forefoot_points",
                               cfg.contact.forefoot_points)):
        for side in SIDES:
            for n in names_:
                frame = f"{side}_{n}"
                if not model.existFrame(frame):
                    raise ConfigError(f"model has no contact frame {frame!r}", file=file,
                                      key=key)
                points.append(ContactPoint(frame, side))
                kinds.append(kind)
    if not cfg.contact.heel_points or not cfg.contact.forefoot_points:
        raise ConfigError("expected at least one point", file=file,
                          key="contact.heel_points" if not cfg.contact.heel_points
                          else "contact.forefoot_points")
    sc = cfg.contact.schedule
    gait = GaitSchedule(sc.foot_flat, sc.heel_off, sc.toe_off)
    schedule = gait.contact_schedule([(p.frame, p.group, k) for p, k in zip(points, kinds,
                                                                            strict=True)],
                                     cfg.leading, span="stride" if stride else "step")
    speed, step_length, step_time = cfg.gait()
    ground = walk_ground(cfg, step_length)
    contact = PointContact(skeleton, points, schedule, ground=ground, mu=cfg.contact.mu,
                           clearance=cfg.contact.clearance,
                           end="periodic" if stride else "mirror",
                           separation=Separation("left", "right",
                                                 cfg.contact.min_foot_distance,
                                                 kind=cfg.contact.foot_separation))

    try:
        mirror = mirror_map(skeleton)
    except ModelError as exc:
        if not stride:  # a stride needs no mirror (it serves only to start from a step)
            raise ConfigError(f"model is not left-right symmetric: {exc.detail}", file=file,
                              key="model") from None
        mirror = None
    tx = names.index("pelvis_tx")
    actuated = np.flatnonzero(np.isfinite(skeleton.effort_limits))
    shift = np.zeros(skeleton.nq)
    shift[tx] = step_length
    rise = step_rise(ground, step_length)
    if rise != 0.0:
        if "pelvis_tz" not in names:
            raise ConfigError("walking up or down needs a model with a pelvis_tz DOF",
                              file=file, key="ground")
        shift[names.index("pelvis_tz")] = rise
    if stride:  # two steps: q(T) = q(0) + 2 d, and forces and torques periodic
        symmetry = Periodicity(2 * shift, n_tau=len(actuated), control_rows={
            contact.name: (contact.control_scale(), contact.cyclic_rows)})
    else:
        symmetry = MirrorSymmetry(
            mirror, shift, tau_mirror=MirrorSymmetry.torque_mirror(mirror, actuated),
            control_mirrors={contact.name: (contact.mirror_matrix(), contact.control_scale(),
                                            contact.cyclic_rows)})
    q_start = np.full(skeleton.nq, np.nan)
    q_start[tx] = 0.0
    constraints = [symmetry, BoundaryCondition("start", q=q_start)]
    arm_check = arm_trunk_check(cfg, skeleton)
    if cfg.arm_clearance and arm_check is not None:
        constraints.append(arm_check)
    # (on a planar model the legs move in two parallel planes and cannot cross, as the
    # feet's separation is left out there)
    if cfg.contact.min_shank_distance and all(contact.lateral_free):
        try:
            constraints.append(ShankClearance(skeleton.model, cfg.contact.min_shank_distance,
                                              cyclic_end=True))
        except ValueError as exc:
            raise ConfigError(f"expected a model with both shanks and ankles ({exc})",
                              file=file, key="contact.min_shank_distance") from None

    if stride:
        scale_torque_capacity(skeleton, actuated, cfg.torque_capacity, file)
    bounds = Bounds.from_skeleton(skeleton, actuated,
                                  acceleration_limit=cfg.solver.acceleration_limit)
    narrow_joint_ranges(skeleton, bounds, cfg.joint_ranges, file, twins=not stride)
    mc = cfg.measure_config()
    weights = joint_weights(skeleton, actuated, mc.joint_weights, file,
                            twins=not stride)
    forces = [contact]
    passive = None
    if cfg.passive_moments.scale > 0:
        act_names = [names[i] for i in actuated]
        legs = (riener_edrich_legs(act_names) if cfg.passive_moments.legs == "riener-edrich"
                else [])
        coupled = {d for leg in legs for d in (leg.hip, leg.knee, leg.ankle)}
        passive = PassiveMoments(PassiveMomentModel(
            names, human55_passive_joints(act_names, exclude=coupled,
                                          mtp=cfg.passive_moments.mtp),
            scale=cfg.passive_moments.scale, legs=legs))
        bounds.q_lower, bounds.q_upper = passive.model.holdable_range(
            bounds.q_lower, bounds.q_upper, skeleton.effort_limits)
        forces.append(passive)
    effort = effort_measure(cfg, weights)
    # Every term in seconds: summed as they are, so that the measure (and its optimum) does
    # not depend on the initial guess through per-term nominals; an unnormalized
    # torque-square (N^2 m^2 s) still needs them.
    terms: list[tuple[float, PerformanceMeasure]] = [(1.0, effort)]
    if cfg.contact.force_regularization > 0:
        terms.append((cfg.contact.force_regularization,
                      ContactForceSquare(contact, cfg.contact.force_time_constant)))
    if passive is not None and mc.passive_weight > 0:
        terms.append((mc.passive_weight,
                      PassiveMomentSquare(passive.model, skeleton.effort_limits)))
    if mc.acceleration_weight > 0:
        terms.append((mc.acceleration_weight, AccelerationSquare()))
    if mc.power_weight > 0:
        terms.append((mc.power_weight, PowerSquare(actuated)))
    measure = (effort if len(terms) == 1
               else WeightedSum(terms, normalize_terms=not effort.normalize))
    problem = Problem(skeleton, Horizon.fixed(2 * step_time if stride else step_time),
                      measure, constraints,
                      forces=forces, actuated=actuated, bounds=bounds)
    s = cfg.solver
    study = Study(problem, HermiteSimpson(cfg.transcription.nodes,
                                          midpoint_controls=cfg.transcription.midpoint_controls,
                                          # (a limited-memory solve uses no Hessian)
                                          block_hessian=(cfg.transcription.block_hessian
                                                         and s.hessian == "exact"),
                                          block_jacobian=cfg.transcription.block_jacobian,
                                          midpoint_smoothing=cfg.transcription.midpoint_smoothing,
                                          torque_scale_floor=cfg.transcription.torque_scale_floor,
                                          compile_derivatives=(
                                              cfg.transcription.compile_derivatives),
                                          compressed=cfg.transcription.compressed,
                                          eliminate_torques=(
                                              cfg.transcription.eliminate_torques),
                                          hessian_regularization=(
                                              cfg.transcription.hessian_regularization),
                                          log=log),
                  IpoptSolver(tolerance=s.tolerance, max_iterations=s.max_iterations,
                              hessian=s.hessian, progress_every=s.progress_every if log else 0,
                              # with the block Hessian, expanding f and g to SX costs more
                              # set-up time than it saves in evaluations
                              expand=False if cfg.transcription.block_hessian else None,
                              options={**WALK_IPOPT_OPTIONS, **cfg.solver.ipopt}),
                  restarts=cfg.solver.restarts, log=log)
    if cfg.contact.foot_separation_last and contact.separates():
        # (its rows hold at the relaxed optimum: that walk is the problem's, no second solve)
        study.relaxed_first = RelaxedFirst(
            dataclasses.replace(problem, forces=[contact.without_separation() if f is contact
                                                 else f for f in forces]),
            "without the foot separation",
            holds=lambda sol: contact.separation_margin(sol.q) >= 0.0)
    pred = WalkPrediction(cfg, skeleton, problem, study, contact, symmetry, mirror, speed,
                          step_length, step_time, body_weight, passive,
                          point_kinds={p.frame: k for p, k in zip(points, kinds, strict=True)},
                          gait_schedule=gait, arm_check=arm_check)
    # The objective's weights (its nominal, the midpoint smoothing's torque scales) from the
    # kinematic pattern, which depends on the config alone: otherwise they follow the start,
    # and predict, predict --cold and a sweep's point solved three problems whose optima
    # differed by up to 2.6 % (docs/walking.md, "Where the objective's weights come from").
    study.transcription.weight_guess = kinematic_guess(pred)
    return pred


def arm_trunk_check(cfg: WalkConfig, skeleton: Skeleton) -> BodyClearance | None:
    """The arms' clearance from the trunk (human55's ``arm_trunk_clearances`` for the
    body's stature) on this model, or None for a model without arms or not predyn's (its
    trunk's size unknown). Imposed with ``arm_clearance: true``; otherwise only measured
    (the summary's ``arm_clearance_min``). The step's end is its start's image (mirror or
    periodic), so its last point's rows are left out."""
    body = subject_body(cfg)[2]
    pairs = human55.arm_trunk_clearances(body[0]) if body is not None else []
    model = skeleton.model
    if not pairs or not all(model.existFrame(f) for p in pairs for f in p[:2]):
        if cfg.arm_clearance:
            raise ConfigError("the arms' clearance from the trunk needs predyn's human55 "
                              "model (its arms and trunk segments); set false for this model",
                              file=str(config_path(cfg)), key="arm_clearance")
        return None
    return BodyClearance(model, [Clearance(*p) for p in pairs], cyclic_end=True)


def walk_ground(cfg: WalkConfig, step_length: float) -> Ground:
    """The config's ground. A stair has one tread per step (going = step length); where its
    first nosing lies is set from the initial guess (:func:`place_stairs`)."""
    g = cfg.ground
    if g.kind == "incline":
        return InclinedPlane(float(np.radians(g.angle)))
    if g.kind == "stairs":
        return Stairs(g.rise, step_length, count=STAIR_STEPS, start=0.0)
    return FlatGround()


#: Steps of a stair the walk sees: the trailing foot's, the leading foot's, the next one.
STAIR_STEPS = 3


def step_rise(ground: Ground, step_length: float) -> float:
    """How much higher (m) the body is after one step on this ground."""
    if isinstance(ground, InclinedPlane):
        return float(step_length * np.tan(ground.angle))
    if isinstance(ground, Stairs):
        return float(ground.rise)
    return 0.0


def effort_measure(cfg: WalkConfig, weights: np.ndarray | None) -> TorqueSquare:
    """The walk's effort: of the actuators' excitations, or of the torques (see the config)."""
    kind = cfg.measure_config().kind
    if kind == "effort" and cfg.actuators.time_constant > 0:
        return ExcitationSquare(weights=weights, time_constant=cfg.actuators.time_constant)
    return TorqueSquare(weights=weights, normalize=kind == "effort")


def scale_torque_capacity(skeleton: Skeleton, actuated: np.ndarray,
                          capacity: dict[str, float], file: str) -> None:
    """Multiply the torque limit of each named actuated DOF by its factor (a stride's
    ``torque_capacity``: a weak muscle group), in the model itself, so that the bounds, the
    effort's normalization and the passive moments' holdable range all see it."""
    names = skeleton.dof_names
    act_names = [names[i] for i in actuated]
    for joint, factor in capacity.items():
        if joint not in act_names:
            raise ConfigError(f"model has no actuated joint {joint!r}", file=file,
                              key=f"torque_capacity.{joint}")
        i = names.index(joint)
        skeleton.model.effortLimit[i] = float(skeleton.model.effortLimit[i]) * factor


def joint_weights(skeleton: Skeleton, actuated: np.ndarray, given: dict[str, float] | None,
                  file: str, twins: bool = True) -> np.ndarray | None:
    """Per actuated DOF the config's ``measure.joint_weights`` (1 where not named).

    A weight applies to the named DOF and its left-right twin, like ``joint_ranges``: the step
    is its own mirror image, so a one-sided weight would act on both legs in turn anyway.
    """
    if given is None:
        return None
    names = skeleton.dof_names
    act_names = [names[i] for i in actuated]
    weights = np.ones(len(actuated))
    for joint, p in given.items():
        if joint not in act_names:
            raise ConfigError(f"model has no actuated joint {joint!r}", file=file,
                              key=f"measure.joint_weights.{joint}")
        twin = twin_name(joint) if twins else joint
        if twin != joint and twin in given and given[twin] != p:
            raise ConfigError(f"expected the same weight as its twin {twin!r} ({given[twin]:g}) "
                              f"on a symmetric step, got {p:g}", file=file,
                              key=f"measure.joint_weights.{joint}")
        for dof in {joint, twin} & set(act_names):
            weights[act_names.index(dof)] = p
    return weights


def narrow_joint_ranges(skeleton: Skeleton, bounds: Bounds,
                        ranges: dict[str, tuple[float, float]], file: str,
                        twins: bool = True) -> None:
    """Apply the config's ``joint_ranges`` (deg for rotations, m for translations) to q bounds.

    Each range must lie inside the model's own range; it applies to the DOF and (``twins``,
    a symmetric step) its twin.
    """
    names = skeleton.dof_names
    rotational = set(skeleton.rotational_dofs)
    for name, (lo, hi) in ranges.items():
        key = f"joint_ranges.{name}"
        if name not in names:
            raise ConfigError(f"model has no DOF {name!r}", file=file, key=key)
        if not lo < hi:
            raise ConfigError(f"expected [lower, upper] with lower < upper, got [{lo}, {hi}]",
                              file=file, key=key)
        for dof in {name, twin_name(name) if twins else name} & set(names):
            i = names.index(dof)
            unit = np.radians if i in rotational else (lambda x: x)
            a, b = float(unit(lo)), float(unit(hi))
            if a < bounds.q_lower[i] - 1e-9 or b > bounds.q_upper[i] + 1e-9:
                span = [bounds.q_lower[i], bounds.q_upper[i]]
                if i in rotational:
                    span = [float(np.degrees(x)) for x in span]
                raise ConfigError(f"expected a range inside the model's "
                                  f"[{span[0]:.4g}, {span[1]:.4g}] of {dof}, got "
                                  f"[{lo}, {hi}]", file=file, key=key)
            bounds.q_lower[i], bounds.q_upper[i] = a, b


# -- initial guess --------------------------------------------------------------------------
def _sagittal_dofs(cfg: WalkConfig) -> set[str]:
    """The DOF names of the sagittal model of the config's subject (its URDF names them)."""
    return set(re.findall(r'<joint name="([^"]+)" type="(?:revolute|prismatic)"',
                          human55.build_sagittal(cfg.subject.stature, cfg.subject.mass)))


def sagittal_stage_config(cfg: WalkConfig, pred: WalkPrediction,
                          log: TextIO | None = None) -> WalkConfig:
    """The same walk on the sagittal model (first stage of ``initial_guess: sagittal``).

    Its rigid foot pivots on the rearmost forefoot points (the metatarsal heads): forefoot
    points further forward (the toe tip) are left out. Loads on segments the sagittal model
    lacks are left out too (its trunk is one lumped segment).
    """
    x0 = np.asarray(pred.contact.positions(np.zeros(pred.skeleton.nq)))
    fore = [(n, x0[0, [p.frame for p in pred.contact.points].index(f"{SIDES[0]}_{n}")])
            for n in cfg.contact.forefoot_points]
    xmin = min(x for _, x in fore)
    keep = [n for n, x in fore if x <= xmin + 1e-3]
    from predyn.tasks.walk.schema import GeneratedModel

    data = cfg.model_dump()
    data["model"] = GeneratedModel(kind="sagittal")
    body = subject_body(cfg)[2]  # the 55-DOF model's body, so the stage walks the same body
    if body is None:
        raise ConfigError("the sagittal stage needs the body of the model: a URDF that predyn "
                          "generated, or subject: (or initial_guess: pattern)",
                          file=str(config_path(cfg)), key="solver.initial_guess")
    data["subject"] = {"stature": body[0], "mass": body[1]}
    data["contact"]["forefoot_points"] = keep
    data["arm_clearance"] = False  # (the sagittal model has no arms)
    data["loads"] = [ld for ld in data["loads"] if ld["segment"] in ("pelvis", "torso")]
    sagittal = _sagittal_dofs(cfg)

    def of_sagittal(per_dof: dict) -> dict:  # the entries of DOF the sagittal model has
        return {k: v for k, v in per_dof.items() if k in sagittal}

    data["joint_ranges"] = of_sagittal(data["joint_ranges"])
    if "torque_capacity" in data:  # (a stride's)
        data["torque_capacity"] = of_sagittal(data["torque_capacity"])
    weights = (data["measure"] or {}).get("joint_weights") if isinstance(
        data["measure"], dict) else None
    if weights:  # the rest do not apply there
        data["measure"]["joint_weights"] = of_sagittal(weights)
        dropped = sorted(set(weights) - sagittal)
        if dropped and log is not None:
            print(f"[stage] sagittal model: joint weights of {', '.join(dropped)} do not apply "
                  "(no such DOF)", file=log)
    data["solver"]["initial_guess"] = "pattern"
    data["name"] = f"{cfg.name or 'walk'} (sagittal stage)"
    return derived_config(cfg, data)


def derived_config(cfg: WalkConfig, data: dict) -> WalkConfig:
    """``data`` (``cfg.model_dump()`` changed) as a config of ``cfg``'s kind (a stride's is
    a stride), its paths relative to ``cfg``'s file."""
    derived = type(cfg).model_validate(data)
    derived._source = config_path(cfg)
    return derived


# -- post-processing ------------------------------------------------------------------------
def control_mirror(pred: WalkPrediction):  # noqa: ANN201
    """Mirror of the force elements' unknowns: the contact forces by
    ``PointContact.mirror_matrix`` (each point its twin's force, f_y flipped); elements
    without unknowns (passive moments) as they are."""
    P = pred.contact.mirror_matrix()

    def mirror(name: str, u: np.ndarray) -> np.ndarray:
        return P @ u if name == pred.contact.name else u.copy()

    return mirror


def add_foot_extras(pred: WalkPrediction, sol: Solution) -> dict[str, dict[str, np.ndarray]]:
    """Put ``grf_<side>`` and ``cop_<side>`` (3, M) into ``sol.extras``; return the wrench."""
    wrench = pred.contact.group_wrench(sol.q, sol.controls[pred.contact.name])
    x0 = np.asarray(pred.contact.positions(np.zeros(pred.skeleton.nq)))
    for side, w in wrench.items():
        sol.extras[f"grf_{side}"] = w["grf"]
        sol.extras[f"cop_{side}"] = w["cop"]
        # CoP in sole coordinates (m): relative to the foot's first forefoot point (on the
        # ground from foot flat to toe off), moved to where that point is at q = 0.
        ids = pred.contact.group_indices(side)
        ref = next((k for k, i in enumerate(ids)
                    if pred.point_kinds[pred.contact.points[i].frame] == "forefoot"), 0)
        shift = x0[:, ids[ref]][:, None] - w["points"][:, :, ref]
        shift[2] = 0.0
        sol.extras[f"cop_{side}_sole"] = w["cop"] + shift
    return wrench


def postprocess(pred: WalkPrediction, step: Solution, out: Path | None,
                wall_start: float, plots: bool = True) -> tuple[Solution, Solution]:
    """Extras, the cycle and the summary; write everything into ``out`` when given (the
    figures only with ``plots``)."""
    wrench = add_foot_extras(pred, step)
    if pred.is_stride:  # the stride is the cycle, its extras included
        cycle = copy.deepcopy(step)
        cycle.summary = {"of": "gait cycle (the stride)"}
    else:
        cycle = full_cycle(step, pred.mirror, pred.shift, control_mirror(pred))
        wrench = add_foot_extras(pred, cycle)
    if pred.passive is not None:  # for exports: net joint moment = tau + tau_passive
        for sol in (step, cycle):
            sol.extras[PASSIVE_EXTRA] = pred.passive.moments(sol.q, sol.v)
    step.summary.update(summarize(pred, step, cycle, time.perf_counter() - wall_start, wrench))
    if pred.is_stride:
        step.summary["asymmetry"] = asymmetry(pred, step, wrench)  # the cycle is the stride
    cycle.summary.update({k: step.summary[k] for k in (
        "speed_m_s", "step_length_m", "step_time_s", "cadence_steps_min", "dof", "nodes",
        "ground")})
    if out is not None:
        out = Path(out)
        step.summary["wall_time_s"] = time.perf_counter() - wall_start
        step.save(out)
        cycle.save(out / CYCLE_DIR)
        atomic_write_text(out / "cycle.csv", cycle.trajectory_csv())
        atomic_write_text(out / "grf.csv", grf_csv(cycle, pred.body_weight))
        if not plots:
            return step, cycle
        from predyn.viz.background import draw
        from predyn.viz.gait_plots import plot_gait

        # (in a child process inside predict's drawing block: beside the validation)
        draw(plot_gait, cycle, out, pred.body_weight, pred.config.leading, foot_outlines(pred))
    return step, cycle


def foot_outlines(pred: WalkPrediction) -> dict[str, np.ndarray]:
    """Per foot the (x, y) of its contact points at q = 0 (m): the outline of the sole."""
    x0 = np.asarray(pred.contact.positions(np.zeros(pred.skeleton.nq)))
    return {side: x0[:2, pred.contact.group_indices(side)] for side in SIDES}


def run(cfg: WalkConfig, out: Path, log: TextIO | None = sys.stdout,
        cold: bool = False, plots: bool = True, release_arms: bool = True,
        held_warm: bool = False) -> Solution:
    """Build, solve, post-process and write ``out``; return the step's solution.

    ``cold``: ignore the gait library (``initial_guess: library`` starts as ``sagittal``).
    ``plots``: draw the gait figures into ``out`` (not for the coarse mesh of a refinement,
    whose figures nobody asked for: 2 s of the sagittal walk's 5). ``release_arms``: False
    ends a walk whose arms are held first (:func:`solve_arms_held_first`) at its held solve
    (a refinement's coarse mesh, when :data:`ARMS_RELEASED_ON_FINE_MESH`). A config with
    ``transcription.first_nodes`` starts from a matching library entry on its own mesh, and
    refines from the coarse mesh (:func:`refine`) only without one. ``held_warm``: a 55-DOF
    walk started from the sagittal stage solves its held solve as a warm start from it
    (:func:`solve_arms_held_first`'s ``warm``): a route to other optima, which
    ``scripts/build_gait_library.py`` tries (its ``held-warm`` start).
    """
    t0 = time.perf_counter()
    first_nodes = cfg.transcription.first_nodes  # (below nodes: the schema checks it)
    start = cfg.solver.initial_guess
    pred = None
    if start == "library" or first_nodes is None:  # (a refinement builds its meshes' own)
        pred = build(cfg, out, log=log)  # (on the config's mesh: build reads no first_nodes)
        pred.study.name = f"{pred.skeleton.nv}-DOF model"  # names the stage in the progress
    if start == "library":
        # (a stair matches only a stair entry: see predyn.tasks.walk.library)
        gait = None if cold or (pred.is_stride and pred.mirror is None) else (
            gait_library.nearest(pred))
        if gait is not None:
            # on the config's own mesh, without a coarse one: the entry is a solved gait
            step = solve_from_library(pred, gait, out, log)
            step, _ = postprocess(pred, step, out, t0, plots)
            return step
        start = "sagittal"
    if first_nodes is not None:
        coarse = on_mesh(separation_deferred(cfg), first_nodes,
                         max(cfg.solver.tolerance, COARSE_TOLERANCE))
        return refine(cfg, run(coarse, Path(out) / COARSE_DIR, log=log, cold=True,
                               plots=False, release_arms=not ARMS_RELEASED_ON_FINE_MESH,
                               held_warm=held_warm),
                      out, log, t0, cold, plots)
    guess = kinematic_guess(pred)
    if start == "sagittal":
        stage = build(sagittal_stage_config(cfg, pred, log), Path(out) / "stage", log=log)
        stage.study.name = "sagittal stage"
        if log is not None:
            print(f"[stage] sagittal model ({stage.skeleton.nv} DOF) first", file=log)
        first = solve_from(stage, kinematic_guess(stage), None, log)
        if first.converged:
            first.summary["contact_frames"] = [p.frame for p in stage.contact.points]
            # what the sagittal model lacks (arms, neck, the frontal plane) at rest, for a
            # task the library does not match as for --cold: lent from another task's gait
            # instead, the held solve of the weights from the pattern found a poor optimum
            # at 0.85-0.95 m/s (measure 0.37-0.38 s against 0.155-0.164 s from rest;
            # docs/walking.md, Initial guess)
            guess = guess_from(pred, first)
            # (the title carries the start: see solve_from_library)
            pred.study.name = f"{pred.skeleton.nv}-DOF model from the sagittal stage"
        elif log is not None:
            print("[stage] sagittal stage did not converge; starting from the pattern",
                  file=log)
    step = solve_from(pred, guess, out, log, release_arms,
                      held_warm=held_warm and start == "sagittal" and first.converged)
    if start == "sagittal":
        step = with_earlier(step, first, "sagittal stage")
    # a walk ended at its held solve is reported as the NLP it was solved in (its measure's
    # weights, its declared arm ranges), not as the config's
    solved_in = (arms_held_prediction(pred, out, None) if step.summary.get(ARMS_HELD_KEY)
                 else pred)
    step, _ = postprocess(solved_in, step, out, t0, plots)
    return step


def solve_from_library(pred: WalkPrediction, gait: gait_library.LibraryGait,
                       out: Path | None, log: TextIO | None = None,
                       multipliers: bool = True) -> Solution:
    """The walk solved warm from the library entry ``gait`` (the nearest to its task).

    A task of the entry's NLP and measure takes the entry's multipliers (unless
    ``multipliers`` is False), its scales and its ground. On another ground the entry's
    motion is a start, but its multipliers and scales belong to another NLP (and a stride's
    NLP is not a step's).
    """
    if log is not None:
        print(f"[start] from the library gait {gait.folder.name} ({gait.speed:.2f} m/s, "
              f"step {gait.step_length:.2f} m); --cold to start without it", file=log)
    # the solve's title carries its start: the progress's estimate of the iterations left
    # comes from the last solve of the same title, and a warm start's few are no estimate
    # for a cold one's many
    pred.study.name = f"{pred.skeleton.nv}-DOF model from {gait.folder.name}"
    same_nlp = gait.same_nlp(pred)
    # the entry's multipliers for a task of its NLP and measure, nearby ones too: 1.4 m/s
    # with them 6 iterations, ~9 s; the policy measured over five nearby tasks, with them
    # 81 s in all against 83 s without (IPOPT's first perturbation then; docs/walking.md,
    # Speed)
    lam = (gait_library.library_multipliers(gait)
           if multipliers and gait.multipliers_apply(pred) else None)
    scales = gait_library.library_scale_guess(pred, gait) if same_nlp else None
    if scales is not None:
        # the NLP of the entry (and its multipliers): scaled from the same guess
        pred.study.transcription.scale_guess = scales
    # (a stride from a step entry: the step and its mirror image)
    start_guess = (stride_guess(pred, gait.solution, gait.step_length)
                   if pred.is_stride and not gait.is_stride
                   else gait_library.library_guess(pred, gait))
    kept = own_ground(pred, gait.ground) if same_nlp else None
    step = pred.study.solve(ground_start(pred, start_guess, kept), warm_start=True,
                            keep_failed=out, multipliers=lam)
    step.summary["start"] = f"library:{gait.folder.name}"
    return step


def compile_derivatives(cfg: WalkConfig, log: TextIO | None = None) -> tuple[list[Path], bool]:
    """Compile the per-point derivatives of the walk's NLP into predyn's cache (as
    ``transcription.compile_derivatives: always`` does) without solving; the libraries
    made (those the cache had are not made again), and whether the NLP now runs compiled
    ones (False: no compiler or no writable cache; each compilation and failure is told to
    ``log``).

    They depend on the model and its contact and passive elements, not on the mesh, the
    task or the measure, so every later walk of this model with ``compile_derivatives:
    auto`` (the default) loads them: human55's take ~40 s of gcc once per machine, and its
    NLP's Jacobian and Hessian then cost 3-4x less per call (docs/walking.md, Speed).
    """
    from predyn.dynamics.codegen import default_cache_dir
    from predyn.transcription import point_blocks

    before = set(default_cache_dir().glob("*.so")) if default_cache_dir().is_dir() else set()
    pred = build(with_section(cfg, "transcription", compile_derivatives="always"), None,
                 log=log)
    nlp = pred.study.transcription.transcribe(pred.problem,
                                              ground_start(pred, kinematic_guess(pred)))
    in_use = point_blocks.uses_compiled(nlp.info.get("jac_g"), nlp.info.get("hess_lag"))
    return sorted(set(default_cache_dir().glob("*.so")) - before), in_use


#: Subfolder of a walk's output with the solution on the coarse mesh of a mesh refinement.
COARSE_DIR = "coarse"


#: A refinement whose coarse mesh holds the arms first (:func:`solve_arms_held_first`, a
#: cold 55-DOF walk) releases them on the fine mesh: the coarse mesh ends at its held solve.
#: Measured on ``configs/walk.yaml`` at 24 intervals from 12, cold (docs/walking.md, Speed):
#: 34 + 33 + 28 iterations, 64.3 s, to 0.16339 s, against 34 + 33 + 29 + 23, 100.7 s, to
#: 0.16345 s with the arms released on both meshes (the same hour; the same features).
ARMS_RELEASED_ON_FINE_MESH = True


#: IPOPT tolerance of the coarse mesh of a refinement (at most the config's): the fine mesh
#: polishes it. Sagittal walk, 20 -> 50 intervals: at 1e-4 (IPOPT's own constraint
#: tolerance) 35 + 17 iterations against 44 + 20 at the config's 1e-6, the same optimum
#: (1e-3: the same 35 + 17; docs/walking.md, Speed).
COARSE_TOLERANCE = 1e-4


def with_section(cfg: WalkConfig, section: str, **keys: object) -> WalkConfig:
    """The config with these keys of its ``section`` (``transcription``, ``contact``, ...)
    changed (a copy keeps the file its paths are relative to)."""
    return cfg.model_copy(update={section: getattr(cfg, section).model_copy(update=keys)})


def separation_deferred(cfg: WalkConfig) -> WalkConfig:
    """The config of a stage before a walk's last NLP: without the foot separation when
    the config imposes it last (``contact.foot_separation_last``), else the config.

    Such a walk's last NLP solves without the rows first (:class:`~predyn.study.
    RelaxedFirst`); its earlier stages (the arms held, the coarse mesh of a refinement) are
    starts and leave them out altogether. Measured on ``configs/walk.yaml`` with
    ``foot_separation: distance`` at 24 intervals from 12, cold (docs/walking.md, Mesh
    study): with the rows last in the held stage too, the held NLP's relaxed optimum (the
    feet a fraction of a mm inside 5 cm) was no start for its rows: 32 + 39 iterations
    there, 127.6 s in all, against 79.5 s for the walk without the rows; the fine NLP took
    0 iterations after its relaxed solve both times (the first form of this function's
    change; no option brings it back).
    """
    if not cfg.contact.foot_separation_last:
        return cfg
    return with_section(cfg, "contact", foot_separation_last=False, min_foot_distance=0.0)


def on_mesh(cfg: WalkConfig, nodes: int, tolerance: float | None = None) -> WalkConfig:
    """The config on ``nodes`` intervals, without mesh refinement (``tolerance``: IPOPT's,
    instead of the config's)."""
    coarse = with_section(cfg, "transcription", nodes=nodes, first_nodes=None)
    return coarse if tolerance is None else with_section(coarse, "solver", tolerance=tolerance)


def refine(cfg: WalkConfig, coarse: Solution, out: Path, log: TextIO | None,
           t0: float, cold: bool = False, plots: bool = True) -> Solution:
    """The config's mesh solved warm from the solution on a coarser one (mesh refinement).

    The fine NLP takes its scales from the coarse solution it starts from, its objective's
    weights from the kinematic pattern (``HermiteSimpson.weight_guess``), so it is the
    direct solve's problem, conditioned by the start: the 55-DOF walk at 24 intervals from
    12 in 23 iterations (34 factorizations) against 30 (47) scaled from the pattern, to a
    lower optimum (0.16345 against 0.16370 s); the sagittal walk at 50 from 12 in 17
    against 18, the same optimum (docs/walking.md, Speed). Measured on the sagittal walk
    at 50 intervals: from 20 intervals (solved to :data:`COARSE_TOLERANCE`) 35 + 17
    iterations, 7 s wall on a 2-core AMD EPYC, the same optimum as the direct solve (260
    iterations, 38 s). A coarse solve that did not converge is not a start: the config's
    mesh is then solved from the config's own start.
    """
    if not coarse.converged:
        if log is not None:
            print("[refine] the coarse mesh did not converge; solving the mesh directly",
                  file=log)
        return run(on_mesh(cfg, cfg.transcription.nodes), out, log=log, cold=cold, plots=plots)
    if log is not None:
        print(f"[refine] {coarse.summary.get('nodes')} intervals solved; now "
              f"{cfg.transcription.nodes}, warm from that solution", file=log)
    coarse_stage = f"{coarse.summary.get('nodes')} intervals" + (
        ", the arms held" if coarse.summary.get(ARMS_HELD_KEY) else "")
    step, _ = solve_warm_from(cfg, coarse, out, log, t0, label=f"refined from {coarse_stage}",
                              plots=plots, earlier=(coarse, coarse_stage),
                              scales_from_start=True)
    return step


def solve_warm_from(cfg: WalkConfig, start: Solution, out: Path | None, log: TextIO | None,
                    t0: float, label: str | None = None, plots: bool = True,
                    earlier: tuple[Solution, str] | None = None,
                    scales_from_start: bool = False) -> tuple[Solution, Solution]:
    """The config solved warm from ``start`` (stretched to the step time), its NLP scaled
    from the kinematic pattern as a cold solve from the pattern is, or from ``start``
    itself (``scales_from_start``: a mesh refinement's, see :func:`refine`); (step, cycle).
    ``label``: the summary's ``start``; ``plots``: as :func:`postprocess`'s; ``earlier``:
    (the solve ``start`` came from, its stage name), for :func:`with_earlier`."""
    pred = build(cfg, out, log=log)
    pred.study.name = f"{pred.skeleton.nv}-DOF model, {cfg.transcription.nodes} intervals"
    pattern = None if scales_from_start else ground_start(pred, kinematic_guess(pred))
    # (placed last: a stair's ground is the one placed under this start)
    begin = ground_start(pred, start.resampled_guess(pred.horizon_time))
    pred.study = with_scales_of(pred.study, begin if pattern is None else pattern)
    # (the start's multipliers, when it has them and they fit this NLP: a sweep's
    # neighbour of the same mesh; docs/walking.md, Speed)
    step = pred.study.solve(begin, warm_start=True, keep_failed=out,
                            multipliers=start.multipliers)
    if label is not None:
        step.summary["start"] = label
    if earlier is not None:
        step = with_earlier(step, *earlier)
    return postprocess(pred, step, out, t0, plots)


#: Rise (m) of the first stair of the continuation in :func:`solve_from`.
STAIR_FIRST_RISE = 0.03


#: Declared arm ranges (deg; each for its twin too) of the first solve of a walk that does
#: not start from its own solved gait: held hanging, then released
#: (:func:`solve_arms_held_first`).
ARMS_HELD = {"left_shoulder_abduction": (-10.0, 30.0), "left_elbow_flexion": (0.0, 60.0),
             "left_shoulder_flexion": (-30.0, 30.0)}


#: Effort weight (at least) of each arm DOF below the girdle in the held solve of
#: :func:`solve_arms_held_first`: the arms priced dear there keep still while the legs and
#: trunk find their gait. Measured (docs/walking.md, Initial guess) on ``configs/walk.yaml
#: --cold``, whose arms are priced per N m (153-426 at shoulder and elbow): held at those
#: prices 41 + 20 iterations, 41 s, to 0.17346 s with the pelvis turning 50 deg; held at
#: 1000, 42 + 28 iterations, 48 s, to 0.16797 s in its own NLP (27/33 within 2 SD).
HELD_ARM_PRICE = 1000.0
#: The arm DOF the held solve leaves at the config's price: the rotations about the arm's own
#: long axes. With the elbow almost straight they move hardly any mass off their axes, so
#: the measure barely sees them. Held dear on the coarse mesh, they stayed where the start put
#: them, and the fine solve spent its last iterations turning them 20-35 deg: 63
#: factorizations against 52 when the coarse mesh turns them too, the same gait
#: (docs/walking.md, Speed).
HELD_AT_CONFIG_PRICE = ("left_shoulder_rotation", "left_elbow_pronation")


def arms_held_config(cfg: WalkConfig, both_sides: bool = False) -> WalkConfig:
    """The config with the arms held by :data:`ARMS_HELD` (the config's own ranges of those
    DOF kept) and priced at least :data:`HELD_ARM_PRICE` each, but for the long-axis
    rotations (:data:`HELD_AT_CONFIG_PRICE`); ``both_sides``: named for the right arm too (a
    stride's ranges have no twins)."""
    ranges = dict(ARMS_HELD)
    if both_sides:
        ranges |= {twin_name(k): v for k, v in ARMS_HELD.items()}
    data = cfg.model_dump()
    data["joint_ranges"] = {**{k: list(v) for k, v in ranges.items()}, **data["joint_ranges"]}
    if isinstance(data["measure"], dict):  # (a measure of several terms keeps its weights)
        weights = data["measure"].get("joint_weights") or {}
        for left in human55.arm_below_girdle("left"):
            if left in HELD_AT_CONFIG_PRICE:
                continue
            # both sides named, with one weight: a walk's weights act on twins too
            price = max(float(weights.get(left, weights.get(twin_name(left), 1.0))),
                        HELD_ARM_PRICE)
            weights |= {left: price, twin_name(left): price}
        data["measure"]["joint_weights"] = weights
    return derived_config(cfg, data)


def arms_held_prediction(pred: WalkPrediction, out: Path | None,
                         log: TextIO | None) -> WalkPrediction:
    """``pred``'s walk with the arms held (:func:`arms_held_config`; both arms of a stride),
    its solve titled so in the progress."""
    held = build(arms_held_config(separation_deferred(pred.config), both_sides=pred.is_stride),
                 out, log=log)
    held.study.name = f"{pred.study.name or 'walk'}, the arms held"
    return held


#: Summary key of a walk's solution that ended at its held solve (``release=False`` of
#: :func:`solve_arms_held_first`): the arms held, in the held NLP.
ARMS_HELD_KEY = "arms_held"


def solve_arms_held_first(pred: WalkPrediction, guess, out: Path | None,  # noqa: ANN001
                          log: TextIO | None, release: bool = True,
                          warm: bool = False) -> Solution:
    """The walk from a guess that is not a solved gait of its task (the sagittal stage's
    motion, the arms at rest): solved first with the arms held hanging (:data:`ARMS_HELD`,
    declared ranges) and priced dear (:data:`HELD_ARM_PRICE`), then, warm from that, as the
    config says.

    From such a start the 55-DOF iterates fling the arms and end in a poor optimum.
    Measured (docs/walking.md, Initial guess) on ``configs/walk.yaml --cold``, the arms at
    rest: unheld 198 iterations to 0.26147 s, the arms abducted to 93° and the feet 0.40 m
    apart; held at :data:`HELD_ARM_PRICE`, then released, 33 + 29 iterations to the
    library entry's optimum (at 0.9 m/s, no library match: 51 + 31). Nothing of the hold
    stays in the problem. A held solve that does not converge is not a start: the walk is
    then solved from the guess directly. ``release`` False returns the held solve itself
    (its summary's :data:`ARMS_HELD_KEY` true): a start for another mesh, which releases
    the arms there.

    ``warm``: the guess is a solved gait (the sagittal stage's), and the held solve starts
    from it as a warm start does (``Study.solve(warm_start=True)``: mu = 1e-6, the unknowns
    kept near the bounds the guess has them at) instead of from mu = 0.1, which first pushes
    the solved motion away from its bounds. Measured (docs/walking.md, Results): on
    ``configs/walk.yaml`` it ends at a lower optimum, 0.15837 s against 0.15948 (at 1.4 m/s
    0.17149 against 0.17496), 28/33 features within 2 SD against 26, in about the same time;
    on ``walk_fast.yaml`` the held solve had not converged after 176 iterations. So it is
    not the default: the library build tries it (``run(held_warm=True)``).
    """
    held = arms_held_prediction(pred, out, log)
    if log is not None:
        print("[stage] the arms held hanging first (declared ranges), then released"
              + ("" if release else " on the next mesh"), file=log)
    first = held.study.solve(ground_start(held, guess), warm_start=warm)
    if not first.converged:
        if log is not None:
            print("[stage] the held solve did not converge; solving with the arms free",
                  file=log)
        return with_earlier(pred.study.solve(ground_start(pred, guess), keep_failed=out),
                            first, "the arms held")
    if not release:
        first.summary[ARMS_HELD_KEY] = True
        return first
    return with_earlier(pred.study.solve(ground_start(pred, first.resampled_guess(
        pred.horizon_time)), warm_start=True, keep_failed=out), first, "the arms held")


def solve_from(pred: WalkPrediction, guess, out: Path | None,  # noqa: ANN001 - GuessProvider
               log: TextIO | None, release_arms: bool = True,
               held_warm: bool = False) -> Solution:
    """Solve the walk from a level-ground guess that is not a solved gait of the task (the
    pattern or a sagittal stage's motion); a stair by continuation in its rise.

    Measured on the sagittal model: the 0.17 m stair from the level gait pattern ends
    locally infeasible (676 iterations), while a 0.03 m stair solves from it and the 0.17 m
    stair from that (130 + 153 iterations). The first stage is the same walk on a stair of
    :data:`STAIR_FIRST_RISE`. A model with human55's arms, on other ground than a stair, is
    solved by :func:`solve_arms_held_first` (``release_arms``: its ``release``;
    ``held_warm``, the guess a solved gait's motion: its ``warm``).
    """
    g = pred.config.ground
    if g.kind != "stairs" and set(ARMS_HELD) <= set(pred.skeleton.dof_names):
        return solve_arms_held_first(pred, guess, out, log, release=release_arms,
                                     warm=held_warm)
    if g.kind == "stairs" and g.rise > STAIR_FIRST_RISE:
        low = pred.config.model_copy(update={"ground": g.model_copy(
            update={"rise": STAIR_FIRST_RISE})})
        low_pred = build(low, out, log=log)
        low_pred.study.name = f"{pred.study.name or 'walk'} on a {STAIR_FIRST_RISE:g} m stair"
        if log is not None:
            print(f"[stage] a {STAIR_FIRST_RISE:g} m stair first, then {g.rise:g} m", file=log)
        first = low_pred.study.solve(ground_start(low_pred, guess))
        stage = f"a {STAIR_FIRST_RISE:g} m stair"
        if first.converged:
            return with_earlier(pred.study.solve(ground_start(pred, first.resampled_guess(
                pred.horizon_time)), keep_failed=out, warm_start=True), first, stage)
        if log is not None:
            print("[stage] the low stair did not converge; solving the stair directly",
                  file=log)
        return with_earlier(pred.study.solve(ground_start(pred, guess), keep_failed=out),
                            first, stage)
    return pred.study.solve(ground_start(pred, guess), keep_failed=out)


def stride_guess(pred: WalkPrediction, step: Solution, step_length: float):  # noqa: ANN201
    """A stride's start from a solved step of ``step_length`` (m): the step and its mirror
    image (the gait cycle), stretched to the stride's time."""
    shift = np.zeros(pred.skeleton.nq)
    shift[pred.skeleton.dof_names.index("pelvis_tx")] = step_length
    cycle = full_cycle(step, pred.mirror, shift, control_mirror(pred))
    return cycle.resampled_guess(pred.horizon_time)


def own_ground(pred: WalkPrediction, solved: dict | None) -> Ground | None:
    """The ground a start was solved on (its ``Ground.describe()``) when it is the walk's
    ground: to keep for that start (:func:`ground_start`). None otherwise."""
    if solved is None or not same_ground(solved, pred.contact.ground.describe()):
        return None
    return ground_from_description(solved)


def ground_start(pred: WalkPrediction, provider,  # noqa: ANN001, ANN201 - a GuessProvider
                 ground: Ground | None = None):
    """A guess made for the walk's ground: a stair placed under its feet (or ``ground``, the
    very ground the start was solved on, kept: a stair placed again would lie a few mm
    elsewhere, another NLP than the start's), then the guess lifted onto the ground (on flat
    ground the guess as it is)."""
    if ground is not None:
        pred.contact.ground = ground
    else:
        place_stairs(pred, provider)
    return on_ground(pred, provider)


def report(solution: Solution) -> str:
    """One line for the terminal."""
    s = solution.summary
    grf = s.get("vertical_grf_bw", {})
    earlier = s.get("earlier_solves", [])
    iterations = f"{solution.iterations} iterations, {solution.solve_time_s:.1f} s solve"
    if earlier:
        total = sum(e["iterations"] for e in earlier) + solution.iterations
        solve = sum(e["solve_time_s"] for e in earlier) + solution.solve_time_s
        stages = ", ".join(f"{e['stage']} {e['iterations']}" for e in earlier)
        iterations = (f"{total} iterations in {len(earlier) + 1} solves ({stages}, the last "
                      f"{solution.iterations}), {solve:.1f} s solve")
    if s.get("relaxed_rows_hold"):
        iterations += (f" (the last solved {s['relaxed_rows_hold']}: the rows it leaves out "
                       "hold there)")
    return (("converged" if solution.converged else "NOT converged") + f" ({solution.status}); "
            f"{iterations}, "
            f"{s.get('wall_time_s', float('nan')):.1f} s wall; {s.get('dof')} DOF, "
            f"{s.get('nodes')} intervals; {s.get('speed_m_s', 0):.2f} m/s, step "
            f"{s.get('step_length_m', 0):.2f} m in {s.get('step_time_s', 0):.3f} s "
            f"({s.get('cadence_steps_min', 0):.0f} steps/min); vertical GRF peaks "
            f"{grf.get('loading_peak', float('nan')):.2f} / "
            f"{grf.get('push_off_peak', float('nan')):.2f} BW, valley "
            f"{grf.get('valley', float('nan')):.2f} BW; "
            f"EOM residual {s.get('dynamics_residual', float('nan')):.1e} N m"
            + arm_warning(s.get("arm_clearance_min"))
            + legs_warning(s.get("shank_distance_min_m")))


#: ``arm_clearance_min`` below which the report says an arm is inside the trunk (the rows
#: hold at the collocation points; between them the fine grid may dip a little below 1)
ARM_INSIDE = 0.95


def below_warning(value: float | None, least: float, words: str) -> str:
    """``"; " + words.format(value)`` when ``value`` is known and below ``least``, else ''."""
    return "" if value is None or value >= least else "; " + words.format(value)


def arm_warning(clearance: float | None) -> str:
    """The report's words on the arms' clearance from the trunk ('' when clear or unknown)."""
    return below_warning(clearance, ARM_INSIDE, "an arm passes through the trunk "
                         "(arm_clearance_min {:.2f} < 1; arm_clearance: true keeps the arms out)")


#: ``shank_distance_min_m`` (m) below which the report says the legs pass through each
#: other: the shanks' axes that close put one inside the other whatever their radii (the
#: drawn shank is 4.9 cm in radius); rows at 5 cm (contact.min_shank_distance) dip to ~3.8
#: cm between collocation points on walk_fast
LEGS_CROSS = 0.02


def legs_warning(distance: float | None) -> str:
    """The report's words on the shanks' least distance ('' when apart or unknown)."""
    return below_warning(distance, LEGS_CROSS, "the legs pass through each other (the shanks' "
                         "axes {:.3f} m apart; contact.min_shank_distance keeps them apart)")


def interpolate_controls(sol: Solution, times: np.ndarray, name: str) -> np.ndarray:
    """A force element's unknowns at ``times`` (quadratic interpolant), for views."""
    return interpolate_quadratic(times, sol.t, sol.controls[name])


def predict(cfg: WalkConfig, out: Path | None = None, start: Solution | None = None,
            log: TextIO | None = None) -> Predicted:
    """:func:`predyn.studies.point.predict` of a walk or stride config (its point predictor
    in ``TASKS``): as ``predyn predict`` runs it, or warm-started from ``start`` with the
    NLP's scales from the cold guess (:func:`~predyn.study.with_scales_of`)."""
    t0 = time.perf_counter()
    if start is None and cfg.solver.initial_guess != "pattern" and out is not None:
        # the config's own start (sagittal stage, or the gait library) as predict runs it
        step = run(cfg, out, log=log)
        return Predicted(step, cycle=Solution.load(Path(out) / CYCLE_DIR))
    if start is not None:
        step, cycle = solve_warm_from(cfg, start, out, log, t0)
        return Predicted(step, cycle=cycle)
    pred = build(cfg, out, log=log)
    step = pred.study.solve(ground_start(pred, kinematic_guess(pred)), keep_failed=out)
    step, cycle = postprocess(pred, step, out, t0)
    return Predicted(step, cycle=cycle)
