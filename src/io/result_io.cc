#include "shankcal/result_io.h"

#include <nlohmann/json.hpp>

#include "io/input_json.h"
#include "io/text_format.h"
#include "shankcal/angles.h"
#include "shankcal/output_files.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal {
namespace {

nlohmann::json VectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json MatrixJson(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(VectorJson(m.row(i).transpose()));
  return rows;
}

// "leg_frame" (README, "OUT.json"): the turn and tilt that apply uses, and the evidence.
nlohmann::json LegFrameJson(const LegFrame& frame) {
  return {{"model", "leg_from_sensor(t) = turn R_y(offset(t))^T R_x(tilt)"},
          {"turn", MatrixJson(frame.Turn())},
          {"turn_name", frame.TurnName()},
          {"tilt_deg", frame.tilt_rad * kRadToDeg},
          {"leg_from_sensor_at_zero_offset", MatrixJson(frame.LegFromSensor(0.0))},
          {"forward",
           {{"resolved", frame.forward_resolved},
            {"swing_skewness", frame.swing_skewness},
            {"walking_blocks", frame.walking_blocks}}},
          {"up",
           {{"resolved", frame.up_resolved},
            {"from", frame.gravity_from},
            {"gravity_alignment", frame.gravity_alignment}}}};
}

}  // namespace

void WriteRecordingCsv(const std::string& path, const Recording& recording) {
  AtomicFileWriter file(path);
  file.Write(recording.has_accel() ? "t,gx,gy,gz,ax,ay,az\n" : "t,gx,gy,gz\n");
  std::string row;
  for (std::size_t k = 0; k < recording.size(); ++k) {
    row.clear();
    AppendFixed(row, recording.t_s[k], 5);
    AppendVector(row, recording.Gyro(k), 7);
    if (recording.has_accel()) AppendVector(row, recording.accel_m_s2[k], 5);
    row.push_back('\n');
    file.Write(row);
  }
  file.Commit();
}

void WriteGridCsv(const std::string& path, const std::vector<GridWindowResult>& grid) {
  AtomicFileWriter file(path);
  file.Write("t,grid_deg,stl_min_rad,stl_mean_rad\n");
  std::string row;
  for (const GridWindowResult& window : grid) {
    row.clear();
    AppendFixed(row, window.t_center_s, 4);
    row.push_back(',');
    AppendFixed(row, window.grid_deg, 0);
    row.push_back(',');
    AppendFixed(row, window.stl_min_rad, 7);
    row.push_back(',');
    AppendFixed(row, window.stl_mean_rad, 7);
    row.push_back('\n');
    file.Write(row);
  }
  file.Commit();
}

std::string CalibrationJson(const CalibrationResult& result, const CalibrationOptions& options,
                            const RunInfo& run) {
  using nlohmann::json;
  json out;
  out["shankcal_version"] = SHANKCAL_VERSION;
  out["input"] = InputJson(run);
  out["options"] = {
      {"window_s", options.windows.length_s},
      {"gap_factor", options.windows.gap_factor},
      {"knot_spacing_s", options.knot_spacing_s},
      {"offset_random_walk_deg_sqrt_h", options.offset_random_walk_deg_sqrt_h},
      {"bias_model", options.bias_model == BiasModel::kConstant ? "constant" : "spline"},
      {"bias_knot_spacing_s", options.bias_knot_spacing_s},
      {"bias_random_walk_deg_s_sqrt_h", options.bias_random_walk_deg_s_sqrt_h},
      {"bias_prior_deg_s", options.bias_prior_deg_s},
      {"smoothing_deg_s", options.smoothing_deg_s},
      {"rest_spread_max_deg_s", options.rest_spread_max_deg_s},
      {"min_single_axis_score", options.min_single_axis_score},
      {"min_motion_deg", options.min_motion_deg},
      {"outlier_threshold", options.outlier_threshold},
      {"detect_steps", options.detect_steps},
      {"min_step_deg", options.min_step_deg},
      // Every other option that can change a result, so that --options-from reproduces
      // the run (src/io/options_json.cc reads them back); threads and verbose cannot.
      {"window_min_fraction", options.windows.min_fraction},
      {"rest_mean_max_deg_s", options.rest_mean_max_deg_s},
      {"rest_axis_spread_max_deg_s", options.rest_axis_spread_max_deg_s},
      {"quiet_axis_spread_max_deg_s", options.quiet_axis_spread_max_deg_s},
      {"quiet_min_pause_s", options.quiet_min_pause_s},
      {"consistency_half_span_s", options.consistency_half_span_s},
      {"consistency_max_deg", options.consistency_max_deg},
      {"step_window_count", options.step_window_count},
      {"min_informative_windows", options.min_informative_windows},
      {"max_reweightings", options.max_reweightings},
      {"compute_covariance", options.compute_covariance},
      {"estimate_tilt", options.estimate_tilt},
      {"offset_drift_prior_deg_per_h", options.offset_drift_prior_deg_per_h}};
  out["offset_observable"] = result.offset_observable;
  out["windows"] = {{"total", result.windows.size()},
                    {"rest", result.rest_windows},
                    {"quiet", result.quiet_windows},
                    {"informative", result.informative_windows},
                    {"used", result.used_windows},
                    {"saturated", result.saturated_windows},
                    {"rejected", result.informative_windows - result.used_windows},
                    {"gaps", result.gap_count}};
  if (!result.offset_observable) {
    out["unobservable_reason"] = result.unobservable_reason;
    return out.dump(2) + "\n";
  }
  out["bias_rad_s"] = VectorJson(result.bias_mean_rad_s);
  out["bias_sigma_rad_s"] = VectorJson(result.bias_sigma_rad_s);
  out["bias_source"] = {result.bias_source[0], result.bias_source[1], result.bias_source[2]};
  out["bias_model"] = result.bias_model == BiasModel::kConstant ? "constant" : "spline";
  // x and z, the flexion axis' plane: "rest" or "quiet" when both come from it.
  out["bias_along_axis_from"] =
      result.bias_source[0] == result.bias_source[2] ? result.bias_source[0] : "prior";
  if (result.bias_model == BiasModel::kSpline) {
    const auto& spline = result.bias_spline_rad_s;
    json knots = json::array(), times = json::array();
    for (int j = 0; j < spline.knot_count(); ++j) {
      knots.push_back(VectorJson(spline.knots()[j]));
      times.push_back(NsToSeconds(spline.knot_time_ns(j)));
    }
    out["bias_spline"] = {{"knot_spacing_s", NsToSeconds(spline.spacing_ns())},
                          {"start_s", NsToSeconds(spline.start_ns())},
                          {"knot_times_s", times},
                          {"knots_rad_s", knots}};
  }
  json segments = json::array();
  for (const OffsetSegment& segment : result.offset) {
    const auto& spline = segment.spline_rad;
    json knots = json::array(), times = json::array();
    for (int j = 0; j < spline.knot_count(); ++j) {
      knots.push_back(spline.knots()[j][0] * kRadToDeg);
      times.push_back(NsToSeconds(spline.knot_time_ns(j)));
    }
    segments.push_back({{"t_begin_s", segment.t_begin_s},
                        {"t_end_s", segment.t_end_s},
                        {"start_s", NsToSeconds(spline.start_ns())},
                        {"knot_times_s", times},
                        {"knots_deg", knots},
                        {"knot_sigma_deg", segment.knot_sigma_deg}});
  }
  out["offset"] = {{"model", "uniform cubic B-spline, one per segment between re-seat steps"},
                   {"knot_spacing_s", options.knot_spacing_s},
                   {"drift_deg_per_h", result.offset_drift_deg_per_h},
                   {"segments", segments}};
  json steps = json::array();
  for (const ReseatStep& step : result.steps) {
    steps.push_back({{"t_s", step.t_s},
                     {"size_deg", step.size_deg},
                     {"sigma_deg", step.sigma_deg},
                     {"pause_begin_s", step.pause_begin_s},
                     {"pause_end_s", step.pause_end_s}});
  }
  out["steps"] = steps;
  out["leg_frame"] = LegFrameJson(result.leg_frame);
  out["tilt"] = {{"estimated", result.tilt.estimated},
                 {"tilt_deg", result.tilt.tilt_deg},
                 {"window_median_deg", result.tilt.window_median_deg},
                 {"window_mad_deg", result.tilt.window_mad_deg},
                 {"windows", result.tilt.windows}};
  json spans = json::array();
  for (const auto& span : result.cross_check.disagreeing_spans) {
    spans.push_back({{"t_begin_s", span.t_begin_s},
                     {"t_end_s", span.t_end_s},
                     {"median_difference_deg", span.median_difference_deg}});
  }
  out["cross_check"] = {{"within_5deg_fraction", result.cross_check.within_5deg_fraction},
                        {"median_difference_deg", result.cross_check.median_difference_deg},
                        {"disagreeing_spans", spans},
                        {"systematic_disagreement", result.cross_check.systematic_disagreement},
                        {"warning", result.cross_check.warning}};
  const SolverReport& solver = result.solver;
  out["solver"] = {{"reweightings", solver.reweightings},
                   {"extrapolations", solver.extrapolations},
                   {"iterations", solver.ceres_iterations},
                   {"initial_cost", solver.initial_cost},
                   {"final_cost", solver.final_cost},
                   {"termination", solver.termination},
                   {"converged", solver.converged},
                   {"variance_factor", solver.variance_factor},
                   {"covariance_inflation", solver.covariance_inflation},
                   {"bout_sigma_deg", solver.bout_sigma_deg},
                   {"time_s", solver.time_s}};
  return out.dump(2) + "\n";
}

void WriteCalibrationJson(const std::string& path, const CalibrationResult& result,
                          const CalibrationOptions& options, const RunInfo& run) {
  AtomicFileWriter file(path);
  file.Write(CalibrationJson(result, options, run));
  file.Commit();
}

void WriteOffsetCsv(const std::string& path, const CalibrationResult& result) {
  AtomicFileWriter file(path);
  file.Write("t,offset_deg,sigma_deg,grid_deg,weight,used,role,bx,by,bz\n");
  std::string row;
  for (const WindowEstimate& window : result.windows) {
    row.clear();
    AppendFixed(row, window.t_center_s, 4);
    row.push_back(',');
    if (result.offset_observable) AppendFixed(row, window.offset_deg, 4);
    row.push_back(',');
    if (result.offset_observable) AppendFixed(row, window.sigma_deg, 4);
    row.push_back(',');
    if (window.grid_deg) row.append(std::to_string(*window.grid_deg));
    row.push_back(',');
    AppendFixed(row, window.weight, 4);
    row.append(window.used() ? ",1," : ",0,");
    row.append(WindowRoleLabel(window.role));
    if (result.offset_observable) {
      AppendVector(row, window.bias_rad_s, 8);
    } else {
      row.append(",,,");
    }
    row.push_back('\n');
    file.Write(row);
  }
  file.Commit();
}

}  // namespace shankcal
