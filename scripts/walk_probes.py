"""The walk probes of docs/walking.md: one-off changes of the model, not shipped, each a real
prediction (or a figure of one), so that the docs' probe figures come from a command.

    python scripts/walk_probes.py ankle-bound [--out DIR]      # sagittal, ankle bound +35 deg
    python scripts/walk_probes.py hip-rotation [--out DIR]     # 55 DOF, clinical hip-rotation stops
    python scripts/walk_probes.py spine-rotation-cost [--out DIR]  # 55 DOF, spine rotations free
    python scripts/walk_probes.py free-moment DIR              # the feet's free moment of a walk
    python scripts/walk_probes.py yaw-momentum DIR             # angular momentum about the
                                                               # vertical, by segment group
    python scripts/walk_probes.py soft-leg-stops [--out DIR]   # 55 DOF, leg ranges ended by
                                                               # the passive moments only
    python scripts/walk_probes.py turn-cost [--out DIR]        # 55 DOF, what the pelvis turn
                                                               # saves, by joint group
    python scripts/walk_probes.py mtp-spring-cost [--out DIR]  # 55 DOF, the passive cost
                                                               # without the MTP spring
    python scripts/walk_probes.py mtp-stiffness [--out DIR]    # sagittal model with toes,
                                                               # the MTP spring's sources
    python scripts/walk_probes.py effort-split DIR1 DIR2       # effort and passive cost of
                                                               # two walks, per DOF
    python scripts/walk_probes.py power-from DIR [--out DIR]   # 55 DOF, the power cost,
                                                               # warm from a walk folder
    python scripts/walk_probes.py arms-down-from DIR [--out DIR]  # 55 DOF, the arms held
                                                               # and released, from a folder
    python scripts/walk_probes.py arm-weights [--out DIR]      # 55 DOF, the arms' effort
                                                               # priced x100 and x1000
    python scripts/walk_probes.py force-rate [--out DIR]       # 55 DOF, the contact force
                                                               # rate priced (t_c 0.035-0.2 s)
    python scripts/walk_probes.py shoulder-bound [--out DIR]   # 55 DOF, the shoulders'
                                                               # adduction bound at -5 deg
    python scripts/walk_probes.py toe-price [--out DIR]        # 55 DOF, the toe's actuator
                                                               # priced per N m as the arms'
    python scripts/walk_probes.py feet-between-nodes DIR       # contact heights between
                                                               # nodes, the feet's gaps, |q''|
    python scripts/walk_probes.py leg-distance DIR             # how close the shanks,
                                                               # knees and ankles come
    python scripts/walk_probes.py vgrf-maxima DIR              # where (% of the cycle) a
                                                               # compared walk's vGRF peaks
    python scripts/walk_probes.py at-bounds DIR                # the DOF of a walk that
                                                               # reach their NLP bounds
    python scripts/walk_probes.py heel-off [--out DIR]         # 55 DOF, the schedule's heel
                                                               # off earlier and later
    python scripts/walk_probes.py girdle-weights [--out DIR]   # 55 DOF, the clavicles'
                                                               # effort priced lower
    python scripts/walk_probes.py girdle-load DIR              # the clavicle torque that
                                                               # holds the arm, posed/hanging
    python scripts/walk_probes.py girdle-spring [--out DIR]    # 55 DOF, the clavicles
                                                               # held up by a spring
    python scripts/walk_probes.py hip-rotation-spring [--out DIR]  # 55 DOF, the hips'
                                                               # rotation on a spring
    python scripts/walk_probes.py spine-rotation-spring [--out DIR]  # 55 DOF, the trunk's
                                                               # twist on its measured spring
    python scripts/walk_probes.py work-cost [--out DIR]        # 55 DOF, the power cost
                                                               # as metabolic-like work
    python scripts/walk_probes.py yaw-chain DIR                # pelvis, thorax and head
                                                               # yaw of a walk
    python scripts/walk_probes.py arm-clearance DIR            # where a walk's elbows and
                                                               # wrists enter the trunk
    python scripts/walk_probes.py carried-arms [--out DIR]     # 55 DOF, the girdle on a
                                                               # spring, the arms priced
    python scripts/walk_probes.py arm-actuators [--out DIR]    # 55 DOF, the arms below the
                                                               # girdle priced x100-x3000
    python scripts/walk_probes.py power-weights [--out DIR]    # 55 DOF, the power cost's
                                                               # weight 0-3
    python scripts/walk_probes.py midpoint-smoothing [--out DIR]  # 55 DOF, the midpoint
                                                               # smoothing x0.25 and x4
    python scripts/walk_probes.py ground-yaw DIR               # the ground's moment about
                                                               # the vertical through the CoM
    python scripts/walk_probes.py arm-prices [--out DIR]       # 55 DOF, the arms priced
                                                               # 1000 per DOF, or per N m
                                                               # on PredSim's four DOF only

- ``ankle-bound``: ``configs/walk_sagittal.yaml`` with the ankle's upper bound moved from +20
  to +35 deg (its holdable range widened after it is computed), once with the shipped
  measure and once without the passive-moment and acceleration costs: is the ankle held by
  its bound?
- ``hip-rotation``: ``configs/walk.yaml`` from the library with Anderson & Pandy's hip
  rotation limit torque shifted so that it reaches 5 N m at the clinical end of range
  (external 38.5 deg, internal 29.6 deg; Kouyoumdjian et al. 2012): thresholds -18.9 and
  +10.0 deg.
- ``spine-rotation-cost``: ``configs/walk.yaml`` from the library with the passive-moment
  cost of the four spine rotations set to 0.
- ``free-moment``: per foot, the vertical moment of its contact forces about its centre of
  pressure (N m), from a walk's result folder.
- ``yaw-momentum``: per segment group of human55 (pelvis, trunk, head, arms, legs), the
  extremes of its angular momentum about the vertical through the body's centre of mass
  (kg m^2/s) over a walk's step, and the whole body's, also over m v H.
- ``turn-cost``: ``configs/walk.yaml`` from the library as shipped and with the pelvis
  rotation held to -10..10 deg (a declared range, the build script's ``pelvis-held``);
  per joint group of human55 the effort term of each, sum over its DOF of
  integral (tau_i / tau_max_i)^2 dt (s; the torques, not the actuators' excitations): where
  the turn saves effort and where it costs.
- ``soft-leg-stops``: ``configs/walk.yaml`` from the library with the hard bounds of the
  leg DOF that have a passive element (hip, knee, ankle, subtalar) moved out by
  ``SOFT_STOP_MARGIN_DEG`` before the holdable range is computed, so that the passive limit
  moments (whose squares the measure costs) end those ranges instead of a bound, whose
  reaction torque costs nothing.
- ``mtp-spring-cost``: ``configs/walk.yaml`` from the library with the passive-moment cost
  of the limit torques and coupled leg moments only, not of the MTP's linear spring (25 N
  m/rad, which stays in the equations of motion): PredSim's ``W.pass_torq`` counts the limit
  torques alone, and the spring priced against the toe's 50 N m limit charges a normal
  roll-off over the toes. It runs with ``passive_moments.mtp: falisse2022``, the spring it
  was measured with (the shipped walk has ``dhondt2024`` since, and its library entry: the
  start is no longer the one the docs' figures came from).
- ``mtp-stiffness``: ``configs/walk_sagittal.yaml`` on the sagittal model with toe joints
  (``build_sagittal(toes=True)``, written into the probe's folder; the toe points loaded
  with the metatarsals), once per MTP element of ``MTP_JOINTS``, once with the toe points
  left out (the toes carry nothing, as on the rigid-foot model), then the doses
  ``MTP_DOSES``, the lumped spring out of the cost only, and the toe actuator priced x100
  (a nearly passive MTP): a model that solves in seconds and has the 55-DOF walk's missing
  push-off.
- ``effort-split``: per DOF of human55 (left and right summed) the effort term of each walk
  folder, integral (tau_i / tau_max_i)^2 dt of the torques (as ``turn-cost``), and the
  passive-moment term before its weight, integral (tau_el,i(q) / tau_max_i)^2 dt, each walk
  rebuilt from the config its summary names.
- ``power-from``: ``configs/walk.yaml`` with ``measure.power_weight: 0.3`` solved warm from
  a walk folder (e.g. the walk held to +-10 deg of pelvis rotation), at most 150 iterations.
- ``arms-down-from``: ``configs/walk.yaml`` warm from a walk folder (e.g. the cold walk's,
  arms raised) with the arms held by the library build's ``ARMS_DOWN`` ranges, then released.
- ``arm-weights``: ``configs/walk.yaml`` from the library with the effort of every arm DOF
  (clavicle to wrist) weighted 100, then 1000, the config's own joint weights kept (PredSim
  prices its arm excitations far above the rest): do the arms then hang and swing?
- ``force-rate``: ``configs/walk.yaml`` from the library with the force-rate term of
  ``ContactForceSquare`` on (``contact.force_time_constant`` ``FORCE_RATE_TIME_CONSTANTS``):
  which of the vertical GRF's extra maxima does a smoother contact force remove?
- ``shoulder-bound``: ``configs/walk.yaml`` from the library with the shoulders' abduction
  range starting at -5 deg instead of the model's -30 (declared, both sides): do the arms
  lean on that bound? Then the same with the arms' effort x100 (as ``arm-weights``).
- ``heel-off``: ``configs/walk.yaml`` from the library with the schedule's heel off at
  ``HEEL_OFF_FRACTIONS`` of the cycle instead of 0.31: does the vertical GRF's maximum
  before the valley move with it?
- ``at-bounds``: the DOF of a walk folder whose angle comes within 0.5 deg of a bound of the
  NLP it was solved with (the model's range, narrowed by ``joint_ranges`` and by the
  passive moments' holdable range): where a hard bound, which costs nothing, holds the
  walk.
- ``girdle-weights``: ``configs/walk.yaml`` from the library with the clavicles' effort
  weighted 0.1 and 0.01 (human55's 60 N m girdle limit is a bound, not a measured
  strength), then 0.01 with shoulder, elbow and wrist x10 and x100 (``GIRDLE_WEIGHTS``):
  do the arms leave the trunk's midline when holding them out from the clavicle costs less?
- ``girdle-spring``: ``configs/walk.yaml`` from the library with a linear spring of
  ``GIRDLE_SPRINGS`` N m/rad about 0 on both clavicle DOF (in the equations of motion and,
  as every passive element, in the passive-moment cost): a girdle that carries the arm's
  weight on its tissues, as the sources' models weld it to the thorax (their shoulder joint
  is thorax to humerus) -- do the arms then hang?
- ``carried-arms``: both at once (without the arms' trunk clearance, as the dose was
  measured), as PredSim's torque-driven arms are: the clavicles on the
  stiffer ``GIRDLE_SPRINGS`` spring (the sources weld the girdle to the thorax) and the
  shoulder's, elbow's and wrist's effort weighted ``CARRIED_ARM_WEIGHTS`` (PredSim prices
  its arm excitations far above the rest): with the girdle carrying the arm and the arm's
  own torques dear, do the arms hang and swing as damped pendulums?
- ``arm-actuators``: ``configs/walk.yaml`` from the library with the effort of the arms
  below the girdle (shoulder, elbow, wrist) weighted ``ARM_ACTUATOR_WEIGHTS`` and the
  clavicles' 1 (``girdle_priced(1, w)``), without the arms' trunk clearance: the dose of the
  shipped arm weight (1000), and where the free arms go.
- ``power-weights``: ``configs/walk.yaml`` from the library with ``measure.power_weight`` at
  ``POWER_WEIGHTS`` instead of 0.3: what the one weight chosen on the 55-DOF features does
  to the walk with the arms priced (the step's width, the pelvis's roll and turn).
- ``midpoint-smoothing``: ``configs/walk.yaml`` from the library with
  ``transcription.midpoint_smoothing`` at ``MIDPOINT_SMOOTHINGS`` instead of 1: how much the
  regularization, which weighs ~6 % of what IPOPT minimizes at the entry, moves the walk.
- ``ground-yaw``: the contact forces' moment about the vertical through the whole body's
  centre of mass over a walk folder's step, M_z = sum_p (-dy_p f_x,p + dx_p f_y,p) with
  (dx_p, dy_p) the contact point's offset from the CoM (N m): the part of the fore-aft forces
  on their lateral levers, which grows with the step's width, the part of the lateral
  forces, and both integrated over the step (N m s; the change they make in the body's yaw
  momentum). The free moment of each foot is in it.
- ``arm-prices``: ``configs/walk.yaml`` from the library with the arms below the girdle
  priced 1000 per DOF whatever its strength (the price before the per-N m rule), and with
  the shipped per-N m price on the four DOF PredSim actuates (the shoulder's three, the
  elbow's flexion) but 1000 on the forearm and the wrist, which PredSim welds: which part
  of the shipped price moves the walk.
- ``arm-clearance``: per elbow and wrist of a walk folder's gait cycle, its least clearance
  from the trunk (the rows of ``arm_clearance_min``: 1 on the drawn trunk's surface, 0 on
  its axis), the share of the cycle it is inside, and where it is then in the pelvis frame.
- ``hip-rotation-spring``: the same with ``HIP_ROTATION_SPRINGS`` N m/rad on both hips'
  rotation (hip rotators that resist being stretched from neutral; no published value):
  does the pelvis then turn less?
- ``spine-rotation-spring``: the same on the four spine levels' axial rotation, with the
  thoracolumbar spine's measured passive axial stiffness (``SPINE_ROTATION_SPRINGS``:
  18.9 N m/rad for the whole spine, the mean of right and left of Kosmopoulos et al. 2012,
  in vivo, 18 young adults; the four levels in series, each 4 x 18.9 N m/rad, the reference's
  equal-split rule) and twice it: the walk's spine takes back the pelvis turn (+-17 deg)
  against no moment within the sources' +-20 deg lumbar range; does the pelvis then turn
  less?
- ``work-cost``: ``configs/walk.yaml`` from the library with its power term priced as
  muscle work is, not squared: integral sum_i (4 P_i+ + 1.2 P_i-) dt of P = tau q' / P_ref
  (smoothed), scaled to equal the squared term at the shipped entry (``WORK_FACTOR``), and
  3x that: does pricing small powers (the turn's) more make the pelvis turn less?
- ``yaw-chain``: the yaw of the pelvis, the spine's rotations summed, the thorax, the neck
  and head, and the head in the world over a walk's step: which segment turns with the legs
  and which counter-rotates.
- ``girdle-load``: per side, the clavicle elevation torque (N m) that would hold the arm
  still at the walk's posture and with shoulder, elbow and wrist at 0, against the walk's
  active clavicle torque: how much of the girdle's load the arm's posture takes off.
- ``feet-between-nodes``: from a walk folder alone (any, a study's too): the lowest contact
  point between nodes, the least lateral gap and distance between the feet at the
  collocation points, and the largest joint acceleration and its DOF.
- ``toe-price``: ``configs/walk.yaml`` with the toe's actuator priced per N m as the arms'
  (``TOE_PRICE``: 959 (50 / 150)^2; PredSim's MTP is passive), from the library entry and
  cold: the toes no longer held up through swing, but the push-off and knee swing weaker.

Each prints its figures and ends with one JSON line.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from unittest.mock import patch

import numpy as np

from predyn.config.loader import config_from_data, read_yaml
from predyn.config.overrides import apply_overrides
from predyn.skeleton import passive as passive_module
from predyn.solution import Solution
from predyn.task.measures import passive_moment_square
from predyn.tasks.walk import run as walk

ROOT = Path(__file__).resolve().parents[1]
#: the README's walk, which most probes change
WALK = ROOT / "configs" / "walk.yaml"
#: the normative set and curves whose correlations the probes report
PRIMARY = "schwartz2008_free"
CURVES = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion", "vgrf_bw")
SPINE_ROTATIONS = tuple(f"{level}_rotation" for level in passive_module.SPINE_LEVELS)


def predict(config: Path, out: Path, keys: dict[str, object],
            start: Path | None = None) -> dict[str, object]:
    """``predyn predict`` of a config with dotted keys set, and the figures the probes use;
    with ``start``, warm from that walk folder instead of the config's own start (as from a
    library entry: ``walk.solve_from_library``)."""
    import time

    from predyn.tasks.walk import library as gait_library
    from predyn.validation import compare_folder

    cfg = config_from_data(apply_overrides(read_yaml(config), keys, str(config)), config)
    # the solver's progress on stderr (a 55-DOF solve runs for minutes); figures on stdout
    if start is None:
        step = walk.run(cfg, out, log=sys.stderr)
    else:
        t0 = time.perf_counter()
        pred = walk.build(cfg, out, log=sys.stderr)
        step = walk.solve_from_library(pred, gait_library.LibraryGait.read(start), out)
        step, _ = walk.postprocess(pred, step, out, t0, plots=False)
    result = compare_folder(out, figure=False)
    features = {f["name"]: f["value"] for f in result["features"] if f["available"]}
    ranges = step.summary["joint_range_deg"]
    return {"converged": step.converged, "status": step.status, "iterations": step.iterations,
            "objective": step.objective, "effort": step.summary.get("effort"),
            "ankle_max_deg": max(r[1] for n, r in ranges.items() if n.endswith("ankle_flexion")),
            "pelvic_rotation_range_deg": features.get("pelvic_rotation_range"),
            "pelvic_tilt_range_deg": features.get("pelvic_tilt_range"),
            "pelvic_obliquity_range_deg": features.get("pelvic_obliquity_range"),
            "step_width_m": features.get("step_width"),
            "vgrf_maxima": features.get("vgrf_local_maxima"),
            "vgrf_peaks_bw": (features.get("vgrf_first_peak"), features.get("vgrf_valley"),
                              features.get("vgrf_second_peak")),
            "arm_leg_r": features.get("arm_leg_antiphase_r"),
            "within_2sd": f"{result['summary']['features_within_2sd']}/"
                          f"{result['summary']['features_judged']}",
            "knee_swing_peak_deg": features.get("knee_swing_peak"),
            "ankle_pushoff_min_deg": features.get("ankle_pushoff_plantarflexion"),
            "toe_max_deg": features.get("toe_dorsiflexion_max"),
            "elbow_max_deg": features.get("elbow_flexion_max"),
            "shoulder_arc_deg": features.get("shoulder_flexion_arc"),
            "shoulder_flexion_max_deg": features.get("shoulder_flexion_max"),
            "shoulder_abduction_max_deg": features.get("shoulder_abduction_max"),
            **{f"r_{k}": result["summary"]["curve_r"][PRIMARY].get(k) for k in CURVES}}


def ankle_bound(out: Path) -> dict[str, object]:
    upper = np.radians(35.0)
    holdable = passive_module.PassiveMomentModel.holdable_range

    def widened(self, lower, upper_, limits, samples=2001):  # noqa: ANN001, ANN202
        lo, hi = holdable(self, lower, upper_, limits, samples)
        hi[[i for i, n in enumerate(self.dof_names) if n.endswith("ankle_flexion")]] = upper
        return lo, hi

    config = ROOT / "configs" / "walk_sagittal.yaml"
    rows = {}
    for label, keys in (("shipped", {}),
                        ("without the two costs", {"measure.passive_weight": 0.0,
                                                   "measure.acceleration_weight": 0.0})):
        rows[f"{label}, bound +20"] = predict(config, out / f"{len(rows)}", keys)
        with patch.object(passive_module.PassiveMomentModel, "holdable_range", widened):
            rows[f"{label}, bound +35"] = predict(config, out / f"{len(rows)}", keys)
    return rows


def hip_rotation(out: Path) -> dict[str, object]:
    shipped = passive_module._HIP_ROTATION
    clinical = passive_module.PassiveJoint(
        "hip_rotation", shipped.k1, shipped.k2, shipped.k3, shipped.k4, np.radians(-18.9),
        np.radians(10.0), damping=shipped.damping, source="probe: clinical range of motion")
    with patch.object(passive_module, "_HIP_ROTATION", clinical):
        return {"hip rotation stops at the clinical range": predict(WALK, out, {})}


def _passive_cost(adjust):  # noqa: ANN001, ANN202
    """A patch of the passive-moment cost: ``adjust(model)`` gives the passive model it is
    built from and a factor on its per-DOF weights (or None); the equations of motion keep
    theirs."""
    cls = passive_moment_square.PassiveMomentSquare
    shipped = cls.__init__

    def adjusted(self, model, limits):  # noqa: ANN001, ANN202
        model, weights = adjust(model)
        shipped(self, model, limits)
        if weights is not None:
            self.weights = self.weights * weights

    return patch.object(cls, "__init__", adjusted)


def _without_spine_rotations(model):  # noqa: ANN001, ANN202
    return model, np.array([n not in SPINE_ROTATIONS for n in model.dof_names], float)


def _without_springs(model):  # noqa: ANN001, ANN202
    # the cost's own copy of the passive model, springs removed (the EOM keep theirs)
    joints = [dataclasses.replace(j, stiffness=0.0) for j in model.joints]
    return passive_module.PassiveMomentModel(model.dof_names, joints, model.scale,
                                             model.legs), None


def spine_rotation_cost(out: Path) -> dict[str, object]:
    with _passive_cost(_without_spine_rotations):
        return {"spine rotations without passive-moment cost": predict(WALK, out, {})}


def mtp_spring_cost(out: Path) -> dict[str, object]:
    with _passive_cost(_without_springs):
        return {"passive cost without the MTP spring":
                predict(WALK, out, {"passive_moments.mtp": "falisse2022"})}


#: the dose rows of mtp-stiffness: (spring N m/rad, damper N m s/rad) put in the place of
#: ``falisse2022``'s 25 and 2
MTP_DOSES = ((10.0, 2.0), (5.0, 2.0), (1.0, 2.0), (0.0, 2.0), (25.0, 0.1))


def mtp_stiffness(out: Path) -> dict[str, object]:
    from predyn.skeleton.human55 import build_sagittal

    out.mkdir(parents=True, exist_ok=True)
    model = out / "sagittal_toes.urdf"
    model.write_text(build_sagittal(toes=True))
    data = read_yaml(ROOT / "configs" / "walk_sagittal.yaml")
    # the generated model is at the default subject; a hand-placed file cannot be rescaled
    data.pop("subject", None)
    data["model"] = str(model)
    config = out / "walk_sagittal_toes.yaml"
    config.write_text(json.dumps(data))  # JSON is YAML
    toes = {"contact.forefoot_points": ["met1", "met5", "toe"]}
    lumped = toes | {"passive_moments.mtp": "falisse2022"}
    rows = {}
    for mtp, joint in passive_module.MTP_JOINTS.items():
        rows[f"toes loaded, MTP {mtp} ({joint.stiffness:g} N m/rad, {joint.damping:g} N m "
             f"s/rad)"] = predict(config, out / mtp, toes | {"passive_moments.mtp": mtp})
    rows["toes unloaded (forefoot points met1, met5)"] = predict(
        config, out / "unloaded", {"contact.forefoot_points": ["met1", "met5"]})
    shipped = passive_module.MTP_JOINTS["falisse2022"]
    for k, d in MTP_DOSES:
        dose = dataclasses.replace(shipped, stiffness=k, damping=d)
        with patch.dict(passive_module.MTP_JOINTS, {"falisse2022": dose}):
            rows[f"toes loaded, MTP {k:g} N m/rad, {d:g} N m s/rad"] = predict(
                config, out / f"k{k:g}_d{d:g}", lumped)
    with _passive_cost(_without_springs):
        rows["toes loaded, falisse2022, its spring out of the cost"] = predict(
            config, out / "spring_cost_0", lumped)
    rows["toes loaded, falisse2022, the toe actuator's effort x100"] = predict(
        config, out / "toe_effort_x100",
        lumped | {"measure.joint_weights": {"left_toe_flexion": 100.0}})
    return rows


#: power-from's measure: the power cost's weight of the docs' probes, and IPOPT's iteration
#: limit per solve of the run the docs' figures came from (docs/walking.md, Results)
POWER_FROM_KEYS = {"measure.power_weight": 0.3, "solver.max_iterations": 150}


def power_from(start: Path, out: Path) -> dict[str, object]:
    return {"power cost 0.3, warm from the start folder": predict(WALK, out, POWER_FROM_KEYS,
                                                                   start=start)}


def arms_down_from(start: Path, out: Path) -> dict[str, object]:
    """The library build's arms-down continuation (``build_gait_library.ARMS_DOWN``) from a
    walk folder instead of the best of the build's starts: held, then released."""
    from build_gait_library import ARMS_DOWN

    held = predict(WALK, out / "held", {"joint_ranges": ARMS_DOWN}, start=start)
    return {"arms held down": held,
            "released": predict(WALK, out / "released", {}, start=out / "held")}


#: how far (deg) soft-leg-stops moves the leg DOF's hard bounds out (then clipped to where the
#: passive moment reaches the actuator's limit)
SOFT_STOP_MARGIN_DEG = 30.0
SOFT_STOP_DOFS = ("hip_flexion", "hip_adduction", "hip_rotation", "knee_flexion",
                  "ankle_flexion", "subtalar")


def soft_leg_stops(out: Path) -> dict[str, object]:
    holdable = passive_module.PassiveMomentModel.holdable_range
    margin = np.radians(SOFT_STOP_MARGIN_DEG)

    def soft(self, lower, upper, limits, samples=2001):  # noqa: ANN001, ANN202
        lo, hi = np.array(lower, float), np.array(upper, float)
        for i, name in enumerate(self.dof_names):
            if name.endswith(SOFT_STOP_DOFS):
                lo[i], hi[i] = lo[i] - margin, hi[i] + margin
        return holdable(self, lo, hi, limits, samples)

    with patch.object(passive_module.PassiveMomentModel, "holdable_range", soft):
        return {"leg ranges ended by the passive moments": predict(WALK, out, {})}


def turn_cost(out: Path) -> dict[str, object]:
    from predyn.skeleton.human55 import HUMAN55_DOF_GROUPS

    config = WALK
    rows: dict[str, dict[str, object]] = {}
    efforts = {}
    for label, keys in (("shipped", {}),
                        ("pelvis rotation held to +-10 deg",
                         {"joint_ranges": {"pelvis_rotation": [-10.0, 10.0]}})):
        folder = out / f"{len(rows)}"
        rows[label] = predict(config, folder, keys)
        cfg = config_from_data(apply_overrides(read_yaml(config), keys, str(config)), config)
        per_dof = dof_costs(walk.build(cfg, None, log=None), Solution.load(folder))
        efforts[label] = {group: sum(per_dof[d][0] for d in dofs if d in per_dof)
                          for group, dofs in HUMAN55_DOF_GROUPS.items()}
    shipped, held = efforts.values()
    for group in sorted(shipped, key=lambda g: held[g] - shipped[g]):
        if shipped[group] or held[group]:
            rows[f"effort of {group}"] = {"turning": shipped[group], "held": held[group],
                                          "held - turning": held[group] - shipped[group]}
    return rows


def dof_costs(pred: walk.WalkPrediction, step: Solution) -> dict[str, tuple[float, float]]:
    """Per actuated DOF of a solved step: integral (tau_i / tau_max_i)^2 dt of its torque (s;
    the torques, not the actuators' excitations) and the passive-moment term of the measure
    before its weight, integral (tau_el,i(q) / tau_max_i)^2 dt (s; 0 without passive
    moments)."""
    limits = np.asarray(pred.skeleton.effort_limits)
    names = pred.skeleton.dof_names
    tau_limits = limits[[names.index(n) for n in step.tau_names]]
    effort = np.trapezoid((step.tau / tau_limits[:, None]) ** 2, step.t, axis=1)
    passive = np.zeros(len(names))
    if pred.passive is not None:
        model = pred.passive.model
        weights = passive_moment_square.PassiveMomentSquare(model, limits).weights
        tau_el = np.asarray(model.function.map(step.t.size)(step.q, np.zeros_like(step.v)))
        passive = np.trapezoid(weights[:, None] * tau_el ** 2, step.t, axis=1)
    return {n: (float(effort[i]), float(passive[names.index(n)]))
            for i, n in enumerate(step.tau_names)}


def effort_split(first: Path, second: Path) -> dict[str, object]:
    """``dof_costs`` of two walk folders, side-merged per DOF (left + right), with the two
    walks' totals; sorted by the second's excess in effort."""
    costs = [dof_costs(walk_of(folder), Solution.load(folder)) for folder in (first, second)]
    merged = []
    for per_dof in costs:
        table: dict[str, list[float]] = {}
        for dof, pair in per_dof.items():
            row = table.setdefault(dof.removeprefix("left_").removeprefix("right_"), [0.0, 0.0])
            row[0], row[1] = row[0] + pair[0], row[1] + pair[1]
        merged.append(table)
    a, b = merged
    rows: dict[str, dict[str, object]] = {
        "total": {"effort_first": sum(v[0] for v in a.values()),
                  "effort_second": sum(v[0] for v in b.values()),
                  "passive_first": sum(v[1] for v in a.values()),
                  "passive_second": sum(v[1] for v in b.values())}}
    for dof in sorted(a, key=lambda d: -abs(b[d][0] - a[d][0])):
        rows[dof] = {"effort_first": a[dof][0], "effort_second": b[dof][0],
                     "effort_diff": b[dof][0] - a[dof][0], "passive_diff": b[dof][1] - a[dof][1]}
    return rows


def walk_of(folder: Path) -> walk.WalkPrediction:
    """The walk a ``predyn predict`` folder (or a ``walk_studies.py`` row's) was predicted
    from, built again (no solve)."""
    from predyn.config import load_config
    from predyn.config.loader import CONFIG_COPY

    run = json.loads((folder / "summary.json").read_text()).get("run") or {}
    # (folders of earlier versions record the config only as given, relative to where the
    # command ran)
    config = run.get("config_resolved") or run.get("config")
    if not config and (folder / CONFIG_COPY).is_file():
        config = folder / CONFIG_COPY  # (a walk_studies.py row's folder)
    if not config:
        raise SystemExit(f"{folder / 'summary.json'}: run.config: expected the config the "
                         "walk was predicted from (a `predyn predict` or a walk_studies.py "
                         "folder)")
    return walk.build(load_config(Path(config)), None, log=None)


def free_moment(folder: Path) -> dict[str, object]:
    """max |T_z| per foot (N m), T_z = sum_p ((x_p - cop) x f_p)_z over the loaded steps."""
    step = Solution.load(folder)
    pred = walk_of(folder)
    u = step.controls[pred.contact.name]
    x, f = pred.contact.positions_at(step.q), pred.contact.world_forces(u)
    wrench = pred.contact.group_wrench(step.q, u)
    out = {}
    for side, w in wrench.items():
        loaded = ~np.isnan(w["cop"][0])
        r = x[:, :, pred.contact.group_indices(side)] - np.nan_to_num(w["cop"])[:, :, None]
        fs = f[:, :, pred.contact.group_indices(side)]
        tz = (r[0] * fs[1] - r[1] * fs[0]).sum(axis=1)[loaded]
        out[side] = {"max_abs_nm": float(np.abs(tz).max()) if tz.size else 0.0,
                     "per_kg": float(np.abs(tz).max() / step.summary["subject"]["mass"])
                     if tz.size else 0.0}
    return out


def yaw_moment_parts(points: np.ndarray, forces: np.ndarray,
                     com: np.ndarray) -> dict[str, np.ndarray]:
    """The contact forces' moment about the vertical through ``com`` (N m, per instant):
    ``points`` and ``forces`` (3, time, point) in the world frame (m, N), ``com`` (3, time);
    the fore-aft forces' part -dy f_x, the lateral forces' part dx f_y, and both."""
    r = points - com[:, :, None]
    parts = {"fore-aft forces": (-r[1] * forces[0]).sum(axis=1),
             "lateral forces": (r[0] * forces[1]).sum(axis=1)}
    parts["both"] = parts["fore-aft forces"] + parts["lateral forces"]
    return parts


def ground_yaw(folder: Path) -> dict[str, object]:
    """Per part of the contact forces' moment about the vertical through the centre of
    mass (see the module docstring): its extremes (N m) and its integral over the step
    (N m s), from the fore-aft forces' lateral levers, the lateral forces' fore-aft levers,
    and both."""
    from predyn.viz.frames import center_of_mass_path

    step = Solution.load(folder)
    pred = walk_of(folder)
    u = step.controls[pred.contact.name]
    x, f = pred.contact.positions_at(step.q), pred.contact.world_forces(u)
    parts = yaw_moment_parts(x, f, center_of_mass_path(pred.skeleton.model, step.q))
    return {k: {"min_nm": float(m.min()), "max_nm": float(m.max()),
                "impulse_nms": float(np.trapezoid(m, step.t)),
                "abs_impulse_nms": float(np.trapezoid(np.abs(m), step.t))}
            for k, m in parts.items()}


#: ``yaw-momentum``'s segment groups: human55's DOF groups (HUMAN55_DOF_GROUPS) merged
YAW_GROUPS = {"global": "pelvis", "spine": "trunk", "neck_head": "head",
              "clavicle": "arms", "shoulder": "arms", "elbow": "arms", "wrist": "arms",
              "hip": "legs", "knee": "legs", "ankle": "legs", "toe": "legs"}


def yaw_momentum(folder: Path) -> dict[str, object]:
    """Per segment group the extremes of L_z (kg m^2/s), the angular momentum about the
    vertical through the whole body's centre of mass, over the step of a walk's folder:
    L_z = sum_i ((R_i h_i)_angular - c x (R_i h_i)_linear)_z, h_i = I_i v_i (Pinocchio's
    spatial inertia and velocity of each body), c the centre of mass."""
    import pinocchio as pin

    from predyn.skeleton.human55 import HUMAN55_DOF_GROUPS

    step = Solution.load(folder)
    model = pin.buildModelFromUrdf(step.model_path)
    data = model.createData()
    group_of = {dof: YAW_GROUPS[part.removeprefix("left_").removeprefix("right_")]
                for part, dofs in HUMAN55_DOF_GROUPS.items() for dof in dofs}
    names = list(dict.fromkeys(YAW_GROUPS.values())) + ["other"]
    rows = [names.index(group_of.get(model.names[i], "other")) for i in range(model.njoints)]
    L = np.zeros((len(names), step.t.size))
    for j in range(step.t.size):
        pin.forwardKinematics(model, data, step.q[:, j], step.v[:, j])
        c = pin.centerOfMass(model, data, step.q[:, j])
        for i in range(1, model.njoints):
            h = data.oMi[i].act(model.inertias[i] * data.v[i])
            L[rows[i], j] += h.angular[2] - np.cross(c, h.linear)[2]
    total = L.sum(axis=0)
    mvh = step.summary["subject"]["mass"] * step.summary["speed_m_s"] * \
        step.summary["subject"]["stature"]
    out = {g: {"min": float(L[k].min()), "max": float(L[k].max())}
           for k, g in enumerate(names) if np.any(L[k])}
    out["whole body"] = {"min": float(total.min()), "max": float(total.max()),
                         "max_abs_per_mvh": float(np.abs(total).max() / mvh)}
    return out


#: arm-clearance: samples of the gait cycle
CLEARANCE_SAMPLES = 201


def trunk_intrusions(pred: walk.WalkPrediction, cycle: Solution,
                     samples: int = CLEARANCE_SAMPLES) -> dict[str, dict[str, object]]:
    """Per limb point of ``pred``'s arm check, over ``cycle`` (the gait cycle): its least
    clearance row value, the share of the cycle below 1 (inside the trunk) and, at its
    least, the time (s) and the point's position in the pelvis frame (m: x forward, y left,
    z up)."""
    import pinocchio as pin

    t = np.linspace(0.0, cycle.final_time, samples)
    q = cycle.sample(t)["q"]
    values = np.asarray(pred.arm_check.values(q))
    model = pred.skeleton.model
    data = model.createData()
    rows = {}
    for point, v in zip(pred.arm_check.points, values, strict=True):
        k = int(np.argmin(v))
        pin.framesForwardKinematics(model, data, q[:, k])
        pelvis = data.oMf[model.getFrameId("pelvis")]
        at = pelvis.actInv(data.oMf[model.getFrameId(point)]).translation
        rows[point] = {"least": float(v[k]), "share_inside": float(np.mean(v < 1.0)),
                       "least_at_s": float(t[k]),
                       "pelvis_frame_m": [round(float(x), 4) for x in at]}
    return rows


def arm_clearance(folder: Path) -> dict[str, object]:
    pred = walk_of(folder)
    if pred.arm_check is None:
        raise SystemExit(f"{folder}: the walk's model has no arms to check (human55's)")
    return trunk_intrusions(pred, Solution.load(folder / "cycle"))


def yaw_chain(folder: Path) -> dict[str, object]:
    """Yaw along human55's axial chain over a walk's step (deg): the pelvis's, the spine's
    four rotations summed, the thorax's (pelvis + spine), the neck's and head's, and the
    head's in the world (all of them). Sums of axial rotations, which is the yaw of each
    segment while the chain's tilts stay small (a few degrees in these walks)."""
    step = Solution.load(folder)
    names = step.dof_names

    def deg(*dofs: str) -> np.ndarray:
        return np.degrees(sum(step.q[names.index(d)] for d in dofs))

    parts = {"pelvis": deg("pelvis_rotation"), "spine": deg(*SPINE_ROTATIONS),
             "thorax": deg("pelvis_rotation", *SPINE_ROTATIONS),
             "neck and head": deg("neck_rotation", "head_rotation"),
             "head": deg("pelvis_rotation", *SPINE_ROTATIONS, "neck_rotation",
                         "head_rotation")}
    return {k: {"min_deg": float(v.min()), "max_deg": float(v.max()),
                "range_deg": float(np.ptp(v))} for k, v in parts.items()}


#: human55's arm groups (each side), whose effort arm-weights prices
ARM_GROUPS = ("clavicle", "shoulder", "elbow", "wrist")


def arms_priced(weight: float) -> dict[str, object]:
    """The key that weights every arm DOF's effort by ``weight``, the config's own joint
    weights (the spine's) kept."""
    from predyn.skeleton.human55 import HUMAN55_DOF_GROUPS

    shipped = read_yaml(WALK)["measure"].get("joint_weights") or {}
    arms = {dof: weight for side in ("left", "right") for group in ARM_GROUPS
            for dof in HUMAN55_DOF_GROUPS[f"{side}_{group}"]}
    return {"measure.joint_weights": {**shipped, **arms}}


#: girdle-weights: the clavicles' effort weight, alone and with the rest of the arm priced
GIRDLE_WEIGHTS = ((0.1, 1.0), (0.01, 1.0), (0.01, 10.0), (0.01, 100.0))


def girdle_priced(clavicle: float, arm: float) -> dict[str, object]:
    """The key that weights the clavicles' effort by ``clavicle`` and the shoulder's,
    elbow's and wrist's by ``arm``, the config's own joint weights (the spine's) kept."""
    from predyn.skeleton.human55 import HUMAN55_DOF_GROUPS

    weights = arms_priced(arm)["measure.joint_weights"]
    for side in ("left", "right"):
        weights |= {dof: clavicle for dof in HUMAN55_DOF_GROUPS[f"{side}_clavicle"]}
    return {"measure.joint_weights": weights}


def girdle_weights(out: Path) -> dict[str, object]:
    return {f"clavicles x{c:g}, shoulder to wrist x{a:g}": predict(
                WALK, out / f"clavicle_{c:g}_arm_{a:g}", girdle_priced(c, a))
            for c, a in GIRDLE_WEIGHTS}


#: girdle-spring: stiffnesses (N m/rad) of a linear spring about 0 on both clavicle DOF
GIRDLE_SPRINGS = (100.0, 400.0)
#: hip-rotation-spring: the same on both hips' rotation
HIP_ROTATION_SPRINGS = (20.0, 80.0)
#: spine-rotation-spring: per-level stiffnesses (N m/rad): the thoracolumbar spine's passive
#: axial stiffness in vivo, (20.3 + 17.4) / 2 N m/rad (Kosmopoulos et al. 2012, Open Spine
#: J 4:1-4), over its four levels in series (k x 4), and twice that
SPINE_ROTATION_SPRINGS = (4 * 18.85, 8 * 18.85)


def with_springs(out: Path, part: str | tuple[str, ...], stiffnesses: tuple[float, ...],
                 label: str, keys: dict[str, object] | None = None,
                 ) -> dict[str, dict[str, object]]:
    """``configs/walk.yaml`` (with dotted ``keys`` set) with a linear spring of each
    stiffness about 0 on every DOF whose name contains ``part`` (a tuple: the DOF of those
    names), on top of its passive element, in the equations of motion and in the
    passive-moment cost as every passive element; its figures."""
    from predyn.task import passive as passive_task

    plain = passive_module.human55_passive_joints
    chosen = (lambda dof: dof in part) if isinstance(part, tuple) else (lambda dof: part in dof)
    rows = {}
    for k in stiffnesses:
        def sprung(*args, k=k, **kwargs):  # noqa: ANN002, ANN003, ANN202
            return [dataclasses.replace(p, stiffness=k) if chosen(p.dof) else p
                    for p in plain(*args, **kwargs)]

        # where the walk and the force element call it (each imported it by name)
        with patch.object(passive_task, "human55_passive_joints", sprung), \
                patch.object(walk, "human55_passive_joints", sprung):
            rows[label.format(k)] = predict(WALK, out / f"k{k:g}", keys or {})
    return rows


def girdle_spring(out: Path) -> dict[str, object]:
    rows = with_springs(out, "_clavicle_", GIRDLE_SPRINGS, "clavicle spring {:g} N m/rad")
    for row, k in zip(rows.values(), GIRDLE_SPRINGS, strict=True):
        row["girdle_load"] = girdle_load(out / f"k{k:g}")
    return rows


#: carried-arms: the shoulder's, elbow's and wrist's effort weights
CARRIED_ARM_WEIGHTS = (100.0, 1000.0)


def carried_arms(out: Path) -> dict[str, object]:
    rows = {}
    for w in CARRIED_ARM_WEIGHTS:
        rows |= with_springs(out / f"arm_x{w:g}", "_clavicle_", GIRDLE_SPRINGS[-1:],
                             f"clavicle spring {{:g}} N m/rad, arm x{w:g}",
                             {**girdle_priced(1.0, w), "arm_clearance": False})
    return rows


#: arm-actuators: the shoulder's, elbow's and wrist's effort weights, the clavicles' at 1
ARM_ACTUATOR_WEIGHTS = (100.0, 300.0, 1000.0, 3000.0)


def arm_actuators(out: Path) -> dict[str, object]:
    return {f"shoulder to wrist x{w:g}": predict(
                WALK, out / f"x{w:g}", {**girdle_priced(1.0, w), "arm_clearance": False})
            for w in ARM_ACTUATOR_WEIGHTS}


#: power-weights: the power cost's weights (the shipped 0.3 aside)
POWER_WEIGHTS = (0.0, 0.1, 1.0, 3.0)


#: arm-prices: the DOF of PredSim's arm actuators (arm_flex, arm_add, arm_rot, elbow_flex)
PREDSIM_ARM_DOFS = ("left_shoulder_flexion", "left_shoulder_abduction",
                    "left_shoulder_rotation", "left_elbow_flexion")


def arm_prices(out: Path) -> dict[str, object]:
    from predyn.skeleton.human55 import arm_below_girdle

    shipped = read_yaml(WALK)["measure"]["joint_weights"]
    arm = arm_below_girdle("left")
    flat = {**shipped, **{dof: 1000.0 for dof in arm}}
    welded = {**shipped, **{dof: 1000.0 for dof in arm if dof not in PREDSIM_ARM_DOFS}}
    return {"every arm DOF x1000": predict(WALK, out / "x1000",
                                           {"measure.joint_weights": flat}),
            "per N m on PredSim's four, forearm and wrist x1000": predict(
                WALK, out / "welded_x1000", {"measure.joint_weights": welded})}


#: toe-price: the arms' price in configs/walk.yaml, 959 (tau_max / 150 N m)^2 (PredSim's arm
#: actuators against its muscles), given to the toe's 50 N m actuator (human55.urdf)
TOE_PRICE = 959.0 * (50.0 / 150.0) ** 2


def toe_price(out: Path) -> dict[str, object]:
    """The toe's actuator priced per N m as the arms' (PredSim's MTP has no actuator), from
    the library entry and cold."""
    from predyn.tasks.walk.library import LIBRARY

    weights = {**read_yaml(WALK)["measure"]["joint_weights"], "left_toe_flexion": TOE_PRICE}
    keys = {"measure.joint_weights": weights}
    return {"toe priced as the arms, from the library": predict(
                WALK, out / "library", keys, start=LIBRARY / "human55_walk_1.3"),
            "toe priced as the arms, cold": predict(
                WALK, out / "cold", keys | {"solver.initial_guess": "sagittal"})}


def power_weights(out: Path) -> dict[str, object]:
    return {f"power weight {w:g}": predict(WALK, out / f"w{w:g}", {"measure.power_weight": w})
            for w in POWER_WEIGHTS}


#: midpoint-smoothing: the transcription's midpoint smoothing weight (the shipped 1 aside)
MIDPOINT_SMOOTHINGS = (0.25, 4.0)


def midpoint_smoothing(out: Path) -> dict[str, object]:
    return with_vgrf_maxima(out, "transcription.midpoint_smoothing", MIDPOINT_SMOOTHINGS,
                            "midpoint smoothing {:g}")


def hip_rotation_spring(out: Path) -> dict[str, object]:
    return with_springs(out, "_hip_rotation", HIP_ROTATION_SPRINGS,
                        "hip rotation spring {:g} N m/rad")


def spine_rotation_spring(out: Path) -> dict[str, object]:
    return with_springs(out, SPINE_ROTATIONS, SPINE_ROTATION_SPRINGS,
                        "spine rotation spring {:.1f} N m/rad per level")


#: work-cost: the metabolic-like work's weights on positive and negative power (the
#: efficiencies ~25 % and ~-120 % of muscle work, Margaria 1968), the smoothing of |P| (of
#: P / P_ref) and the factor that makes the term equal the squared power's at the shipped
#: entry (its 0.3 x 0.1305 s against 2.696 s of work, measured on the README command's
#: folder), and the multiples of it solved
WORK_POSITIVE, WORK_NEGATIVE, WORK_SMOOTHING = 4.0, 1.2, 0.01
WORK_FACTOR = 0.048378
WORK_SCALES = (1.0, 3.0)


def work_cost(out: Path) -> dict[str, object]:
    import casadi as ca

    from predyn.task.measures.power_square import PowerSquare

    rows = {}
    for scale in WORK_SCALES:
        def work(self, traj, scale=scale):  # noqa: ANN001, ANN202
            dof = list(range(traj.nv)) if self.actuated is None else self.actuated
            p = traj.tau * traj.v[dof, :] / self.reference
            mag = ca.sqrt(p ** 2 + WORK_SMOOTHING ** 2)
            positive, negative = (mag + p) / 2, (mag - p) / 2
            return traj.integrate(ca.sum1(WORK_POSITIVE * positive + WORK_NEGATIVE * negative)
                                  ) * (WORK_FACTOR * scale)

        with patch.object(PowerSquare, "expression", work):
            rows[f"work cost x{scale:g}"] = predict(WALK, out / f"x{scale:g}", {})
    return rows


def girdle_load(folder: Path) -> dict[str, object]:
    """Per side, the clavicle elevation torque that holds the arm still (N m; RNEA at zero
    speed and acceleration) at the walk's posture and with shoulder, elbow and wrist at 0
    (the arm hanging from the same clavicle), against the walk's active torque there."""
    import pinocchio as pin

    step = Solution.load(folder)
    model = pin.buildModelFromUrdf(step.model_path)
    data = model.createData()
    index = {model.names[j]: model.joints[j].idx_q for j in range(1, model.njoints)}
    to_model = [index[n] for n in step.dof_names]
    zero = np.zeros(model.nv)
    rows = {}
    for side in ("left", "right"):
        dof = f"{side}_clavicle_elevation"
        hanging = [index[n] for n in step.dof_names if n.startswith(side) and any(
            part in n for part in ("_shoulder_", "_elbow_", "_wrist_"))]
        held, hung = [], []
        for k in range(step.q.shape[1]):
            q = np.zeros(model.nq)
            q[to_model] = step.q[:, k]
            held.append(pin.rnea(model, data, q, zero, zero)[index[dof]])
            q[hanging] = 0.0
            hung.append(pin.rnea(model, data, q, zero, zero)[index[dof]])
        active = step.tau[step.tau_names.index(dof)]
        rows[side] = {"static_at_posture_mean_abs_Nm": float(np.mean(np.abs(held))),
                      "static_arm_hanging_mean_abs_Nm": float(np.mean(np.abs(hung))),
                      "active_mean_abs_Nm": float(np.mean(np.abs(active)))}
    return rows


def arm_weights(out: Path) -> dict[str, object]:
    return {f"arm effort x{w:g}": predict(WALK, out / f"x{w:g}", arms_priced(w))
            for w in (100.0, 1000.0)}


#: at-bounds: how near a bound an angle counts as on it (deg)
AT_BOUND_DEG = 0.5


def at_bounds(folder: Path) -> dict[str, object]:
    step = Solution.load(folder)
    pred = walk_of(folder)
    b = pred.problem.bounds
    rows = {}
    # (predyn's models have one DOF per joint: a DOF's index is its q index)
    for i in pred.skeleton.rotational_dofs:
        name = pred.skeleton.dof_names[i]
        lo, hi = np.degrees(b.q_lower[i]), np.degrees(b.q_upper[i])
        q = np.degrees(step.q[i])
        near_lo, near_hi = q.min() - lo < AT_BOUND_DEG, hi - q.max() < AT_BOUND_DEG
        if near_lo or near_hi:
            rows[name] = {"range_deg": [round(float(q.min()), 2), round(float(q.max()), 2)],
                          "bounds_deg": [round(float(lo), 2), round(float(hi), 2)],
                          "at": "lower" if near_lo and not near_hi else
                                "upper" if near_hi and not near_lo else "both",
                          "share_of_points_at_bound": round(float(np.mean(
                              (q - lo < AT_BOUND_DEG) | (hi - q < AT_BOUND_DEG))), 2)}
    return rows


#: feet-between-nodes: instants at which the step's contact points are sampled
BETWEEN_NODES_SAMPLES = 2001


def feet_between_nodes(folder: Path) -> dict[str, object]:
    """From a walk folder alone (its solution, model and contact frames): the lowest height
    of any contact point at BETWEEN_NODES_SAMPLES instants of the step (between nodes too,
    m), the least lateral gap (y_left - y_right) and the least distance between a left-foot
    and a right-foot point at the collocation points (m), and the largest |q''| (rad/s^2)
    with its DOF."""
    from predyn.dynamics import frame_placement
    from predyn.skeleton import Skeleton

    step = Solution.load(folder)
    summary = json.loads((folder / "summary.json").read_text())
    model = Skeleton.from_urdf(step.model_path, root=step.root, visuals=False).model
    frames = summary["contact_frames"]

    def positions(q: np.ndarray) -> np.ndarray:  # (3, points, frames)
        return np.stack([np.asarray(frame_placement(model, f).map(q.shape[1])(q)[0])
                         for f in frames], axis=2)

    fine = positions(step.sample(np.linspace(0.0, step.final_time, BETWEEN_NODES_SAMPLES))["q"])
    at = positions(step.q)
    left = [i for i, f in enumerate(frames) if f.startswith("left_")]
    right = [i for i, f in enumerate(frames) if f.startswith("right_")]
    lateral = at[1][:, left][:, :, None] - at[1][:, right][:, None, :]
    apart = np.linalg.norm(at[:, :, left][:, :, :, None] - at[:, :, right][:, :, None, :],
                           axis=0)
    a = np.abs(step.a)
    k = int(np.argmax(a.max(axis=1)))
    return {"contact points": {"lowest_height_between_nodes_m": float(fine[2].min()),
                               "least_lateral_gap_m": float(lateral.min()),
                               "least_distance_m": float(apart.min())},
            "accelerations": {"largest_rad_s2": float(a[k].max()),
                              "dof": step.dof_names[k]}}


def leg_distance(folder: Path, samples: int = BETWEEN_NODES_SAMPLES) -> dict[str, object]:
    """From a walk folder alone: how close the legs come to each other over the step, at
    ``samples`` instants (between nodes too). The shank as the segment from the knee joint
    (the ``*_shank`` frame) to the ankle joint (``*_rearfoot``, or the sagittal model's
    ``*_foot``): the least distance between the two shanks (m), when (s) and where along
    each (the fraction from the knee), and the least knee-to-knee and ankle-to-ankle
    distances. Distances between axes: a body's surfaces meet at the sum of its two radii."""
    from predyn.skeleton import Skeleton
    from predyn.task.constraints.shank_clearance import shank_distances, shank_ends

    step = Solution.load(folder)
    model = Skeleton.from_urdf(step.model_path, root=step.root, visuals=False).model
    t = np.linspace(0.0, step.final_time, samples)
    ends = shank_ends(model, step.sample(t)["q"])  # left knee, left ankle, right knee, ...
    shanks = shank_distances(ends)
    k = int(np.argmin([d for d, _, _ in shanks]))
    knees = np.linalg.norm(ends[:, 0] - ends[:, 2], axis=1)
    ankles = np.linalg.norm(ends[:, 1] - ends[:, 3], axis=1)
    return {"shanks": {"least_distance_m": shanks[k][0], "at_s": float(t[k]),
                       "left_from_knee": shanks[k][1], "right_from_knee": shanks[k][2]},
            "joints": {"least_knee_distance_m": float(knees.min()),
                       "least_ankle_distance_m": float(ankles.min())}}


#: shoulder-bound's declared abduction range (deg; it applies to both sides)
SHOULDER_BOUND = {"left_shoulder_abduction": [-5.0, 180.0]}


def shoulder_bound(out: Path) -> dict[str, object]:
    bound = {"joint_ranges": SHOULDER_BOUND}
    return {"shoulder abduction >= -5 deg": predict(WALK, out / "bound", bound),
            "the same, the arms' effort x100": predict(
                WALK, out / "bound_arms_x100", bound | arms_priced(100.0))}


#: force-rate's time constants t_c (s): the actuators' 35 ms, then longer
FORCE_RATE_TIME_CONSTANTS = (0.035, 0.1, 0.2)


def vgrf_maxima_at(folder: Path) -> list[int]:
    """Where (% of the cycle) the vertical GRF of a compared walk folder has its stance
    maxima: the validation's prominence on the 1 % curve its validation.json keeps (the
    ``vgrf_local_maxima`` feature counts on the 0.25 % grid and may see one narrow maximum
    more)."""
    from predyn.grf import force_peaks
    from predyn.validation.features import PEAK_PROMINENCE_BW, stance_end, window

    curve = json.loads((folder / "validation.json").read_text())["curves"]["vgrf_bw"]
    pct, bw = np.asarray(curve["pct"]), np.asarray(curve["predicted"])
    p, v = window(pct, bw, 0.0, stance_end(pct, bw))
    return [round(float(p[i])) for i in force_peaks(v, PEAK_PROMINENCE_BW)]


def vgrf_maxima(folder: Path) -> dict[str, object]:
    """The vgrf-maxima probe: :func:`vgrf_maxima_at` of a walk folder and how many."""
    at = vgrf_maxima_at(folder)
    return {"vertical GRF maxima": {"count": len(at), "at_pct": at}}


def with_vgrf_maxima(out: Path, key: str, values: tuple[float, ...],
                     label: str) -> dict[str, object]:
    """``configs/walk.yaml`` with ``key`` at each value, its figures and its GRF maxima."""
    rows = {}
    for value in values:
        folder = out / f"{key.rsplit('.', 1)[-1]}_{value:g}"
        rows[label.format(value)] = (predict(WALK, folder, {key: value})
                                     | {"vgrf_maxima_at_pct": vgrf_maxima_at(folder)})
    return rows


def force_rate(out: Path) -> dict[str, object]:
    return with_vgrf_maxima(out, "contact.force_time_constant", FORCE_RATE_TIME_CONSTANTS,
                            "force time constant {:g} s")


#: heel-off's fractions of the cycle (the shipped schedule's is 0.31, Perry)
HEEL_OFF_FRACTIONS = (0.26, 0.36, 0.41)


def heel_off(out: Path) -> dict[str, object]:
    return with_vgrf_maxima(out, "contact.schedule.heel_off", HEEL_OFF_FRACTIONS,
                            "heel off at {:g}")


#: probes that solve from the shipped config, writing under --out
SOLVE_PROBES = {"ankle-bound": ankle_bound, "hip-rotation": hip_rotation,
                "spine-rotation-cost": spine_rotation_cost, "soft-leg-stops": soft_leg_stops,
                "turn-cost": turn_cost, "mtp-spring-cost": mtp_spring_cost,
                "mtp-stiffness": mtp_stiffness, "arm-weights": arm_weights,
                "force-rate": force_rate, "shoulder-bound": shoulder_bound,
                "heel-off": heel_off, "girdle-weights": girdle_weights,
                "girdle-spring": girdle_spring, "hip-rotation-spring": hip_rotation_spring,
                "spine-rotation-spring": spine_rotation_spring,
                "work-cost": work_cost, "carried-arms": carried_arms,
                "arm-actuators": arm_actuators, "power-weights": power_weights,
                "arm-prices": arm_prices, "midpoint-smoothing": midpoint_smoothing,
                "toe-price": toe_price}
#: probes that read walk folders instead: how many, and the probe
FOLDER_PROBES = {"free-moment": (1, free_moment), "yaw-momentum": (1, yaw_momentum),
                 "ground-yaw": (1, ground_yaw),
                 "effort-split": (2, effort_split), "power-from": (1, power_from),
                 "arms-down-from": (1, arms_down_from), "at-bounds": (1, at_bounds),
                 "girdle-load": (1, girdle_load), "yaw-chain": (1, yaw_chain),
                 "feet-between-nodes": (1, feet_between_nodes),
                 "leg-distance": (1, leg_distance), "vgrf-maxima": (1, vgrf_maxima),
                 "arm-clearance": (1, arm_clearance)}
#: folder probes that solve from their folder, writing under --out too
SOLVE_FROM_FOLDER = ("power-from", "arms-down-from")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("probe", choices=(*SOLVE_PROBES, *FOLDER_PROBES))
    ap.add_argument("folders", nargs="*", type=Path,
                    help="walk result folders: one for free-moment, yaw-momentum, "
                         "ground-yaw, yaw-chain, at-bounds, girdle-load, arm-clearance, "
                         "feet-between-nodes, leg-distance, vgrf-maxima, "
                         "power-from and arms-down-from (the start), two for effort-split")
    ap.add_argument("--out", type=Path, default=Path("out/walk_probes"))
    args = ap.parse_args(argv)
    need, probe = FOLDER_PROBES.get(args.probe, (0, SOLVE_PROBES.get(args.probe)))
    if len(args.folders) != need:
        ap.error(f"{args.probe}: expected {need} walk result folder(s), got "
                 f"{len(args.folders)}")
    out = args.out / args.probe
    if args.probe in FOLDER_PROBES:
        result = (probe(*args.folders, out) if args.probe in SOLVE_FROM_FOLDER
                  else probe(*args.folders))
    else:
        result = probe(out)
    for label, figures in result.items():
        print(f"{label:45s} " + "  ".join(
            f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in figures.items()))
    print(json.dumps({"probe": args.probe, "result": result}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
