// The offset over the day (the paper's Fig. 3), svg#offset-plot (internal).
//
// Top: each window's grid minimiser as a dot (used, rejected, not walking; binned for
// display), the Ceres spline with its +-1 sigma band, shaded stretches without walking and
// where grid and spline disagree. Bottom, on the same time axis: the bias-free rate about
// the estimated flexion axis as a min/max envelope per pixel column. Re-seat steps cross
// both.
//
// Why a file of its own: this is the report's main figure and its largest; it alone
// evaluates the model sample by sample (through the result's methods), in parallel.
#pragma once

#include <string>
#include <vector>

#include "report/report_data.h"

namespace shankcal::report {

// The <svg> element, with the ids listed in include/shankcal/report.h.
std::string OffsetFigure(const ReportData& d, const std::vector<Stretch>& unestimated);

}  // namespace shankcal::report
