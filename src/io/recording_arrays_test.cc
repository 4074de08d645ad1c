// Arrays in memory give the recording that the CSV reader gives for the same numbers
// (recording_arrays.h), and are refused for what a file's rows are refused for, naming
// the array and the sample.
#include "shankcal/recording_arrays.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

struct Arrays {
  std::vector<double> t_s, gyro, accel;
  SampleArrays View(bool with_accel = true) const {
    return {t_s.size(), t_s.data(), gyro.data(), with_accel ? accel.data() : nullptr};
  }
  std::string Csv() const {
    std::string text = "t,gx,gy,gz,ax,ay,az\n";
    char row[256];
    for (std::size_t k = 0; k < t_s.size(); ++k) {
      std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t_s[k],
                    gyro[3 * k], gyro[3 * k + 1], gyro[3 * k + 2], accel[3 * k],
                    accel[3 * k + 1], accel[3 * k + 2]);
      text += row;
    }
    return text;
  }
};

Arrays Swing(std::size_t n) {
  Arrays a;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    a.t_s.push_back(t);
    a.gyro.insert(a.gyro.end(), {0.3 * std::sin(t), -0.2 + 0.001 * t, 2.5 * std::cos(5.0 * t)});
    a.accel.insert(a.accel.end(), {0.1 * t, 9.81, -0.5 * std::sin(t)});
  }
  return a;
}

std::string ErrorOf(const Arrays& a, const CsvReadOptions& options = {}) {
  try {
    RecordingFromArrays("calibrate", a.View(), options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RecordingFromArrays, GivesTheCsvReadersRecordingForTheSameNumbers) {
  const Arrays a = Swing(300);
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  for (const GyroUnit unit : {GyroUnit::kRadPerSecond, GyroUnit::kDegPerSecond}) {
    options.gyro_unit = unit;
    const Recording from_file = ParseRecordingCsv(a.Csv(), "rec.csv", options);
    const Recording from_arrays = RecordingFromArrays("arrays", a.View(), options);
    ASSERT_EQ(from_arrays.size(), from_file.size());
    EXPECT_EQ(from_arrays.t_s, from_file.t_s);
    for (std::size_t k = 0; k < from_file.size(); ++k) {
      ASSERT_EQ(from_arrays.gyro_rad_s[k], from_file.gyro_rad_s[k]) << k;
      ASSERT_EQ(from_arrays.accel_m_s2[k], from_file.accel_m_s2[k]) << k;
    }
  }
}

TEST(RecordingFromArrays, AFloat32GyroIsTheCsvReadersFloat32Gyro) {
  // The Python module's grid and calibrate hold the rates as the CLI's do.
  const Arrays a = Swing(300);
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  options.gyro_unit = GyroUnit::kDegPerSecond;
  options.float32_gyro = true;
  const Recording from_file = ParseRecordingCsv(a.Csv(), "rec.csv", options);
  const Recording from_arrays = RecordingFromArrays("arrays", a.View(), options);
  EXPECT_TRUE(from_arrays.gyro_rad_s.empty());
  EXPECT_EQ(from_arrays.t_s, from_file.t_s);
  ASSERT_EQ(from_arrays.gyro_f32_rad_s.size(), from_file.size());
  for (std::size_t k = 0; k < from_file.size(); ++k) {
    ASSERT_EQ(from_arrays.gyro_f32_rad_s[k], from_file.gyro_f32_rad_s[k]) << k;
  }
}

TEST(RecordingFromArrays, DropsTheAccelerometerWhenNotKeptAndHasNoneWithoutIt) {
  const Arrays a = Swing(10);
  CsvReadOptions options;
  options.keep_accel = false;
  EXPECT_FALSE(RecordingFromArrays("a", a.View(), options).has_accel());
  EXPECT_FALSE(RecordingFromArrays("a", a.View(false), {}).has_accel());
  EXPECT_TRUE(RecordingFromArrays("a", a.View(), {}).has_accel());
}

TEST(RecordingFromArrays, TimesThatDoNotIncreaseAreNamedBySample) {
  Arrays a = Swing(100);
  a.t_s[40] = a.t_s[38];
  EXPECT_EQ(ErrorOf(a), "calibrate: t_s[40] = 0.38 goes back from t_s[39] = 0.39; times must "
                        "be strictly increasing");
  a.t_s[40] = a.t_s[39];
  EXPECT_EQ(ErrorOf(a), "calibrate: t_s[40] = 0.39 repeats t_s[39] = 0.39; times must be "
                        "strictly increasing");
  a.t_s[40] = 1e12;  // milliseconds since the epoch
  EXPECT_NE(ErrorOf(a).find("t_s[40] = 1e+12 s is beyond the +-4e9 s"), std::string::npos)
      << ErrorOf(a);
}

TEST(RecordingFromArrays, NonFiniteValuesAreNamedByArraySampleAndAxis) {
  Arrays a = Swing(100);
  a.gyro[3 * 17 + 2] = NAN;
  EXPECT_EQ(ErrorOf(a), "calibrate: gyro_rad_s[17, 2] = nan is not a finite number");
  a = Swing(100);
  a.accel[3 * 5 + 0] = INFINITY;
  EXPECT_EQ(ErrorOf(a), "calibrate: accel_m_s2[5, 0] = inf is not a finite number");
  a = Swing(100);
  a.t_s[0] = NAN;
  EXPECT_EQ(ErrorOf(a), "calibrate: t_s[0] = nan is not a finite number");
}

TEST(RecordingFromArrays, DegreesGivenAsRadiansAreRefusedAtTheLargestRate) {
  Arrays a = Swing(100);
  for (double& g : a.gyro) g *= kRadToDeg;  // about 143 deg/s at most, on z
  const std::string error = ErrorOf(a);
  EXPECT_NE(error.find("calibrate: |gyro_rad_s[0, 2]| = 143.239 exceeds 50 rad/s"),
            std::string::npos) << error;
  EXPECT_NE(error.find("look like deg/s"), std::string::npos) << error;
  CsvReadOptions degrees;
  degrees.gyro_unit = GyroUnit::kDegPerSecond;
  EXPECT_EQ(ErrorOf(a, degrees), "accepted");
}

}  // namespace
}  // namespace shankcal
