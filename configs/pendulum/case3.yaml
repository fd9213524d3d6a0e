# Pendulum study, case 3 (sec. 6.4): case 2 plus one state response q(0.76 s) from the true motion.
task: trajectory
name: pendulum case 3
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
transcription: {nodes: 60}
