# A person stands in the corridor, off its centre line, facing across it: the robot passes
# them (sonar and laser see them) without a bump.
map: ../../../config/maps/xavier_floor.yaml
seed: 4
time_limit_s: 600
robot:
  start: {place: lab_home}
line:
  count: 0
people:
  - {x_m: 14.5, y_m: 10.55, theta_deg: -90}
