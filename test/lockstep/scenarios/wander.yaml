# The lockstep test: the robot wanders in the foyer among a line of 4, a late joiner and a
# bystander, on a sensor-driven test component.
map: ../../../config/maps/xavier_floor.yaml
seed: 13
time_limit_s: 30
robot:
  start: {x_m: 21.0, y_m: 12.0, theta_deg: 30}
line:
  count: 4
  spacing: uniform
late_joiners:
  - {time_s: 3, count: 1, from: arrival, interval_s: 2}
bystanders:
  - {near: last, side: random, offset_m: [1.5, 2.5], along_m: [-0.5, 0.5], facing: random}
service:
  time_s: [8, 12]
