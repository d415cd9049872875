# config/scenarios/line_of_3.yaml with the robot starting 4 m from the observation point (where
# the navigator would have brought it) and a slower attendant, so that the line is still there
# when the robot arrives and the ctest stays short.
map: ../../../config/maps/xavier_floor.yaml
seed: 3
time_limit_s: 300
robot:
  start: {x_m: 21.5, y_m: 12.0, theta_deg: 0}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
service:
  time_s: [60, 90]
  robot_time_s: [10, 20]
