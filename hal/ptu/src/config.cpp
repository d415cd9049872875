// The `ptu` backend's parameters: names, defaults, units and checks (docs/hal/ptu.md).
#include "lineup/hal/ptu/config.hpp"

namespace lineup::hal::ptu {

Config load_config(Parameters& p) {
  Config c;
  c.device = p.get<std::string>("ptu_device", "", "serial device of the pan-tilt unit, e.g. /dev/ttyS1");
  if (c.device.empty()) p.fail("ptu_device", "must name the pan-tilt unit's serial device");
  c.baud = p.get<int>("ptu_baud", 9600, "serial speed, baud (the unit's factory default is 9600)");
  if (c.baud != 9600 && c.baud != 19200 && c.baud != 38400 && c.baud != 57600 && c.baud != 115200) {
    p.fail("ptu_baud", "must be one of 9600, 19200, 38400, 57600, 115200");
  }
  c.reply_timeout_s = p.get_in_range<double>("ptu_reply_timeout_s", 0.5, 0.02, 10.0, "wait for a reply, s");
  c.reset_timeout_s = p.get_in_range<double>("ptu_reset_timeout_s", 30.0, 0.1, 120.0, "wait for the homing after a reset, s");
  c.poll_rate_hz = p.get_in_range<double>("ptu_poll_rate_hz", 10.0, 0.5, 50.0, "position queries, Hz");
  c.reconnect_s = p.get_in_range<double>("ptu_reconnect_s", 1.0, 0.02, 60.0, "wait before reopening after a failure, s");
  c.pan_sign = p.get<int>("ptu_pan_sign", 1, "+1 when the unit's positive pan turns left (CCW from above), else -1");
  if (c.pan_sign != 1 && c.pan_sign != -1) p.fail("ptu_pan_sign", "must be 1 or -1");
  c.tilt_sign = p.get<int>("ptu_tilt_sign", 1, "+1 when the unit's positive tilt looks down, else -1");
  if (c.tilt_sign != 1 && c.tilt_sign != -1) p.fail("ptu_tilt_sign", "must be 1 or -1");
  return c;
}

}  // namespace lineup::hal::ptu
