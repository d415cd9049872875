#!/bin/sh
# Instantiates the two-computer DDS profile when LINEUP_THIS_IP is set (robot or compose split),
# then runs the command. Without it the default loopback profile applies.
set -eu
if [ -n "${LINEUP_THIS_IP:-}" ]; then
  template=/opt/lineup/share/lineup/config/dds/robot_two_computers.xml.template
  sed -e "s/THIS_IP/${LINEUP_THIS_IP}/g" -e "s/BASE_IP/${LINEUP_BASE_IP:?}/g" \
      -e "s/VISION_IP/${LINEUP_VISION_IP:?}/g" "$template" > /tmp/lineup_robot.xml
  export LINEUP_DDS_PROFILES=/tmp/lineup_robot.xml
  export LINEUP_DDS_PROFILE=lineup_robot
fi
exec "$@"
