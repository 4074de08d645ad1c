// The report's shared data (report_data.h).
#include "report/report_data.h"

#include <stdexcept>

namespace shankcal::report {

TimeScale ChooseTimeScale(double t0_s, double t1_s) {
  const double span_s = t1_s - t0_s;
  if (span_s >= 2.0 * 3600.0) return {t0_s, 3600.0, "h"};
  if (span_s >= 120.0) return {t0_s, 60.0, "min"};
  return {t0_s, 1.0, "s"};
}

ReportData MakeReportData(const Recording& recording, const Segmentation& segmentation,
                          const std::vector<GridWindowResult>& grid,
                          const CalibrationResult& result, const CalibrationOptions& options,
                          const RunInfo& run) {
  if (recording.size() < 2 || segmentation.windows.empty() ||
      grid.size() != segmentation.windows.size() ||
      result.windows.size() != segmentation.windows.size()) {
    throw std::invalid_argument(
        "report: the recording, segmentation, grid and result do not match");
  }
  const double t_begin_s = recording.t_s.front();
  const double t_end_s = recording.t_s.back();
  return {recording, segmentation, grid,    result,
          options,   run,          t_begin_s, t_end_s,
          ChooseTimeScale(t_begin_s, t_end_s)};
}

bool Observable(const ReportData& d) {
  return d.result.offset_observable && !d.result.offset.empty();
}

std::vector<Stretch> UnestimatedStretches(const ReportData& d) {
  std::vector<Stretch> stretches;
  double previous_s = d.t_begin_s;
  auto close = [&](double t_s) {
    if (t_s - previous_s >= kUnestimatedMinS) stretches.push_back({previous_s, t_s});
  };
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    if (d.result.windows[w].role != WindowRole::kInformative) continue;
    close(d.segmentation.windows[w].t_start_s);
    previous_s = d.segmentation.windows[w].t_end_s;
  }
  close(d.t_end_s);
  return stretches;
}

}  // namespace shankcal::report
