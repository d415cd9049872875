host: {name: installed, heartbeat_period_s: 0.2}
components:
  - name: greeter
    library: greeter
    parameters: {name: barista}
