# Two in line; one more person walks up from the side and joins the end just as the robot comes
# near it (the race for the last place: the paper's late joiner), and another arrives later, when
# the robot is already in line.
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
  - {time_s: 0, robot_within_m: 3.0, count: 1, from: line_side}
  - {time_s: 80, count: 1, from: arrival}
service:
  time_s: [25, 40]
