# Three in line (one or two are served while the robot is on its way); one more person, standing
# 2 m off the end of the line, joins it as soon as the robot comes within 1.3 m of the place where
# the next in line would stand. The robot looks from 1.5 m beside the line, so that is after its
# look, as it starts to drive in: the joiner takes the place the robot planned for itself, the
# paper's late joiner ("another person would enter the line after the robot had determined where
# the end of the line should be"). The joiner takes the place once within
# walking.join_radius_m of it. Another arrives later, when the robot is in line.
# (Until 2026-12-24 the first joiner walked 3.6 m from line_side at 1.6 m: they came during the
# look, and the robot saw them and planned behind them in both modes.)
map: ../maps/xavier_floor.yaml
seed: 21
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
late_joiners:
  - {time_s: 0, robot_within_m: 1.3, count: 1, from: line_near}
  - {time_s: 80, count: 1, from: arrival}
service:
  time_s: [30, 45]
