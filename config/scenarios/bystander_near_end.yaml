# Three in line; a bystander beside the last person (off the line's axis, facing the line), and
# one standing behind the end of the line but facing away (near the line, not in it).
map: ../maps/xavier_floor.yaml
seed: 31
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 3
  spacing: uniform
  orientation_sigma_deg: 8
bystanders:
  - {near: last, side: left, offset_m: [1.5, 2.5], along_m: [-0.3, 0.3], facing: line}
  - {near: last, side: left, offset_m: [0.2, 0.4], along_m: [1.6, 1.9], facing: away}
service:
  time_s: [20, 40]
