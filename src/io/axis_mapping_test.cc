#include <array>
#include <string>

#include <Eigen/LU>  // determinant()

#include <gtest/gtest.h>

#include "io/csv_test_support.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

// The UsageError message for `spec`, or "" when it is accepted.
std::string RefusalOf(const std::string& spec) {
  try {
    AxisMapping::Parse(spec);
  } catch (const UsageError& error) {
    return error.what();
  }
  return "";
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

using csv_test::Contains;

TEST(AxisMappingTest, DefaultIsIdentity) {
  EXPECT_EQ(AxisMapping().sensor_from_file(), Eigen::Matrix3d::Identity());
}

TEST(AxisMappingTest, IdentitySpellings) {
  for (const char* spec : {"x,y,z", "+x,+y,+z", " x , y , z ", "X,Y,Z"}) {
    EXPECT_EQ(AxisMapping::Parse(spec).sensor_from_file(), Eigen::Matrix3d::Identity())
        << spec;
  }
}

TEST(AxisMappingTest, NcsuMappingEntries) {
  // S.x = -file.z, S.y = file.y, S.z = file.x.
  const AxisMapping mapping = AxisMapping::Parse("-z,y,x");
  Eigen::Matrix3d expected;
  expected << 0, 0, -1,
              0, 1, 0,
              1, 0, 0;
  EXPECT_EQ(mapping.sensor_from_file(), expected);
  EXPECT_EQ(mapping.Apply(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(-3, 2, 1));
}

TEST(AxisMappingTest, GaitmapFootMapping) {
  // The shared foot recordings' mapping: S.x = file.x, S.y = file.z, S.z = -file.y.
  const AxisMapping mapping = AxisMapping::Parse("x,z,-y");
  EXPECT_EQ(mapping.Apply(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, 3, -2));
}

TEST(AxisMappingTest, MirroredMappingRefused) {
  for (const char* spec : {"y,x,z", "-x,y,z", "x,y,-z", "-x,-y,-z", "z,y,x", "-z,-y,x"}) {
    const std::string message = RefusalOf(spec);
    EXPECT_TRUE(StartsWith(message, "--axes")) << spec << ": " << message;
    EXPECT_TRUE(Contains(message, "reflection, not a rotation")) << message;
    EXPECT_TRUE(Contains(message, "flip the sign of one axis")) << message;
  }
}

TEST(AxisMappingTest, MirroredMessageSuggestsAProperMapping) {
  const std::string message = RefusalOf("y,x,z");
  EXPECT_TRUE(Contains(message, "--axes=-y,x,z")) << message;
  EXPECT_EQ(RefusalOf("-y,x,z"), "");
  EXPECT_TRUE(Contains(RefusalOf("-x,y,z"), "--axes=x,y,z"));
}

TEST(AxisMappingTest, RepeatedAxisRefused) {
  for (const char* spec : {"x,x,z", "x,-x,z", "z,y,z", "y,y,y"}) {
    const std::string message = RefusalOf(spec);
    EXPECT_TRUE(StartsWith(message, "--axes")) << spec << ": " << message;
    EXPECT_TRUE(Contains(message, "twice")) << message;
  }
}

TEST(AxisMappingTest, WrongTokenCountRefused) {
  for (const char* spec : {"", "x", "x,y", "x,y,z,x", "x,y,z,"}) {
    const std::string message = RefusalOf(spec);
    EXPECT_TRUE(StartsWith(message, "--axes")) << spec << ": " << message;
    EXPECT_TRUE(Contains(message, "not 3")) << message;
  }
}

TEST(AxisMappingTest, UnknownAxisRefused) {
  for (const char* spec : {"w,y,z", "x,y,", "x,,z", "--x,y,z", "xy,z,x", "1,2,3", "-,y,z"}) {
    const std::string message = RefusalOf(spec);
    EXPECT_TRUE(StartsWith(message, "--axes")) << spec << ": " << message;
    EXPECT_TRUE(Contains(message, "is not an axis")) << message;
  }
}

// Every signed permutation of x, y, z: 6 orders times 8 sign patterns. Exactly the 24
// proper rotations among them must be accepted, each with the matrix its spec describes.
TEST(AxisMappingTest, AllTwentyFourProperMappingsAcceptedAndNoOthers) {
  const std::array<std::array<int, 3>, 6> orders = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  int accepted = 0;
  int refused = 0;
  for (const auto& order : orders) {
    for (int sign_bits = 0; sign_bits < 8; ++sign_bits) {
      std::string spec;
      Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
      for (int sensor_axis = 0; sensor_axis < 3; ++sensor_axis) {
        const bool negative = (sign_bits >> sensor_axis) & 1;
        if (sensor_axis > 0) spec += ",";
        spec += negative ? "-" : "";
        spec += static_cast<char>('x' + order[sensor_axis]);
        expected(sensor_axis, order[sensor_axis]) = negative ? -1.0 : 1.0;
      }
      const std::string message = RefusalOf(spec);
      if (expected.determinant() > 0) {
        ++accepted;
        ASSERT_EQ(message, "") << spec;
        const Eigen::Matrix3d matrix = AxisMapping::Parse(spec).sensor_from_file();
        EXPECT_EQ(matrix, expected) << spec;
        EXPECT_DOUBLE_EQ(matrix.determinant(), 1.0) << spec;
        EXPECT_TRUE((matrix.transpose() * matrix).isIdentity(0.0)) << spec;
      } else {
        ++refused;
        EXPECT_TRUE(Contains(message, "reflection")) << spec << ": " << message;
      }
    }
  }
  EXPECT_EQ(accepted, 24);
  EXPECT_EQ(refused, 24);
}

}  // namespace
}  // namespace shankcal
