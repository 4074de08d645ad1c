// Classifying a recording's windows as its rates are read (src/estimators/window_stream.h).
#include "estimators/window_stream.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "core/parallel_for.h"
#include "core/release_pages.h"

namespace shankcal::internal {

WindowStream::WindowStream(Recording times, Segmentation segmentation,
                           const GridOptions& grid_options, const CalibrationOptions& options,
                           const WindowStreamOptions& stream)
    : times_(std::move(times)),
      segmentation_(std::move(segmentation)),
      grid_options_(grid_options),
      options_(options),
      stream_(stream),
      blocks_(SwingBlocks(times_.t_s)),
      keep_(times_.size(), false),
      identity_(RecordingIdentity::Of(times_, "")),
      grid_(segmentation_.windows.size()),
      features_(stream.keep_samples ? segmentation_.windows.size() : 0),
      walking_(blocks_.size(), 0) {
  grid_options_.Validate();
}

WindowStream::WindowStream(std::size_t expected_samples, const GridOptions& grid_options,
                           const CalibrationOptions& options, const WindowStreamOptions& stream)
    : streaming_(true), grid_options_(grid_options), options_(options), stream_(stream) {
  grid_options_.Validate();
  options_.windows.Validate();
  // Reserved, not touched: the pages come as the times do, and a week's 0.48 GB is never
  // copied by a vector's doubling.
  times_.t_s.reserve(expected_samples);
}

void WindowStream::AddBlock(const Recording& block) {
  if (!streaming_) throw std::logic_error("WindowStream: AddBlock with the times given first");
  if (block.t_s.size() != block.gyro_f32_rad_s.size()) {
    throw std::logic_error("WindowStream: a block without its float32 rates");
  }
  if (block.t_s.empty()) return;
  if (times_.t_s.empty()) {
    times_.t_origin_ns = block.t_origin_ns;
    times_.source = block.source;
  } else if (block.t_origin_ns != times_.t_origin_ns || !(block.t_s.front() > times_.t_s.back())) {
    throw std::logic_error("WindowStream: a block's times do not follow the last block's");
  }
  times_.t_s.insert(times_.t_s.end(), block.t_s.begin(), block.t_s.end());
  CutArrived(false);
  Add(block.gyro_f32_rad_s);
}

// Without the times first: the windows and swing blocks that the times so far close, and
// room for their classes.
void WindowStream::CutArrived(bool at_end) {
  if (!window_cutter_ && times_.t_s.size() >= 2) {
    window_cutter_.emplace(options_.windows, MedianStepS(times_.t_s), times_.t_s.front());
    segmentation_.median_dt_s = window_cutter_->median_dt_s();
  }
  if (window_cutter_) window_cutter_->Cut(times_.t_s, at_end, segmentation_);
  block_cutter_.Cut(times_.t_s, at_end, blocks_);
  grid_.resize(segmentation_.windows.size());
  if (stream_.keep_samples) features_.resize(segmentation_.windows.size());
  walking_.resize(blocks_.size(), 0);
  keep_.resize(times_.t_s.size(), false);
}

// Whether the whole recording's median step, `median_dt_s`, cuts the windows as the first
// block's did: each long step the same dropout or not under both.
bool WindowStream::CutAsTheWholeRecording(double median_dt_s) const {
  const double cut_under = window_cutter_->median_dt_s();
  if (median_dt_s == cut_under) return true;
  const std::vector<double>& t_s = times_.t_s;
  const double gap_factor = options_.windows.gap_factor;
  for (std::size_t k : window_cutter_->long_steps()) {
    if (IsDropout(t_s, k, gap_factor, cut_under) != IsDropout(t_s, k, gap_factor, median_dt_s)) {
      return false;
    }
  }
  // A smaller median makes steps long that were not: none of those may be a dropout.
  if (median_dt_s < cut_under) {
    for (std::size_t k = 0; k + 1 < t_s.size(); ++k) {
      const double dt_s = t_s[k + 1] - t_s[k];
      if (dt_s > gap_factor * median_dt_s && !(dt_s > gap_factor * cut_under) &&
          IsDropout(t_s, k, gap_factor, median_dt_s)) {
        return false;
      }
    }
  }
  return true;
}

void WindowStream::Add(const std::vector<Eigen::Vector3f>& gyro_f32_rad_s) {
  if (samples_added() + gyro_f32_rad_s.size() > times_.size()) {
    throw std::logic_error("WindowStream: more rates than times");
  }
  const auto first = times_.t_s.begin() + static_cast<std::ptrdiff_t>(samples_added());
  buffer_.t_s.insert(buffer_.t_s.end(), first,
                     first + static_cast<std::ptrdiff_t>(gyro_f32_rad_s.size()));
  buffer_.gyro_f32_rad_s.insert(buffer_.gyro_f32_rad_s.end(), gyro_f32_rad_s.begin(),
                                gyro_f32_rad_s.end());
  if (stream_.keep_samples) {
    for (const Eigen::Vector3f& rate : gyro_f32_rad_s) saturation_.Add(rate);
  }
  ProcessReady();
  DropProcessed();
}

bool WindowStream::Kept(std::size_t w) const {
  return stream_.keep_samples && MayInform(features_[w], grid_[w], options_);
}

// Classifies the windows and blocks whose samples are all in the buffer.
void WindowStream::ProcessReady() {
  const std::vector<Window>& windows = segmentation_.windows;
  const std::size_t available = samples_added();
  std::size_t ready_end = next_window_;
  while (ready_end < windows.size() && windows[ready_end].end_step < available) ++ready_end;
  if (ready_end > next_window_) {
    // The ready windows, their samples counted from the buffer's first.
    Segmentation ready;
    ready.median_dt_s = segmentation_.median_dt_s;
    for (std::size_t w = next_window_; w < ready_end; ++w) {
      Window window = windows[w];
      window.first_step -= buffer_begin_;
      window.end_step -= buffer_begin_;
      ready.windows.push_back(window);
    }
    const std::vector<GridWindowResult> grid = RunGridSearch(buffer_, ready, grid_options_);
    if (stream_.keep_samples) {
      ParallelForBlocks(ready.windows.size(), options_.threads, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          features_[next_window_ + i] = ComputeWindowFeature(buffer_, ready.windows[i]);
        }
      });
    }
    for (std::size_t i = 0; i < ready.windows.size(); ++i) {
      const std::size_t w = next_window_ + i;
      grid_[w] = grid[i];
      if (!Kept(w)) continue;
      // Its samples, the one after its last step included (its time ends the last step).
      for (std::size_t k = windows[w].first_step; k <= windows[w].end_step; ++k) keep_[k] = true;
    }
    next_window_ = ready_end;
  }
  while (next_block_ < blocks_.size() && blocks_[next_block_].end <= available) {
    const SampleRange block = blocks_[next_block_];
    const SampleRange in_buffer{block.begin - buffer_begin_, block.end - buffer_begin_};
    if (stream_.swing_about_z) swing_about_z_.AddBlock(buffer_, in_buffer);
    if (stream_.keep_samples && IsSwingBlock(buffer_, in_buffer)) {
      walking_[next_block_] = 1;
      for (std::size_t k = block.begin; k < block.end; ++k) keep_[k] = true;
    }
    ++next_block_;
  }
}

// Moves the kept rates of the samples that no window or block still to come holds out of
// the buffer, and drops the rest.
void WindowStream::DropProcessed() {
  std::size_t drop_end = samples_added();
  if (next_window_ < segmentation_.windows.size()) {
    drop_end = std::min(drop_end, segmentation_.windows[next_window_].first_step);
  }
  if (next_block_ < blocks_.size()) drop_end = std::min(drop_end, blocks_[next_block_].begin);
  if (streaming_) {
    // Nor those of a window or block not cut yet.
    drop_end = std::min(drop_end, block_cutter_.open_begin());
    drop_end = std::min(drop_end, window_cutter_ ? window_cutter_->first_unclosed_step() : 0);
  }
  if (drop_end <= buffer_begin_) return;
  std::size_t kept_here = 0;
  for (std::size_t k = buffer_begin_; k < drop_end; ++k) kept_here += keep_[k] ? 1 : 0;
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(kept_here);  // exactly: a week keeps some 18 million rates
  // The kept times move down to the front of the times, in place (never past a time not
  // yet read), and the pages of those read are given back; without the times first, the
  // checks of Finish need them all, and they move there.
  std::vector<double>& t_s = times_.t_s;
  for (std::size_t k = buffer_begin_; k < drop_end; ++k) {
    if (!keep_[k]) continue;
    kept.push_back(buffer_.gyro_f32_rad_s[k - buffer_begin_]);
    if (!streaming_) t_s[kept_count_] = t_s[k];
    ++kept_count_;
  }
  if (!streaming_) ReleasePages(t_s.data() + kept_count_, t_s.data() + drop_end);
  if (!kept.empty()) kept_rates_.push_back(std::move(kept));
  const auto dropped = static_cast<std::ptrdiff_t>(drop_end - buffer_begin_);
  buffer_.t_s.erase(buffer_.t_s.begin(), buffer_.t_s.begin() + dropped);
  buffer_.gyro_f32_rad_s.erase(buffer_.gyro_f32_rad_s.begin(),
                               buffer_.gyro_f32_rad_s.begin() + dropped);
  buffer_begin_ = drop_end;
}

std::optional<ReducedRecording> WindowStream::Finish() {
  if (streaming_) CutArrived(true);
  if (samples_added() != times_.size()) {
    throw std::logic_error("WindowStream: fewer rates than times");
  }
  ProcessReady();
  DropProcessed();
  ReducedRecording out;
  out.identity = identity_;
  if (streaming_) {
    out.identity = RecordingIdentity::Of(times_, "");
    const double median_dt_s = times_.size() >= 2 ? MedianStepS(times_.t_s) : 0.0;
    if (window_cutter_ && !CutAsTheWholeRecording(median_dt_s)) return std::nullopt;
    segmentation_.median_dt_s = median_dt_s;
    // The kept times to the front, as DropProcessed moves them with the times first.
    std::vector<double>& t_s = times_.t_s;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < t_s.size(); ++k) {
      if (keep_[k]) t_s[kept++] = t_s[k];
    }
    // The rest given back before the kept ones are copied out (a week: 0.34 GB of 0.48).
    ReleasePages(t_s.data() + kept, t_s.data() + t_s.size());
  }
  out.recording.t_origin_ns = times_.t_origin_ns;
  out.recording.source = times_.source;
  // The kept times are the times' front (DropProcessed), the rates in pieces: each goes
  // to its own array, and what held it back to the kernel.
  out.recording.t_s.assign(times_.t_s.begin(),
                           times_.t_s.begin() + static_cast<std::ptrdiff_t>(kept_count_));
  ReleasePages(times_.t_s.data(), times_.t_s.data() + times_.t_s.size());
  times_ = Recording{};
  out.recording.gyro_f32_rad_s.reserve(kept_count_);
  for (std::vector<Eigen::Vector3f>& piece : kept_rates_) {
    out.recording.gyro_f32_rad_s.insert(out.recording.gyro_f32_rad_s.end(), piece.begin(),
                                        piece.end());
    ReleasePages(piece.data(), piece.data() + piece.size());
    std::vector<Eigen::Vector3f>().swap(piece);
  }

  // A sample's index among the kept ones, for increasing samples.
  std::size_t rank = 0, sample = 0;
  const auto kept_before = [&](std::size_t k) {
    for (; sample < k; ++sample) rank += keep_[sample] ? 1 : 0;
    return rank;
  };
  out.segmentation = segmentation_;
  for (std::size_t w = 0; w < out.segmentation.windows.size(); ++w) {
    Window& window = out.segmentation.windows[w];
    const std::size_t steps = window.step_count();
    window.first_step = kept_before(window.first_step);
    window.end_step = window.first_step + (Kept(w) ? steps : 0);
  }
  rank = 0;
  sample = 0;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (!walking_[b]) continue;
    const std::size_t begin = kept_before(blocks_[b].begin);
    out.swing_blocks.push_back({begin, begin + (blocks_[b].end - blocks_[b].begin)});
  }
  std::vector<bool>().swap(keep_);
  out.swing_skewness_about_z = stream_.swing_about_z ? swing_about_z_.Skewness() : 0.0;
  if (stream_.keep_samples) {
    out.classes = ClassesFromFeatures(std::move(features_),
                                      saturation_.SaturatedWindows(segmentation_), grid_, options_);
  }
  out.grid = std::move(grid_);
  return out;
}

}  // namespace shankcal::internal
