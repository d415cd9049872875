# The robot's devices in simulation, with no robot attached: the simulator and the drivers
# that will run unchanged on Xavier (only `backend:` differs there).
#   build/apps/lineup_host/lineup_host --config config/deployments/sim_base.yaml
#   build/apps/lineup/lineup topic echo base/odom          # in another terminal
# Ground truth (sim/ground_truth) is for evaluation tools only: no behaviour component may
# subscribe to it.
host:
  name: sim_base
  domain: 0
  clock: sim
components:
  - name: simulator
    library: simulator
    parameters:
      scenario: scenarios/line_of_3.yaml   # relative: against the source tree's config/
      real_time_factor: 1.0                # 0 = as fast as possible
  - name: base
    library: base_driver
    parameters:
      backend: sim
      max_v_mps: 0.20
      watchdog_s: 0.5
  - name: head
    library: head_driver
    parameters:
      backend: sim
  - name: speech
    library: speech
    parameters:
      backend: sim
  - name: cup                              # cup/image, rendered by the simulator (cup_camera_rate_hz, 5 Hz)
    library: cup_camera
    parameters:
      backend: sim
  - name: stereo                           # camera/stereo, rendered by the simulator (camera_rate_hz, 5 Hz)
    library: stereo_camera
    parameters:
      backend: sim
