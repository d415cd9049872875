# A straight line of three, facing the counter with natural variance.
map: ../maps/xavier_floor.yaml
seed: 3
time_limit_s: 600
robot:
  start: {place: foyer_entrance}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
service:
  time_s: [20, 40]
  robot_time_s: [10, 20]
