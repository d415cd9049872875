# The vision computer's components in simulation: the simulator renders the stereo pair, the
# head and stereo_camera drivers run as on the robot (backend: sim), and people_detector
# publishes everyone in view in the robot frame.
#   build/apps/lineup_host/lineup_host --config config/deployments/sim_vision.yaml
#   build/apps/lineup/lineup topic echo people/detections      # in another terminal
# Ground truth (sim/ground_truth) is for evaluation tools only: no behaviour component may
# subscribe to it.
host:
  name: sim_vision
  domain: 0
  clock: sim
components:
  - name: simulator
    library: simulator
    parameters:
      # The robot stands beside the line of 3, facing it: all three in view.
      scenario: scenarios/beside_line_of_3.yaml   # against config/
      real_time_factor: 1.0
      camera_rate_hz: 5.0
      camera_tilt_axis_z_m: 1.20
  - name: head
    library: head_driver
    parameters:
      backend: sim
  - name: stereo
    library: stereo_camera
    parameters:
      backend: sim
  - name: people
    library: people_detector
    parameters:
      tilt_axis_z_m: 1.20      # the simulator's camera_tilt_axis_z_m: keep the two equal
      max_depth_m: 4.0
      track_gate_m: 0.5
