#include "shankcal/grid_search.h"

#include <cmath>
#include <string>

#include "shankcal/errors.h"
#include "shankcal/stl.h"
#include "parallel_for.h"

namespace shankcal {

void GridOptions::Validate() const {
  if (step_deg <= 0 || 180 % step_deg != 0) {
    throw UsageError("--step must be a positive number of degrees that divides 180, got " +
                     std::to_string(step_deg));
  }
  if (threads < 1) throw UsageError("--threads must be at least 1");
}

std::vector<int> SweepAnglesDeg(int step_deg) {
  std::vector<int> angles_deg;
  for (int a = -90 + step_deg; a <= 90; a += step_deg) angles_deg.push_back(a);
  return angles_deg;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

struct SweepTable {
  std::vector<int> angles_deg;
  std::vector<double> sin_theta, cos_theta;
  explicit SweepTable(int step_deg) : angles_deg(SweepAnglesDeg(step_deg)) {
    for (int a : angles_deg) {
      sin_theta.push_back(std::sin(a * kPi / 180.0));
      cos_theta.push_back(std::cos(a * kPi / 180.0));
    }
  }
};

// Fills `stl_rad` (one per sweep angle) for one window; `steps` is reused scratch.
void SweepWindow(const Recording& recording, const Window& window,
                 const Eigen::Vector3d& bias_rad_s, const SweepTable& table,
                 std::vector<StepHalfChord>& steps, std::vector<double>& stl_rad) {
  steps.clear();
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    steps.push_back(MakeStepHalfChord(recording.gyro_rad_s[k] - bias_rad_s,
                                      recording.t_s[k + 1] - recording.t_s[k]));
  }
  stl_rad.assign(table.angles_deg.size(), 0.0);
  for (std::size_t i = 0; i < table.angles_deg.size(); ++i) {
    double sum_rad = 0.0;
    for (const StepHalfChord& step : steps) {
      sum_rad += StepArcRad(step, table.sin_theta[i], table.cos_theta[i]);
    }
    stl_rad[i] = sum_rad;
  }
}

GridWindowResult Summarize(const Window& window, const SweepTable& table,
                           const std::vector<double>& stl_rad) {
  GridWindowResult result;
  result.t_center_s = window.t_center_s();
  std::size_t best = 0;
  double total_rad = 0.0;
  for (std::size_t i = 0; i < stl_rad.size(); ++i) {
    total_rad += stl_rad[i];
    // Strict '<': ties go to the first angle in sweep order, so the result is reproducible.
    if (stl_rad[i] < stl_rad[best]) best = i;
  }
  result.grid_deg = table.angles_deg[best];
  result.stl_min_rad = stl_rad[best];
  result.stl_mean_rad = total_rad / static_cast<double>(stl_rad.size());
  return result;
}

}  // namespace

std::vector<double> WindowStlCurveRad(const Recording& recording, const Window& window,
                                      const GridOptions& options) {
  options.Validate();
  const SweepTable table(options.step_deg);
  std::vector<StepHalfChord> steps;
  std::vector<double> stl_rad;
  SweepWindow(recording, window, options.bias_rad_s, table, steps, stl_rad);
  return stl_rad;
}

std::vector<GridWindowResult> RunGridSearch(const Recording& recording,
                                            const Segmentation& segmentation,
                                            const GridOptions& options) {
  options.Validate();
  const SweepTable table(options.step_deg);
  const std::vector<Window>& windows = segmentation.windows;
  std::vector<GridWindowResult> results(windows.size());

  // Each window's result depends on that window alone: identical for any thread count.
  auto work = [&](std::size_t begin, std::size_t end) {
    std::vector<StepHalfChord> steps;
    std::vector<double> stl_rad;
    for (std::size_t w = begin; w < end; ++w) {
      SweepWindow(recording, windows[w], options.bias_rad_s, table, steps, stl_rad);
      results[w] = Summarize(windows[w], table, stl_rad);
    }
  };
  internal::ParallelForBlocks(windows.size(), options.threads, work);
  return results;
}

}  // namespace shankcal
