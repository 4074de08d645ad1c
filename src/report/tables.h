// The report's tables (internal): the hour-by-hour table (table#hourly-table), the list
// of stretches where the offset could not be estimated (#unestimated-list), and the
// run-info tables of inputs, options, solver and version.
//
// Why a file of its own: tables count windows and read the calibration JSON; they share
// nothing with the SVG drawing but the number text (svg.h), and are checked by tests
// on their own terms (totals, agreement shares).
#pragma once

#include <string>
#include <vector>

#include "report/report_data.h"

namespace shankcal::report {

// One row per hour of the recording (the last one shorter), with a totals footer.
std::string HourlyTable(const ReportData& d);

// The unestimated stretches with their length and the spline's largest sigma there, or a
// sentence saying there are none.
std::string UnestimatedList(const ReportData& d, const std::vector<Stretch>& stretches);

// The version, then the scalar members of the JSON's "input", "options", "solver",
// "windows" and "cross_check" objects, one two-column table each. `json_text` is the
// calibration JSON (CalibrationJson).
std::string RunInfoTables(const std::string& json_text);

}  // namespace shankcal::report
