# One step of normal walking with the 55-DOF digital human (predictive dynamics, Xiang et al.).
# Available information: subject, speed and step length, the contact schedule's event
# fractions (Perry: heel strike 0 %, foot flat 8 %, heel off 31 %, toe off 60 % of the cycle,
# so each double support is 10 % of the cycle), friction. Everything else is predicted.
task: walk
name: fast walking, 1.6 m/s
model: ../models/human55.urdf
subject: {stature: 1.75, mass: 75.0}
speed: 1.6          # m/s (fast walking)
step_length: 0.78   # m (Murray et al.: men 0.79 m at 1.54 m/s)
contact:
  mu: 0.8
  heel_points: [heel]
  forefoot_points: [met1, met5, toe]
  schedule: {foot_flat: 0.08, heel_off: 0.31, toe_off: 0.60}
  clearance: 0.015
  # Legs cannot pass through each other: every left-foot point at least 5 cm from every
  # right-foot point in space, imposed last (each NLP solved without the rows first; where
  # they do not hold there, then with them from that solution and its multipliers). Imposed
  # sideways (`lateral`) the rows floor the step width at ~0.13 m and the finer meshes widen
  # it to 0.19-0.30 m; from the start, IPOPT's path ends in a wider-stepping, costlier walk
  # (docs/walking.md, Mesh study).
  min_foot_distance: 0.05   # m
  foot_separation: distance
  foot_separation_last: true
  # ... nor above the feet: without this the fast step's swing shank passes through the
  # stance one (their axes 0.1 mm apart; the step 0.038 m wide); the shanks' axes at
  # least 5 cm apart in every NLP of the walk (docs/walking.md, Other configs)
  min_shank_distance: 0.05   # m
# The performance measure: the effort of the actuators, plus what stretched tissue and fast
# segment motions cost (PredSim's passive-torque and acceleration terms, Falisse et al. 2019;
# docs/walking.md "Physiology"): passive moments are not free, a trunk rocking about the hips
# is not either. The squared power of each active torque (|tau q'| / 100 W) prices the work
# that effort alone leaves free: without it the whole body yawed ~75 deg about the stance hip
# with the arms unpriced, and the step is 0.23 m wide with them priced (docs/walking.md,
# Results "A cost on the actuators' power"). The spine's effort counted
# once: human55 bends at four levels in series where one lumbar actuator of 300 N m carries
# the moment in the sources, so each level's effort is weighted tau_max^2 / (4 * 300^2)
# (flexion 250, bending 200, rotation 100 N m; docs/walking.md, Results). The arms below
# the girdle are torque actuators priced per N m as PredSim prices its 150 N m arm
# actuators against its muscles (excitation weight 1e6 over 8 actuators against activation
# weight 2000 over 92 muscles of ~6 per leg DOF): weight 959 (tau_max / 150 N m)^2, so
# shoulder flexion and abduction 425.9, rotation 153.3, elbow 345.0, pronation 9.6, wrist
# 26.6 and 17.0 (1000 each before, whatever the DOF's strength). Unpriced, the arms are a
# cheap counterweight held behind the back (docs/walking.md, Physiology, Results).
measure:
  kind: effort
  passive_weight: 3.0
  acceleration_weight: 0.01
  power_weight: 0.3
  joint_weights: {l5s1_flexion: 0.1736, l5s1_bending: 0.1111, l5s1_rotation: 0.0278,
                  l3l4_flexion: 0.1736, l3l4_bending: 0.1111, l3l4_rotation: 0.0278,
                  t12l1_flexion: 0.1736, t12l1_bending: 0.1111, t12l1_rotation: 0.0278,
                  t6t7_flexion: 0.1736, t6t7_bending: 0.1111, t6t7_rotation: 0.0278,
                  left_shoulder_flexion: 425.9, left_shoulder_abduction: 425.9,
                  left_shoulder_rotation: 153.3, left_elbow_flexion: 345.0,
                  left_elbow_pronation: 9.6, left_wrist_flexion: 26.6,
                  left_wrist_deviation: 17.0}
# Physiology (docs/walking.md, "Physiology"): passive joint moments in the equations of
# motion (Riener & Edrich legs, Anderson & Pandy limit torques, PredSim damping), first-order
# torque actuators whose excitations the effort counts (t_a = 35 ms), and legs that cannot
# cross. None of it comes from gait data. The toe joint's own spring (D'Hondt et al. 2024,
# 1 N m/rad), not the 25 N m/rad that lumps the plantar fascia in: that one also holds the
# toes down when the lifting foot has let its load go (docs/walking.md, Physiology).
# Arms cannot pass through the trunk: elbow and wrist stay outside the drawn pelvis, lumbar
# and lower-thorax segments (docs/walking.md, Physiology). With the arms priced as
# actuators they hang and swing, and without it the hanging hand sweeps into the pelvis.
arm_clearance: true
passive_moments: {scale: 1.0, legs: riener-edrich, mtp: dhondt2024}
actuators: {time_constant: 0.035}
# 24 intervals (22 ms each), solved cold on 12 first: the mesh study's (docs/walking.md, Mesh
# study): from 24 to 64 intervals the step widens 0.084 -> 0.104 m, the knee's swing peak
# rises 57 -> 62 deg, the effort 9 % (not converged; the cold walk at 24 takes ~75 s); at 12
# the step is 1 cm wide. A library start solves the 24 intervals at once.
# torque_scale_floor: an unloaded torque (a hanging arm) is scaled by at least 10 % of its limit.
transcription: {nodes: 24, first_nodes: 12, torque_scale_floor: 0.1}
# initial_guess: library starts from the nearest solved gait shipped with predyn
# (predyn/data/gaits, docs/walking.md "Initial guess"); with `predict --cold` or no match it
# solves the walk on the sagittal model first (a few seconds) and starts from its motion.
solver: {tolerance: 1.0e-4, max_iterations: 3000, hessian: exact, initial_guess: library}
