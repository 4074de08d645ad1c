// Reading fields of a JSON file with messages that name the file and the field's path
// ("offset.segments[1].start_s"), shared by the calibration and options readers
// (internal): every value is checked for its type and finiteness before it is used.
#pragma once

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/json_position.h"
#include "shankcal/errors.h"

namespace shankcal {

// The whole text of a JSON file; an InputError "cannot open <what>" when it cannot be read.
inline std::string ReadJsonFileText(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open " + what);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class JsonFieldReader {
 public:
  using Json = nlohmann::json;

  // kInput: a file's field, an InputError naming the file and the field. kUsage: a value
  // a caller gave by name (the Python module's keywords), a UsageError "FIELD what".
  enum class Errors { kInput, kUsage };

  // `text`: the file's JSON text, which must outlive the reader; a message about a field
  // then names its line too ("cal.json:7: field 'options.window_s': ...").
  explicit JsonFieldReader(std::string name, Errors errors = Errors::kInput,
                           std::string_view text = {})
      : name_(std::move(name)), errors_(errors), text_(text) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    if (errors_ == Errors::kUsage) throw UsageError(field.empty() ? what : field + " " + what);
    const std::size_t line = field.empty() ? 0 : internal::JsonValueLine(text_, field);
    throw InputError(name_, line, field, what, InputError::Part::kField);
  }

  const Json& Member(const Json& object, const std::string& parent, const char* key) const {
    const std::string field = Join(parent, key);
    if (!object.is_object()) Fail(parent, "must be an object, not " + TypeName(object));
    const auto it = object.find(key);
    if (it == object.end()) Fail(field, "is required");
    return *it;
  }

  double Number(const Json& value, const std::string& field) const {
    if (!value.is_number()) Fail(field, "must be a number, not " + TypeName(value));
    const double x = value.get<double>();
    if (!std::isfinite(x)) Fail(field, "must be finite");
    return x;
  }

  double PositiveNumber(const Json& value, const std::string& field) const {
    const double x = Number(value, field);
    if (!(x > 0.0)) Fail(field, "must be positive");
    return x;
  }

  std::vector<double> Numbers(const Json& value, const std::string& field) const {
    if (!value.is_array()) Fail(field, "must be an array of numbers, not " + TypeName(value));
    std::vector<double> numbers;
    for (std::size_t i = 0; i < value.size(); ++i) {
      numbers.push_back(Number(value[i], field + "[" + std::to_string(i) + "]"));
    }
    return numbers;
  }

  Eigen::Vector3d Vector3(const Json& value, const std::string& field) const {
    const std::vector<double> numbers = Numbers(value, field);
    if (numbers.size() != 3) Fail(field, "must hold 3 numbers (x, y, z)");
    return {numbers[0], numbers[1], numbers[2]};
  }

  int Integer(const Json& value, const std::string& field) const {
    if (!value.is_number_integer()) Fail(field, "must be an integer, got " + value.dump());
    const auto x = value.get<long long>();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
      Fail(field, "is out of range");
    }
    return static_cast<int>(x);
  }

  bool Bool(const Json& value, const std::string& field) const {
    if (!value.is_boolean()) Fail(field, "must be true or false");
    return value.get<bool>();
  }

  std::string String(const Json& value, const std::string& field) const {
    if (!value.is_string()) Fail(field, "must be a string, not " + TypeName(value));
    return value.get<std::string>();
  }

  static std::string Join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

 private:
  static std::string TypeName(const Json& value) { return value.type_name(); }
  std::string name_;
  Errors errors_;
  std::string_view text_;
};

}  // namespace shankcal
