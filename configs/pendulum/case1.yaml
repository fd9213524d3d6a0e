# Pendulum study, case 1 (Xiang et al. 2010, sec. 6.2, Table 1): simple swing without
# oscillation, boundary conditions only, T = 0.43 s. Boundary values are taken from the true
# motion: forward dynamics under tau = 0.1 sin 5t from rest at q = 0.
task: trajectory
name: pendulum case 1
model: ../../models/pendulum.urdf
horizon: {final_time: 0.43}
measure: torque-square
reference:
  torque: {kind: sine, amplitude: 0.1, frequency: 5.0}
  q0: [0.0]
  v0: [0.0]
boundary_conditions:
  - {at: start, q: [0.0], v: [0.0]}
  - {at: end, q: reference, v: reference}
transcription: {nodes: 40}
