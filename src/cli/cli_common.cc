#include "cli_common.h"

#include <algorithm>

namespace shankcal::cli {

void InputOptions::AddTo(CLI::App& app) {
  app.add_option("input", path, "Recording CSV (t,gx,gy,gz[,ax,ay,az])")->required();
  app.add_option("--gyro-unit", gyro_unit, "Unit of gx,gy,gz: rad/s or deg/s")
      ->capture_default_str();
  app.add_option("--axes", axes,
                 "File axes onto sensor axes with signs, e.g. -z,y,x (S.x = -file.z, ...)")
      ->capture_default_str();
}

CsvReadOptions InputOptions::ReadOptions() const {
  CsvReadOptions options;
  options.gyro_unit = ParseGyroUnit(gyro_unit);
  options.axes = AxisMapping::Parse(axes);
  return options;
}

double MedianOf(std::vector<double> values) {
  if (values.empty()) return 0.0;
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace shankcal::cli
