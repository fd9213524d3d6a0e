# Pendulum study, case 2 (sec. 6.3): oscillating motion, boundary conditions only, T = 1.79 s.
task: trajectory
name: pendulum case 2
model: ../../models/pendulum.urdf
horizon: {final_time: 1.79}
measure: torque-square
reference:
  torque: {kind: sine, amplitude: 0.1, frequency: 5.0}
  q0: [0.0]
  v0: [0.0]
boundary_conditions:
  - {at: start, q: [0.0], v: [0.0]}
  - {at: end, q: reference, v: reference}
transcription: {nodes: 60}
