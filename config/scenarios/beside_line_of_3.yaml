# A line of 3 at the counter, seen from the side: the robot stands 2.4 m south of the line,
# facing north (90 degrees), so all three people are in the camera's view and none hides
# another. Long service times keep them standing for the test's few seconds.
map: ../maps/xavier_floor.yaml
seed: 3
time_limit_s: 120
robot:
  start: {x_m: 24.7, y_m: 11.6, theta_deg: 90}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
service:
  time_s: 100
  robot_time_s: 100
