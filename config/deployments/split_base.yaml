# The "base" computer's half of a two-computer split (demo components until the robot's exist).
host: {name: base}
components:
  - name: talker
    library: talker
    parameters: {rate_hz: 5, text: "from base"}
