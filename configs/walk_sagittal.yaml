# One step of normal walking with the sagittal (planar) reduction of the digital human:
# 10 DOF (pelvis_tx, pelvis_tz, pelvis_tilt unactuated; spine, hips, knees, ankles). Its foot is
# one rigid segment (no toe joint), so the forefoot contact points are the metatarsal heads:
# with the toe tip also loaded a rigid foot could not lift its heel.
task: walk
name: normal walking, sagittal model, 1.3 m/s
model: ../models/sagittal.urdf
subject: {stature: 1.75, mass: 75.0}
speed: 1.3
step_length: 0.68
contact:
  mu: 0.8
  heel_points: [heel]
  forefoot_points: [met1, met5]
  schedule: {foot_flat: 0.08, heel_off: 0.31, toe_off: 0.60}
  clearance: 0.015
  min_foot_distance: 0.05   # m (not imposed on a planar model: its feet cannot move sideways)
# The performance measure: the effort of the actuators, plus what stretched tissue and fast
# segment motions cost (PredSim's passive-torque and acceleration terms, Falisse et al. 2019;
# docs/walking.md "Physiology"): passive moments are not free, a trunk rocking about the hips
# is not either.
measure: {kind: effort, passive_weight: 3.0, acceleration_weight: 0.01}
# Physiology (docs/walking.md, "Physiology"): passive joint moments in the equations of
# motion (Riener & Edrich legs, Anderson & Pandy limit torques, PredSim damping), first-order
# torque actuators whose excitations the effort counts (t_a = 35 ms), and legs that cannot
# cross. None of it comes from gait data.
passive_moments: {scale: 1.0, legs: riener-edrich}
actuators: {time_constant: 0.035}
transcription: {nodes: 20}
solver: {tolerance: 1.0e-6, max_iterations: 3000, hessian: exact, progress_every: 50}
