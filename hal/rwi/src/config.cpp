// The `rwi` backend's parameters: names, defaults, units and checks (docs/hal/rwi_base.md).
#include "lineup/hal/rwi/config.hpp"

namespace lineup::hal::rwi {

Config load_config(Parameters& p) {
  Config c;
  c.device = p.get<std::string>("rwi_device", "", "serial device of the RWI base controller, e.g. /dev/ttyS0");
  if (c.device.empty()) p.fail("rwi_device", "must name the base controller's serial device");
  c.baud = p.get<int>("rwi_baud", 9600, "serial speed, baud");
  if (c.baud != 9600 && c.baud != 19200 && c.baud != 38400 && c.baud != 57600 && c.baud != 115200) {
    p.fail("rwi_baud", "must be one of 9600, 19200, 38400, 57600, 115200");
  }
  c.counts_per_cm = p.get_in_range<double>("rwi_counts_per_cm", 273.0, 10.0, 2000.0,
                                           "translate encoder counts per cm (273 in Xavier-era code; unverified)");
  c.rot_counts_per_rev = p.get_in_range<double>("rwi_rot_counts_per_rev", 1024.0, 16.0, 65536.0,
                                                "heading counts per turn");
  c.rotate_positive_cw = p.get<bool>("rwi_rotate_positive_cw", true, "the base's positive rotation is clockwise");
  const int bit = p.get<int>("rwi_direction_bit", 0x800, "status word bit meaning 'negative direction' (0x800 or 0x100)");
  if (bit <= 0 || bit > 0x8000 || (bit & (bit - 1)) != 0) p.fail("rwi_direction_bit", "must be a single bit of a 16-bit word");
  c.direction_bit = static_cast<std::uint16_t>(bit);
  c.status_bumps = p.get<bool>("rwi_status_bumps", true, "ask for the bump switch field in status reports");
  c.bumps_active_low = p.get<bool>("rwi_bumps_active_low", true, "a 0 bit is a pressed panel (FFFF = none)");
  c.bump_panels = p.get_in_range<int>("rwi_bump_panels", 8, 1, 12, "bump panels on bits 0..n-1, panel 0 ahead, CCW");
  c.status_period_s = p.get_in_range<double>("rwi_status_period_s", 0.1, 0.02, 10.0, "status report period, s");
  c.watchdog_s = p.get_in_range<double>("rwi_watchdog_s", 2.0, 0.1, 255.0, "the controller's watchdog, s");
  c.status_timeout_s = p.get_in_range<double>("rwi_status_timeout_s", 1.0, 0.05, 60.0, "no report for this long: link failure, s");
  if (c.status_timeout_s <= c.status_period_s) p.fail("rwi_status_timeout_s", "must be longer than rwi_status_period_s");
  c.reconnect_s = p.get_in_range<double>("rwi_reconnect_s", 1.0, 0.02, 60.0, "wait before reopening, s");
  c.connect_timeout_s = p.get_in_range<double>("rwi_connect_timeout_s", 2.0, 0.1, 60.0, "first report after connecting, s");
  c.trans_accel_mps2 = p.get_in_range<double>("rwi_trans_accel_mps2", 0.3, 0.01, 5.0, "the controller's translate acceleration, m/s^2");
  c.rot_accel_radps2 = p.get_in_range<double>("rwi_rot_accel_radps2", 1.5, 0.01, 20.0, "the controller's rotate acceleration, rad/s^2");
  const auto protocol = p.get<std::string>("rwi_protocol", "direct", "direct (binary MCP, BeeSoft) or ascii (Xavier's rwibase_interface)");
  if (protocol != "direct" && protocol != "ascii") p.fail("rwi_protocol", "must be 'direct' or 'ascii'");
  c.ascii = protocol == "ascii";
  c.enter_direct_mode = p.get<bool>("rwi_enter_direct_mode", true, "send the ASCII 'DM' sequence before binary commands");
  return c;
}

}  // namespace lineup::hal::rwi
