// Parsing `--axes` (DESIGN.md, "File contract"): which signed file axis feeds each sensor
// axis. Only proper rotations are accepted, because a mirrored mapping flips the sense of
// every measured rotation and the calibration would silently fit the wrong leg motion.
#include <array>
#include <cctype>
#include <string>
#include <string_view>

#include <Eigen/LU>  // determinant()

#include "shankcal/axis_mapping.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

constexpr const char* kAxesHelp =
    "each of the three entries is x, y or z with an optional sign, as in --axes=-z,y,x";

std::string_view TrimSpaces(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

struct SignedAxis {
  int file_axis = 0;  // 0, 1, 2 for x, y, z
  double sign = 1.0;
};

SignedAxis ParseSignedAxis(std::string_view token, std::string_view spec) {
  SignedAxis parsed;
  std::string_view axis = token;
  if (!axis.empty() && (axis.front() == '+' || axis.front() == '-')) {
    parsed.sign = axis.front() == '-' ? -1.0 : 1.0;
    axis.remove_prefix(1);
  }
  if (axis.size() == 1) {
    const char letter = static_cast<char>(std::tolower(static_cast<unsigned char>(axis[0])));
    if (letter >= 'x' && letter <= 'z') {
      parsed.file_axis = letter - 'x';
      return parsed;
    }
  }
  throw UsageError("--axes: '" + std::string(token) + "' in '" + std::string(spec) +
                   "' is not an axis; " + kAxesHelp);
}

// `spec` with the sign of its first entry flipped: a proper rotation when `spec` is a
// mirrored one, offered as a likely fix.
std::string FlipFirstSign(const std::array<std::string_view, 3>& tokens) {
  std::string_view first = tokens[0];
  std::string flipped;
  if (!first.empty() && first.front() == '-') {
    flipped = std::string(first.substr(1));
  } else {
    if (!first.empty() && first.front() == '+') first.remove_prefix(1);
    flipped = "-" + std::string(first);
  }
  return flipped + "," + std::string(tokens[1]) + "," + std::string(tokens[2]);
}

}  // namespace

AxisMapping AxisMapping::Parse(std::string_view spec) {
  std::array<std::string_view, 3> tokens;
  std::size_t token_count = 0;
  std::size_t token_start = 0;
  while (true) {
    const std::size_t comma = spec.find(',', token_start);
    const std::size_t token_end = comma == std::string_view::npos ? spec.size() : comma;
    if (token_count < tokens.size()) {
      tokens[token_count] = TrimSpaces(spec.substr(token_start, token_end - token_start));
    }
    ++token_count;
    if (comma == std::string_view::npos) break;
    token_start = comma + 1;
  }
  if (token_count != tokens.size()) {
    throw UsageError("--axes: '" + std::string(spec) + "' has " +
                     std::to_string(token_count) + " entries, not 3; " + kAxesHelp);
  }

  // Row i says which signed file axis becomes sensor axis i.
  Eigen::Matrix3d sensor_from_file = Eigen::Matrix3d::Zero();
  std::array<bool, 3> file_axis_used{};
  for (int sensor_axis = 0; sensor_axis < 3; ++sensor_axis) {
    const SignedAxis entry = ParseSignedAxis(tokens[sensor_axis], spec);
    if (file_axis_used[entry.file_axis]) {
      const char axis_letter = static_cast<char>('x' + entry.file_axis);
      throw UsageError("--axes: file axis '" + std::string(1, axis_letter) +
                       "' appears twice in '" + std::string(spec) +
                       "'; each of x, y and z must appear exactly once");
    }
    file_axis_used[entry.file_axis] = true;
    sensor_from_file(sensor_axis, entry.file_axis) = entry.sign;
  }

  // A signed permutation has determinant exactly +1 or -1.
  if (sensor_from_file.determinant() < 0.0) {
    throw UsageError("--axes: '" + std::string(spec) +
                     "' is a reflection, not a rotation (a mirrored, left-handed frame "
                     "would flip the sense of every rotation); flip the sign of one axis, "
                     "for example --axes=" + FlipFirstSign(tokens));
  }
  return AxisMapping(sensor_from_file);
}

std::string AxisMapping::ToString() const {
  std::string text;
  for (int sensor_axis = 0; sensor_axis < 3; ++sensor_axis) {
    if (sensor_axis > 0) text += ',';
    for (int file_axis = 0; file_axis < 3; ++file_axis) {
      const double entry = sensor_from_file_(sensor_axis, file_axis);
      if (entry == 0.0) continue;
      if (entry < 0.0) text += '-';
      text += static_cast<char>('x' + file_axis);
    }
  }
  return text;
}

}  // namespace shankcal
