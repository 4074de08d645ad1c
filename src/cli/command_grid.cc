#include "cli_common.h"
#include "progress.h"

#include "core/median.h"
#include "io/text_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "shankcal/angles.h"
#include "shankcal/errors.h"
#include "shankcal/output_files.h"
#include "shankcal/result_io.h"
#include "shankcal/calibration.h"
#include "shankcal/grid_search.h"

namespace shankcal::cli {
namespace {

struct GridCommand {
  InputOptions input;
  std::string out_path, sweep_csv_path;
  double window_s = 1.0;
  int step_deg = 1;
  int threads = 2;
  bool strict = false;
  LowMemoryFlags memory;

  void AddTo(CLI::App& app) {
    input.AddTo(app);
    Warnings::AddStrictFlag(app, &strict);
    app.add_option("--out", out_path, "Grid CSV to write (t,grid_deg,stl_min_rad,stl_mean_rad)")
        ->required();
    app.add_option("--window", window_s, "Window length, s")
        ->capture_default_str()
        ->check(FiniteWithin(0.01, 86400.0));
    app.add_option("--step", step_deg, "Sweep step, deg (divides 180)")->capture_default_str();
    app.add_option("--threads", threads, "Worker threads")->capture_default_str();
    app.add_option("--sweep-csv", sweep_csv_path,
                   "Also write the STL summed over all windows at each sweep angle "
                   "(theta_deg,stl_sum_rad): the paper's Fig. 2");
    memory.AddTo(app, "only the times and the results", "--sweep-csv or --axes auto");
  }

  int Run() const {
    CheckOutputPath(out_path, "--out", {input.path});
    if (!sweep_csv_path.empty()) CheckOutputPath(sweep_csv_path, "--sweep-csv", {input.path});
    WindowOptions window_options;
    window_options.length_s = window_s;
    window_options.Validate();
    GridOptions grid_options;
    grid_options.step_deg = step_deg;
    grid_options.threads = threads;
    grid_options.Validate();
    Progress progress(false);
    progress.Step(0, 3, "reading " + input.path);
    CsvReadOptions read_options = input.ReadOptions(threads);
    read_options.keep_accel = false;  // the grid reads the gyro only
    read_options.float32_gyro = true;  // half the memory (csv_reader.h)
    std::vector<std::string> needing_every_sample;
    if (!sweep_csv_path.empty()) {
      needing_every_sample.push_back("write --sweep-csv, which sums every window's STL curve");
    }
    const bool in_blocks = memory.ReadInBlocks(input, needing_every_sample);
    CsvReadReport read_report;
    Warnings warnings;
    // --low-memory: the times and rates in one read where it can (keeping no sample),
    // else the times first; either way the swing about -z is warned of from the rates'
    // read.
    internal::WindowStreamOptions stream;
    stream.keep_samples = false;
    stream.swing_about_z = true;
    std::optional<internal::ReducedRecording> reduced;
    if (in_blocks) {
      CalibrationOptions cut;
      cut.windows = window_options;
      cut.threads = threads;
      reduced = ReadTimesAndRatesOnce(input.path, read_options, grid_options, cut, stream);
    }
    Recording recording;
    if (reduced) {
      WarnOfGravityOffY(GravityFromSlices(input.path, read_options), read_options, warnings);
      WarnOfSwingAboutMinusZ(reduced->swing_skewness_about_z, warnings);
    } else {
      if (in_blocks) ReadTimesFirst(read_options);
      recording = ReadInput(input, read_options, &read_report, false, warnings, nullptr,
                            !in_blocks);
    }
    progress.Step(1, 3, "grid search");
    const RecordingGrid gridded =
        reduced      ? RecordingGrid{std::move(reduced->segmentation), std::move(reduced->grid)}
        : in_blocks ? GridReadingRatesAgain(std::move(recording), read_options, window_options,
                                             grid_options, stream, warnings)
                     : GridRecording(input.path, recording, window_options, grid_options);
    const Segmentation& segmentation = gridded.segmentation;
    const std::vector<GridWindowResult>& grid = gridded.grid;
    progress.Step(2, 3, "writing outputs");
    WriteGridCsv(out_path, grid);
    if (!sweep_csv_path.empty()) WriteSweep(recording, segmentation, grid_options);
    progress.Clear();
    std::vector<double> moving;
    for (const auto& window : grid) {
      if (window.single_axis_score() >= 0.3 && window.stl_mean_rad * kRadToDeg >= 20.0) {
        moving.push_back(window.grid_deg);
      }
    }
    std::printf("grid: %zu windows of %.2f s (%zu dropouts); %zu with swinging motion\n",
                grid.size(), window_s, segmentation.gap_count, moving.size());
    PrintDroppedRows(read_report);
    if (moving.empty()) {
      // Walking swings the shank about one axis in the sensor's x-z plane; wrong axes or
      // a wrong unit hide it, so say where to look.
      warnings.Warn("no window shows the shank's swing (one dominant axis, 20 deg/s or "
                    "more); if the recording holds walking, check --axes and --gyro-unit");
    }
    if (!moving.empty()) {
      const double median = internal::Median(moving);
      std::vector<double> deviations;
      for (double g : moving) deviations.push_back(std::abs(WrapHalfTurnDeg(g - median)));
      std::printf("grid offset: median %.0f deg, MAD %.1f deg over swinging windows\n", median,
                  internal::Median(deviations));
    }
    std::printf("wrote %s\n", out_path.c_str());
    return warnings.ExitStatus(strict);
  }

  // --low-memory: the windows of `times` (the file's times, read without rates), and the
  // grid over them from the rates read again in blocks.
  RecordingGrid GridReadingRatesAgain(Recording times, const CsvReadOptions& read,
                                      const WindowOptions& window_options,
                                      const GridOptions& grid_options,
                                      const internal::WindowStreamOptions& stream,
                                      Warnings& warnings) const {
    RecordingGrid out;
    out.segmentation = SegmentIntoWindows(times.t_s, window_options);
    RequireAtLeastOneWindow(input.path, times.t_s, out.segmentation, window_options.length_s);
    internal::ReducedRecording reduced = ReadRatesAgain(
        input.path, std::move(times), out.segmentation, read, grid_options, {}, stream);
    WarnOfSwingAboutMinusZ(reduced.swing_skewness_about_z, warnings);
    out.grid = std::move(reduced.grid);
    return out;
  }

  void WriteSweep(const Recording& recording, const Segmentation& segmentation,
                  const GridOptions& grid_options) const {
    const std::vector<int> angles_deg = SweepAnglesDeg(grid_options.step_deg);
    std::vector<double> total_rad(angles_deg.size(), 0.0);
    for (const Window& window : segmentation.windows) {
      const std::vector<double> curve = WindowStlCurveRad(recording, window, grid_options);
      for (std::size_t i = 0; i < curve.size(); ++i) total_rad[i] += curve[i];
    }
    AtomicFileWriter file(sweep_csv_path);
    file.Write("theta_deg,stl_sum_rad\n");
    std::size_t best = 0;
    for (std::size_t i = 0; i < angles_deg.size(); ++i) {
      std::string row = std::to_string(angles_deg[i]) + ",";
      AppendFixed(row, total_rad[i], 6);
      file.Write(row + "\n");
      if (total_rad[i] < total_rad[best]) best = i;
    }
    file.Commit();
    std::printf("sweep: summed STL lowest at %d deg (%d-degree steps); wrote %s\n",
                angles_deg[best], grid_options.step_deg, sweep_csv_path.c_str());
  }
};


}  // namespace

Subcommand AddGridCommand(CLI::App& parent) {
  auto command = std::make_shared<GridCommand>();
  CLI::App* app = parent.add_subcommand("grid", "The paper's per-window 1-degree sweep");
  command->AddTo(*app);
  app->footer("Example: shankcal grid rec.csv --axes=-z,y,x --out grid.csv");
  return {app, [command](const std::string& command_line) { (void)command_line; return command->Run(); }};
}

}  // namespace shankcal::cli
