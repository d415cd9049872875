# Nobody in line; the robot stands at the point of service, so that an order is heard at once
# and the cup comes 1 s later.
map: ../../../config/maps/xavier_floor.yaml
seed: 5
time_limit_s: 600
robot:
  start: {place: point_of_service}
line:
  count: 0
service:
  robot_time_s: 1
