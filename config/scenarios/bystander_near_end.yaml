# Three in line; a bystander beside the last person (off the line's axis, facing the line), and
# one standing just behind the end of the line and a little off its axis, on the far side from the
# robot, facing any way (waiting for a friend, reading a phone): near the line, not in it. By
# position and personal space alone (the paper's rule) they are the next in line; the paper's
# robot queued behind such a person and stayed there (paper, Section 5).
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
  - {near: last, side: right, offset_m: [0.40, 0.55], along_m: [0.65, 0.80], facing: random}
service:
  time_s: [20, 40]
  # The one at the counter has a long order: the line still stands where it stood, bystanders
  # included, when the robot looks at it (~65-75 s in). With 20-40 s, one to three had been served
  # by then, the line had moved up away from the bystanders, and the trap was gone.
  first_time_s: [80, 100]
