# Pendulum study, case 4 (sec. 6.5): case 2 plus state responses q(0.76 s) and q(1.30 s).
task: trajectory
name: pendulum case 4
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
state_responses:
  - {time: 0.76, q: reference}
  - {time: 1.30, q: reference}
transcription: {nodes: 60}
