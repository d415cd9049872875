host: {name: host_a, heartbeat_period_s: 0.5}
components:
  - name: talker
    library: talker
    parameters: {rate_hz: 20, text: "one coffee"}
