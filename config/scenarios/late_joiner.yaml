# Two in line; one more person arrives while the robot is approaching and joins the end, and
# another arrives later, when the robot is already in line.
map: ../maps/xavier_floor.yaml
seed: 21
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 2
  spacing: uniform
  orientation_sigma_deg: 8
late_joiners:
  - {time_s: 12, count: 1, from: arrival}
  - {time_s: 80, count: 1, from: arrival}
service:
  time_s: [25, 40]
