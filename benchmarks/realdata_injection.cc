// The real-recording benchmark of the calibration (README, "Results"): each shared NCSU
// recording, with a known rotation about y injected into its gyro (a ramp plus a step)
// and a known constant bias, is calibrated with and without the injection. The recovered
// difference must match the injection: within 0.5 degrees RMS away from the step, and the
// bias within 0.001 rad/s. It also reports how far the spline moves on stairs up against
// the raw grid.
//
// Usage: shankcal_realdata_injection [REALDATA_DIR]   (default ../shared/realdata)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "shankcal/angles.h"
#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/stl.h"

#include "testing/ncsu_labels.h"

namespace {

using namespace shankcal;

using shankcal::testing::NcsuLabelAt;
using shankcal::testing::ReadNcsuLabels;

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string directory = argc > 1 ? argv[1] : "../shared/realdata";
  std::printf("| recording | ramp + step recovered, RMS deg (away from step) | step found, deg | "
              "bias difference error, rad/s (along the axis) | rest windows | stairs-up: spline vs level, max deg | "
              "stairs-up: grid vs level, median deg |\n|---|---|---|---|---|---|---|\n");
  int failures = 0, measured = 0;
  for (const char* stem : {"ncsu_terrain_s001_01_shin_40hz", "ncsu_terrain_s002_04_shin_40hz",
                           "ncsu_terrain_s003_02_shin_40hz"}) {
    const std::string path = directory + "/" + stem + ".csv";
    if (!std::ifstream(path).good()) {
      std::printf("| %s | (absent) | | | | | |\n", stem);
      continue;
    }
    ++measured;
    CsvReadOptions read;
    read.axes = AxisMapping::Parse("-z,y,x");
    const Recording clean = ReadRecordingCsv(path, read);
    const auto labels = ReadNcsuLabels(directory + "/" + stem + ".labels.csv");

    // A ramp of 4 degrees over the recording and a 5-degree step at 55 % of it.
    const double t_end = clean.t_s.back();
    const double step_t = 0.55 * t_end;
    auto injected_deg = [&](double t) { return 4.0 * t / t_end + (t > step_t ? 5.0 : 0.0); };
    const Eigen::Vector3d added_bias(0.003, -0.002, 0.004);
    Recording injected = clean;
    for (std::size_t k = 0; k < injected.size(); ++k) {
      injected.gyro_rad_s[k] =
          SensorFromLeg(injected_deg(injected.t_s[k]) * kDegToRad) * clean.gyro_rad_s[k] + added_bias;
    }
    const CalibrationOptions options;
    const CalibrationResult a = Calibrate(clean, options);
    const CalibrationResult b = Calibrate(injected, options);
    if (!a.offset_observable || !b.offset_observable) {
      std::printf("| %s | unobservable | | | | | |\n", stem);
      ++failures;
      continue;
    }
    double error2 = 0.0;
    std::size_t count = 0;
    std::vector<double> level, stairs_spline, stairs_grid;
    for (std::size_t w = 0; w < a.windows.size(); ++w) {
      const WindowEstimate& e = a.windows[w];
      const int label = NcsuLabelAt(labels, e.t_center_s);
      if (label == 0 && e.role == WindowRole::kInformative) level.push_back(e.offset_deg);
      if (label == 2) {
        stairs_spline.push_back(e.offset_deg);
        if (e.grid_deg && e.role == WindowRole::kInformative) stairs_grid.push_back(*e.grid_deg);
      }
      if (std::abs(e.t_center_s - step_t) < 60.0 || e.role != WindowRole::kInformative) continue;
      const double recovered = WrapHalfTurnDeg(b.windows[w].offset_deg - e.offset_deg);
      error2 += std::pow(recovered - injected_deg(e.t_center_s), 2);
      ++count;
    }
    const double rms_deg = std::sqrt(error2 / static_cast<double>(count));
    // The clean bias seen through the injected rotation, plus the added bias.
    Eigen::Vector3d expected_bias = added_bias;
    for (const WindowEstimate& e : a.windows) {
      expected_bias += SensorFromLeg(injected_deg(e.t_center_s) * kDegToRad) * e.bias_rad_s /
                       static_cast<double>(a.windows.size());
    }
    const Eigen::Vector3d bias_error_vector = b.bias_mean_rad_s - expected_bias;
    const double bias_error = bias_error_vector.norm();
    // The STL cannot see the bias along the flexion axis; only rest windows can.
    const Eigen::Vector3d axis = FlexionAxis(Median(level) * kDegToRad);
    const double along_axis = std::abs(bias_error_vector.dot(axis));
    const double level_deg = Median(level);
    double stairs_max_deg = 0.0;
    for (double s : stairs_spline) stairs_max_deg = std::max(stairs_max_deg, std::abs(s - level_deg));
    std::vector<double> grid_deviation;
    for (double g : stairs_grid) grid_deviation.push_back(std::abs(WrapHalfTurnDeg(g - level_deg)));
    std::string steps;
    for (const ReseatStep& step : b.steps) {
      char text[64];
      std::snprintf(text, sizeof(text), "%s%+.2f at %.0f s", steps.empty() ? "" : "; ", step.size_deg, step.t_s);
      steps += text;
    }
    std::printf("| %s | %.3f | %s | %.5f (%.5f) | %zu | %.2f | %.1f |\n", stem, rms_deg,
                steps.empty() ? "none" : steps.c_str(), bias_error, along_axis, a.rest_windows,
                stairs_max_deg, Median(grid_deviation));
    if (rms_deg > 0.5 || bias_error > 0.001 || stairs_max_deg > 3.0) ++failures;
  }
  // Nothing found is no pass: say so (the default folder is relative to the working
  // directory; pass the realdata folder as the argument).
  if (measured == 0) {
    std::printf("\nno recording found in %s: nothing measured\n", directory.c_str());
    return 2;
  }
  std::printf("\n%s\n", failures == 0 ? "all targets met" : "TARGETS MISSED");
  return failures == 0 ? 0 : 1;
}
