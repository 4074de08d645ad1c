// A recording too large to hold (a week at 100 Hz: 60 million samples, 1.2 GB of times
// and rates), classified from its rates as they are read, block by block, keeping only the
// samples that the calibration reads again: those of the windows that may inform the
// offset and of the swing's walking blocks (`calibrate --low-memory`; README, "A week in
// bounded memory"). Every number is the one that the whole recording in memory gives.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/window_cutter.h"
#include "estimators/axis_detection.h"
#include "estimators/window_classification.h"
#include "shankcal/calibration_options.h"
#include "shankcal/grid_result.h"
#include "shankcal/grid_search.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct WindowStreamOptions {
  // Whether to classify the windows (features, saturation) and keep the samples that the
  // calibration reads again (`calibrate`); `grid` needs neither, and without them the
  // reduced recording has no samples and no classes. Default: true.
  bool keep_samples = true;
  // Whether to sum the swing's skewness about S.z (SwingSkewnessAboutZ: `grid`'s
  // half-turn warning). Default: false.
  bool swing_about_z = false;
};

struct ReducedRecording {
  // The kept samples, in time order, with their times (t_origin_ns and source as the
  // whole recording's); rates in float32.
  Recording recording;
  // Every window of the whole recording, its sample indices into `recording`: a window
  // whose samples are not kept (rest, uninformative) is empty (first_step == end_step).
  Segmentation segmentation;
  std::vector<GridWindowResult> grid;  // one per window
  WindowClasses classes;               // as ClassifyWindows gives them (keep_samples)
  // The swing's walking 1 s blocks (SwingAboutFlexionAxis), indices into `recording`.
  std::vector<SampleRange> swing_blocks;
  // SwingSkewnessAboutZ of the whole recording (WindowStreamOptions::swing_about_z; else 0).
  double swing_skewness_about_z = 0.0;
  // The whole recording's samples and times (its sha256 empty).
  RecordingIdentity identity;
};

class WindowStream {
 public:
  // `times`: the whole recording's times (its t_s, without rates: CsvReadOptions::
  // keep_gyro false), and `segmentation`, its windows.
  WindowStream(Recording times, Segmentation segmentation, const GridOptions& grid_options,
               const CalibrationOptions& options, const WindowStreamOptions& stream = {});

  // Without the times first: they come with the rates (AddBlock), and the windows are cut
  // as they arrive, under the median step of the first block's times (SegmentIntoWindows
  // takes the whole recording's); Finish checks that the whole recording's median cuts
  // them alike. `expected_samples`: about how many samples the recording holds (room for
  // its times is reserved).
  WindowStream(std::size_t expected_samples, const GridOptions& grid_options,
               const CalibrationOptions& options, const WindowStreamOptions& stream = {});

  // The next samples' rates, rad/s, in file order (with the times first).
  void Add(const std::vector<Eigen::Vector3f>& gyro_f32_rad_s);
  // The next samples, their times (counted from the recording's first, t_origin_ns alike)
  // and rates (without the times first). Throws std::logic_error when the times do not
  // increase from the last block's (the caller checks the file first).
  void AddBlock(const Recording& block);
  std::size_t samples_added() const { return buffer_begin_ + buffer_.size(); }

  // Without the times first, after the last block: the whole recording's times, for the
  // checks that need them all (the reader's sample interval), before Finish.
  const std::vector<double>& times() const { return times_.t_s; }

  // After the last sample (throws std::logic_error when fewer or more were added than
  // the times hold). Without the times first: empty when the whole recording's median step
  // would have cut its windows otherwise than the first block's did (a recording whose
  // rate changes; the caller then reads it with its times first).
  std::optional<ReducedRecording> Finish();

 private:
  void CutArrived(bool at_end);
  bool CutAsTheWholeRecording(double median_dt_s) const;
  void ProcessReady();
  void DropProcessed();
  bool Kept(std::size_t w) const;  // whether window w's samples are kept

  Recording times_;
  Segmentation segmentation_;
  // Without the times first: the cutters, from the first block with two samples on.
  bool streaming_ = false;
  std::optional<WindowCutter> window_cutter_;
  SwingBlockCutter block_cutter_;
  GridOptions grid_options_;
  CalibrationOptions options_;
  WindowStreamOptions stream_;
  SwingAboutZStream swing_about_z_;
  std::vector<SampleRange> blocks_;  // every swing block of the times

  // The rates of samples [buffer_begin_, buffer_begin_ + buffer_.size()), with their times.
  Recording buffer_;
  std::size_t buffer_begin_ = 0;
  std::size_t next_window_ = 0, next_block_ = 0;  // the first not yet classified
  std::vector<bool> keep_;  // per sample of the whole recording
  RecordingIdentity identity_;  // with the times first: theirs
  // The kept samples so far: their times the first kept_count_ of times_.t_s, their rates
  // in pieces (no vector's doubling on a week's rates).
  std::vector<std::vector<Eigen::Vector3f>> kept_rates_;
  std::size_t kept_count_ = 0;

  std::vector<GridWindowResult> grid_;
  std::vector<WindowFeature> features_;
  std::vector<char> walking_;  // per swing block
  SaturationStream saturation_;
};

}  // namespace shankcal::internal
