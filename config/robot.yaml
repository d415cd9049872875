# Xavier, the real robot, in one host process: every device named (docs/hal/ptu.md,
# docs/hal/rwi_base.md, docs/hal/speech_espeak.md, docs/hal/cameras.md).
#   build/apps/lineup_host/lineup_host --config config/robot.yaml
#
# STATUS: the base and the pan-tilt head have been run against their emulators; speech (espeak-ng)
# and the cameras (V4L2) have been tested without hardware only. Before the first run on the
# robot: write config/stereo_calibration.yaml with `lineup calibrate` (the stereo camera refuses
# to start without it) and put the cameras' real device names below. A camera device that does
# not exist stops the host at start-up, naming it. The sonar ring (Denning) and the laser
# striper (Nomadic Sensus 500) have no public wire protocol: they are `none` (no readings), so
# nothing that needs them can run on this robot yet.
#
# Serial device names are Xavier-era defaults: check them on the machine (udev names under
# /dev/serial/by-id are more stable than /dev/ttySN; likewise /dev/v4l/by-id for the cameras).
host:
  name: xavier
  domain: 0
  clock: wall
components:
  - name: base
    library: base_driver
    parameters:
      backend: rwi                  # RWI B24 controller, binary direct mode
      rwi_device: /dev/ttyS0        # Xavier's software used ttyS0 at 9600 baud
      rwi_baud: 9600
      rwi_protocol: direct          # binary MCP as BeeSoft drove Xavier; `ascii` for rwibase_interface: OPEN POINT
      rwi_counts_per_cm: 273.0      # Xavier-era code's BASE_COUNTS_PER_CM; UNVERIFIED for this base: calibrate
      rwi_rot_counts_per_rev: 1024.0
      rwi_rotate_positive_cw: true  # BeeSoft: the base's positive rotation is clockwise
      rwi_direction_bit: 2048       # 0x800, the MCP header's direction bit; Xavier's ASCII parser used 0x100 (256): UNVERIFIED
      rwi_status_bumps: true        # bump switches in the status report (bit 3): INFERRED from the ASCII protocol
      rwi_bumps_active_low: true    # FFFF = no bump (Xavier code); BeeSoft's simulator had the opposite: UNVERIFIED
      rwi_bump_panels: 8            # UNVERIFIED: count and order of the B24's panels
      rwi_status_period_s: 0.1
      rwi_watchdog_s: 2.0           # the controller's own watchdog, re-armed every 0.8 s
      rwi_status_timeout_s: 1.0
      sonar_backend: none           # Denning ring: protocol not public (devices.md section 9.7)
      laser_backend: none           # Sensus 500 striper: protocol not public
      bumpers_backend: rwi          # from the base controller's status reports
      max_v_mps: 0.20               # the paper's top speed
      watchdog_s: 0.5
  - name: head
    library: head_driver
    parameters:
      backend: ptu                  # Directed Perception PTU-46-17.5, ASCII protocol
      ptu_device: /dev/ttyS1        # UNVERIFIED: which port the head used on Xavier
      ptu_baud: 9600                # factory default
      ptu_pan_sign: 1               # UNVERIFIED: direction of the unit's positive pan and tilt
      ptu_tilt_sign: 1
  - name: speech
    library: speech
    parameters:
      backend: espeak               # espeak-ng, in-process (Xavier had a commercial TTS board)
      espeak_voice: en-us
      espeak_rate_wpm: 160
      espeak_output: audio          # the default sound device; `wav` + espeak_wav_dir to record instead
  - name: stereo
    library: stereo_camera
    parameters:
      backend: v4l2                 # two V4L2 cameras on the head, one thread each, paired by stamp
      v4l2_left_device: /dev/video0   # UNVERIFIED: use the /dev/v4l/by-id names of the two cameras
      v4l2_right_device: /dev/video1
      v4l2_width: 640
      v4l2_height: 480
      v4l2_fps: 15
      exposure_s: 0.01              # manual, the same on both (stereo matching wants equal photometry)
      gain_db: 0.0
      max_skew_s: 0.033             # half a frame period at 15 Hz
      calibration_file: config/stereo_calibration.yaml   # from `lineup calibrate`
  - name: cup
    library: cup_camera
    parameters:
      backend: v4l2                 # the cup-holder camera, looking down into the holder
      v4l2_device: /dev/video2      # UNVERIFIED
      v4l2_width: 320
      v4l2_height: 240
      v4l2_fps: 5
      exposure_s: 0.02
      gain_db: 0.0
