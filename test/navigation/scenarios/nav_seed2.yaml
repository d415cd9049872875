# Navigation in the simulator (test/navigation/nav_sim_test.cpp), seed 2: the robot starts at
# the lab's home; nobody in line; typical odometry noise drawn from the seed.
map: ../../../config/maps/xavier_floor.yaml
seed: 2
time_limit_s: 600
robot:
  start: {place: lab_home}
line:
  count: 0
