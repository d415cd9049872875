// sim::Simulator — owns a lineup::sim::World loaded from a scenario, steps it at the
// scenario's fixed step (10 ms by default) and serves the simulated devices over DDS. The HAL's
// `sim` backends (lineup_hal) are the clients of the sim/* topics; behaviour components never
// see them. See docs/components/simulator.md.
//
// | topic            | dir | type                 | QoS     | rate (simulated time)        | notes                  |
// |------------------|-----|----------------------|---------|------------------------------|------------------------|
// | lineup/clock     | out | msg::Clock           | state   | every step (100 Hz)          | simulated time         |
// | sim/ground_truth | out | msg::GroundTruth     | sensor  | ground_truth_rate_hz (10 Hz) | EVALUATION ONLY        |
// | sim/base/odom    | out | msg::Odometry        | sensor  | odom_rate_hz (50 Hz)         | noisy wheel odometry   |
// | sim/base/state   | out | msg::BaseState       | state   | odom_rate_hz / 5 (10 Hz)     | motors, battery, bump  |
// | sim/base/bumpers | out | msg::BumpPanels      | sensor  | odom_rate_hz / 5, on change  | panels from the front  |
// | sim/base/sonar   | out | msg::SonarRing       | sensor  | sonar_rate_hz (10 Hz)        | m; +inf = no echo      |
// | sim/base/laser   | out | msg::LaserStripeScan | sensor  | laser_rate_hz (10 Hz)        | m; +inf = no return    |
// | sim/cup/state    | out | msg::CupState        | state   | 5 Hz, and on change          | the World's cup holder |
// | sim/camera/stereo | out | msg::StereoFrame    | sensor  | camera_rate_hz (5 Hz; 0 off) | rendered pair, loaned; stamp = time shown |
// | sim/cup/image    | out | msg::MonoImage       | sensor  | cup_camera_rate_hz (5 Hz)    | cup-holder camera, lighting flicker |
// | sim/camera/stereo/rate | in | msg::CameraDemand | state | the stereo driver on demand | render a pair at least 1 / rate_hz after the last (at most camera_rate_hz); 0 = none |
// | sim/cup/rate     | in  | msg::CameraDemand    | state   | the cup camera driver on demand | the same for the cup-holder images (at most cup_camera_rate_hz) |
// | sim/head/state   | in  | msg::PanTiltState    | state   | from the sim PanTilt backend | head pan/tilt for the cameras |
// | sim/base/cmd     | in  | msg::VelocityCommand | command | from the sim base backend    | m/s, rad/s             |
// | sim/speech/heard | in  | msg::SpeechRequest   | event   | from the sim speech backend  | what the attendant hears |
//
// Parameters: scenario (path; relative: against the source tree's config/), real_time_factor
// (0 = as fast as possible, default 1), odom_rate_hz, sonar_rate_hz, laser_rate_hz,
// ground_truth_rate_hz, cmd_timeout_s (device watchdog, default 1.0 s), battery_v; cameras:
// camera_rate_hz (5, simulated time; 0 = no images), camera_width_px (640), camera_height_px
// (480), camera_focal_px (500), camera_baseline_m (0.12), camera_noise_sigma (2 grey levels),
// camera_tilt_axis_z_m (1.20), camera_threads (1); cup-holder camera: cup_camera_rate_hz (5),
// cup_noise_sigma (2), cup_flicker (0.06), cup_light_drift (0.12).
//
// Cameras: at each camera tick the step loop snapshots the world (people, robot pose, head
// state) and hands it to a render thread; stepping goes on meanwhile, but not past the next
// camera tick while the previous pair is still being rendered, so every tick gives exactly one
// frame (deterministic) and a slow render slows simulated time instead of dropping frames. The
// executor only copies the finished pair into a loan and publishes it. Nothing is rendered while
// sim/camera/stereo has no reader. The World never depends on the images: its trace stays the same.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>
#include <vector>

#include <lineup/core/component.hpp>
#include <lineup/core/header.hpp>
#include <lineup/topics.hpp>
#include <spdlog/spdlog.h>

#include "lineup/sim/render/cup_holder.hpp"
#include "lineup/sim/render/stereo_renderer.hpp"
#include "lineup/sim/render/world_scene.hpp"
#include "lineup/sim/scenario.hpp"
#include "lineup/sim/trace.hpp"
#include "lineup/sim/world.hpp"

namespace sim_component {

using lineup::Nanos;
namespace msg = lineup::msg;
namespace topics = lineup::topics;

std::filesystem::path resolve_config_path(const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_absolute()) return p;
  return std::filesystem::path(LINEUP_SOURCE_CONFIG_DIR) / p;
}

namespace render = lineup::sim::render;

// The stereo renderer on its own thread: one job at a time; `done` runs on the render thread
// when the frame (or an error) is ready.
class RenderWorker {
 public:
  struct Job {
    std::int64_t time_ns = 0;
    std::uint64_t seq = 0;
    std::vector<lineup::sim::Person> people;
    lineup::sim::Pose2 robot_pose;
    render::HeadState head;
  };
  RenderWorker(const render::StereoCameraConfig& config, const render::StaticScene& scene, std::function<void()> done)
      : renderer_(config), scene_(scene), done_(std::move(done)), thread_([this] { run(); }) {}
  ~RenderWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  void submit(Job job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = std::move(job);
    }
    cv_.notify_all();
  }
  // Only between done() and the next submit(): the render thread does not touch these then.
  const render::StereoFrame& frame() const { return frame_; }
  const Job& finished() const { return finished_; }
  const std::string& error() const { return error_; }

 private:
  void run() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
        if (stop_) return;
        job = std::move(*job_);
        job_.reset();
      }
      try {
        renderer_.render(scene_, job.people, job.robot_pose, job.head, job.seq, frame_);
        error_.clear();
      } catch (const std::exception& e) {
        error_ = e.what();
      }
      finished_ = std::move(job);
      done_();
    }
  }
  render::StereoRenderer renderer_;
  const render::StaticScene& scene_;
  std::function<void()> done_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Job> job_;
  bool stop_ = false;
  render::StereoFrame frame_;
  Job finished_;
  std::string error_;
  std::thread thread_;  // last: starts when everything above exists
};

namespace {
// The steps at which a camera's images are made (the stereo pair, the cup holder's images): every
// `every` steps (the camera's own rate; 0 = off) until its driver on demand asks for a rate
// (sim/camera/stereo/rate, sim/cup/rate); then an image at least 1 / rate_hz after the last one,
// never more often than every `every` steps, so that the asked rate is met exactly and no image
// is made for the driver to drop; rate 0: none.
class ImageSchedule {
 public:
  void start(std::uint64_t every) { every_ = period_ = every; }
  std::uint64_t every() const { return every_; }
  std::uint64_t period() const { return period_; }  // steps between images; 0 = none
  // The driver's rate; false (nothing changed) when it is negative or not finite.
  bool ask(double rate_hz, double step_s) {
    if (!std::isfinite(rate_hz) || rate_hz < 0.0) return false;
    period_ = rate_hz <= 0.0 ? 0
                             : std::max<std::uint64_t>(every_, static_cast<std::uint64_t>(
                                                                   std::ceil(1.0 / (rate_hz * step_s) - 1e-6)));
    return true;
  }
  bool due(std::uint64_t t) const {
    if (every_ == 0 || period_ == 0) return false;
    return last_ ? t >= *last_ + period_ : t % every_ == 0;
  }
  void made(std::uint64_t t) { last_ = t; }

 private:
  std::uint64_t every_ = 0, period_ = 0;
  std::optional<std::uint64_t> last_;  // the step of the last image made
};
}  // namespace

class Simulator final : public lineup::Component {
 public:
  void on_configure(lineup::Context& ctx) override {
    ctx_ = &ctx;
    auto& params = ctx.params();
    const auto scenario = params.get<std::string>("scenario", "scenarios/empty_counter.yaml",
                                                  "scenario file; relative paths resolve against config/");
    rtf_ = params.get_in_range<double>("real_time_factor", 1.0, 0.0, 1000.0,
                                       "simulated seconds per wall second; 0 = as fast as possible");
    const double odom_hz = params.get_in_range<double>("odom_rate_hz", 50.0, 0.1, 1000.0, "odometry rate, simulated time");
    const double sonar_hz = params.get_in_range<double>("sonar_rate_hz", 10.0, 0.1, 1000.0, "sonar rate");
    const double laser_hz = params.get_in_range<double>("laser_rate_hz", 10.0, 0.1, 1000.0, "laser stripe rate");
    const double truth_hz = params.get_in_range<double>("ground_truth_rate_hz", 10.0, 0.1, 1000.0, "ground truth rate");
    cmd_timeout_ = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(params.get_in_range<double>(
        "cmd_timeout_s", 1.0, 0.05, 60.0, "device watchdog: zero velocity when no command for this long, s")));
    battery_v_ = params.get_in_range<double>("battery_v", 24.0, 0.0, 100.0, "reported battery voltage, V");
    const double camera_hz = params.get_in_range<double>("camera_rate_hz", 5.0, 0.0, 100.0,
                                                         "stereo pair rate, simulated time; 0 = no images");
    render::StereoCameraConfig cam;
    cam.width_px = params.get_in_range<int>("camera_width_px", 640, 16, 640, "stereo image width, px");
    cam.height_px = params.get_in_range<int>("camera_height_px", 480, 16, 480, "stereo image height, px");
    cam.focal_px = params.get_in_range<double>("camera_focal_px", 500.0, 10.0, 5000.0, "focal length fx = fy, px");
    cam.baseline_m = params.get_in_range<double>("camera_baseline_m", 0.12, 0.01, 1.0, "stereo baseline, m");
    cam.noise_sigma = params.get_in_range<double>("camera_noise_sigma", 2.0, 0.0, 50.0, "image noise, grey levels");
    cam.mount.tilt_axis_z_m =
        params.get_in_range<double>("camera_tilt_axis_z_m", 1.20, 0.1, 3.0, "head tilt axis above the floor, m");
    cam.threads = params.get_in_range<int>("camera_threads", 1, 1, 16, "render threads");
    const double cup_hz = params.get_in_range<double>("cup_camera_rate_hz", 5.0, 0.0, 100.0,
                                                      "cup-holder image rate, simulated time; 0 = no images");
    cup_camera_.noise_sigma =
        params.get_in_range<double>("cup_noise_sigma", 2.0, 0.0, 50.0, "cup-holder image noise, grey levels");
    cup_lighting_.flicker_amplitude = params.get_in_range<double>(
        "cup_flicker", 0.06, 0.0, 0.45, "cup-holder image: per-frame brightness flicker, relative amplitude");
    cup_lighting_.drift_amplitude = params.get_in_range<double>(
        "cup_light_drift", 0.12, 0.0, 0.45, "cup-holder image: slow brightness drift, relative amplitude");

    lockstep_ = params.get<bool>("lockstep", false,
                                 "deterministic lockstep: step only when every executor of the host is idle");
    if (lockstep_ && rtf_ != 0.0) {
      params.fail("lockstep", "needs real_time_factor: 0 (lockstep runs as fast as the components allow)");
    }
    trace_dir_ = params.get<std::string>("trace_dir", "",
                                         "write <trace_dir>/<scenario>.csv and .png at deactivation; empty = no trace");
    const double trace_every_s = params.get_in_range<double>("trace_every_s", 0.5, 0.01, 60.0,
                                                             "trace sample period, simulated s");
    const auto path = resolve_config_path(scenario);
    const auto seed = params.get_in_range<std::int64_t>("seed", 0, 0, std::int64_t{1} << 40,
                                                        "random seed of the world; 0 = the scenario's own");
    try {
      auto sc = lineup::sim::load_scenario(path);
      if (seed != 0) sc.seed = static_cast<std::uint64_t>(seed);
      world_ = std::make_unique<lineup::sim::World>(sc);
    } catch (const std::exception& e) {
      params.fail("scenario", std::string("cannot be loaded: ") + e.what());
    }
    const double step_s = static_cast<double>(world_->step_ns()) * 1e-9;
    auto every = [step_s](double hz) { return std::max<std::uint64_t>(1, std::llround(1.0 / (hz * step_s))); };
    odom_every_ = every(odom_hz);
    state_every_ = every(odom_hz / 5.0);
    sonar_every_ = every(sonar_hz);
    laser_every_ = every(laser_hz);
    truth_every_ = every(truth_hz);
    cup_every_ = every(5.0);
    pairs_.start(camera_hz > 0.0 ? every(camera_hz) : 0);
    trace_every_ = every(1.0 / trace_every_s);
    if (!trace_dir_.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(trace_dir_, ec);
      if (ec || !std::filesystem::is_directory(trace_dir_)) {
        params.fail("trace_dir", "'" + trace_dir_ + "' is not a directory that can be created: " + ec.message());
      }
      trace_ = std::make_unique<lineup::sim::Trace>();
      trace_->scenario = world_->scenario().name;
      trace_->robot_radius_m = world_->robot().params().radius_m;
      trace_->record(*world_);
    }
    cup_images_.start(cup_hz > 0.0 ? every(cup_hz) : 0);
    if (cup_images_.every() > 0) {
      cup_image_pub_ = ctx.publisher(topics::kSimCupImage);
      // As for the stereo pair: a driver on demand asks for fewer images (none while nobody needs them).
      cup_rate_sub_ = ctx.subscribe(topics::kSimCupCameraRate, [this, step_s](const msg::CameraDemand& d) {
        if (!cup_images_.ask(d.rate_hz(), step_s)) ctx_->log().warn("sim/cup/rate: rate_hz {} ignored", d.rate_hz());
      });
    }
    if (pairs_.every() > 0) {
      try {
        cam.validate();
        scene_ = std::make_unique<render::StaticScene>(render::scene_of(*world_));
        camera_config_ = cam;
      } catch (const std::exception& e) {
        params.fail("camera_rate_hz", std::string("cameras cannot be set up: ") + e.what());
      }
      camera_pub_ = ctx.publisher(topics::kSimCameraStereo);
      head_sub_ = ctx.subscribe(topics::kSimHeadState, [this](const msg::PanTiltState& h) {
        head_.pan_rad = h.pan_rad();
        head_.tilt_rad = h.tilt_rad();
      });
      // A driver on demand asks for fewer pairs (none while nobody needs them): ImageSchedule.
      rate_sub_ = ctx.subscribe(topics::kSimCameraStereoRate, [this, step_s](const msg::CameraDemand& d) {
        const std::uint64_t before = pairs_.period();
        if (!pairs_.ask(d.rate_hz(), step_s)) {
          ctx_->log().warn("sim/camera/stereo/rate: rate_hz {} ignored", d.rate_hz());
          return;
        }
        if (pairs_.period() != before)
          ctx_->log().debug("stereo pairs: {}", pairs_.period() == 0 ? std::string("none asked for")
                                                                      : fmt::format("{:.2f} Hz", 1.0 / (static_cast<double>(pairs_.period()) * step_s)));
      });
    }

    clock_pub_ = ctx.publisher(topics::kClock);
    truth_pub_ = ctx.publisher(topics::kSimGroundTruth);
    odom_pub_ = ctx.publisher(topics::kSimBaseOdom);
    state_pub_ = ctx.publisher(topics::kSimBaseState);
    bump_pub_ = ctx.publisher(topics::kSimBaseBumpers);
    sonar_pub_ = ctx.publisher(topics::kSimBaseSonar);
    laser_pub_ = ctx.publisher(topics::kSimBaseLaser);
    cup_pub_ = ctx.publisher(topics::kSimCupState);
    cmd_sub_ = ctx.subscribe(topics::kSimBaseCmd, [this](const msg::VelocityCommand& c) {
      world_->command_velocity(c.v_mps(), c.omega_radps());
      last_cmd_ns_ = world_->time_ns();
      have_cmd_ = true;
    });
    heard_sub_ = ctx.subscribe(topics::kSimSpeechHeard, [this](const msg::SpeechRequest& s) {
      const std::string text = s.text().to_string();
      ctx_->log().info("the attendant hears: \"{}\"", text);
      world_->hear(text);
    });
    ctx.log().info("scenario {} loaded ({} people, step {} ms, real-time factor {})", path.string(),
                   world_->people().size(), step_s * 1e3, rtf_);
    publish_all(true);  // time 0: the clock and every device, so that drivers start at once
  }

  void on_activate() override {
    running_ = true;
    // Lockstep: the first poll publishes the devices (and renders the pair) at the current time
    // once every component of the host is active.
    lockstep_clock_sent_ = true;
    if (pairs_.every() > 0 && !render_) {
      const std::uint64_t generation = ++render_generation_;  // a worker of an earlier activation is ignored
      render_ = std::make_unique<RenderWorker>(camera_config_, *scene_, [this, generation] {
        ctx_->post([this, generation] {
          if (generation == render_generation_) on_rendered();
        });
      });
      if (!lockstep_) submit_render();  // the pair at the current time (time 0 on the first activation)
    }
    if (lockstep_) {
      // Nothing here runs on a timer: each poll runs when this executor is idle, and continues
      // only when every other executor of the host is idle too (docs/simulator.md).
      idle_watch_ = ctx_->watch_process_idle([this] { lockstep_poll(); });
      ctx_->post_idle([this] { lockstep_poll(); });
    } else if (rtf_ > 0.0) {
      wall_start_ = std::chrono::steady_clock::now();
      sim_start_ns_ = world_->time_ns();
      const auto period = std::max<Nanos>(std::chrono::milliseconds(1),
                                          Nanos(static_cast<long long>(static_cast<double>(world_->step_ns()) / rtf_)));
      timer_ = ctx_->wall_timer(period, [this] { real_time_tick(); });
    } else {
      ctx_->post([this] { fast_batch(); });
    }
  }
  void on_deactivate() override {
    running_ = false;
    idle_watch_.reset();
    timer_.reset();
    render_.reset();  // joins the render thread; a frame in flight is dropped
    render_busy_ = false;
    waiting_for_render_ = false;
    if (pairs_rendered_ > 0) {
      ctx_->log().info("{} stereo pairs rendered, {:.1f} % of their pixels ray-cast (the rest cached); "
                       "{} mostly ray-cast (cameras moving)",
                       pairs_rendered_, 100.0 * traced_share_sum_ / static_cast<double>(pairs_rendered_),
                       pairs_mostly_traced_);
    }
    if (cup_images_.every() > 0) ctx_->log().info("{} cup-holder images rendered", cup_image_seq_);
    write_trace();
  }
  void on_cleanup() override {
    cmd_sub_.reset();
    heard_sub_.reset();
    head_sub_.reset();
    rate_sub_.reset();
    cup_rate_sub_.reset();
    render_.reset();
    scene_.reset();
    world_.reset();
  }

 private:
  // The trace of the run so far, at every deactivation (so also on SIGINT/SIGTERM through the
  // host's shutdown). Blocking file I/O, but in a lifecycle transition, not in a callback.
  void write_trace() {
    if (!trace_) return;
    trace_->record(*world_);
    const auto base = std::filesystem::path(trace_dir_) / (trace_->scenario.empty() ? "trace" : trace_->scenario);
    try {
      lineup::sim::write_trace_csv(*trace_, base.string() + ".csv");
      lineup::sim::write_trace_png(*trace_, world_->map(), world_->places(), base.string() + ".png");
      ctx_->log().info("trace of {:.1f} s written to {}.csv and .png", world_->time_s(), base.string());
    } catch (const std::exception& e) {
      ctx_->log().error("trace_dir: cannot write the trace: {}", e.what());
    }
  }

  // Lockstep: two phases per step, each published only when the rest of the host is idle at the
  // current simulated time. Phase 1 steps the world and publishes the clock, so that the host
  // sets the time and every timer due at it runs (and what it causes settles); phase 2
  // publishes the devices at that time (and the stereo pair, waiting for the render), so that
  // components react to them with the clock already there. Samples sent inside the process are
  // queued on the receivers' executors inside write() (Fast DDS intra-process delivery), so a
  // quiescence check after a publish sees them.
  void lockstep_poll() {
    if (!running_ || render_busy_) return;  // on_rendered() polls again
    if (!ctx_->others_quiescent(Nanos(world_->time_ns()))) return;  // the next idle executor polls again
    if (lockstep_clock_sent_) {
      publish_devices(false);
      if (pairs_.due(tick_)) submit_render();
      lockstep_clock_sent_ = false;
    } else {
      if (!advance()) {
        if (!lockstep_finished_) {
          lockstep_finished_ = true;  // everything has settled: say so (paused = 1)
          publish_clock();
        }
        return;
      }
      publish_clock();
      lockstep_clock_sent_ = true;
    }
    ctx_->post_idle([this] { lockstep_poll(); });  // also when nobody else had anything to do
  }

  // Real time (scaled): as many steps as simulated time lags the scaled wall clock, at most 10
  // per tick (a slower machine falls behind instead of stalling the executor).
  void real_time_tick() {
    if (!running_) return;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    const auto target_ns = sim_start_ns_ + static_cast<std::int64_t>(wall_s * rtf_ * 1e9);
    int steps = 0;
    while (world_->time_ns() + world_->step_ns() <= target_ns && steps < 10) {
      if (blocked_by_render()) {  // the camera is slower than the clock: simulated time waits
        wall_start_ = std::chrono::steady_clock::now();
        sim_start_ns_ = world_->time_ns();
        return;
      }
      if (!one_step()) break;
      ++steps;
    }
    if (steps == 10) {  // behind: restart the reference instead of catching up in a burst
      wall_start_ = std::chrono::steady_clock::now();
      sim_start_ns_ = world_->time_ns();
    }
  }
  // As fast as possible: batches of about 2 ms wall time, then yield to the executor's other work.
  void fast_batch() {
    if (!running_) return;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
    bool more = true;
    while (more && std::chrono::steady_clock::now() < until) {
      if (blocked_by_render()) {
        waiting_for_render_ = true;  // on_rendered() resumes
        return;
      }
      more = one_step();
    }
    if (more) ctx_->post([this] { fast_batch(); });
  }
  // The next step would reach a camera tick while the previous pair is still rendering.
  bool blocked_by_render() const { return render_busy_ && pairs_.due(tick_ + 1); }
  void submit_render() {
    if (!render_ || render_busy_ || camera_pub_.matched() == 0) return;
    RenderWorker::Job job;
    job.time_ns = world_->time_ns();
    job.seq = tick_ / pairs_.every();  // the frame's index: its noise seed, the same whoever listens
    job.people = world_->people();
    job.robot_pose = world_->robot_state().pose;
    job.head = head_;
    render_busy_ = true;
    pairs_.made(tick_);
    render_->submit(std::move(job));
  }
  // On the executor, after the render thread finished a job.
  void on_rendered() {
    if (!render_ || !render_busy_) return;
    publish_frame();
    render_busy_ = false;
    if (waiting_for_render_ && running_) {
      waiting_for_render_ = false;
      ctx_->post([this] { fast_batch(); });
    }
    if (lockstep_ && running_) ctx_->post_idle([this] { lockstep_poll(); });
  }
  void publish_frame() {
    const auto& job = render_->finished();
    if (!render_->error().empty()) {
      ctx_->log().error("stereo render at {:.2f} s failed: {}", static_cast<double>(job.time_ns) * 1e-9, render_->error());
      return;
    }
    const auto& f = render_->frame();
    ++pairs_rendered_;
    const double traced = static_cast<double>(f.traced_px) / (2.0 * f.left.width * f.left.height);
    traced_share_sum_ += traced;
    if (traced > 0.5) ++pairs_mostly_traced_;
    auto loan = camera_pub_.loan();
    if (!loan) {
      if (camera_no_loan_++ == 0) ctx_->log().warn("sim/camera/stereo: no loan (pool exhausted), frame dropped");
      return;
    }
    msg::StereoFrame& m = *loan;
    lineup::stamp(m.header(), Nanos(job.time_ns), camera_seq_++, "stereo_left");
    fill_calibration(m.left_calibration(), f, false);
    fill_calibration(m.right_calibration(), f, true);
    const auto w = static_cast<std::uint32_t>(f.left.width), h = static_cast<std::uint32_t>(f.left.height);
    m.left_width(w);
    m.left_height(h);
    m.left_step(w);
    m.right_width(w);
    m.right_height(h);
    m.right_step(w);
    m.exposure_s(0.0f);  // instantaneous
    m.gain_db(0.0f);
    std::memcpy(m.left().data(), f.left.data.data(), f.left.data.size());
    std::memcpy(m.right().data(), f.right.data.data(), f.right.data.size());
    loan.publish();
  }
  static void fill_calibration(msg::CameraCalibration& c, const render::StereoFrame& f, bool right) {
    const auto& k = f.intrinsics;
    c.K() = {k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0};
    c.D().fill(0.0);
    c.R() = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    c.P() = {k.fx_px, 0.0, k.cx_px, right ? -k.fx_px * f.baseline_m : 0.0, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
    c.baseline_m(f.baseline_m);
    c.width(static_cast<std::uint32_t>(k.width_px));
    c.height(static_cast<std::uint32_t>(k.height_px));
    c.distortion_model(msg::CALIBRATION_DISTORTION_NONE);
    c.valid(1);
    c.reserved().fill(0);
  }
  bool one_step() {
    if (!advance()) return false;
    publish_all(false);
    if (pairs_.due(tick_)) submit_render();  // only when someone listens
    return true;
  }
  // One world step (false at the time limit), with the device watchdog and the trace.
  bool advance() {
    if (world_->time_up()) {
      if (!time_up_logged_) ctx_->log().info("scenario time limit reached at {:.2f} s", world_->time_s());
      time_up_logged_ = true;
      return false;
    }
    if (have_cmd_ && world_->time_ns() - last_cmd_ns_ >= cmd_timeout_.count()) {
      world_->command_velocity(0.0, 0.0);  // layer 1: the device's own watchdog
      have_cmd_ = false;
    }
    world_->step();
    ++tick_;
    if (trace_ && tick_ % trace_every_ == 0) trace_->record(*world_);
    return true;
  }

  void publish_all(bool all) {
    publish_clock();
    publish_devices(all);
  }
  void publish_clock() {
    const Nanos now(world_->time_ns());
    msg::Clock c;
    c.now_ns(static_cast<std::uint64_t>(now.count()));
    c.wall_ns(static_cast<std::uint64_t>(
        std::chrono::duration_cast<Nanos>(std::chrono::system_clock::now().time_since_epoch()).count()));
    c.tick(tick_);
    c.real_time_factor(rtf_);
    c.simulated(1);
    c.paused(world_->time_up() && (!lockstep_ || lockstep_finished_) ? 1 : 0);
    clock_pub_.publish(c);
  }
  void publish_devices(bool all) {
    const Nanos now(world_->time_ns());
    const auto bits = world_->bump_bits();
    if (all || tick_ % odom_every_ == 0) publish_odometry(now);
    // Bumpers with the base state (10 Hz) and at once on a change: at the odometry rate they woke
    // their three subscribers 40 more times a second with nothing new.
    if (all || tick_ % state_every_ == 0 || bits != last_bits_) {
      publish_bumpers(now, bits);
      publish_state(now, bits);
    }
    last_bits_ = bits;
    if (all || tick_ % sonar_every_ == 0) publish_sonar(now);
    if (all || tick_ % laser_every_ == 0) publish_laser(now);
    if (all || tick_ % truth_every_ == 0) publish_ground_truth(now);
    const bool cup = world_->cup_in_holder();
    if (all || tick_ % cup_every_ == 0 || cup != last_cup_) publish_cup(now, cup);
    last_cup_ = cup;
    if (cup_images_.period() > 0 && (all || cup_images_.due(tick_))) {
      cup_images_.made(tick_);
      publish_cup_image(now, cup);
    }
  }

  void publish_odometry(Nanos now) {
    const auto& o = world_->odometry();
    msg::Odometry m;
    lineup::stamp(m.header(), now, odom_seq_++, "odom");
    m.pose().x_m(o.pose.x_m);
    m.pose().y_m(o.pose.y_m);
    m.pose().theta_rad(o.pose.theta_rad);
    m.twist().vx_mps(o.v_mps);
    m.twist().omega_radps(o.omega_rad_s);
    odom_pub_.publish(m);
  }
  void publish_state(Nanos now, std::uint32_t bits) {
    const auto& limits = world_->robot().params().limits;
    msg::BaseState m;
    lineup::stamp(m.header(), now, state_seq_++, "base");
    m.battery_voltage_v(battery_v_);
    m.odometer_m(world_->odometry().distance_m);
    m.v_limit_mps(static_cast<float>(limits.max_speed_mps));
    m.omega_limit_radps(static_cast<float>(limits.max_rotation_rad_s));
    m.motors_enabled(1);
    m.bumped(bits != 0 ? 1 : 0);
    state_pub_.publish(m);
  }
  void publish_bumpers(Nanos now, std::uint32_t bits) {
    const auto& rp = world_->robot().params();
    const int n = std::clamp(rp.bump_panels, 0, 12);
    msg::BumpPanels m;
    lineup::stamp(m.header(), now, bump_seq_++, "base");
    for (int i = 0; i < n; ++i) {
      m.angle_rad()[i] = static_cast<float>(i * 2.0 * std::numbers::pi / n);
      m.width_rad()[i] = static_cast<float>(2.0 * std::numbers::pi / n);
      m.pressed()[i] = (bits >> i) & 1U;
    }
    m.count(static_cast<std::uint8_t>(n));
    m.mount_radius_m(static_cast<float>(rp.radius_m));
    m.mount_height_m(0.10f);
    bump_pub_.publish(m);
  }
  void publish_sonar(Nanos now) {
    const auto& p = world_->sonar_params();
    const auto scan = world_->sense_sonar();
    msg::SonarRing m;
    lineup::stamp(m.header(), now, sonar_seq_++, "base");
    const float inf = std::numeric_limits<float>::infinity();
    std::uint32_t mask = 0;
    for (std::size_t i = 0; i < 24; ++i) {
      if (i < scan.ranges_m.size()) {
        m.range_m()[i] = std::isnan(scan.ranges_m[i]) ? inf : static_cast<float>(scan.ranges_m[i]);
        m.angle_rad()[i] = static_cast<float>(static_cast<double>(i) * 2.0 * std::numbers::pi / p.count);
        mask |= 1U << i;
      } else {
        m.range_m()[i] = std::numeric_limits<float>::quiet_NaN();
      }
    }
    m.fired_mask(mask);
    m.mount_radius_m(static_cast<float>(p.ring_radius_m));
    m.mount_height_m(static_cast<float>(p.height_m));
    m.beam_width_rad(static_cast<float>(p.beam_width_rad));
    m.range_min_m(static_cast<float>(p.min_range_m));
    m.range_max_m(static_cast<float>(p.max_range_m));
    sonar_pub_.publish(m);
  }
  void publish_laser(Nanos now) {
    const auto& p = world_->laser_params();
    const auto scan = world_->sense_laser();
    msg::LaserStripeScan m;
    lineup::stamp(m.header(), now, laser_seq_++, "base");
    const auto n = std::min<std::size_t>(scan.ranges_m.size(), m.ranges_m().size());
    for (std::size_t i = 0; i < n; ++i) {
      m.ranges_m()[i] = std::isnan(scan.ranges_m[i]) ? std::numeric_limits<float>::infinity()
                                                     : static_cast<float>(scan.ranges_m[i]);
    }
    m.count(static_cast<std::uint32_t>(n));
    m.angle_min_rad(static_cast<float>(lineup::sim::laser_ray_bearing_rad(p, 0)));
    m.angle_increment_rad(p.rays > 1 ? static_cast<float>(p.fov_rad / (p.rays - 1)) : 0.0f);
    m.range_min_m(static_cast<float>(p.min_range_m));
    m.range_max_m(static_cast<float>(p.max_range_m));
    m.mount_x_m(static_cast<float>(p.mount_R.x_m));
    m.mount_height_m(static_cast<float>(p.height_m));
    laser_pub_.publish(m);
  }
  void publish_ground_truth(Nanos now) {
    const auto rs = world_->robot_state();
    msg::GroundTruth m;
    lineup::stamp(m.header(), now, truth_seq_++, "world");
    m.robot_pose().x_m(rs.pose.x_m);
    m.robot_pose().y_m(rs.pose.y_m);
    m.robot_pose().theta_rad(rs.pose.theta_rad);
    m.robot_twist().vx_mps(rs.v_mps);
    m.robot_twist().omega_radps(rs.omega_rad_s);
    if (world_->places().has("point_of_service")) {
      const auto& pos = world_->places().pose("point_of_service");
      m.point_of_service().x_m(pos.x_m);
      m.point_of_service().y_m(pos.y_m);
      m.point_of_service().theta_rad(pos.theta_rad);
    }
    for (const auto& p : world_->people()) {
      if (m.people().size() >= 64) break;
      msg::GroundTruthPerson g;
      g.pose().x_m(p.pose.x_m);
      g.pose().y_m(p.pose.y_m);
      g.pose().theta_rad(p.pose.theta_rad);
      g.chest_a_m(static_cast<float>(p.body.shoulder_width_m / 2));
      g.chest_b_m(static_cast<float>(p.body.chest_depth_m / 2));
      g.height_m(static_cast<float>(p.body.height_m));
      g.id(p.id);
      g.in_line(p.line_index >= 0 ? 1 : 0);
      g.line_index(static_cast<std::uint32_t>(std::max(p.line_index, 0)));
      m.people().push_back(g);
    }
    m.robot_line_index(world_->robot_line_index());
    m.robot_bump_bits(world_->bump_bits());
    m.robot_served(world_->robot_served() ? 1 : 0);
    m.cup_in_holder(world_->cup_in_holder() ? 1 : 0);
    truth_pub_.publish(m);
  }
  void publish_cup(Nanos now, bool cup) {
    msg::CupState m;
    lineup::stamp(m.header(), now, cup_seq_++, "cup_holder");
    m.cup_present(cup ? 1 : 0);
    m.confidence(cup ? 1.0f : 0.0f);
    m.change_score(cup ? 1.0f : 0.0f);
    m.threshold(0.5f);
    m.holder_visible(1);
    m.reference_valid(1);
    cup_pub_.publish(m);
  }

  // The cup-holder camera looking into the holder (160x120, from the shading kept per cup state,
  // so it is rendered inline). The frame index seeds the noise and the flicker: the same run gives the
  // same images whoever listens.
  void publish_cup_image(Nanos now, bool cup) {
    if (cup_image_pub_.matched() == 0) return;
    const std::uint64_t frame = tick_ / cup_images_.every();
    render::CupHolderCameraConfig c = cup_camera_;
    render::cup_lighting(cup_lighting_, static_cast<double>(now.count()) * 1e-9, frame, world_->scenario().seed, c.gain,
                         c.offset_grey);
    const render::Image8 img = cup_renderer_.render(cup, frame ^ (world_->scenario().seed << 32), c);
    auto loan = cup_image_pub_.loan();
    if (!loan) {
      if (cup_no_loan_++ == 0) ctx_->log().warn("sim/cup/image: no loan (pool exhausted), frame dropped");
      return;
    }
    msg::MonoImage& m = *loan;
    lineup::stamp(m.header(), now, cup_image_seq_++, "cup_camera");
    m.width(static_cast<std::uint32_t>(img.width));
    m.height(static_cast<std::uint32_t>(img.height));
    m.step(static_cast<std::uint32_t>(img.width));
    m.data_size(static_cast<std::uint32_t>(img.data.size()));
    m.exposure_s(0.0f);
    m.gain_db(static_cast<float>(20.0 * std::log10(c.gain)));
    m.encoding(msg::IMAGE_ENCODING_MONO8);
    m.reserved().fill(0);
    std::memcpy(m.data().data(), img.data.data(), img.data.size());
    loan.publish();
  }

  lineup::Context* ctx_ = nullptr;
  std::unique_ptr<lineup::sim::World> world_;
  double rtf_ = 1.0;
  double battery_v_ = 24.0;
  Nanos cmd_timeout_{1'000'000'000};
  std::uint64_t odom_every_ = 2, state_every_ = 10, sonar_every_ = 10, laser_every_ = 10, truth_every_ = 10,
                cup_every_ = 20;
  std::uint64_t tick_ = 0;
  std::uint64_t odom_seq_ = 0, state_seq_ = 0, bump_seq_ = 0, sonar_seq_ = 0, laser_seq_ = 0, truth_seq_ = 0,
                cup_seq_ = 0;
  std::uint32_t last_bits_ = 0;
  bool last_cup_ = false;
  bool have_cmd_ = false;
  std::int64_t last_cmd_ns_ = 0;
  bool running_ = false;
  bool time_up_logged_ = false;
  std::chrono::steady_clock::time_point wall_start_;
  std::int64_t sim_start_ns_ = 0;

  lineup::Publisher<msg::Clock> clock_pub_;
  lineup::Publisher<msg::GroundTruth> truth_pub_;
  lineup::Publisher<msg::Odometry> odom_pub_;
  lineup::Publisher<msg::BaseState> state_pub_;
  lineup::Publisher<msg::BumpPanels> bump_pub_;
  lineup::Publisher<msg::SonarRing> sonar_pub_;
  lineup::Publisher<msg::LaserStripeScan> laser_pub_;
  lineup::Publisher<msg::CupState> cup_pub_;
  lineup::Subscription cmd_sub_;
  lineup::Subscription heard_sub_;
  lineup::Timer timer_;
  // Cameras
  ImageSchedule pairs_;  // when stereo pairs are rendered
  std::uint64_t pairs_rendered_ = 0;       // for the log at deactivation
  std::uint64_t pairs_mostly_traced_ = 0;  // more than half of the pixels ray-cast
  double traced_share_sum_ = 0.0;
  lineup::Subscription rate_sub_;
  std::uint64_t camera_seq_ = 0, camera_no_loan_ = 0, render_generation_ = 0;
  render::StereoCameraConfig camera_config_;
  std::unique_ptr<render::StaticScene> scene_;
  render::HeadState head_;
  bool render_busy_ = false;
  bool waiting_for_render_ = false;
  lineup::Publisher<msg::StereoFrame> camera_pub_;
  lineup::Subscription head_sub_;
  // Cup-holder camera
  ImageSchedule cup_images_;  // when cup-holder images are made
  lineup::Subscription cup_rate_sub_;
  std::uint64_t cup_image_seq_ = 0, cup_no_loan_ = 0;
  render::CupHolderCameraConfig cup_camera_;
  render::CupHolderRenderer cup_renderer_;  // the holder's shading kept between frames
  render::CupLighting cup_lighting_;
  lineup::Publisher<msg::MonoImage> cup_image_pub_;
  // Lockstep and trace
  bool lockstep_ = false;
  bool lockstep_clock_sent_ = false;
  bool lockstep_finished_ = false;  // the time limit is reached and the last step has settled
  lineup::IdleWatch idle_watch_;
  std::string trace_dir_;
  std::uint64_t trace_every_ = 50;
  std::unique_ptr<lineup::sim::Trace> trace_;
  std::unique_ptr<RenderWorker> render_;  // last: its thread posts into the members above
};

}  // namespace sim_component

LINEUP_REGISTER_COMPONENT(sim_component::Simulator)
