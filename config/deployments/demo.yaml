# The framework demo: two components talking through one host.
#   build/apps/lineup_host/lineup_host --config config/deployments/demo.yaml
host:
  name: demo
  domain: 0
  heartbeat_period_s: 1.0
components:
  - name: talker
    library: talker
    parameters:
      rate_hz: 2.0
      text: "one coffee, please"
  - name: listener
    library: listener
