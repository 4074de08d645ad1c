// Reading OUT.json back (include/shankcal/calibration_file.h). The reader trusts nothing:
// every field that applying needs is checked for type, finiteness and consistency, and
// the first problem is reported with its path in the JSON ("offset.segments[1].start_s").
#include "shankcal/calibration_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/input_json.h"
#include "io/json_fields.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

using Json = nlohmann::json;

// The calibration file's fields, and the check that its knot times agree.
class CalibrationReader : public JsonFieldReader {
 public:
  using JsonFieldReader::JsonFieldReader;

  // knot_times_s is redundant with start and spacing; when present it must agree, which
  // catches a hand-edited file whose knots no longer mean what their times say.
  void CheckKnotTimes(const Json& parent_object, const std::string& parent, std::int64_t start_ns,
                      std::int64_t spacing_ns, int knot_count) const {
    const auto it = parent_object.find("knot_times_s");
    if (it == parent_object.end()) return;
    const std::string field = Join(parent, "knot_times_s");
    const std::vector<double> times = Numbers(*it, field);
    if (static_cast<int>(times.size()) != knot_count) {
      Fail(field, "has " + std::to_string(times.size()) + " entries for " +
                      std::to_string(knot_count) + " knots");
    }
    for (int j = 0; j < knot_count; ++j) {
      const double expected_s =
          NsToSeconds(start_ns + static_cast<std::int64_t>(j - 1) * spacing_ns);
      if (std::abs(times[j] - expected_s) > 1e-6) {
        Fail(field + "[" + std::to_string(j) + "]",
             "does not match start_s + (j - 1) * knot_spacing_s");
      }
    }
  }
};

OffsetSegment ReadSegment(const CalibrationReader& reader, const Json& value,
                          const std::string& where, std::int64_t spacing_ns) {
  OffsetSegment segment;
  segment.t_begin_s = reader.Number(reader.Member(value, where, "t_begin_s"), where + ".t_begin_s");
  segment.t_end_s = reader.Number(reader.Member(value, where, "t_end_s"), where + ".t_end_s");
  if (segment.t_end_s < segment.t_begin_s) reader.Fail(where + ".t_end_s", "is before t_begin_s");
  const std::int64_t start_ns =
      SecondsToNs(reader.Number(reader.Member(value, where, "start_s"), where + ".start_s"));
  const std::vector<double> knots_deg =
      reader.Numbers(reader.Member(value, where, "knots_deg"), where + ".knots_deg");
  if (knots_deg.size() < 4) reader.Fail(where + ".knots_deg", "a cubic spline needs 4 knots");
  std::vector<Eigen::Matrix<double, 1, 1>> knots_rad;
  for (double k : knots_deg) knots_rad.push_back(Eigen::Matrix<double, 1, 1>(k * kDegToRad));
  segment.spline_rad = UniformCubicBSpline<1>(start_ns, spacing_ns, std::move(knots_rad));
  reader.CheckKnotTimes(value, where, start_ns, spacing_ns, segment.spline_rad.knot_count());
  const auto sigma = value.find("knot_sigma_deg");
  if (sigma != value.end()) {
    segment.knot_sigma_deg = reader.Numbers(*sigma, where + ".knot_sigma_deg");
    if (!segment.knot_sigma_deg.empty() && segment.knot_sigma_deg.size() != knots_deg.size()) {
      reader.Fail(where + ".knot_sigma_deg", "must be empty or hold one entry per knot");
    }
  }
  return segment;
}

void ReadOffset(const CalibrationReader& reader, const Json& root, CalibrationFile& file) {
  const Json& offset = reader.Member(root, "", "offset");
  const double spacing_s = reader.PositiveNumber(reader.Member(offset, "offset", "knot_spacing_s"),
                                                 "offset.knot_spacing_s");
  const std::int64_t spacing_ns = SecondsToNs(spacing_s);
  const Json& segments = reader.Member(offset, "offset", "segments");
  if (!segments.is_array() || segments.empty()) {
    reader.Fail("offset.segments", "must be a non-empty array of spline segments");
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string where = "offset.segments[" + std::to_string(i) + "]";
    file.offset.push_back(ReadSegment(reader, segments[i], where, spacing_ns));
    if (i > 0 && file.offset[i].t_begin_s < file.offset[i - 1].t_begin_s) {
      reader.Fail(where + ".t_begin_s", "segments must be in time order");
    }
  }
}

void ReadSteps(const CalibrationReader& reader, const Json& root, CalibrationFile& file) {
  const auto it = root.find("steps");
  if (it == root.end()) return;
  if (!it->is_array()) reader.Fail("steps", "must be an array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string where = "steps[" + std::to_string(i) + "]";
    ReseatStep step;
    step.t_s = reader.Number(reader.Member((*it)[i], where, "t_s"), where + ".t_s");
    step.size_deg = reader.Number(reader.Member((*it)[i], where, "size_deg"), where + ".size_deg");
    // Optional (files from before they were written): sigma 0, the pause at t_s.
    const Json& value = (*it)[i];
    const auto optional = [&](const char* key, double fallback) {
      const auto found = value.find(key);
      return found == value.end() ? fallback : reader.Number(*found, where + "." + key);
    };
    step.sigma_deg = optional("sigma_deg", 0.0);
    if (step.sigma_deg < 0.0) reader.Fail(where + ".sigma_deg", "must not be negative");
    step.pause_begin_s = optional("pause_begin_s", step.t_s);
    step.pause_end_s = optional("pause_end_s", step.t_s);
    if (step.pause_end_s < step.pause_begin_s) {
      reader.Fail(where + ".pause_end_s", "is before pause_begin_s");
    }
    file.steps.push_back(step);
  }
}

void ReadBias(const CalibrationReader& reader, const Json& root, CalibrationFile& file) {
  std::string model = root.contains("bias_spline") ? "spline" : "constant";
  if (root.contains("bias_model")) model = reader.String(root["bias_model"], "bias_model");
  if (model == "constant") {
    file.bias_model = BiasModel::kConstant;
    file.bias_constant_rad_s = reader.Vector3(reader.Member(root, "", "bias_rad_s"), "bias_rad_s");
    return;
  }
  if (model != "spline")
    reader.Fail("bias_model", "must be 'constant' or 'spline', got '" + model + "'");
  file.bias_model = BiasModel::kSpline;
  const Json& spline = reader.Member(root, "", "bias_spline");
  const std::int64_t spacing_ns = SecondsToNs(reader.PositiveNumber(
      reader.Member(spline, "bias_spline", "knot_spacing_s"), "bias_spline.knot_spacing_s"));
  const std::int64_t start_ns = SecondsToNs(
      reader.Number(reader.Member(spline, "bias_spline", "start_s"), "bias_spline.start_s"));
  const Json& knots = reader.Member(spline, "bias_spline", "knots_rad_s");
  if (!knots.is_array() || knots.size() < 4) {
    reader.Fail("bias_spline.knots_rad_s", "must be an array of at least 4 [x, y, z] knots");
  }
  std::vector<Eigen::Vector3d> knots_rad_s;
  for (std::size_t j = 0; j < knots.size(); ++j) {
    knots_rad_s.push_back(
        reader.Vector3(knots[j], "bias_spline.knots_rad_s[" + std::to_string(j) + "]"));
  }
  file.bias_spline_rad_s = UniformCubicBSpline<3>(start_ns, spacing_ns, std::move(knots_rad_s));
  reader.CheckKnotTimes(spline, "bias_spline", start_ns, spacing_ns,
                        file.bias_spline_rad_s.knot_count());
}

// "leg_frame": optional (files from before it was written have none: no turn, no tilt).
// Its turn must be one of the four half turns (diag of +-1, a proper rotation).
void ReadLegFrame(const CalibrationReader& reader, const Json& root, CalibrationFile& file) {
  const auto it = root.find("leg_frame");
  if (it == root.end()) return;
  const Json& frame = *it;
  file.leg_frame_recorded = true;
  const Json& turn = reader.Member(frame, "leg_frame", "turn");
  if (!turn.is_array() || turn.size() != 3) {
    reader.Fail("leg_frame.turn", "must be a 3x3 matrix (three rows of three numbers)");
  }
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    m.row(i) = reader.Vector3(turn[i], "leg_frame.turn[" + std::to_string(i) + "]").transpose();
  }
  const Eigen::Vector3d signs = m.diagonal();
  const bool is_half_turn = (m - Eigen::Matrix3d(signs.asDiagonal())).cwiseAbs().maxCoeff() == 0.0 &&
                            signs.cwiseAbs() == Eigen::Vector3d::Ones() &&
                            signs.x() * signs.y() * signs.z() == 1.0;
  if (!is_half_turn) {
    reader.Fail("leg_frame.turn", "must be diag(x, y, z) with each +-1 and x y z = 1 (no turn or "
                                  "a half turn about one axis)");
  }
  file.leg_frame.y_sign = signs.y() > 0.0 ? 1 : -1;
  file.leg_frame.z_sign = signs.z() > 0.0 ? 1 : -1;
  const double tilt_deg = reader.Number(reader.Member(frame, "leg_frame", "tilt_deg"),
                                        "leg_frame.tilt_deg");
  if (!(std::abs(tilt_deg) < 90.0)) reader.Fail("leg_frame.tilt_deg", "must lie in (-90, 90)");
  file.leg_frame.tilt_rad = tilt_deg * kDegToRad;
  // The evidence, for the record; optional.
  const auto evidence = [&](const char* part, const char* key) -> const Json* {
    const auto p = frame.find(part);
    if (p == frame.end() || !p->is_object()) return nullptr;
    const auto k = p->find(key);
    return k == p->end() ? nullptr : &*k;
  };
  if (const Json* v = evidence("forward", "resolved"); v != nullptr && v->is_boolean()) {
    file.leg_frame.forward_resolved = v->get<bool>();
  }
  if (const Json* v = evidence("forward", "swing_skewness")) {
    file.leg_frame.swing_skewness = reader.Number(*v, "leg_frame.forward.swing_skewness");
  }
  if (const Json* v = evidence("up", "resolved"); v != nullptr && v->is_boolean()) {
    file.leg_frame.up_resolved = v->get<bool>();
  }
  if (const Json* v = evidence("up", "gravity_alignment")) {
    file.leg_frame.gravity_alignment = reader.Number(*v, "leg_frame.up.gravity_alignment");
  }
  if (const Json* v = evidence("up", "from")) {
    file.leg_frame.gravity_from = reader.String(*v, "leg_frame.up.from");
  }
}

}  // namespace

CalibrationFile ParseCalibrationJson(std::string_view text, const std::string& name) {
  const CalibrationReader reader(name, CalibrationReader::Errors::kInput, text);
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    reader.Fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) reader.Fail("", "a calibration must be a JSON object");
  CalibrationFile file;
  file.path = name;
  const Json& observable = reader.Member(root, "", "offset_observable");
  if (!observable.is_boolean()) reader.Fail("offset_observable", "must be true or false");
  file.offset_observable = observable.get<bool>();
  const RecordedInput input = ReadInputJson(reader, root);
  file.read = input.read;
  file.recording = input.recording;
  if (!file.offset_observable) {
    if (root.contains("unobservable_reason")) {
      file.unobservable_reason = reader.String(root["unobservable_reason"], "unobservable_reason");
    }
    return file;
  }
  ReadOffset(reader, root, file);
  ReadSteps(reader, root, file);
  ReadBias(reader, root, file);
  ReadLegFrame(reader, root, file);
  return file;
}

CalibrationFile LoadCalibrationJson(const std::string& path) {
  return ParseCalibrationJson(ReadJsonFileText(path, "calibration file"), path);
}

}  // namespace shankcal
