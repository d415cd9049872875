# Navigation with three people in line at the counter (lineup_bench_navigation --scenario): the
# robot starts at the lab's home; the route's line_approach leg ends beside the line.
map: ../../../config/maps/xavier_floor.yaml
seed: 5
time_limit_s: 600
robot:
  start: {place: lab_home}
line:
  count: 3
  spacing: uniform
