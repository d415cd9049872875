#pragma once
// rwi::Device: the RWI B24 base controller in binary direct mode on a serial line, driven from
// its own I/O thread (no DDS; the `rwi` MobileBase and Bumpers backends are thin adapters).
// Other threads only fill a one-slot velocity mailbox and read snapshots.
//
// Connecting (at start and after every failure): open the port, "\rBE FFFF\rDM\r" (enter
// direct mode), wait, drain, seven zero bytes (resynchronise the command parser), then: joystick
// off, accelerations, halt both axes, status fields and period, the controller's watchdog. The
// link is up when the first status report arrives. While up, the watchdog is re-armed every
// 0.4 x its interval from the I/O thread. No status report for status_timeout_s, or an I/O
// error, is a link failure: halt is sent (best effort), the port is closed and reopened after
// reconnect_s. After a failure and after the controller's watchdog fired, only commands given
// after the link came back (or after the watchdog message) are sent: nothing stale is replayed.
//
// With `ascii` the same commands go out in the ASCII command language ("TV b1c\r") and the
// ASCII status reports and messages are parsed instead (which of the two Xavier used is an open
// point); the rest is the same.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lineup::hal::rwi {

struct Config {
  std::string device;                 // e.g. /dev/ttyS0
  int baud = 9600;
  double counts_per_cm = 273.0;       // translate encoder counts per cm [unverified for the B24]
  double rot_counts_per_rev = 1024.0; // heading and rotate counts per turn
  bool rotate_positive_cw = true;     // the base's positive rotation (R+) is clockwise
  std::uint16_t direction_bit = 0x0800;  // status word bit for "negative direction" (0x0100 in Xavier's ASCII code)
  bool status_bumps = true;           // ask for the bump switch field (bit 3) [inferred]
  bool bumps_active_low = true;       // a 0 bit is a pressed panel (FFFF = none) [unverified]
  int bump_panels = 8;                // panels on the bumper bits 0..n-1, evenly spaced, panel 0 ahead
  double status_period_s = 0.1;       // status report period
  double watchdog_s = 2.0;            // the controller's own watchdog interval
  double status_timeout_s = 1.0;      // no report for this long: link failure
  double reconnect_s = 1.0;
  double connect_timeout_s = 2.0;     // first report after entering direct mode
  double trans_accel_mps2 = 0.3;
  double rot_accel_radps2 = 1.5;
  double battery_period_s = 5.0;
  bool enter_direct_mode = true;      // send "\rBE FFFF\rDM\r" first (false: the line is already binary)
  bool ascii = false;                 // the ASCII command language instead of direct mode [open point]
};

struct Odometry {
  double x_m = 0, y_m = 0, theta_rad = 0;  // start pose = origin, CCW
  double v_mps = 0, omega_radps = 0;
  double distance_m = 0;
  std::uint32_t clock = 0;  // the base's clock, 1/256 s
};

struct Status {
  bool connected = false;
  bool motors_enabled = false;  // neither axis limp
  bool fault = false;           // error report or link failure, until the next connect
  std::uint16_t bumps_raw = 0;
  std::vector<bool> bumped;     // per panel
  double battery_v = 0;
  std::uint8_t error_flags = 0; // last error report (TERR 1, TC 2, RERR 4, RC 8, BHI 0x10, BLO 0x20)
  std::string last_error;
  std::uint64_t reports = 0, bad_packets = 0, bad_reports = 0, watchdog_fired = 0, error_reports = 0,
                resyncs = 0, link_failures = 0, connects = 0, commands_sent = 0, dropped_commands = 0;
  bool any_bump() const {
    for (bool b : bumped) {
      if (b) return true;
    }
    return false;
  }
};

class Device {
 public:
  explicit Device(Config config);
  ~Device();  // halts the base, stops the reports, closes the port
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // Forward speed (m/s) and CCW turn rate (rad/s) to hold. False (counted) while disconnected.
  bool set_velocity(double v_mps, double omega_radps);
  Status status() const;
  std::optional<Odometry> odometry() const;
  const Config& config() const { return config_; }

  // Called on the I/O thread after every status report; must not block (post it elsewhere).
  int add_listener(std::function<void()> listener);
  void remove_listener(int id);

 private:
  struct Velocity {
    double v, omega;
  };
  class Link;
  void run();
  bool connect(Link& link);
  void serve(Link& link);
  void fail(Link& link, const std::string& why);
  void handle(Link& link, const std::vector<std::uint8_t>& packet);

  Config config_;
  mutable std::mutex mutex_;
  Status status_;
  std::optional<Odometry> odom_;
  std::optional<Velocity> pending_;
  std::map<int, std::function<void()>> listeners_;
  int next_listener_ = 0;
  std::atomic<bool> stop_{false};
  int wake_fd_ = -1;
  std::thread thread_;
  // I/O thread only:
  std::optional<std::uint32_t> last_clock_;
  std::optional<std::uint16_t> last_heading_;
  Velocity sent_{0, 0};
  bool sent_valid_ = false;
};

}  // namespace lineup::hal::rwi
