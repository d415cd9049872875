# A straight line of six.
map: ../maps/xavier_floor.yaml
seed: 6
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 6
  spacing: uniform
  orientation_sigma_deg: 10
service:
  time_s: [20, 40]
  robot_time_s: [10, 20]
