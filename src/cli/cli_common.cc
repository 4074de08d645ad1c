#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "shankcal/errors.h"

namespace shankcal::cli {

void InputOptions::AddTo(CLI::App& app) {
  app.add_option("input", path, "Recording CSV (t,gx,gy,gz[,ax,ay,az])")->required();
  app.add_option("--gyro-unit", gyro_unit, "Unit of gx,gy,gz: rad/s or deg/s")
      ->capture_default_str();
  app.add_option("--axes", axes,
                 "File axes onto sensor axes with signs, e.g. -z,y,x (S.x = -file.z, ...)")
      ->capture_default_str();
}

CsvReadOptions InputOptions::ReadOptions(int threads) const {
  CsvReadOptions options;
  options.threads = threads;
  options.gyro_unit = ParseGyroUnit(gyro_unit);
  options.axes = AxisMapping::Parse(axes);
  return options;
}

CLI::Validator FiniteWithin(double min, double max) {
  char range[64];
  std::snprintf(range, sizeof range, "[%g, %g]", min, max);
  const std::string description = std::string("a finite number in ") + range;
  return CLI::Validator(
      [min, max, description](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || value < min ||
            value > max) {
          return "'" + text + "' is not " + description;
        }
        return {};
      },
      description);
}

}  // namespace shankcal::cli
