# The robot at lab_home, three people in line at the counter; typical odometry noise.
map: ../../../config/maps/xavier_floor.yaml
seed: 5
time_limit_s: 300
robot:
  start: {place: lab_home}
line:
  count: 3
  spacing: uniform
