// The vision slice end to end: one lineup_host process (sim_vision_test.yaml: simulator, head,
// stereo_camera, people_detector on the simulated clock) and this test's own participant, which
// turns the head (head/cmd), then compares people/detections with sim/ground_truth (the test
// may read ground truth; components may not).
//
// A person counts as visible when the chest centre is 1.4-3.9 m ahead of the camera, the body
// (0.3 m either side) is inside the horizontal field of view, the top of the head (+0.1 m for a
// hat) inside the vertical one, and no nearer person covers more than 30 % of its angular
// width. Requirements:
//  - every visible person is detected (within 0.3 m) in >= 90 % of the frames;
//  - position error median <= 6 cm (the library's median is <= 5 cm,
//    test/people_detection/detector_test.cpp, plus 1 cm for the path through the head state and
//    the robot frame), max <= 20 cm: the people stand side-on to the camera (the line faces the
//    counter), and for the back-diagonal view (the person 0.9 m to the right, 120 degrees from
//    facing the camera) the fitted orientation is ~30 degrees off, which slides the centre of the
//    fixed-size ellipse along the visible arc by 16-18 cm (measured, every frame; the axis
//    confusion bound is semi-major - semi-minor = 16 cm, plus ~3 cm of fit noise);
//  - <= 5 % of detections are more than 0.3 m from every person (false detections);
//  - ids stable: at most 2 different ids per person over the run;
//  - the messages: frame "base", source_seq increasing, processing_time_s finite and >= 0, no
//    non-finite value anywhere.
#include <catch2/catch.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/eventually.hpp"
#include "support/observer.hpp"

extern char** environ;

using namespace std::chrono_literals;
using lineup::test::eventually;
namespace msg = lineup::msg;

namespace {

constexpr int kDomain = 141;
constexpr double kPi = 3.14159265358979323846;
constexpr double kPan = -0.08, kTilt = 0.12;  // rad, where the test turns the head
constexpr double kHalfFovH = 0.5686;           // atan(319.5 / 500)
constexpr double kHalfFovV = 0.4465;           // atan(239.5 / 500)

// lineup_host as a child process, its output in a log file; SIGTERM on destruction.
class HostProcess {
 public:
  explicit HostProcess(const std::string& config) : log_(std::string(LINEUP_TEST_WORK_DIR) + "/host.log") {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    const std::string domain = std::to_string(kDomain);
    std::vector<char*> argv{const_cast<char*>(LINEUP_HOST_BIN), const_cast<char*>("--config"),
                            const_cast<char*>(config.c_str()), const_cast<char*>("--domain"),
                            const_cast<char*>(domain.c_str()), nullptr};
    const int rc = posix_spawn(&pid_, LINEUP_HOST_BIN, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
  }
  ~HostProcess() { stop(); }
  bool running() const { return pid_ > 0 && ::kill(pid_, 0) == 0 && !exited_; }
  // SIGTERM, then waits up to 10 s (then SIGKILL). Returns the exit status (-1 if killed).
  int stop() {
    if (pid_ <= 0 || exited_) return status_;
    ::kill(pid_, SIGTERM);
    int st = 0;
    for (int i = 0; i < 200; ++i) {
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        return status_;
      }
      std::this_thread::sleep_for(50ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &st, 0);
    exited_ = true;
    status_ = -1;
    return status_;
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  pid_t pid() const { return pid_; }

 private:
  std::string log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
};

struct Seen {
  double x_m, y_m, range_m, theta_rad;
  std::uint32_t id;
  std::uint8_t facing;
};

struct Frame {
  std::uint64_t stamp_ns = 0, source_seq = 0;
  std::string frame_id;
  float processing_time_s = 0;
  std::vector<Seen> people;
  bool finite = true;
};

bool finite(const msg::PersonDetection& p) {
  bool ok = std::isfinite(p.position().x_m()) && std::isfinite(p.position().y_m()) &&
            std::isfinite(p.position().z_m());
  for (float v : {p.theta_rad(), p.orientation_confidence(), p.chest_x_m(), p.chest_y_m(),
                  p.chest_a_m(), p.chest_b_m(), p.chest_angle_rad(), p.chest_score(), p.head_x_m(),
                  p.head_y_m(), p.head_radius_m(), p.head_score(), p.head_height_m(),
                  p.chest_height_m(), p.confidence()}) {
    ok = ok && std::isfinite(v);
  }
  return ok && p.confidence() >= 0.0f && p.confidence() <= 1.0f;
}

struct TruthPerson {
  std::uint32_t id;
  double x_m, y_m, theta_rad, height_m;  // robot frame
};

// Ground truth in the robot frame.
std::vector<TruthPerson> in_robot_frame(const msg::GroundTruth& g) {
  const auto& r = g.robot_pose();
  const double c = std::cos(r.theta_rad()), s = std::sin(r.theta_rad());
  std::vector<TruthPerson> out;
  for (const auto& p : g.people()) {
    const double dx = p.pose().x_m() - r.x_m(), dy = p.pose().y_m() - r.y_m();
    out.push_back({p.id(), c * dx + s * dy, -s * dx + c * dy,
                   std::remainder(p.pose().theta_rad() - r.theta_rad(), 2 * kPi), p.height_m()});
  }
  return out;
}

// Which people the camera (head at kPan, kTilt; left optical centre 0.06 m left of the pan axis)
// sees whole and unhidden.
std::vector<bool> visible(const std::vector<TruthPerson>& people) {
  const double cam_x = -std::sin(kPan) * 0.06, cam_y = std::cos(kPan) * 0.06;
  struct View {
    double fwd, bearing, half_width;
  };
  std::vector<View> v;
  for (const auto& p : people) {
    const double dx = p.x_m - cam_x, dy = p.y_m - cam_y;
    const double fwd = std::cos(kPan) * dx + std::sin(kPan) * dy;
    const double lat = -std::sin(kPan) * dx + std::cos(kPan) * dy;
    const double range = std::hypot(fwd, lat);
    v.push_back({fwd, std::atan2(lat, fwd), std::atan2(0.3, std::max(range, 0.1))});
  }
  std::vector<bool> out(people.size(), false);
  for (std::size_t i = 0; i < people.size(); ++i) {
    const View& a = v[i];
    if (a.fwd < 1.4 || a.fwd > 3.9) continue;
    if (std::abs(a.bearing) + a.half_width > kHalfFovH) continue;
    if (std::atan2(people[i].height_m + 0.1 - 1.2, a.fwd) > kHalfFovV - kTilt - 0.02) continue;
    bool hidden = false;
    for (std::size_t j = 0; j < people.size(); ++j) {
      if (j == i || v[j].fwd >= a.fwd || v[j].fwd <= 0.0) continue;
      const double lo = std::max(a.bearing - a.half_width, v[j].bearing - v[j].half_width);
      const double hi = std::min(a.bearing + a.half_width, v[j].bearing + v[j].half_width);
      if (hi - lo > 0.3 * 2.0 * a.half_width) hidden = true;
    }
    out[i] = !hidden;
  }
  return out;
}

}  // namespace

TEST_CASE("people_detector in simulation: every visible person found, in the robot frame") {
  lineup::test::Observer obs(kDomain);
  std::mutex m;
  std::vector<Frame> frames;
  std::map<std::uint64_t, msg::GroundTruth> truths;
  bool head_there = false;
  std::uint64_t head_there_ns = 0;
  auto people_sub = obs.context.subscribe(lineup::topics::kPeople, [&](const msg::People& p) {
    Frame f;
    f.stamp_ns = p.header().stamp_ns();
    f.source_seq = p.source_seq();
    f.frame_id = std::string(lineup::frame_id(p.header()));
    f.processing_time_s = p.processing_time_s();
    for (const auto& d : p.people()) {
      f.finite = f.finite && finite(d);
      f.people.push_back({d.position().x_m(), d.position().y_m(),
                          std::hypot(d.position().x_m(), d.position().y_m()), d.theta_rad(), d.id(),
                          d.facing()});
    }
    std::lock_guard<std::mutex> lock(m);
    frames.push_back(std::move(f));
  });
  auto truth_sub =
      obs.context.subscribe(lineup::topics::kSimGroundTruth, [&](const msg::GroundTruth& g) {
        std::lock_guard<std::mutex> lock(m);
        truths[g.header().stamp_ns()] = g;
      });
  auto head_sub = obs.context.subscribe(lineup::topics::kHeadState, [&](const msg::PanTiltState& h) {
    std::lock_guard<std::mutex> lock(m);
    if (!head_there && std::abs(h.pan_rad() - kPan) < 0.002 &&
        std::abs(h.tilt_rad() - kTilt) < 0.002 && h.moving() == 0) {
      head_there = true;
      head_there_ns = h.header().stamp_ns();
    }
  });
  auto head_cmd = obs.context.publisher(lineup::topics::kHeadCmd);

  HostProcess host(LINEUP_TEST_DEPLOYMENT);
  REQUIRE(host.pid() > 0);
  // Turn the head (repeated until the state says it got there: the command may precede
  // discovery).
  const bool turned = eventually(
      [&] {
        msg::PanTiltCommand c;
        c.pan_rad(static_cast<float>(kPan));
        c.tilt_rad(static_cast<float>(kTilt));
        head_cmd.publish(c);
        std::this_thread::sleep_for(100ms);
        std::lock_guard<std::mutex> lock(m);
        return head_there || !host.running();
      },
      20s);
  INFO(host.log());
  REQUIRE(host.running());
  REQUIRE(turned);
  // 15 frames taken after the head stood still (and a frame period later).
  auto settled = [&] {
    std::lock_guard<std::mutex> lock(m);
    return std::count_if(frames.begin(), frames.end(), [&](const Frame& f) {
             return f.stamp_ns > head_there_ns + 250'000'000;
           }) >= 15;
  };
  const bool enough = eventually([&] { return settled() || !host.running(); }, 25s);
  const int rc = host.stop();
  INFO(host.log());
  REQUIRE(enough);
  CHECK(rc == 0);

  std::lock_guard<std::mutex> lock(m);
  REQUIRE(!frames.empty());
  std::vector<double> errors;
  std::map<std::uint32_t, std::set<std::uint32_t>> ids_of;  // truth id -> detection ids
  std::map<std::uint32_t, int> visible_frames, detected_frames;
  int detections = 0, false_detections = 0, evaluated = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    CHECK(f.frame_id == "base");
    CHECK(f.finite);
    CHECK(std::isfinite(f.processing_time_s));
    CHECK(f.processing_time_s >= 0.0f);
    if (k > 0) CHECK(f.source_seq > frames[k - 1].source_seq);
    if (f.stamp_ns <= head_there_ns + 250'000'000) continue;
    // Ground truth of the same instant (both on simulated ticks; 10 Hz against 5 Hz).
    auto it = truths.lower_bound(f.stamp_ns > 50'000'000 ? f.stamp_ns - 50'000'000 : 0);
    if (it == truths.end() || it->first > f.stamp_ns + 50'000'000) continue;
    ++evaluated;
    const auto people = in_robot_frame(it->second);
    const auto vis = visible(people);
    for (std::size_t i = 0; i < people.size(); ++i) {
      double best = 1e9;
      std::uint32_t id = 0;
      for (const auto& d : f.people) {
        const double e = std::hypot(d.x_m - people[i].x_m, d.y_m - people[i].y_m);
        if (e < best) {
          best = e;
          id = d.id;
        }
      }
      if (best <= 0.3) ids_of[people[i].id].insert(id);
      if (!vis[i]) continue;
      ++visible_frames[people[i].id];
      if (best <= 0.3) {
        ++detected_frames[people[i].id];
        errors.push_back(best);
      }
    }
    for (const auto& d : f.people) {
      ++detections;
      double best = 1e9;
      for (const auto& p : people) best = std::min(best, std::hypot(d.x_m - p.x_m, d.y_m - p.y_m));
      if (best > 0.3) ++false_detections;
    }
    if (k + 1 == frames.size() || evaluated == 1) {
      for (std::size_t i = 0; i < people.size(); ++i) {
        std::printf("[sim] truth id %u at (%.2f, %.2f) theta %.0f deg height %.2f visible %d\n",
                    people[i].id, people[i].x_m, people[i].y_m, people[i].theta_rad * 180 / kPi,
                    people[i].height_m, vis[i] ? 1 : 0);
      }
      for (const auto& d : f.people) {
        std::printf("[sim] detection id %u at (%.2f, %.2f) theta %.0f deg facing %u\n", d.id,
                    d.x_m, d.y_m, d.theta_rad * 180 / kPi, d.facing);
      }
    }
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors.empty() ? 1e9 : errors[errors.size() / 2];
  const double worst = errors.empty() ? 1e9 : errors.back();
  const double p90 = errors.empty() ? 1e9 : errors[errors.size() * 9 / 10];
  std::printf("[sim] %zu frames, %d evaluated; %zu visible-person matches, position error median "
              "%.1f cm p90 %.1f cm max %.1f cm; %d of %d detections false; processing_time_s last "
              "%.3f\n",
              frames.size(), evaluated, errors.size(), median * 100, p90 * 100, worst * 100,
              false_detections,
              detections, frames.back().processing_time_s);
  REQUIRE(evaluated >= 10);
  REQUIRE_FALSE(visible_frames.empty());
  for (const auto& [id, n] : visible_frames) {
    INFO("person " << id << ": detected in " << detected_frames[id] << " of " << n << " frames");
    CHECK(detected_frames[id] >= 0.9 * n);
  }
  CHECK(median <= 0.06);
  CHECK(worst <= 0.20);
  CHECK(false_detections <= 0.05 * detections);
  for (const auto& [id, ids] : ids_of) {
    INFO("person " << id << " had " << ids.size() << " track ids");
    CHECK(ids.size() <= 2);
    CHECK(ids.count(0) == 0);
  }
}
