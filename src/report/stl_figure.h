// STL against the offset angle (the paper's Fig. 2), svg#stl-plot (internal).
//
// Up to three representative windows (a typical used one, the most informative, a
// rejected or non-walking one), each its STL over the 1-degree sweep with the bias
// removed, and a panel of the summed objective as the whole spline is shifted by
// -20..+20 degrees, whose bottom should be at zero.
//
// Why a file of its own: it alone recomputes STL from the recording (the grid estimator's
// sweep and the half-chord kernel), which ties it to the estimators, not to drawing.
#pragma once

#include <string>

#include "report/report_data.h"

namespace shankcal::report {

// The <svg> element, or a <p> saying there is nothing to show (no window with motion).
std::string StlFigure(const ReportData& d);

}  // namespace shankcal::report
