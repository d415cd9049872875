# The robot faces the foyer's east wall (x = 29 m) 0.49 m from its bumper: driving ahead bumps.
map: ../../../config/maps/xavier_floor.yaml
seed: 1
time_limit_s: 120
robot:
  start: {x_m: 28.2, y_m: 10.0, theta_deg: 0}
line:
  count: 0
