# The robot's two computers as two containers on one link (an integration-test stand-in).
#   docker compose -f docker/compose.yaml up --build
# "base" runs the talker, "vision" the listener: the same split the robot uses, by config only.
name: lineup
x-lineup: &lineup
  build: {context: .., dockerfile: docker/Dockerfile}
  image: lineup
  environment: &env
    LINEUP_BASE_IP: 172.30.0.10
    LINEUP_VISION_IP: 172.30.0.11
  stop_signal: SIGTERM
  shm_size: 256m
services:
  base:
    <<: *lineup
    environment: {<<: *env, LINEUP_THIS_IP: 172.30.0.10}
    networks: {robot: {ipv4_address: 172.30.0.10}}
    command: [lineup_host, --config, /opt/lineup/share/lineup/config/deployments/split_base.yaml]
  vision:
    <<: *lineup
    environment: {<<: *env, LINEUP_THIS_IP: 172.30.0.11}
    networks: {robot: {ipv4_address: 172.30.0.11}}
    command: [lineup_host, --config, /opt/lineup/share/lineup/config/deployments/split_vision.yaml]
networks:
  robot:
    ipam: {config: [{subnet: 172.30.0.0/24}]}
