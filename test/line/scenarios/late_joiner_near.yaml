# config/scenarios/late_joiner.yaml with the robot starting 4 m from the observation point and
# the late joiners timed to arrive while the robot looks for the end of the line and enters it.
map: ../../../config/maps/xavier_floor.yaml
seed: 21
time_limit_s: 300
robot:
  start: {x_m: 21.5, y_m: 12.0, theta_deg: 0}
line:
  count: 2
  spacing: uniform
  orientation_sigma_deg: 8
late_joiners:
  - {time_s: 8, count: 1, from: arrival}
  - {time_s: 22, count: 1, from: arrival}
service:
  time_s: [60, 90]
