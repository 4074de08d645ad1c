// Reading simulator scenarios (datasets/*.json).
//
// The file is one JSON object whose keys are the GaitScenario field names; "bouts" is
// an array of objects with the ActivityBout field names and "activity" spelled as in
// TRUTH.csv ("walk", "stairs_up", ...); "gait_model" is "a" or "b". Absent keys keep
// their defaults. Unknown keys
// are refused, so a typo such as "offset_inital_deg" fails loudly instead of silently
// simulating the default.

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/json_position.h"
#include "shankcal/errors.h"
#include "shankcal/simulator.h"

namespace shankcal {
namespace {

using Json = nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A numeric scenario field with its allowed closed range.
struct NumberField {
  const char* key;
  double GaitScenario::*member;
  double min;
  double max;
};

constexpr NumberField kNumberFields[] = {
    {"sample_rate_hz", &GaitScenario::sample_rate_hz, 1e-3, 10000.0},
    {"hours", &GaitScenario::hours, 0.0, 72.0},
    {"offset_initial_deg", &GaitScenario::offset_initial_deg, -360.0, 360.0},
    {"offset_drift_deg_per_h", &GaitScenario::offset_drift_deg_per_h, -90.0, 90.0},
    {"reseat_step_deg", &GaitScenario::reseat_step_deg, -90.0, 90.0},
    {"bias_initial_deg_s", &GaitScenario::bias_initial_deg_s, 0.0, 100.0},
    {"bias_drift_deg_s", &GaitScenario::bias_drift_deg_s, 0.0, 100.0},
    {"noise_density_deg_s", &GaitScenario::noise_density_deg_s, 0.0, 100.0},
    {"stride_variability", &GaitScenario::stride_variability, 0.0, 0.5},
    {"off_axis_amplitude_deg_s", &GaitScenario::off_axis_amplitude_deg_s, 0.0, 500.0},
    {"wobble_amplitude_deg_s", &GaitScenario::wobble_amplitude_deg_s, 0.0, 500.0},
    {"heel_strike_shock_deg_s", &GaitScenario::heel_strike_shock_deg_s, 0.0, 1000.0},
    {"stairs_axis_tilt_deg", &GaitScenario::stairs_axis_tilt_deg, -60.0, 60.0},
    {"turn_angle_min_deg", &GaitScenario::turn_angle_min_deg, 0.0, 360.0},
    {"turn_angle_max_deg", &GaitScenario::turn_angle_max_deg, 0.0, 360.0},
    {"sitting_probability", &GaitScenario::sitting_probability, 0.0, 1.0},
    {"fidget_amplitude_deg_s", &GaitScenario::fidget_amplitude_deg_s, 0.0, 500.0},
    {"accel_noise_m_s2", &GaitScenario::accel_noise_m_s2, 0.0, 100.0},
    {"gait_b_heading_drift_deg_s", &GaitScenario::gait_b_heading_drift_deg_s, -30.0, 30.0},
    {"gait_b_axial_coupling_deg", &GaitScenario::gait_b_axial_coupling_deg, -30.0, 30.0},
    {"gait_b_abduction_coupling_deg", &GaitScenario::gait_b_abduction_coupling_deg, -30.0,
     30.0},
};

constexpr Activity kActivities[] = {
    Activity::kWalk,       Activity::kCurve, Activity::kTurn,  Activity::kStairsUp,
    Activity::kStairsDown, Activity::kRest,  Activity::kFidget};

std::string KnownScenarioKeys() {
  std::string keys = "name, description, gait_model, bouts, reseat_steps";
  for (const NumberField& f : kNumberFields) keys += std::string(", ") + f.key;
  return keys;
}

class ScenarioReader {
 public:
  // `text`, the file's JSON (outliving the reader), gives each message its field's line.
  ScenarioReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    const std::size_t line = field.empty() ? 0 : internal::JsonValueLine(text_, field);
    throw InputError(path_, line, field, what, InputError::Part::kField);
  }

  double Number(const Json& value, const std::string& field, double min,
                double max) const {
    if (!value.is_number()) Fail(field, "must be a number, not " + TypeName(value));
    const double x = value.get<double>();
    if (!std::isfinite(x) || x < min || x > max) {
      Fail(field,
           "must be in [" + Format(min) + ", " + Format(max) + "], got " + Format(x));
    }
    return x;
  }

  std::string String(const Json& value, const std::string& field) const {
    if (!value.is_string()) Fail(field, "must be a string, not " + TypeName(value));
    return value.get<std::string>();
  }

  int Count(const Json& value, const std::string& field, int max) const {
    if (!value.is_number_integer()) {
      Fail(field, "must be a whole number, not " + TypeName(value));
    }
    const auto x = value.get<long long>();
    if (x < 0 || x > max) Fail(field, "must be in [0, " + std::to_string(max) + "]");
    return static_cast<int>(x);
  }

  ActivityBout Bout(const Json& value, const std::string& where) const {
    if (!value.is_object()) Fail(where, "must be an object, not " + TypeName(value));
    ActivityBout bout;
    bool has_activity = false, has_duration = false;
    for (const auto& item : value.items()) {
      const std::string& key = item.key();
      const std::string field = where + "." + key;
      if (key == "activity") {
        bout.activity = ParseActivity(String(item.value(), field), field);
        has_activity = true;
      } else if (key == "duration_s") {
        bout.duration_s = Number(item.value(), field, 1e-3, 7.0 * 24 * 3600);
        has_duration = true;
      } else if (key == "speed_m_s") {
        bout.speed_m_s = Number(item.value(), field, 0.1, 3.0);
      } else if (key == "curve_radius_m") {
        bout.curve_radius_m = Number(item.value(), field, -kInf, kInf);
        if (std::abs(bout.curve_radius_m) < 1.0) {
          Fail(field, "must be at least 1 m in magnitude (the sign picks the side)");
        }
      } else {
        Fail(field,
             "unknown key (known: activity, duration_s, speed_m_s, curve_radius_m)");
      }
    }
    if (!has_activity) Fail(where + ".activity", "is required");
    if (!has_duration) Fail(where + ".duration_s", "is required");
    return bout;
  }

 private:
  Activity ParseActivity(const std::string& label, const std::string& field) const {
    std::string known;
    for (Activity a : kActivities) {
      if (label == ActivityLabel(a)) return a;
      known += std::string(known.empty() ? "" : ", ") + ActivityLabel(a);
    }
    Fail(field, "unknown activity '" + label + "' (known: " + known + ")");
  }

  static std::string TypeName(const Json& value) { return value.type_name(); }
  static std::string Format(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string s = std::to_string(x);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

  std::string path_;
  std::string_view text_;
};

}  // namespace

GaitScenario LoadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open scenario file");
  std::ostringstream read;
  read << in.rdbuf();
  const std::string text = read.str();
  const ScenarioReader reader(path, text);
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    reader.Fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) reader.Fail("", "a scenario must be a JSON object");

  GaitScenario scenario;
  for (const auto& item : root.items()) {
    const std::string& key = item.key();
    const Json& value = item.value();
    if (key == "name") {
      scenario.name = reader.String(value, key);
    } else if (key == "description") {
      scenario.description = reader.String(value, key);
    } else if (key == "gait_model") {
      scenario.gait_model = reader.String(value, key);
      if (scenario.gait_model != "a" && scenario.gait_model != "b") {
        reader.Fail(key, "must be \"a\" or \"b\", got \"" + scenario.gait_model + "\"");
      }
    } else if (key == "reseat_steps") {
      scenario.reseat_steps = reader.Count(value, key, 1000);
    } else if (key == "bouts") {
      if (!value.is_array()) reader.Fail(key, "must be an array of bouts");
      scenario.bouts.clear();
      for (std::size_t i = 0; i < value.size(); ++i) {
        scenario.bouts.push_back(
            reader.Bout(value[i], "bouts[" + std::to_string(i) + "]"));
      }
    } else {
      const NumberField* field = nullptr;
      for (const NumberField& f : kNumberFields) {
        if (key == f.key) field = &f;
      }
      if (field == nullptr)
        reader.Fail(key, "unknown key (known: " + KnownScenarioKeys() + ")");
      scenario.*(field->member) = reader.Number(value, key, field->min, field->max);
    }
  }

  // Checks that span fields.
  if (scenario.hours == 0.0 && scenario.bouts.empty()) {
    reader.Fail("bouts",
                "a scenario needs bouts, or hours > 0 for a daily-life schedule");
  }
  if (scenario.turn_angle_min_deg > scenario.turn_angle_max_deg) {
    reader.Fail("turn_angle_min_deg", "must not exceed turn_angle_max_deg");
  }
  if (scenario.reseat_steps > 0 && scenario.hours == 0.0) {
    bool has_rest = false;
    for (const ActivityBout& b : scenario.bouts)
      has_rest |= b.activity == Activity::kRest;
    if (!has_rest)
      reader.Fail("reseat_steps", "re-seats happen in rest bouts; there are none");
  }
  return scenario;
}

GaitScenario ResolveScenario(const ScenarioRequest& request) {
  GaitScenario scenario;
  if (!request.scenario_path.empty()) scenario = LoadScenario(request.scenario_path);
  if (request.hours >= 0.0) {
    if (!(request.hours > 0.0)) throw UsageError("--hours must be positive");
    scenario.hours = request.hours;
  }
  if (scenario.hours <= 0.0 && scenario.bouts.empty()) {
    throw UsageError("nothing to simulate: give --scenario FILE or --hours H");
  }
  if (!std::isnan(request.offset_initial_deg)) {
    scenario.offset_initial_deg = request.offset_initial_deg;
  }
  if (!std::isnan(request.offset_drift_deg_per_h)) {
    scenario.offset_drift_deg_per_h = request.offset_drift_deg_per_h;
  }
  if (request.reseat_steps >= 0) scenario.reseat_steps = request.reseat_steps;
  if (!request.gait_model.empty()) scenario.gait_model = request.gait_model;
  return scenario;
}

}  // namespace shankcal
