# Five in line: two turned sideways and one standing backwards (facing away from the person
# ahead); spacing follows each pair's personal spaces.
map: ../maps/xavier_floor.yaml
seed: 41
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 5
  spacing: uniform
  orientation_sigma_deg: 12
  facings: [forward, left, forward, backwards, right]
service:
  time_s: [20, 40]
