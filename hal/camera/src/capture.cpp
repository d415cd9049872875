#include "lineup/hal/camera/capture.hpp"

#include "mono_mat.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace lineup::hal::camera {

std::vector<std::string> mismatches(const std::string& device, const std::vector<SettingCheck>& checks) {
  std::vector<std::string> out;
  for (const auto& c : checks) {
    if (std::isfinite(c.read_back) && std::abs(c.requested - c.read_back) <= c.tolerance) continue;
    std::ostringstream s;
    s << device << ": " << c.name << " requested " << c.requested << ", device reports " << c.read_back;
    out.push_back(s.str());
  }
  return out;
}

MonoFrame to_mono(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() == 1) {
    gray = image;
  } else {
    throw std::runtime_error("frame has " + std::to_string(image.channels()) + " channels");
  }
  if (gray.depth() != CV_8U) throw std::runtime_error("frame is not 8-bit");
  if (!gray.isContinuous()) gray = gray.clone();
  MonoFrame f;
  f.width = static_cast<std::uint32_t>(gray.cols);
  f.height = static_cast<std::uint32_t>(gray.rows);
  f.step = f.width;
  f.data.assign(gray.data, gray.data + gray.total());
  return f;
}

namespace {

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(const V4l2Config& config, std::vector<std::string>& warnings) : config_(config) {
    if (!std::filesystem::exists(config.device))
      throw std::runtime_error("v4l2 camera '" + config.device +
                               "' does not exist (not plugged in, or another name: see /dev/v4l/by-id)");
    cap_.open(config.device, cv::CAP_V4L2);
    if (!cap_.isOpened())
      throw std::runtime_error("v4l2 camera '" + config.device +
                               "' cannot be opened by OpenCV's V4L2 backend (not a capture device, busy, or no permission)");
    // FOURCC first (it re-initialises the device), then the size, then the rate.
    cap_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc('G', 'R', 'E', 'Y'));
    cap_.set(cv::CAP_PROP_CONVERT_RGB, 0);
    cap_.set(cv::CAP_PROP_FRAME_WIDTH, config.width);
    cap_.set(cv::CAP_PROP_FRAME_HEIGHT, config.height);
    cap_.set(cv::CAP_PROP_FPS, config.fps);
    cap_.set(cv::CAP_PROP_BUFFERSIZE, 2);  // a fresh frame, not a stale one
    const double fourcc = cap_.get(cv::CAP_PROP_FOURCC);
    const double grey = cv::VideoWriter::fourcc('G', 'R', 'E', 'Y');
    auto m = mismatches(config.device, {{"fourcc GREY", grey, fourcc, 0.0},
                                        {"width_px", double(config.width), cap_.get(cv::CAP_PROP_FRAME_WIDTH), 0.0},
                                        {"height_px", double(config.height), cap_.get(cv::CAP_PROP_FRAME_HEIGHT), 0.0},
                                        {"fps", config.fps, cap_.get(cv::CAP_PROP_FPS), 0.5}});
    warnings.insert(warnings.end(), m.begin(), m.end());
  }
  std::optional<MonoFrame> grab(std::chrono::milliseconds timeout) override {
    std::vector<int> ready;
    const std::vector<cv::VideoCapture> streams{cap_};
    if (!cv::VideoCapture::waitAny(streams, ready, static_cast<std::int64_t>(timeout.count()) * 1000000) ||
        ready.empty())
      return std::nullopt;
    if (!cap_.grab()) throw std::runtime_error("v4l2 camera '" + config_.device + "': grab failed");
    cv::Mat image;
    if (!cap_.retrieve(image) || image.empty())
      throw std::runtime_error("v4l2 camera '" + config_.device + "': retrieve failed");
    return to_mono(image);
  }
  std::vector<std::string> apply(const CameraSettings& s) override {
    std::vector<SettingCheck> checks;
    if (s.exposure_s > 0) {
      cap_.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2 menu: 1 = manual
      const double units = s.exposure_s * config_.exposure_units_per_s;
      cap_.set(cv::CAP_PROP_EXPOSURE, units);
      checks.push_back({"auto_exposure (1 = manual)", 1, cap_.get(cv::CAP_PROP_AUTO_EXPOSURE), 0.0});
      checks.push_back({"exposure", units, cap_.get(cv::CAP_PROP_EXPOSURE), std::max(1.0, 0.02 * units)});
    } else {
      cap_.set(cv::CAP_PROP_AUTO_EXPOSURE, 3);  // aperture priority: automatic
      checks.push_back({"auto_exposure (3 = auto)", 3, cap_.get(cv::CAP_PROP_AUTO_EXPOSURE), 0.0});
    }
    const double gain = s.gain_db * config_.gain_per_db;
    cap_.set(cv::CAP_PROP_GAIN, gain);
    checks.push_back({"gain", gain, cap_.get(cv::CAP_PROP_GAIN), std::max(1.0, 0.02 * std::abs(gain))});
    return mismatches(config_.device, checks);
  }
  std::string name() const override { return config_.device; }

 private:
  V4l2Config config_;
  cv::VideoCapture cap_;
};

}  // namespace

std::unique_ptr<FrameSource> open_v4l2(const V4l2Config& config, std::vector<std::string>& warnings) {
  return std::make_unique<V4l2Source>(config, warnings);
}

CaptureThread::CaptureThread(std::unique_ptr<FrameSource> source, std::function<Nanos()> now, Sink sink,
                             Warn warn, std::chrono::milliseconds poll)
    : source_(std::move(source)), now_(std::move(now)), sink_(std::move(sink)), warn_(std::move(warn)), poll_(poll) {
  thread_ = std::thread([this] { run(); });
}

CaptureThread::~CaptureThread() {
  stop_ = true;
  thread_.join();
}

void CaptureThread::apply(const CameraSettings& settings) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = settings;
}

CameraSettings CaptureThread::settings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_ ? *pending_ : settings_;
}

CaptureThread::Stats CaptureThread::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void CaptureThread::run() {
  std::uint64_t seq = 0;
  while (!stop_) {
    std::optional<CameraSettings> pending;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending.swap(pending_);
    }
    try {
      if (pending) {
        for (const auto& m : source_->apply(*pending))
          if (warn_) warn_(m);
        std::lock_guard<std::mutex> lock(mutex_);
        settings_ = *pending;
      }
      auto frame = source_->grab(poll_);
      if (!frame) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.timeouts;
        continue;
      }
      frame->capture_stamp = now_();
      frame->seq = seq++;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        frame->settings = settings_;
        ++stats_.frames;
      }
      if (sink_) sink_(std::move(*frame));
    } catch (const std::exception& e) {
      if (warn_) warn_(source_->name() + ": capture stopped: " + e.what());
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.failed = true;
      return;
    }
  }
}

}  // namespace lineup::hal::camera
