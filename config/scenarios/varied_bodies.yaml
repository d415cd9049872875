# Five in line with very different bodies: a tall man with a hat, a short person, a broad one,
# a slim one with a hat, and one drawn at random.
map: ../maps/xavier_floor.yaml
seed: 51
time_limit_s: 900
robot:
  start: {place: foyer_entrance}
bodies:
  height_m: [1.50, 1.95]
  hat_probability: 0.3
line:
  count: 5
  spacing: uniform
  orientation_sigma_deg: 8
  bodies:
    - {height_m: 1.95, girth: 0.7, hat: true}
    - {height_m: 1.50, girth: 0.3, hat: false}
    - {height_m: 1.75, girth: 1.0, head_radius_m: 0.105}
    - {height_m: 1.62, girth: 0.0, head_radius_m: 0.085, hat: true}
service:
  time_s: [20, 40]
