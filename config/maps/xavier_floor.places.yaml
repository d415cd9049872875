# Named places on the map (metres, degrees counter-clockwise from +x).
# point_of_service: where the head of the line stands, facing the counter.
map: xavier_floor.yaml
counter: {x_m: 26.5, y_m: 14, theta_deg: 0, size_x_m: 0.8, size_y_m: 3, height_m: 1.05}
poses:
  arrival: {x_m: 17.75, y_m: 1.6, theta_deg: 90}
  attendant: {x_m: 27.5, y_m: 14, theta_deg: 180}
  counter: {x_m: 26.5, y_m: 14, theta_deg: 180}
  exit: {x_m: 22, y_m: 18.6, theta_deg: 90}
  exit_waypoint: {x_m: 25, y_m: 16.4, theta_deg: 150}
  foyer_entrance: {x_m: 16.6, y_m: 10, theta_deg: 0}
  lab_door: {x_m: 9.6, y_m: 10, theta_deg: 0}
  lab_home: {x_m: 5, y_m: 11, theta_deg: 0}
  line_approach: {x_m: 25.6, y_m: 12.5, theta_deg: 90}
  line_near: {x_m: 23.6, y_m: 16, theta_deg: -90}
  line_side: {x_m: 23, y_m: 17.5, theta_deg: -90}
  point_of_service: {x_m: 25.6, y_m: 14, theta_deg: 0}
