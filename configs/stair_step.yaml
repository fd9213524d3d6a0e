# One step up a stair (rise 0.17 m, one tread per step: going = step length 0.30 m), climbed
# step over step, 55-DOF digital human. The step ends a tread ahead and a rise higher.
# Available information: subject, speed and step length, the contact schedule's event
# fractions (Perry: heel strike 0 %, foot flat 8 %, heel off 31 %, toe off 60 % of the cycle,
# so each double support is 10 % of the cycle), friction. Everything else is predicted.
task: walk
name: stair ascent, rise 0.17 m
model: ../models/human55.urdf
subject: {stature: 1.75, mass: 75.0}
speed: 0.5          # m/s (stair ascent: ~90-100 steps/min)
step_length: 0.30   # m: the going of the stair
contact:
  mu: 0.8
  heel_points: [heel]
  forefoot_points: [met1, met5, toe]
  schedule: {foot_flat: 0.08, heel_off: 0.31, toe_off: 0.60}
  clearance: 0.015
  min_foot_distance: 0.05   # m, every left-foot point left of every right-foot point
ground: {kind: stairs, rise: 0.17}   # m per step
# The performance measure: the effort of the actuators, plus what stretched tissue and fast
# segment motions cost (PredSim's passive-torque and acceleration terms, Falisse et al. 2019;
# docs/walking.md "Physiology"): passive moments are not free, a trunk rocking about the hips
# is not either.
measure: {kind: effort, passive_weight: 3.0, acceleration_weight: 0.01}
# Physiology (docs/walking.md, "Physiology"): passive joint moments in the equations of
# motion (Riener & Edrich legs, Anderson & Pandy limit torques, PredSim damping), first-order
# torque actuators whose excitations the effort counts (t_a = 35 ms), and legs that cannot
# cross. None of it comes from gait data. The toe joint keeps the spring its library entry
# was solved with (Falisse et al. 2022, 25 N m/rad; the walks have D'Hondt et al. 2024's:
# docs/walking.md, Physiology).
passive_moments: {scale: 1.0, legs: riener-edrich, mtp: falisse2022}
actuators: {time_constant: 0.035}
# 24 intervals (25 ms each): at 12 the swing toe passed through the nosing's corner between
# collocation points (5 mm deep); at 24 it clears it (docs/tasks.md).
# torque_scale_floor: an unloaded torque (a hanging arm) is scaled by at least 10 % of its limit.
transcription: {nodes: 24, torque_scale_floor: 0.1}
# initial_guess: library starts from the stair entry shipped with predyn (predyn/data/gaits,
# human55_stair_0.17, a rise within 0.05 m); with `predict --cold` or no match it solves the
# walk on the sagittal model first and climbs by continuation in the rise (the arms end
# raised on that path: docs/tasks.md).
solver: {tolerance: 1.0e-4, max_iterations: 3000, hessian: exact, initial_guess: library}
