// The user's mapping of a file's axes onto the sensor frame (DESIGN.md, "File contract").
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace shankcal {

// Maps the file's axes onto the sensor frame, with signs. "-z,y,x" means
// S.x = -file.z, S.y = file.y, S.z = file.x. Only proper rotations are accepted: a
// mirrored mapping would silently flip the sense of every rotation.
class AxisMapping {
 public:
  AxisMapping() : sensor_from_file_(Eigen::Matrix3d::Identity()) {}

  // Throws UsageError naming --axes for a malformed, repeated or mirrored mapping.
  static AxisMapping Parse(std::string_view spec);

  // The mapping in --axes' own form, lower case with signs only where negative
  // ("-z,y,x"): what OUT.json records, and Parse reads back to the same mapping.
  std::string ToString() const;

  const Eigen::Matrix3d& sensor_from_file() const { return sensor_from_file_; }
  Eigen::Vector3d Apply(const Eigen::Vector3d& file_vector) const {
    return sensor_from_file_ * file_vector;
  }

 private:
  explicit AxisMapping(const Eigen::Matrix3d& m) : sensor_from_file_(m) {}
  Eigen::Matrix3d sensor_from_file_;
};

}  // namespace shankcal
