// The gyro bias over time, svg#bias-plot (internal): the estimated b(t) per sensor axis
// (path#bias-x, -y, -z) and, as faint dots, the mean rates of rest windows, which read
// the bias directly while the leg is still.
//
// Why a file of its own: one figure, one file; it shares only the toolkit (svg.h) and the
// time axis with the others.
#pragma once

#include <string>

#include "report/report_data.h"

namespace shankcal::report {

// The <svg> element; call only for an observable offset (there is no bias otherwise).
std::string BiasFigure(const ReportData& d);

}  // namespace shankcal::report
