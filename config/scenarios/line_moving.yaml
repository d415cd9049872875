# A line of five that moves while the robot approaches: short service times, so people are
# served and step up while the robot is still on its way and while it looks for the end.
map: ../maps/xavier_floor.yaml
seed: 11
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 5
  spacing: uniform
  orientation_sigma_deg: 8
late_joiners:
  - {time_s: 30, count: 1, from: arrival}
service:
  time_s: [12, 20]
  robot_time_s: [10, 20]
