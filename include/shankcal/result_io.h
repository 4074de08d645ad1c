// Writing shankcal's files (DESIGN.md, "File contract"). Every writer is atomic
// (output_files.h) and throws OutputError when it cannot write.
#pragma once

#include <string>
#include <vector>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/csv_reader.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"

namespace shankcal {

// t,gx,gy,gz[,ax,ay,az]: rad/s and m/s^2, sensor frame.
void WriteRecordingCsv(const std::string& path, const Recording& recording);


// t,grid_deg,stl_min_rad,stl_mean_rad: one row per window.
void WriteGridCsv(const std::string& path, const std::vector<GridWindowResult>& grid);

// What produced a result, for reproducing it: OUT.json's "input".
// What --axes auto found (read.axes then holds the mapping chosen), for OUT.json's
// input.axes_auto; not written when the axes were given.
struct AxesFound {
  bool found = false;
  double leg_alignment = 0.0, flexion_alignment = 0.0, swing_skewness = 0.0;
  std::string leg_from, unresolved;
};

struct RunInfo {
  std::string input_path;
  CsvReadOptions read;  // how the input was read (its recorded fields)
  std::string command_line;
  RecordingIdentity recording;  // which recording it was
  CsvReadReport read_report;    // rows dropped (--nonfinite drop)
  AxesFound axes_found;         // --axes auto
};

// The calibration JSON (README, "OUT.json"). Its text is a function of the inputs alone,
// except solver.time_s.
std::string CalibrationJson(const CalibrationResult& result, const CalibrationOptions& options,
                            const RunInfo& run);
void WriteCalibrationJson(const std::string& path, const CalibrationResult& result,
                          const CalibrationOptions& options, const RunInfo& run);

// One row per window: t,offset_deg,sigma_deg,grid_deg,weight,used,role,bx,by,bz.
void WriteOffsetCsv(const std::string& path, const CalibrationResult& result);

}  // namespace shankcal
