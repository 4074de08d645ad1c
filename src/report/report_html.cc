// The HTML calibration report (include/shankcal/report.h): the page around the figures
// and tables, i.e. its style sheet, header and summary, the numbered sections with their
// captions, and the assembly.
//
// Everything is drawn as inline SVG: no script, no fonts or styles from the network, so
// the file opens anywhere, today and in ten years, and prints. The page is also
// well-formed XML (every element closed, only XML's own entities), so `xmllint --noout`
// checks it.
//
// The parts, each in its own file under src/report/: report_data.h (what every part
// reads), svg.h (the drawing toolkit), style.h (colours and geometry), offset_figure.h,
// stl_figure.h, bias_figure.h and tables.h.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "report/bias_figure.h"
#include "report/offset_figure.h"
#include "report/report_data.h"
#include "report/stl_figure.h"
#include "report/svg.h"
#include "report/tables.h"
#include "shankcal/angles.h"
#include "shankcal/output_files.h"
#include "shankcal/report.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal {
namespace report {
namespace {

// The style sheet: a narrow column on screen, A4 on paper, no section split across pages.
constexpr const char* kStyle = R"(
body{font-family:"DejaVu Sans",Arial,Helvetica,sans-serif;color:#222;line-height:1.4;max-width:1120px;margin:20px auto;padding:0 14px}
h1{font-size:1.55em;margin:0 0 .2em}
h2{font-size:1.2em;margin:1.5em 0 .4em;padding-bottom:.15em;border-bottom:1px solid #bbb}
p.meta{color:#555;margin:.2em 0 .8em}
ul.summary{margin:.3em 0;padding-left:1.2em}
.warning{background:#fff3cd;border:1px solid #d9b44a;padding:6px 10px;margin:.6em 0}
figure{margin:0}
figcaption{font-size:.88em;color:#444;margin:.2em 0 .6em}
svg{display:block;width:100%;height:auto;max-width:1100px}
table{border-collapse:collapse;font-size:.84em;margin:.4em 0}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:right;vertical-align:top}
thead th,tfoot th{background:#f0f0f0}
.text{text-align:left}
tr.unestimated td{background:#f3f3f3;color:#777}
table.keyvalue{display:inline-table;margin:0 14px 10px 0}
table.keyvalue caption{font-weight:bold;text-align:left}
table.keyvalue th{background:#f7f7f7;text-align:left;font-weight:normal}
pre{font-size:.72em;background:#f7f7f7;padding:8px;overflow:auto;max-height:36em}
footer{margin-top:2em;font-size:.8em;color:#666}
ul.columns{columns:3;font-size:.9em}
@page{size:A4;margin:12mm}
@media print{
body{max-width:none;margin:0;padding:0;font-size:9pt}
section,figure,table{break-inside:avoid}
h2{break-after:avoid}
pre{max-height:none;white-space:pre-wrap}
}
)";

std::string SummaryList(const ReportData& d) {
  const CalibrationResult& r = d.result;
  std::string html = "<ul class=\"summary\">";
  if (Observable(d)) {
    std::vector<double> sigmas;
    for (const WindowEstimate& e : r.windows) sigmas.push_back(e.sigma_deg);
    std::nth_element(sigmas.begin(),
                     sigmas.begin() + static_cast<std::ptrdiff_t>(sigmas.size() / 2), sigmas.end());
    html += "<li><b>Offset</b> " + Fixed(r.OffsetDeg(d.t_begin_s), 2) + "\u00b0 at the start, " +
            Fixed(r.OffsetDeg(d.t_end_s), 2) + "\u00b0 at the end; median 1\u03c3 " +
            Fixed(sigmas[sigmas.size() / 2], 2) + "\u00b0; drift " +
            Signed(r.offset_drift_deg_per_h, 2) + "\u00b0/h; " + std::to_string(r.steps.size()) +
            " re-seat step" + (r.steps.size() == 1 ? "" : "s");
    for (const ReseatStep& step : r.steps) {
      html += ", " + Signed(step.size_deg, 2) + "\u00b0 at " + ClockText(step.t_s - d.t_begin_s);
    }
    html += ".</li>";
    const Eigen::Vector3d b = r.bias_mean_rad_s * kRadToDeg;
    html += "<li><b>Gyro bias</b> (mean over the recording) (" + Fixed(b.x(), 4) + ", " +
            Fixed(b.y(), 4) + ", " + Fixed(b.z(), 4) + ") \u00b0/s, " +
            (r.bias_model == BiasModel::kSpline ? "a spline" : "constant") + ", 1\u03c3 (" +
            Fixed(r.bias_sigma_rad_s.x() * kRadToDeg, 4) + ", " +
            Fixed(r.bias_sigma_rad_s.y() * kRadToDeg, 4) + ", " +
            Fixed(r.bias_sigma_rad_s.z() * kRadToDeg, 4) + ") \u00b0/s, " +
            Escape(BiasSourceText(r)) +
            // Without rest the source's text already says why walking does not tell it.
            (r.bias_source[0] != "prior" ? " (the STL, which gait biases, is not used for it)"
                                         : "") +
            ".</li>";
  }
  html += "<li><b>Windows</b> " + std::to_string(r.windows.size()) + ": " +
          std::to_string(r.informative_windows) + " informative (walking), " +
          std::to_string(r.used_windows) + " used, " +
          std::to_string(r.informative_windows - r.used_windows) + " rejected, " +
          std::to_string(r.rest_windows) + " rest; " + std::to_string(r.gap_count) +
          " dropouts.</li>";
  if (Observable(d)) {
    html += "<li><b>Grid cross-check</b> " + Fixed(100.0 * r.cross_check.within_5deg_fraction, 1) +
            "% of informative windows within 5\u00b0 of the spline, median difference " +
            Signed(r.cross_check.median_difference_deg, 2) + "\u00b0.</li>";
    html += "<li><b>Solver</b> " + Escape(r.solver.termination) +
            (r.solver.converged ? "" : " (not converged)") + " after " +
            std::to_string(r.solver.reweightings) + " reweightings and " +
            std::to_string(r.solver.ceres_iterations) + " Ceres iterations, " +
            Fixed(r.solver.time_s, 2) + " s.</li>";
  }
  html += "</ul>";
  if (!r.cross_check.warning.empty()) {
    html += "<p class=\"warning\">Warning: " + Escape(r.cross_check.warning) + "</p>";
  }
  return html;
}

std::string Header(const ReportData& d) {
  const double span_s = d.t_end_s - d.t_begin_s;
  std::string html =
      "<header><h1>Mounting offset and gyro bias: calibration report</h1><p class=\"meta\">" +
      Escape(d.run.input_path.empty() ? d.recording.source : d.run.input_path) + " \u00b7 " +
      Fixed(span_s / 3600.0, 2) + " h, " + std::to_string(d.recording.size()) + " samples (" +
      Fixed(d.segmentation.median_dt_s > 0.0 ? 1.0 / d.segmentation.median_dt_s : 0.0, 0) +
      " Hz) \u00b7 --gyro-unit " + Escape(GyroUnitName(d.run.read.gyro_unit)) +
      " --axes=" + Escape(d.run.read.axes.ToString()) +
      " \u00b7 shankcal " + SHANKCAL_VERSION + "</p>";
  if (!Observable(d)) {
    html += "<p id=\"unobservable\" class=\"warning\"><b>No offset estimate.</b> " +
            Escape(d.result.unobservable_reason) +
            ". The plots show the raw data; there is no calibration to apply to the recording.</p>";
  }
  return html + SummaryList(d) + "</header>";
}

std::string OffsetSection(const ReportData& d, const std::vector<Stretch>& unestimated) {
  std::string html = "<section id=\"offset\"><h2>1. The offset over the day</h2><figure>" +
                     OffsetFigure(d, unestimated);
  html +=
      "<figcaption>Top: each 1 s window's own STL minimiser (the paper's 1\u00b0 grid search) as a "
      "dot, "
      "coloured by its part in the fit: used (robust weight &gt; 0), rejected (walking-like but "
      "down-weighted to 0, e.g. stairs) and not walking (rest windows are not drawn). Dots are "
      "binned per pixel column and degree; darker dots stand for more windows. ";
  if (Observable(d)) {
    html +=
        "The line is the Ceres spline \u03b8(t), the band its \u00b11\u03c3 (covariance of the "
        "knots, "
        "inflated for serially correlated windows). Before the first and after the last walking "
        "window the spline is held constant. ";
  }
  html +=
      Observable(d)
          ? "Bottom: the angular rate about the estimated flexion axis, (g \u2212 "
            "b(t))\u00b7u(\u03b8(t)), "
            "as its minimum\u2013maximum per pixel column (the paper's Fig. 3, lower panel)."
          : "Bottom: the sensor's raw z rate (there is no estimated axis to project on), as its "
            "minimum\u2013maximum per pixel column.";
  html += "</figcaption></figure></section>";
  return html;
}

std::string StlSection(const ReportData& d) {
  return "<section id=\"stl\"><h2>2. STL against the offset angle</h2><figure>" + StlFigure(d) +
         "<figcaption>The spherical trace length of the corrected z axis over one 1 s window, "
         "for every candidate offset (1\u00b0 steps), as in the paper's Fig. 2. Walking gives one "
         "clear "
         "minimum; a rejected or non-walking window gives a shallow or misplaced one. The last "
         "panel "
         "sums the STL over all informative windows while the whole spline is shifted: the "
         "solution "
         "(shift 0) should sit at its bottom.</figcaption></figure></section>";
}

std::string BiasSection(const ReportData& d) {
  std::string html = "<section id=\"bias\"><h2>3. Gyro bias over time</h2>";
  if (!Observable(d)) {
    return html +
           "<p>No bias estimate: the calibration stops before solving when the offset is "
           "unobservable.</p></section>";
  }
  html +=
      "<figure>" + BiasFigure(d) + "<figcaption>The estimated bias b(t) per sensor axis (" +
      std::string(d.result.bias_model == BiasModel::kSpline ? "a coarse spline" : "a constant") +
      "), " + Escape(BiasSourceText(d.result)) +
      ", with the 1\u03c3 of its mean as a band. " +
      std::string(d.result.rest_windows > 0
                      ? "The faint dots are the mean rates of rest windows (binned), which "
                        "read the bias directly while the leg is still. "
                      : "The recording has no rest windows to plot. ") +
      "The STL is not used for the bias: real gait's mean off-axis rate (coning, turning) "
      "would pass for bias.</figcaption></figure></section>";
  return html;
}

std::string HourlySection(const ReportData& d, const std::vector<Stretch>& unestimated) {
  return "<section id=\"hourly\"><h2>4. Hour by hour</h2>" + HourlyTable(d) +
         UnestimatedList(d, unestimated) +
         "<p>Walking minutes count informative windows (swinging about one axis); the grid column "
         "is the "
         "share of them whose own minimiser lies within 5\u00b0 of the spline.</p></section>";
}

std::string RunInfoSection(const std::string& json_text) {
  return "<section id=\"run-info\"><h2>5. Inputs, options, solver and version</h2>"
         "<p>Everything needed to reproduce this report: the same input read the same "
         "way, with these options, gives the same result (apart from the solver time).</p>"
         "<div class=\"tables\">" +
         RunInfoTables(json_text) +
         "</div><details><summary>The calibration JSON (as written by --out)</summary><pre>" +
         Escape(json_text) + "</pre></details></section>";
}

// The whole page.
std::string PageHtml(const ReportData& d) {
  const std::vector<Stretch> unestimated = UnestimatedStretches(d);
  const std::string json_text = CalibrationJson(d.result, d.options, d.run);

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>"
      "<meta name=\"generator\" content=\"shankcal " SHANKCAL_VERSION
      "\"/><title>shankcal report: " +
      Escape(d.run.input_path.empty() ? d.recording.source : d.run.input_path) +
      "</title><style>" + kStyle + "</style></head><body>\n";
  html += Header(d) + "\n";
  html += OffsetSection(d, unestimated) + "\n";
  html += StlSection(d) + "\n";
  html += BiasSection(d) + "\n";
  html += HourlySection(d, unestimated) + "\n";
  html += RunInfoSection(json_text) + "\n";
  html += "<footer>Written by shankcal " SHANKCAL_VERSION ": " + Escape(d.run.command_line) +
          "</footer></body></html>\n";
  return html;
}

}  // namespace
}  // namespace report

std::string CalibrationReportHtml(const Recording& recording, const Segmentation& segmentation,
                                  const std::vector<GridWindowResult>& grid,
                                  const CalibrationResult& result,
                                  const CalibrationOptions& options, const RunInfo& run) {
  return report::PageHtml(
      report::MakeReportData(recording, segmentation, grid, result, options, run));
}

void WriteCalibrationReport(const std::string& path, const Recording& recording,
                            const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationResult& result, const CalibrationOptions& options,
                            const RunInfo& run) {
  const std::string html =
      CalibrationReportHtml(recording, segmentation, grid, result, options, run);
  AtomicFileWriter file(path);
  file.Write(html);
  file.Commit();
}

}  // namespace shankcal
