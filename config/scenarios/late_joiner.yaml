# Three in line (one or two are served while the robot is on its way); one more person walks up
# from the side (about 3.6 m away) and joins the end as soon as the robot comes within 1.6 m of
# the place where the next in line would stand, i.e. as the robot reaches the point 1.5 m beside
# it from which it looks: the person walks in while the robot looks and starts to enter, a race
# for the last place (the paper's late joiner: "another person would enter the line after the
# robot had determined where the end of the line should be"). The joiner takes the place once
# within walking.join_radius_m of it. Another arrives later, when the robot is in line.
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
  - {time_s: 0, robot_within_m: 1.6, count: 1, from: line_side}
  - {time_s: 80, count: 1, from: arrival}
service:
  time_s: [30, 45]
