// A recording's rates as `grid` and `calibrate` hold them (CsvReadOptions::float32_gyro).
#pragma once

#include "shankcal/recording.h"

namespace shankcal::testing {

// `recording` with its double rates rounded once to float32, as the CSV reader rounds them.
inline Recording WithFloat32Rates(const Recording& recording) {
  Recording out = recording;
  out.gyro_f32_rad_s.clear();
  for (const auto& g : recording.gyro_rad_s) out.gyro_f32_rad_s.push_back(g.cast<float>());
  out.gyro_rad_s.clear();
  return out;
}

}  // namespace shankcal::testing
