# line_of_3, with the robot standing on the line's axis behind its last member, facing the counter.
map: ../../../config/maps/xavier_floor.yaml
seed: 3
time_limit_s: 120
robot:
  start: {x_m: 20.5, y_m: 14.0, theta_deg: 0}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
service:
  time_s: [20, 40]
  robot_time_s: [10, 20]
