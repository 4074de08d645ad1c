// The users' view of one calibration: a single self-contained HTML file (inline SVG, no
// script, no network) that shows what the calibration found and how far to trust it.
//
// Sections, with the element ids that tests and scripts may rely on:
// - offset over time (the paper's Fig. 3), svg#offset-plot: per-window grid minimisers
//   as dots (g#grid-dots-used, g#grid-dots-rejected, g#grid-dots-uninformative), the
//   Ceres spline (path#offset-spline) with its +-1 sigma band (path#offset-sigma-band),
//   re-seat steps (g#reseat-steps) and, on the same time axis, the bias-free rate about
//   the estimated flexion axis (path#flexion-rate-trace);
// - STL against the offset angle (the paper's Fig. 2), svg#stl-plot: representative
//   windows (path#stl-curve-typical, path#stl-curve-most-informative,
//   path#stl-curve-rejected) and the summed objective as the whole spline is shifted
//   (path#stl-objective-shift);
// - the bias over time, svg#bias-plot (path#bias-x, path#bias-y, path#bias-z) with the
//   1-sigma of its mean as bands (path#bias-sigma-band-x, -y, -z);
// - an hour-by-hour table, table#hourly-table;
// - inputs, options, solver and version, section#run-info (from CalibrationJson).
// An unobservable offset still gives a report, one that says so (p#unobservable).
//
// Long recordings are decimated for display (a min/max envelope per pixel column for the
// rate trace, at most a few thousand dots), so a 14 h day stays well under a megabyte.
#pragma once

#include <string>
#include <vector>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"
#include "shankcal/windows.h"

namespace shankcal {

// The report as text. `segmentation` and `grid` are the ones `result` was computed from;
// options.threads sets the worker threads (the text does not depend on it).
std::string CalibrationReportHtml(const Recording& recording, const Segmentation& segmentation,
                                  const std::vector<GridWindowResult>& grid,
                                  const CalibrationResult& result,
                                  const CalibrationOptions& options, const RunInfo& run);

// The same, written atomically to `path` (output_files.h). Throws OutputError.
void WriteCalibrationReport(const std::string& path, const Recording& recording,
                            const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationResult& result, const CalibrationOptions& options,
                            const RunInfo& run);

}  // namespace shankcal
