# Nobody at the counter: the robot should go straight to the point of service and order.
map: ../maps/xavier_floor.yaml
seed: 1
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 0
service:
  robot_time_s: [10, 20]
