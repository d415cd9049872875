# The vision slice in simulation for people_detector_sim_test: simulator (cameras at 5 Hz),
# head, stereo camera and people detector in one host. The test passes --domain.
host: {name: vision_test, clock: sim}
components:
  - name: simulator
    library: simulator
    parameters:
      scenario: scenarios/beside_line_of_3.yaml  # against config/
      real_time_factor: 1.0
      camera_rate_hz: 5.0
  - {name: head, library: head_driver, parameters: {backend: sim}}
  - {name: stereo, library: stereo_camera, parameters: {backend: sim}}
  - name: detector
    library: people_detector
    parameters: {tilt_axis_z_m: 1.20}
