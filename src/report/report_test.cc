// The HTML report: well-formed, holds every promised series, stays small on a long day,
// reports an unobservable offset, is hooked into `calibrate --report`, and renders to a
// non-blank picture in a headless browser (when one is installed).
#include "io/text_format.h"
#include "shankcal/angles.h"
#include "shankcal/report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "shankcal/calibration.h"
#include "shankcal/grid_search.h"
#include "shankcal/output_files.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "testing/test_files.h"
#include "testing/test_seed.h"

namespace shankcal {
namespace {

namespace fs = std::filesystem;

using testing::SeedFromTestName;

ActivityBout Bout(Activity activity, double duration_s) {
  ActivityBout bout;
  bout.activity = activity;
  bout.duration_s = duration_s;
  return bout;
}

// Everything a report is made from.
struct Calibrated {
  Recording recording;
  Segmentation segmentation;
  std::vector<GridWindowResult> grid;
  CalibrationResult result;
  CalibrationOptions options;
};

Calibrated CalibrateRecording(Recording recording) {
  Calibrated c;
  c.recording = std::move(recording);
  c.segmentation = SegmentIntoWindows(c.recording.t_s, c.options.windows);
  c.grid = RunGridSearch(c.recording, c.segmentation);
  c.result = Calibrate(c.recording, c.segmentation, c.grid, c.options);
  return c;
}

// A quarter hour of walking, stairs, rest, fidgeting and a turn: every window role occurs.
const Calibrated& DailyMix() {
  static const Calibrated calibrated = [] {
    GaitScenario scenario;
    scenario.name = "report mix";
    scenario.offset_initial_deg = 15.0;
    scenario.offset_drift_deg_per_h = 4.0;
    scenario.bouts = {Bout(Activity::kWalk, 240),  Bout(Activity::kStairsUp, 40),
                      Bout(Activity::kWalk, 120),  Bout(Activity::kRest, 90),
                      Bout(Activity::kFidget, 40), Bout(Activity::kWalk, 200),
                      Bout(Activity::kTurn, 8),    Bout(Activity::kWalk, 180)};
    return CalibrateRecording(SimulateGait(scenario, 20261213).recording);
  }();
  return calibrated;
}

std::string Report(const Calibrated& c, int threads = 2) {
  CalibrationOptions options = c.options;
  options.threads = threads;
  RunInfo run{"mix.csv", {}, "shankcal calibrate mix.csv --out mix.json --report r.html", {}};
  return CalibrationReportHtml(c.recording, c.segmentation, c.grid, c.result, options, run);
}

// Every element closed, in order (a small XML check that needs no tool). Returns the
// first problem, or "" when the tags balance.
std::string TagBalanceProblem(const std::string& html) {
  std::vector<std::string> open;
  std::size_t i = 0;
  while ((i = html.find('<', i)) != std::string::npos) {
    if (html.compare(i, 4, "<!--") == 0) {
      i = html.find("-->", i);
      if (i == std::string::npos) return "unclosed comment";
      continue;
    }
    const std::size_t end = html.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = html.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '!') continue;  // <!DOCTYPE html>
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) {
        return "</" + name + "> closes <" + (open.empty() ? "nothing" : open.back()) + ">";
      }
      open.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;  // <circle .../>
    open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
    if (open.back() == "style") {
      // CSS is raw text; it ends at its closing tag.
      i = html.find("</style>", i);
      if (i == std::string::npos) return "unclosed <style>";
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

std::size_t Count(const std::string& haystack, const std::string& needle) {
  std::size_t count = 0;
  for (std::size_t i = haystack.find(needle); i != std::string::npos;
       i = haystack.find(needle, i + needle.size())) {
    ++count;
  }
  return count;
}

// The element with this id, as its opening tag's text.
std::string OpeningTag(const std::string& html, const std::string& id) {
  const std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const std::size_t begin = html.rfind('<', at);
  return html.substr(begin, html.find('>', at) - begin + 1);
}

// The d attribute of path#id.
std::string PathData(const std::string& html, const std::string& id) {
  const std::string tag = OpeningTag(html, id);
  const std::size_t d = tag.find(" d=\"");
  if (tag.rfind("<path", 0) != 0 || d == std::string::npos) return "";
  return tag.substr(d + 4, tag.find('"', d + 4) - d - 4);
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

using testing::ReadFile;
using testing::TestDirectory;

// Runs a shell command; its exit code (-1 when it did not exit normally).
int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReportTest, TagsBalanceAndEverySeriesIsThere) {
  const std::string html = Report(DailyMix());
  ASSERT_TRUE(DailyMix().result.offset_observable);
  EXPECT_EQ(TagBalanceProblem(html), "");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* path_id :
       {"offset-spline", "offset-sigma-band", "flexion-rate-trace", "stl-curve-typical",
        "stl-curve-most-informative", "stl-curve-rejected", "stl-objective-shift", "bias-x",
        "bias-y", "bias-z", "bias-sigma-band-x", "bias-sigma-band-y", "bias-sigma-band-z"}) {
    EXPECT_FALSE(PathData(html, path_id).empty()) << "path#" << path_id;
  }
  for (const char* id :
       {"offset-plot", "stl-plot", "bias-plot", "grid-dots-used", "grid-dots-rejected",
        "grid-dots-uninformative", "reseat-steps", "hourly-table", "run-info"}) {
    EXPECT_FALSE(OpeningTag(html, id).empty()) << "#" << id;
  }
  EXPECT_FALSE(Contains(html, "id=\"unobservable\""));
  // Dots for the used windows, and as many windows behind them as the result has.
  EXPECT_TRUE(Contains(OpeningTag(html, "grid-dots-used"),
                       "data-windows=\"" + std::to_string(DailyMix().result.used_windows) + "\""));
  EXPECT_GT(Count(html, "<circle"), 50u);
}

TEST(ReportTest, IsSelfContainedAndPrintable) {
  const std::string html = Report(DailyMix());
  EXPECT_FALSE(Contains(html, "<script"));
  EXPECT_FALSE(Contains(html, "src="));
  EXPECT_FALSE(Contains(html, "href="));
  EXPECT_FALSE(Contains(html, "@import"));
  // The only URL is the SVG namespace name, which is never fetched.
  EXPECT_EQ(Count(html, "http"), Count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_TRUE(Contains(html, "@media print"));
}

TEST(ReportTest, AxesHaveUnitsAndTheRunCanBeReproduced) {
  const std::string html = Report(DailyMix());
  for (const char* label :
       {"time since start (min)", "mounting offset \u03b8 (\u00b0)", "flexion rate (\u00b0/s)",
        "offset angle \u03b8 (\u00b0)", "STL in the 1 s window (rad)",
        "shift of the spline (\u00b0)", "gyro bias (\u00b0/s)", "Ceres spline", "\u00b11\u03c3"}) {
    EXPECT_TRUE(Contains(html, label)) << label;
  }
  EXPECT_TRUE(Contains(html, "shankcal calibrate mix.csv --out mix.json --report r.html"));
  EXPECT_TRUE(Contains(html, "knot_spacing_s"));
  EXPECT_TRUE(Contains(html, "termination"));
  EXPECT_TRUE(Contains(html, "shankcal_version"));
  // The offset's drift, as the result has it.
  const Calibrated& mix = DailyMix();
  char drift[64];
  std::snprintf(drift, sizeof drift, "drift %+.2f\u00b0/h", mix.result.offset_drift_deg_per_h);
  EXPECT_TRUE(Contains(html, drift)) << drift;
  // The bias comes with its uncertainty and where it came from.
  EXPECT_TRUE(Contains(html, "1\u03c3 of its mean as a band"));
  EXPECT_TRUE(Contains(html, "rest window"));
}

// Without rest (the mix's rest bout, 400-490 s, swaying at 3 deg/s on every axis), the
// caption says that quiet pauses gave the bias and that there are no rest windows to plot.
TEST(ReportTest, ABiasFromQuietPausesIsSaidSo) {
  Recording swaying = DailyMix().recording;
  for (std::size_t k = 0; k < swaying.size(); ++k) {
    const double t_s = swaying.t_s[k];
    if (t_s < 400.5 || t_s > 489.5) continue;
    swaying.gyro_rad_s[k] += 3.0 * kDegToRad *
                             Eigen::Vector3d(std::sin(2.0 * kPi * 0.6 * t_s),
                                             std::sin(2.0 * kPi * 0.75 * t_s + 1.0),
                                             std::sin(2.0 * kPi * 0.9 * t_s + 2.0));
  }
  const Calibrated c = CalibrateRecording(std::move(swaying));
  ASSERT_EQ(c.result.rest_windows, 0u);
  ASSERT_EQ(c.result.bias_source[0], "quiet");
  const std::string html = Report(c);
  EXPECT_TRUE(Contains(html, "quiet pause (no rest windows") ||
              Contains(html, "quiet pauses (no rest windows"));
  EXPECT_TRUE(Contains(html, "no rest windows to plot"));
  EXPECT_FALSE(Contains(html, "faint dots are the mean rates of rest"));
  EXPECT_TRUE(Contains(Report(DailyMix()), "faint dots are the mean rates of rest"));
}

TEST(ReportTest, HourlyTableAgreesWithTheResult) {
  const Calibrated& c = DailyMix();
  const std::string html = Report(c);
  const std::size_t table = html.find("<table id=\"hourly-table\"");
  ASSERT_NE(table, std::string::npos);
  const std::string body = html.substr(table, html.find("</table>", table) - table);
  // Under an hour: one hour row, then the total row.
  EXPECT_EQ(Count(body, "<tr"), 3u);
  EXPECT_TRUE(Contains(body, "<th>" + std::to_string(c.result.used_windows) + "</th>"));
  std::size_t compared = 0, agreeing = 0;
  for (const WindowEstimate& e : c.result.windows) {
    if (e.role != WindowRole::kInformative || !e.grid_deg) continue;
    ++compared;
    if (std::abs(WrapHalfTurnDeg(*e.grid_deg - e.offset_deg)) <= 5.0) ++agreeing;
  }
  std::string percent;
  AppendFixed(percent, 100.0 * static_cast<double>(agreeing) / static_cast<double>(compared), 1);
  EXPECT_TRUE(Contains(body, percent + "%")) << percent;
}

TEST(ReportTest, DoesNotDependOnTheThreadCount) {
  EXPECT_EQ(Report(DailyMix(), 1), Report(DailyMix(), 3));
}

TEST(ReportTest, XmllintFindsItWellFormed) {
  if (!fs::exists("/usr/bin/xmllint")) GTEST_SKIP() << "xmllint not installed (libxml2-utils)";
  const TestDirectory dir;
  const fs::path path = dir / "report.html";
  RunInfo run{"mix.csv", {}, "test", {}};
  const Calibrated& c = DailyMix();
  WriteCalibrationReport(path.string(), c.recording, c.segmentation, c.grid, c.result, c.options,
                         run);
  // As XML: stricter than HTML (every element closed, no undeclared entities).
  EXPECT_EQ(RunShell("/usr/bin/xmllint --noout " + path.string() + " 2>" + (dir / "err").string()),
            0)
      << ReadFile(dir / "err");
}

// A long day built directly (14 h, 50 400 windows at 10 Hz), without calibrating it, to
// check that decimation keeps the file small.
Calibrated SyntheticLongDay() {
  constexpr double kRateHz = 10.0;
  constexpr double kHours = 14.0;
  constexpr double kOffsetDeg = 15.0;
  Calibrated c;
  const Eigen::Vector3d axis = FlexionAxis(kOffsetDeg * kDegToRad);
  const auto samples = static_cast<std::size_t>(kHours * 3600.0 * kRateHz);
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) / kRateHz;
    const bool walking = static_cast<long long>(t / 300.0) % 3 == 0;  // 5 of every 15 min
    c.recording.t_s.push_back(t);
    c.recording.gyro_rad_s.push_back(walking ? (3.0 * std::sin(2.0 * 3.14159265358979 * t)) * axis
                                             : Eigen::Vector3d(1e-3, -1e-3, 2e-3));
  }
  c.segmentation = SegmentIntoWindows(c.recording.t_s, c.options.windows);
  const std::size_t windows = c.segmentation.windows.size();
  c.grid.resize(windows);
  c.result.windows.resize(windows);
  for (std::size_t w = 0; w < windows; ++w) {
    const double t = c.segmentation.windows[w].t_center_s();
    const bool walking = static_cast<long long>(t / 300.0) % 3 == 0;
    GridWindowResult& g = c.grid[w];
    WindowEstimate& e = c.result.windows[w];
    g.t_center_s = e.t_center_s = t;
    g.grid_deg = walking ? kOffsetDeg + static_cast<double>(static_cast<int>(w * 7 % 11) - 5)
                         : static_cast<double>(static_cast<int>(w * 37 % 180) - 89);
    g.stl_mean_rad = walking ? 1.5 : 0.2;
    g.stl_min_rad = walking ? 0.2 : 0.19;
    e.grid_deg = static_cast<int>(g.grid_deg);
    e.offset_deg = kOffsetDeg;
    e.sigma_deg = 0.3;
    e.role = walking ? WindowRole::kInformative
             : w % 2 ? WindowRole::kRest
                     : WindowRole::kUninformative;
    e.weight = walking && w % 20 != 0 ? 1.0 : 0.0;
    c.result.informative_windows += walking ? 1 : 0;
    c.result.used_windows += e.used() ? 1 : 0;
    c.result.rest_windows += e.role == WindowRole::kRest ? 1 : 0;
  }
  c.result.offset_observable = true;
  OffsetSegment segment;
  segment.t_begin_s = 0.0;
  segment.t_end_s = c.recording.t_s.back();
  const std::int64_t spacing_ns = SecondsToNs(120.0);
  const int knots =
      UniformCubicBSpline<1>::KnotCountToCover(0, SecondsToNs(segment.t_end_s), spacing_ns);
  segment.spline_rad =
      UniformCubicBSpline<1>(0, spacing_ns,
                             std::vector<Eigen::Matrix<double, 1, 1>>(
                                 knots, Eigen::Matrix<double, 1, 1>(kOffsetDeg * kDegToRad)));
  segment.knot_covariance_deg2.assign(knots, {0.09, 0.0, 0.0, 0.0});
  segment.knot_sigma_deg.assign(knots, 0.3);
  c.result.offset.push_back(segment);
  c.result.steps.push_back({7.0 * 3600.0, 0.0});
  c.result.bias_model = BiasModel::kConstant;
  c.result.bias_constant_rad_s = Eigen::Vector3d(1e-3, -1e-3, 2e-3);
  c.result.bias_mean_rad_s = c.result.bias_constant_rad_s;
  return c;
}

TEST(ReportTest, ALongDayIsDecimatedToAFewHundredKilobytes) {
  const Calibrated c = SyntheticLongDay();
  ASSERT_EQ(c.segmentation.windows.size(), 50400u);
  const std::string html = Report(c);
  EXPECT_EQ(TagBalanceProblem(html), "");
  EXPECT_LT(html.size(), 2'000'000u);
  // At most 2500 dots per class, and a few hundred rest-window bias dots.
  EXPECT_LE(Count(html, "<circle"), 3u * 2500u + 3u * 260u + 20u);
  // The rate trace is an envelope of one column per pixel: two points per column.
  EXPECT_LE(Count(PathData(html, "flexion-rate-trace"), ","), 2u * 1008u);
  EXPECT_TRUE(Contains(html, "time since start (h)"));
  // Fourteen hour rows and the total.
  const std::size_t table = html.find("<table id=\"hourly-table\"");
  EXPECT_EQ(Count(html.substr(table, html.find("</table>", table) - table), "<tr"), 16u);
}

// Rest only: no walking, so no offset; the report says so instead of failing.
TEST(ReportTest, AnUnobservableOffsetGivesAReportThatSaysSo) {
  GaitScenario scenario;
  scenario.name = "rest only";
  scenario.bouts = {Bout(Activity::kRest, 120), Bout(Activity::kFidget, 20),
                    Bout(Activity::kRest, 60)};
  const Calibrated c = CalibrateRecording(SimulateGait(scenario, SeedFromTestName()).recording);
  ASSERT_FALSE(c.result.offset_observable);
  const std::string html = Report(c);
  EXPECT_EQ(TagBalanceProblem(html), "");
  EXPECT_FALSE(OpeningTag(html, "unobservable").empty());
  EXPECT_TRUE(Contains(html, "unobservable"));
  EXPECT_TRUE(PathData(html, "offset-spline").empty());
  EXPECT_FALSE(PathData(html, "flexion-rate-trace").empty());
  EXPECT_FALSE(OpeningTag(html, "hourly-table").empty());
  EXPECT_TRUE(Contains(html, "no walking"));
}

TEST(ReportCliTest, CalibrateWritesTheReportAndChecksItsPathFirst) {
  const TestDirectory dir;
  const fs::path csv = dir / "mix.csv";
  WriteRecordingCsv(csv.string(), DailyMix().recording);
  const std::string cli = SHANKCAL_CLI_PATH;
  const std::string quiet = " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  ASSERT_EQ(RunShell(cli + " calibrate " + csv.string() + " --out " + (dir / "cal.json").string() +
                     " --report " + (dir / "report.html").string() + quiet),
            0)
      << ReadFile(dir / "err");
  const std::string html = ReadFile(dir / "report.html");
  EXPECT_EQ(TagBalanceProblem(html), "");
  EXPECT_FALSE(PathData(html, "offset-spline").empty());
  EXPECT_TRUE(Contains(ReadFile(dir / "out"), "report.html (report,"));

  // An unwritable report path fails before any work: no JSON either.
  EXPECT_EQ(RunShell(cli + " calibrate " + csv.string() + " --out " + (dir / "cal2.json").string() +
                     " --report " + (dir / "missing" / "r.html").string() + quiet),
            5);
  EXPECT_FALSE(fs::exists(dir / "cal2.json"));
  EXPECT_TRUE(Contains(ReadFile(dir / "err"), "--report"));
  // Nor over the input.
  EXPECT_EQ(RunShell(cli + " calibrate " + csv.string() + " --out " + (dir / "cal3.json").string() +
                     " --report " + csv.string() + quiet),
            5);
}

TEST(ReportCliTest, AnUnobservableRecordingStillGetsAReport) {
  GaitScenario scenario;
  scenario.name = "rest only";
  scenario.bouts = {Bout(Activity::kRest, 90)};
  const TestDirectory dir;
  WriteRecordingCsv((dir / "rest.csv").string(),
                    SimulateGait(scenario, SeedFromTestName()).recording);
  EXPECT_EQ(RunShell(std::string(SHANKCAL_CLI_PATH) + " calibrate " + (dir / "rest.csv").string() +
                     " --out " + (dir / "cal.json").string() + " --report " +
                     (dir / "report.html").string() + " >/dev/null 2>&1"),
            3);
  const std::string html = ReadFile(dir / "report.html");
  EXPECT_EQ(TagBalanceProblem(html), "");
  EXPECT_FALSE(OpeningTag(html, "unobservable").empty());
}

// PNG width and height from the IHDR chunk (bytes 16..23, big-endian).
std::pair<std::uint32_t, std::uint32_t> PngSize(const std::string& png) {
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  if (png.size() < 24 || png.compare(1, 3, "PNG") != 0) return {0, 0};
  return {be32(16), be32(20)};
}

std::string Screenshot(const fs::path& dir, const fs::path& html, const std::string& name) {
  const fs::path png = dir / (name + ".png");
  const fs::path profile = dir / (name + "_profile");
  fs::create_directories(profile);
  const std::string command =
      "timeout 180 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
      "--disable-background-networking --disable-component-update --disable-sync --no-first-run "
      "--user-data-dir=" +
      profile.string() + " --screenshot=" + png.string() + " --window-size=1400,2400 file://" +
      html.string() + " >/dev/null 2>&1";
  EXPECT_EQ(RunShell(command), 0) << command;
  return ReadFile(png);
}

TEST(ReportScreenshotTest, HeadlessChromiumDrawsThePlots) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium not installed";
  const TestDirectory dir;
  {
    std::ofstream(dir / "report.html") << Report(DailyMix());
    std::ofstream(dir / "blank.html") << "<!DOCTYPE html><html><body></body></html>\n";
  }
  const std::string report_png = Screenshot(dir.path(), dir / "report.html", "report");
  const std::string blank_png = Screenshot(dir.path(), dir / "blank.html", "blank");
  EXPECT_EQ(PngSize(report_png), (std::pair<std::uint32_t, std::uint32_t>{1400, 2400}));
  ASSERT_FALSE(blank_png.empty());
  // A single-colour page compresses to almost nothing; plots, text and dots do not.
  EXPECT_GT(report_png.size(), 10 * blank_png.size())
      << report_png.size() << " bytes against a blank page's " << blank_png.size();
}

}  // namespace
}  // namespace shankcal
