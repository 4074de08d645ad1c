// What every part of the report reads (internal): the calibration's inputs and result,
// the recording's time span and the time unit its axes use, and the stretches where the
// offset could not be estimated.
//
// Why a header of its own: the figures, the tables and the page all take the same
// inputs; one struct passed by reference keeps their signatures short and alike, and the
// derived facts (time unit, observability, unestimated stretches) are worked out once.
#pragma once

#include <string>
#include <vector>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"
#include "shankcal/windows.h"

namespace shankcal::report {

// Seconds since the recording's start in the unit that suits its length.
struct TimeScale {
  double t0_s = 0.0;
  double unit_s = 3600.0;
  std::string unit = "h";
  double operator()(double t_s) const { return (t_s - t0_s) / unit_s; }
};

// Hours from 2 h on, minutes from 2 min on, else seconds.
TimeScale ChooseTimeScale(double t0_s, double t1_s);

// What every section reads. The references must outlive it.
struct ReportData {
  const Recording& recording;
  const Segmentation& segmentation;
  const std::vector<GridWindowResult>& grid;
  const CalibrationResult& result;
  const CalibrationOptions& options;
  const RunInfo& run;
  double t_begin_s = 0.0, t_end_s = 0.0;
  TimeScale time;
};

// Checks that the inputs match (throws std::invalid_argument) and sets the span and the
// time scale.
ReportData MakeReportData(const Recording& recording, const Segmentation& segmentation,
                          const std::vector<GridWindowResult>& grid,
                          const CalibrationResult& result, const CalibrationOptions& options,
                          const RunInfo& run);

// The result has an offset to draw (else the report shows the raw data only).
bool Observable(const ReportData& d);

// A stretch without an informative window this long is listed as not estimated.
constexpr double kUnestimatedMinS = 600.0;

struct Stretch {
  double t_begin_s = 0.0, t_end_s = 0.0;
};

// Stretches of at least kUnestimatedMinS without an informative window: there the offset
// comes from the smoothness prior alone (or, before the first and after the last walking,
// is held constant).
std::vector<Stretch> UnestimatedStretches(const ReportData& d);

}  // namespace shankcal::report
