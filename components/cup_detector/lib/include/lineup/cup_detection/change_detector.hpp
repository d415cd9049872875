#pragma once
// lineup::cup_detection — has a cup been put into the holder? The paper (Section 4) waits "until
// the camera image changes significantly" against the empty holder. This detector, without
// middleware and with OpenCV only in its .cpp:
//
//  1. Reference: the mean of `reference_frames` blurred images of the empty holder (taken at the
//     start, on request, and again whenever the holder has been empty and stable for
//     `rereference_frames` frames, so slow lighting drift is followed).
//  2. Brightness normalisation: a robust fit ref ~ gain * image + offset over the region of
//     interest (least squares, refitted twice on the pixels within 2.5 robust sigmas), so a
//     global brightness change or flicker (exposure, mains lighting) does not count as change.
//  3. Robust threshold: a pixel has changed when its normalised residual exceeds residual_k
//     times the residuals' robust sigma (1.4826 x median |r|, never below noise_floor); isolated
//     pixels are removed by a 3x3 opening.
//  4. change_score = changed fraction of the ROI / full_score_fraction, clamped to 0..1.
//  5. Debounce with hysteresis: cup_present is set after `debounce_frames` consecutive frames
//     with score > threshold and cleared after as many with score < release_threshold.
//
// The ROI must include deck around the hole (the cup must cover less than half of it): the
// unchanged deck is what the brightness normalisation is fitted to.

#include <cstdint>
#include <memory>

namespace lineup::cup_detection {

// A borrowed mono8 image: pixel (row r, column c) is data[r * step + c].
struct ImageView {
  int width = 0;
  int height = 0;
  int step = 0;
  const std::uint8_t* data = nullptr;
};

struct DetectorConfig {
  // Region of interest, as fractions of the image (x to the right, y down).
  double roi_x = 0.0, roi_y = 0.0, roi_width = 1.0, roi_height = 1.0;
  double blur_sigma_px = 1.0;         // Gaussian blur before comparing (0: none)
  double noise_floor = 1.5;           // grey levels: the residual sigma is never taken below this
  double residual_k = 5.0;            // changed pixel: |residual| > residual_k x sigma
  double full_score_fraction = 0.04;  // changed fraction of the ROI that scores 1
  double threshold = 0.5;             // change_score above which a cup is present
  double release_threshold = 0.25;    // change_score below which the holder is empty again
  int debounce_frames = 3;            // consecutive frames beyond a threshold to change state
  int reference_frames = 3;           // frames averaged into a reference
  int rereference_frames = 50;        // empty and stable this long: new reference (0: never)

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

struct Result {
  bool cup_present = false;
  bool changed = false;          // cup_present changed with this frame
  bool reference_valid = false;  // false while the reference is being taken
  bool reference_taken = false;  // a reference was completed with this frame
  double change_score = 0.0;     // 0..1
  double confidence = 0.0;       // 0..1 that a cup is present
  double gain = 1.0;             // brightness normalisation of this frame
  double offset = 0.0;
  std::uint32_t frames_evaluated = 0;  // frames compared since the reference was taken
};

class ChangeDetector {
 public:
  explicit ChangeDetector(DetectorConfig config);
  ~ChangeDetector();
  ChangeDetector(ChangeDetector&&) noexcept;
  ChangeDetector& operator=(ChangeDetector&&) noexcept;

  // Throws std::invalid_argument for an empty image or step < width. An image of another size
  // than the reference starts a new reference.
  Result process(const ImageView& image);
  // The holder is empty now: the next reference_frames images become the reference, and
  // cup_present is cleared.
  void take_reference();

  bool cup_present() const;
  bool reference_valid() const;
  const DetectorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lineup::cup_detection
