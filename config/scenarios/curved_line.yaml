# A line of five that bends to the right (seen from the counter) by 15 degrees per person.
map: ../maps/xavier_floor.yaml
seed: 11
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
line:
  count: 5
  spacing: uniform
  orientation_sigma_deg: 8
  bend_deg_per_person: -15
service:
  time_s: [20, 40]
