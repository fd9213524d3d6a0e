"""Schema of a walking prediction (``task: walk``): one step of steady, symmetric gait.

Only what is available information goes here: the subject, the walking speed and step length
(or either with the step time), the contact schedule's event fractions, carried loads. Every
value is checked against what people do (adults walk at ~0.5-2.0 m/s, preferred 1.2-1.4 m/s,
steps of 0.4-1.0 m); anything else is a :class:`~predyn.errors.ConfigError` naming the key.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from predyn.config.base import (
    BoundValue,
    Count,
    Flag,
    Iterations,
    PositiveFloat,
    Real,
    SolverConfigBase,
    Strict,
    Tolerance,
    TranscriptionConfigBase,
    Weight,
)
from predyn.skeleton.anthropometry import MASS_RANGE, STATURE_RANGE

#: Plausible walking (beyond ~2.5 m/s people run; below 0.3 m/s they shuffle).
SPEED_RANGE = (0.3, 2.5)  # m/s
STEP_LENGTH_RANGE = (0.2, 1.2)  # m
STEP_TIME_RANGE = (0.25, 1.5)  # s
DEFAULT_SPEED = 1.3  # m/s
DEFAULT_STEP_LENGTH = 0.68  # m (Murray et al.: women 0.66 m, men 0.79 m)
#: Going (tread depth) of stairs people climb step over step (building codes: >= 0.25-0.28 m).
STAIR_GOING_RANGE = (0.25, 0.40)  # m


class GeneratedModel(Strict):
    """Regenerate the model for the subject's stature and mass."""

    kind: Literal["human55", "sagittal"]


class SubjectConfig(Strict):
    """The subject: the ranges are those of the model generator (``anthropometry``)."""

    stature: Annotated[Real, Field(ge=STATURE_RANGE[0], le=STATURE_RANGE[1])] = 1.75  # m
    mass: Annotated[Real, Field(ge=MASS_RANGE[0], le=MASS_RANGE[1])] = 75.0  # kg


class ScheduleConfig(Strict):
    """Contact events as fractions of the gait cycle from heel strike of the same foot."""

    foot_flat: Annotated[Real, Field(ge=0.0, lt=0.5)] = 0.08
    heel_off: Annotated[Real, Field(gt=0.0, lt=0.5)] = 0.31
    toe_off: Annotated[Real, Field(gt=0.5, lt=0.75)] = 0.60

    @model_validator(mode="after")
    def _order(self) -> ScheduleConfig:
        if not self.foot_flat < self.heel_off:
            raise ValueError(f"foot_flat ({self.foot_flat}) < heel_off ({self.heel_off})")
        return self


class ContactConfig(Strict):
    mu: Annotated[Real, Field(gt=0.0, le=2.0)] = 0.8
    #: contact frames per foot without the side prefix (``left_heel``, ``right_heel``, ...)
    heel_points: list[str] = ["heel"]
    forefoot_points: list[str] = ["met1", "met5", "toe"]
    schedule: ScheduleConfig = ScheduleConfig()
    #: minimum height of the swing foot's points in mid-swing (m)
    clearance: Annotated[Real, Field(ge=0.0, le=0.1)] = 0.015
    #: weight of the contact-force regularization next to the effort (see ContactForceSquare)
    force_regularization: Weight = 1e-2
    #: time constant t_c (s) of its force-rate term (see ContactForceSquare; 0: off)
    force_time_constant: Annotated[Real, Field(ge=0.0, le=0.2)] = 0.0
    #: least distance (m; 0: not imposed) between every left-foot and every right-foot point,
    #: as ``foot_separation`` measures it: the legs cannot pass through each other
    min_foot_distance: Annotated[Real, Field(ge=0.0, le=0.3)] = 0.05
    #: least distance (m; 0: not imposed) between the two shanks' axes, knee to ankle, at
    #: every collocation point and in every NLP of the walk (``predyn.task.constraints.
    #: shank_clearance``): the swing leg cannot pass through the stance leg above the feet
    min_shank_distance: Annotated[Real, Field(ge=0.0, le=0.3)] = 0.0
    #: ``lateral``: every left-foot point that far to the left of every right-foot point, at
    #: every collocation point (a floor on the step width too: the feet's inner edges that
    #: far apart in double support); ``distance``: the points' distance in space, so feet
    #: apart fore-aft need no lateral gap (docs/walking.md, Mesh study); ``horizontal``:
    #: their distance in the ground's plane, so a lifted foot cannot pass over the other
    foot_separation: Literal["lateral", "distance", "horizontal"] = "lateral"
    #: impose the separation last: the walk's NLP is solved first without its rows, then
    #: with them, warm from that solution and its multipliers (``predyn.study.
    #: RelaxedFirst``); where the feet stay apart anyway that walk is the solution (the rows
    #: hold there: no second solve; earlier stages leave the rows out; docs/walking.md,
    #: Mesh study: IPOPT's path with the rows from the start ends in a wider-stepping,
    #: costlier optimum)
    foot_separation_last: Flag = False

    def separation_record(self) -> dict[str, object]:
        """The separation rows as a walk's summary records them (the library compares
        them before it hands an entry's multipliers to a task): kind, least distance (m;
        0: none), whether imposed last, and the shanks' least distance where imposed."""
        record = {"kind": self.foot_separation,
                  "min_distance_m": float(self.min_foot_distance),
                  "last": bool(self.foot_separation_last)}
        if self.min_shank_distance:  # (walks without it record what they did before)
            record["min_shank_distance_m"] = float(self.min_shank_distance)
        return record


class PassiveConfig(Strict):
    """Passive joint moments (``predyn.skeleton.passive``): published limit torques and damping."""

    #: factor on every published coefficient (1: as published; 0: no passive moments)
    scale: Annotated[Real, Field(ge=0.0, le=10.0)] = 1.0
    #: hip, knee and ankle flexion: ``riener-edrich`` (coupled whole-joint moments of
    #: muscles and ligaments, Riener & Edrich 1999) or ``anderson`` (limit torques of
    #: Anderson & Pandy 1999 as PredSim uses them next to its muscles)
    legs: Literal["riener-edrich", "anderson"] = "riener-edrich"
    #: the toe (MTP) joint's spring and damper (``predyn.skeleton.passive.MTP_JOINTS``):
    #: ``dhondt2024`` (1 N m/rad, 0.1 N m s/rad: the joint's own, D'Hondt et al. 2024) or
    #: ``falisse2022`` (25 N m/rad, 2 N m s/rad: the plantar fascia lumped in, Falisse et
    #: al. 2022). Spelled out here, not imported: config loading does not import CasADi
    mtp: Literal["dhondt2024", "falisse2022"] = "dhondt2024"


class ActuatorConfig(Strict):
    """First-order torque actuators; the effort is that of their excitations."""

    #: activation time constant (s; PredSim: 0.035). 0: the effort is on the torques.
    time_constant: Annotated[Real, Field(ge=0.0, le=0.2)] = 0.035


class GroundConfig(Strict):
    """The ground walked on (``predyn.task.contact.ground``).

    ``flat``: the floor; ``incline``: a plane rising at ``angle`` degrees along the walking
    direction (negative: downhill); ``stairs``: a stair of ``rise`` (m) per step with one
    tread per step (its going is the step length), climbed step over step.
    """

    kind: Literal["flat", "incline", "stairs"] = "flat"
    #: incline: slope (deg; ramps are walked up to ~10-15 deg, ADA ramps <= 4.8 deg)
    angle: Annotated[Real, Field(ge=-15.0, le=15.0)] | None = None
    #: stairs: height of each step (m; building codes: 0.10-0.20 m, typically ~0.17 m)
    rise: Annotated[Real, Field(gt=0.0, le=0.25)] | None = None

    @model_validator(mode="after")
    def _keys_of_kind(self) -> GroundConfig:
        if self.kind == "incline" and self.angle is None:
            raise ValueError("an incline needs angle (deg)")
        if self.kind == "stairs" and self.rise is None:
            raise ValueError("stairs need rise (m)")
        if self.kind != "incline" and self.angle is not None:
            raise ValueError(f"angle only with kind: incline (kind is {self.kind})")
        if self.kind != "stairs" and self.rise is not None:
            raise ValueError(f"rise only with kind: stairs (kind is {self.kind})")
        return self


class LoadConfig(Strict):
    segment: str
    mass: Annotated[Real, Field(gt=0, le=150.0)]  # kg
    offset: tuple[Real, Real, Real] = (0.0, 0.0, 0.0)  # m, segment frame


class WalkMeasureConfig(Strict):
    """``effort``: sum (tau_i / tau_max_i)^2 integrated; ``torque-square``: sum tau_i^2.

    ``joint_weights`` p_i >= 0 multiply each DOF's term (default 1). A weight applies to the
    named DOF and to its left-right twin (the step is symmetric); naming both with different
    weights is an error.
    """

    kind: Literal["effort", "torque-square"] = "effort"
    joint_weights: dict[str, Weight] | None = None
    #: weight of the elastic passive moments' cost next to the effort (each over its DOF's
    #: torque limit, see PassiveMomentSquare; 0: passive moments are free)
    passive_weight: Weight = 0.0
    #: weight of the joint accelerations' cost next to the effort (see AccelerationSquare)
    acceleration_weight: Weight = 0.0
    #: weight of the actuators' squared mechanical power next to the effort (see
    #: PowerSquare; 0: off, as in every shipped config: docs/walking.md, Results)
    power_weight: Weight = 0.0


class WalkTranscriptionConfig(TranscriptionConfigBase):
    nodes: Annotated[Count, Field(ge=4, le=200)] = 20
    #: tau and contact forces at interval midpoints: "linear" (mean of the nodes) or "free"
    midpoint_controls: Literal["free", "linear"] = "free"
    #: weight of the penalty on free midpoint controls leaving the mean of their nodes
    #: (HermiteSimpson's midpoint_smoothing; 0: off)
    midpoint_smoothing: Weight = 1.0
    #: assemble the exact Hessian and the constraints' Jacobian from the per-point ones of the
    #: inverse dynamics, contact forces, passive moments and frame positions (the same
    #: matrices, cheaper; see HermiteSimpson)
    block_hessian: Flag = True
    block_jacobian: Flag = True
    #: run those per-point derivatives as compiled C, cached on disk once per machine:
    #: "auto" when they compile in a few seconds (the sagittal model's, ~3 s; human55's take
    #: ~35 s: those only when a run with "always" left them in the cache), "always",
    #: "never" (HermiteSimpson's compile_derivatives)
    compile_derivatives: Literal["auto", "always", "never"] = "auto"
    #: least scale of each torque and its equation-of-motion row, as a fraction of the
    #: torque limit (HermiteSimpson's torque_scale_floor)
    torque_scale_floor: Annotated[Real, Field(ge=1e-3, le=1.0)] = 1e-3
    #: mesh refinement: solve on this many intervals first (from the config's start), then
    #: on ``nodes`` warm from that solution (None: on ``nodes`` at once; docs/walking.md)
    first_nodes: Annotated[Count, Field(ge=4, le=200)] | None = None
    #: compressed Hermite-Simpson: the midpoint states are expressions of their nodes, not
    #: unknowns (HermiteSimpson's compressed; joint ranges then hold at the nodes only)
    compressed: Flag = False
    #: the joint torques as the inverse dynamics' expressions, not unknowns: only the
    #: unactuated rows of the equations of motion stay constraints, the torque limits are
    #: not imposed (HermiteSimpson's eliminate_torques; docs/walking.md, Speed)
    eliminate_torques: Flag = False
    #: epsilon of a Levenberg-Marquardt term epsilon I in the block Hessian IPOPT is given
    #: (HermiteSimpson's hessian_regularization; 0: the exact Hessian)
    hessian_regularization: Annotated[Real, Field(ge=0.0, le=1.0)] = 0.0

    @model_validator(mode="after")
    def _torques_of_their_own(self) -> WalkTranscriptionConfig:
        if self.eliminate_torques and self.midpoint_controls == "linear":
            raise ValueError("eliminate_torques needs midpoint_controls: free (an eliminated "
                             "torque's midpoint is the dynamics' value, not its nodes' mean)")
        if self.hessian_regularization > 0 and not self.block_hessian:
            raise ValueError("hessian_regularization needs block_hessian: true (the term is "
                             "added to the block Hessian; CasADi's own has none)")
        return self


class WalkSolverConfig(SolverConfigBase):
    """The shared solver keys, with a walk's defaults (tolerance 1e-6, at most 1000
    iterations), and the walk's own."""

    tolerance: Tolerance = 1e-6
    max_iterations: Iterations = 1000
    #: joint acceleration bound (rad/s^2 and m/s^2), see docs/walking.md
    acceleration_limit: Annotated[Real, Field(gt=0, le=1e6)] = 200.0
    #: "pattern": the kinematic gait pattern; "sagittal": solve the walk on the sagittal
    #: model first (from the pattern) and start from its motion (see docs/walking.md);
    #: "library": warm-start from the nearest solved gait shipped with predyn
    #: (predyn.tasks.walk.library), else as "sagittal"
    initial_guess: Literal["pattern", "sagittal", "library"] = "pattern"
    #: restarts from the last iterate when IPOPT's line search fails near a feasible point
    #: (see predyn.study.Study)
    restarts: Annotated[Count, Field(ge=0, le=10)] = 2


class WalkConfig(Strict):
    task: Literal["walk"]
    name: str | None = None
    model: str | GeneratedModel = "../models/human55.urdf"
    subject: SubjectConfig = SubjectConfig()
    speed: PositiveFloat | None = None  # m/s
    step_length: PositiveFloat | None = None  # m
    step_time: PositiveFloat | None = None  # s
    leading: Literal["left", "right"] = "right"
    contact: ContactConfig = ContactConfig()
    ground: GroundConfig = GroundConfig()
    loads: list[LoadConfig] = []
    passive_moments: PassiveConfig = PassiveConfig()
    actuators: ActuatorConfig = ActuatorConfig()
    #: keep the arms outside the trunk: elbow and wrist outside the drawn trunk segments
    #: (human55's ``arm_trunk_clearances``; BodyClearance), a constraint at every point.
    #: Off by default: the shipped walks swing an elbow through the trunk, and with it on
    #: they carry the arms behind the back and the cold path stalls (docs/walking.md,
    #: Physiology); the summary's ``arm_clearance_min`` measures it either way
    arm_clearance: Flag = False
    #: joint ranges narrower than the model's, in degrees (rotations) or metres
    #: (translations): declared information about the task, e.g. arms at the sides. Each
    #: applies to the named DOF and to its left-right twin (the step is symmetric).
    joint_ranges: dict[str, tuple[BoundValue, BoundValue]] = {}
    measure: Literal["effort", "torque-square"] | WalkMeasureConfig = "effort"
    transcription: WalkTranscriptionConfig = WalkTranscriptionConfig()
    solver: WalkSolverConfig = WalkSolverConfig()

    def gait(self) -> tuple[float, float, float]:
        """(speed m/s, step length m, step time s) from the two given (defaults fill in)."""
        v, L, T = self.speed, self.step_length, self.step_time
        if T is None:
            v = DEFAULT_SPEED if v is None else v
            L = DEFAULT_STEP_LENGTH if L is None else L
            return v, L, L / v
        if v is not None and L is None:
            return v, v * T, T
        L = DEFAULT_STEP_LENGTH if L is None else L
        return L / T, L, T

    def semantic_errors(self) -> list[tuple[str, str]]:
        errors = []
        # keys that would otherwise be ignored without a word
        passive_weight = self.measure_config().passive_weight
        if passive_weight > 0 and self.passive_moments.scale == 0:
            errors.append(("measure.passive_weight", f"a cost of the passive moments needs "
                                                     f"them in the model (passive_moments."
                                                     f"scale > 0); got passive_weight "
                                                     f"{passive_weight:g} with scale 0"))
        first, nodes = self.transcription.first_nodes, self.transcription.nodes
        if first is not None and first >= nodes:
            errors.append(("transcription.first_nodes", f"expected fewer intervals than "
                                                        f"nodes ({nodes}) for the coarse mesh "
                                                        f"solved first, got {first}"))
        if None not in (self.speed, self.step_length, self.step_time):
            errors.append(("step_time", "give two of speed, step_length, step_time, not all "
                                        "three"))
            return errors
        v, L, T = self.gait()
        if self.ground.kind == "stairs" and not STAIR_GOING_RANGE[0] <= L <= STAIR_GOING_RANGE[1]:
            errors.append(("step_length", f"expected a step length (the stair's going, one "
                                          f"tread per step) in [{STAIR_GOING_RANGE[0]}, "
                                          f"{STAIR_GOING_RANGE[1]}] m on stairs, got {L:.3g} m"))
            return errors
        for key, x, (lo, hi), unit, what in (
                ("speed", v, SPEED_RANGE, "m/s", "people walk at 0.5-2.0 m/s, preferred "
                                                "1.2-1.4 m/s; above ~2.5 m/s they run"),
                ("step_length", L, STEP_LENGTH_RANGE, "m", "adult steps are ~0.4-1.0 m "
                                                         "(Murray: 0.66-0.79 m)"),
                ("step_time", T, STEP_TIME_RANGE, "s", "adults take ~90-135 steps/min, "
                                                     "i.e. 0.45-0.65 s per step")):
            if not lo <= x <= hi:
                given = key if getattr(self, key) is not None else (
                    "speed" if self.speed is not None else "step_length")
                errors.append((given, f"expected a walking {key.replace('_', ' ')} in "
                                      f"[{lo}, {hi}] {unit} ({what}), got {x:.3g} {unit}"))
                break
        return errors

    def measure_config(self) -> WalkMeasureConfig:
        if isinstance(self.measure, str):
            return WalkMeasureConfig(kind=self.measure)
        return self.measure

    def joint_weights(self) -> dict[str, float]:
        """The measure's per-DOF weights as declared ({} without any)."""
        return dict(self.measure_config().joint_weights or {})

    def condition(self) -> dict[str, object]:
        """What the task declares about the body beyond its numbers (speed, step, subject)
        and its ground, as a walk's summary records it and the gait library matches it:
        the task when it is not a step, the carried loads, the declared joint ranges; {} for
        a plain step. JSON values (lists, floats), so that a recorded one compares equal."""
        out: dict[str, object] = {}
        if self.task != "walk":
            out["task"] = self.task
        if self.loads:
            out["loads"] = [{"segment": load.segment, "mass": float(load.mass),
                             "offset": [float(x) for x in load.offset]} for load in self.loads]
        if self.joint_ranges:
            out["joint_ranges"] = {k: [float(lo), float(hi)]
                                   for k, (lo, hi) in sorted(self.joint_ranges.items())}
        return out
