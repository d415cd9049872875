host: {name: host_b, heartbeat_period_s: 0.5}
components:
  - name: listener
    library: listener
    parameters: {log_every: 10}
