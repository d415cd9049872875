# The whole coffee errand in simulation, in one host process (issue 6, paper Table 2):
#   build/apps/lineup_host/lineup_host --config config/sim_coffee.yaml
#   build/apps/lineup/lineup order coffee --wait          # in another terminal
#   build/apps/lineup/lineup errand status --follow
# Simulated clock: the simulator is the time source; every timer runs on simulated time.
#
# Run by scripts/run.sh (quick start 1) and by test/bench/errand_trials.
#
# Data flow: simulator -> drivers (base, head, speech, cameras) -> people_detector, localizer,
# cup_detector -> errand -> navigator / stand_in_line -> drive_mux (owner from drive/select) ->
# base/cmd_vel -> base_driver.
host:
  name: sim_coffee
  domain: 0
  clock: sim
components:
  - name: simulator
    library: simulator
    parameters:
      scenario: scenarios/line_of_3.yaml   # relative: against the source tree's config/
      real_time_factor: 0                  # 0 = as fast as the machine allows (1 = real time)
      # Step only when every component of the host is idle. Free-running at factor 0, the world
      # outruns the components on a fast machine (the robot never left its start: the navigator's
      # goal timed out after 170 simulated s within 1 s of wall).
      lockstep: true
      camera_rate_hz: 5.0
      trace_dir: /tmp/lineup_trace         # the run's trace CSV and top-down PNG, written at the end
  # Drivers: the same on Xavier, only `backend:` differs.
  - name: base
    library: base_driver
    parameters: {backend: sim, max_v_mps: 0.20, watchdog_s: 0.5}
  - name: head
    library: head_driver
    parameters: {backend: sim}
  - name: speech
    library: speech
    parameters: {backend: sim}
  - name: cup_camera                       # sim/cup/image -> cup/image
    library: cup_camera
    # On demand: images only while the errand needs to know about the cup (between errands, and
    # from ordering until the cup is thanked for); the simulator then renders only those.
    parameters: {backend: sim, on_demand: true}
  - name: stereo                           # sim/camera/stereo -> camera/stereo
    library: stereo_camera
    # On demand: pairs only while someone needs them (stand_in_line: every pair while it finds the
    # end of the line, joins and waits in line; navigator: people_rate_hz, 0.5 Hz, while it drives).
    # The simulator then renders only those: the rendered pair and its disparity are most of a
    # simulated run's CPU.
    parameters: {backend: sim, on_demand: true}
  # Perception.
  - name: people                           # camera/stereo -> people/detections
    library: people_detector
  - name: cup_detector                     # cup/image -> cup/state
    library: cup_detector
    parameters: {debounce_frames: 3, threshold: 0.5}
  # Localisation, navigation, standing in line, arbitration.
  - name: localizer                        # base/odom, base/sonar, base/laser -> nav/pose
    library: localizer
    parameters: {initial_place: foyer_entrance}   # where the scenarios start the robot
  - name: navigator                        # nav/goal -> nav/cmd_vel, nav/status
    library: navigator
  - name: stand_in_line                    # line/task, people/detections -> line/cmd_vel, line/status
    library: stand_in_line
  - name: drive_mux                        # drive/select + */cmd_vel -> base/cmd_vel
    library: drive_mux
  # The errand: Table 2.
  - name: errand
    library: errand
    parameters:
      places_file: maps/xavier_floor.places.yaml
      approach_place: line_approach
      point_of_service_place: point_of_service
      default_return_place: foyer_entrance   # if no nav/pose was heard when the order came
      phrase: "Hello. One {item}, please."
      waiting_for_cup_timeout_s: 300
