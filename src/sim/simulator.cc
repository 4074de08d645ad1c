// Synthetic shank gyro recordings with known truth: the driver behind SimulateGait.
//
// The parts, each in its own file in src/sim/:
//   random.h           reproducible random streams, one per purpose;
//   gait_plan.h        the schedule (given, or a drawn daily life) as timed bouts with
//                      motion targets and headings;
//   stride_template.h  the sagittal swing over one stride;
//   motion_model.h     world_from_band(t) of gait model A: the shank's motion, the
//                      frames, and why the truth offset is the angle the STL finds;
//   gait_model_b.h     gait model B, for testing: phase-locked, coning off-axis motion
//                      and heading drift, and why its truth offset is tilted;
//   mounting_offset.h  theta(t): drift and re-seats;
//   error_models.h     the gyro bias and the white noise;
//   sim_math.h         rotations, Exp/Log on SO(3), smooth steps.
//
// Model
// -----
// Sensor S sits in the band B at the mounting offset: sensor_from_band = R_y(theta), so
// the flexion axis reads u(theta) in S.
//
//   world_from_sensor(t) = world_from_band(t) * R_y(theta(t))^T
//
// Every sample time gets its orientation, and the gyro sample is the constant body
// rate that carries one orientation to the next, w_k = Log(S_k^T S_{k+1}) / dt_k, so
// R_{k+1} = R_k Exp(w_k dt_k) holds exactly (the design's integration model), re-seats
// of theta included. Then the bias and white noise are added.
//
// Truth
// -----
// Model A ("gait_model": "a", the default): TRUTH offset_deg is theta(t) itself: the gait
// is designed so that the offset that the STL criterion finds in level walking is the
// mounting angle (motion_model.h, "Why the truth offset is theta(t) itself").
// Model B ("b", gait_model_b.h): its phase-locked off-axis motion tilts the functional
// swing axis by a small angle c, so TRUTH offset_deg is theta(t) + c, with c computed
// here from a long noise-free level walk of model B (FunctionalAxisTiltDeg).
// The bias column is the bias model's value, for either model.

#include "shankcal/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include "shankcal/angles.h"
#include "shankcal/stl.h"
#include "shankcal/windows.h"
#include "sim/error_models.h"
#include "sim/gait_model_b.h"
#include "sim/gait_plan.h"
#include "sim/motion_model.h"
#include "sim/mounting_offset.h"
#include "sim/random.h"
#include "sim/sim_math.h"

namespace shankcal {
namespace {

using sim::BiasModel;
using sim::BoutPlan;
using sim::BuildPlan;
using sim::DrawDailySchedule;
using sim::LogSO3;
using sim::MotionModel;
using sim::OffsetModel;
using sim::Random;
using sim::RotY;
using sim::Stream;
using sim::WhiteNoise;

constexpr double kGravity_m_s2 = 9.81;
constexpr double kTruthRate_hz = 10.0;  // TRUTH rows every 0.1 s

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("GaitScenario: " + what);
}

void ValidateScenario(const GaitScenario& s) {
  Require(std::isfinite(s.sample_rate_hz) && s.sample_rate_hz > 0.0 &&
              s.sample_rate_hz <= 10000.0,
          "sample_rate_hz must be in (0, 10000]");
  Require(std::isfinite(s.hours) && s.hours >= 0.0 && s.hours <= 72.0,
          "hours must be in [0, 72]");
  Require(s.hours > 0.0 || !s.bouts.empty(), "needs bouts, or hours > 0");
  for (std::size_t i = 0; i < s.bouts.size(); ++i) {
    const ActivityBout& b = s.bouts[i];
    const std::string where = "bouts[" + std::to_string(i) + "].";
    Require(std::isfinite(b.duration_s) && b.duration_s > 0.0,
            where + "duration_s must be > 0");
    Require(std::isfinite(b.speed_m_s) && b.speed_m_s > 0.0 && b.speed_m_s <= 3.0,
            where + "speed_m_s must be in (0, 3]");
    Require(b.activity != Activity::kCurve ||
                (std::isfinite(b.curve_radius_m) && std::abs(b.curve_radius_m) >= 1.0),
            where + "curve_radius_m must be at least 1 m in magnitude");
  }
  Require(s.reseat_steps >= 0, "reseat_steps must be >= 0");
  Require(std::isfinite(s.offset_initial_deg) &&
              std::isfinite(s.offset_drift_deg_per_h) && std::isfinite(s.reseat_step_deg),
          "offset fields must be finite");
  Require(s.bias_initial_deg_s >= 0.0 && s.bias_drift_deg_s >= 0.0 &&
              s.noise_density_deg_s >= 0.0 && s.accel_noise_m_s2 >= 0.0,
          "bias and noise magnitudes must be >= 0");
  Require(s.stride_variability >= 0.0 && s.stride_variability <= 0.5,
          "stride_variability must be in [0, 0.5]");
  Require(s.off_axis_amplitude_deg_s >= 0.0 && s.wobble_amplitude_deg_s >= 0.0 &&
              s.heel_strike_shock_deg_s >= 0.0 && s.fidget_amplitude_deg_s >= 0.0,
          "motion amplitudes must be >= 0");
  Require(
      std::isfinite(s.stairs_axis_tilt_deg) && std::abs(s.stairs_axis_tilt_deg) <= 60.0,
      "stairs_axis_tilt_deg must be within +-60");
  Require(s.turn_angle_min_deg >= 0.0 && s.turn_angle_min_deg <= s.turn_angle_max_deg &&
              s.turn_angle_max_deg <= 360.0,
          "turn angles need 0 <= turn_angle_min_deg <= turn_angle_max_deg <= 360");
  Require(s.sitting_probability >= 0.0 && s.sitting_probability <= 1.0,
          "sitting_probability must be in [0, 1]");
  Require(s.gait_model == "a" || s.gait_model == "b", "gait_model must be \"a\" or \"b\"");
  Require(std::isfinite(s.gait_b_heading_drift_deg_s) &&
              std::abs(s.gait_b_heading_drift_deg_s) <= 30.0 &&
              std::isfinite(s.gait_b_axial_coupling_deg) &&
              std::abs(s.gait_b_axial_coupling_deg) <= 30.0 &&
              std::isfinite(s.gait_b_abduction_coupling_deg) &&
              std::abs(s.gait_b_abduction_coupling_deg) <= 30.0,
          "gait_b_* fields must be within +-30");
}

}  // namespace

const char* ActivityLabel(Activity activity) {
  switch (activity) {
    case Activity::kWalk:
      return "walk";
    case Activity::kCurve:
      return "curve";
    case Activity::kTurn:
      return "turn";
    case Activity::kStairsUp:
      return "stairs_up";
    case Activity::kStairsDown:
      return "stairs_down";
    case Activity::kRest:
      return "rest";
    case Activity::kFidget:
      return "fidget";
  }
  return "unknown";
}

namespace {

// The samples and the truth rows, driven by one motion model (MotionModel for "a",
// GaitModelB for "b"). TRUTH offset_deg here is theta(t); SimulateGait adds model B's
// tilt.
template <typename Motion>
Simulation SimulateWith(const GaitScenario& scenario, const std::vector<BoutPlan>& plan,
                        const OffsetModel& offset, const BiasModel& bias, WhiteNoise& noise,
                        Motion& motion) {
  const double rate_hz = scenario.sample_rate_hz;
  const double duration_s = plan.back().end_s;
  const std::size_t n = static_cast<std::size_t>(std::floor(duration_s * rate_hz + 1e-6));
  Simulation sim;
  Recording& rec = sim.recording;
  rec.source = "simulated:" + scenario.name;
  rec.t_s.resize(n);
  rec.gyro_rad_s.resize(n);
  rec.accel_m_s2.resize(n);

  const double gyro_noise_rad_s = scenario.noise_density_deg_s * kDegToRad;
  const double accel_noise = scenario.accel_noise_m_s2;
  const Eigen::Vector3d up_world(0.0, kGravity_m_s2, 0.0);  // specific force at rest
  // Sensor position from the knee, sensor frame: on the outside of the upper shank.
  const Eigen::Vector3d sensor_from_knee_m(0.0, -0.12, 0.0);

  double offset_rad = offset.OffsetRad(0.0);
  Eigen::Matrix3d world_from_sensor = motion.Advance(0.0) * RotY(offset_rad).transpose();
  double gait_weight = motion.gait_weight();
  Eigen::Vector3d previous_rate = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const double t_next = static_cast<double>(k + 1) / rate_hz;
    const double next_offset_rad = offset.OffsetRad(t_next);
    const Eigen::Matrix3d next_world_from_sensor =
        motion.Advance(t_next) * RotY(next_offset_rad).transpose();
    const double dt = t_next - t;
    const Eigen::Vector3d rate =
        LogSO3(world_from_sensor.transpose() * next_world_from_sensor) / dt;

    rec.t_s[k] = t;
    rec.gyro_rad_s[k] = rate + bias.BiasRadS(t) + noise.Draw(gyro_noise_rad_s);

    // Rough specific force: gravity, the shank's rotation about the knee (tangential
    // and centripetal), and the heel-strike spike along the shank.
    const Eigen::Vector3d rate_change =
        k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d((rate - previous_rate) / dt);
    Eigen::Vector3d accel = world_from_sensor.transpose() * up_world +
                            rate_change.cross(sensor_from_knee_m) +
                            rate.cross(rate.cross(sensor_from_knee_m));
    accel.y() += motion.HeelStrikeSpike(t) * std::min(gait_weight, 1.0);
    rec.accel_m_s2[k] = accel + noise.Draw(accel_noise);

    previous_rate = rate;
    world_from_sensor = next_world_from_sensor;
    gait_weight = motion.gait_weight();
  }

  // Truth on a 0.1 s grid over the samples' span.
  SimulationTruth& truth = sim.truth;
  const double last_t = n > 0 ? rec.t_s.back() : 0.0;
  const std::size_t truth_n =
      static_cast<std::size_t>(std::floor(last_t * kTruthRate_hz + 1e-9)) + 1;
  truth.t_s.reserve(truth_n);
  truth.offset_deg.reserve(truth_n);
  truth.bias_rad_s.reserve(truth_n);
  truth.activity.reserve(truth_n);
  std::size_t bout = 0;
  for (std::size_t j = 0; j < truth_n; ++j) {
    const double t = static_cast<double>(j) / kTruthRate_hz;
    while (bout + 1 < plan.size() && t >= plan[bout + 1].start_s) ++bout;
    truth.t_s.push_back(t);
    truth.offset_deg.push_back(offset.OffsetRad(t) / kDegToRad);
    truth.bias_rad_s.push_back(bias.BiasRadS(t));
    truth.activity.push_back(plan[bout].activity);
  }
  return sim;
}

bool IsModelB(const GaitScenario& scenario) { return scenario.gait_model == "b"; }

// The recording and truth with TRUTH offset_deg = theta(t) (no tilt added).
Simulation SimulateMounted(const GaitScenario& scenario, std::uint64_t seed) {
  Random plan_rng(seed, Stream::kPlan);
  const std::vector<ActivityBout> bouts =
      scenario.hours > 0.0 ? DrawDailySchedule(scenario.hours, plan_rng) : scenario.bouts;
  const std::vector<BoutPlan> plan = BuildPlan(scenario, bouts, plan_rng);
  const OffsetModel offset(scenario, plan, plan_rng);
  Random bias_rng(seed, Stream::kBias);
  const BiasModel bias(scenario, bias_rng);
  WhiteNoise noise(seed);
  if (IsModelB(scenario)) {
    sim::GaitModelB motion(scenario, plan, seed);
    Simulation result = SimulateWith(scenario, plan, offset, bias, noise, motion);
    result.truth.stride_start_s = motion.stride_start_s();
    return result;
  }
  MotionModel motion(scenario, plan, seed);
  return SimulateWith(scenario, plan, offset, bias, noise, motion);
}

// Model B's functional-axis tilt c, deg (gait_model_b.h, "Why the truth offset is not
// the mount angle"): the minimiser of the summed exact STL of a 600 s noise-free,
// bias-free level walk at theta = 0 and 1.3 m/s, with a fixed seed. The scenario's own
// gait settings (sample rate, amplitudes, variability, drift) are kept.
double FunctionalAxisTiltDeg(const GaitScenario& scenario) {
  constexpr double kWalk_s = 600.0;
  constexpr double kEdge_s = 5.0;  // leave out the gait start and stop
  constexpr std::uint64_t kTiltSeed = 0x7e11u;
  GaitScenario level = scenario;
  level.name = scenario.name + ":tilt";
  level.hours = 0.0;
  ActivityBout walk;
  walk.activity = Activity::kWalk;
  walk.duration_s = kWalk_s;
  walk.speed_m_s = 1.3;
  level.bouts = {walk};
  level.offset_initial_deg = 0.0;
  level.offset_drift_deg_per_h = 0.0;
  level.reseat_steps = 0;
  level.bias_initial_deg_s = 0.0;
  level.bias_drift_deg_s = 0.0;
  level.noise_density_deg_s = 0.0;
  level.accel_noise_m_s2 = 0.0;
  const Recording rec = SimulateMounted(level, kTiltSeed).recording;
  std::vector<Window> windows;
  for (const Window& w : SegmentIntoWindows(rec.t_s, WindowOptions{}).windows) {
    if (w.t_start_s >= kEdge_s && w.t_end_s <= kWalk_s - kEdge_s) windows.push_back(w);
  }
  auto summed_stl = [&](double theta_deg) {
    double sum = 0.0;
    for (const Window& w : windows) sum += WindowStlRad(rec, w, theta_deg * kDegToRad);
    return sum;
  };
  // Sweep, then refine around the best step twice.
  double best_deg = 0.0;
  double step_deg = 0.25;
  double lo_deg = -20.0, hi_deg = 20.0;
  for (int pass = 0; pass < 3; ++pass) {
    double best_stl = std::numeric_limits<double>::infinity();
    const int steps = static_cast<int>(std::lround((hi_deg - lo_deg) / step_deg));
    for (int i = 0; i <= steps; ++i) {
      const double theta_deg = lo_deg + i * step_deg;
      const double stl = summed_stl(theta_deg);
      if (stl < best_stl) {
        best_stl = stl;
        best_deg = theta_deg;
      }
    }
    lo_deg = best_deg - step_deg;
    hi_deg = best_deg + step_deg;
    step_deg /= pass == 0 ? 10.0 : 5.0;  // 0.25, 0.025, 0.005 deg
  }
  return best_deg;
}

}  // namespace

Simulation SimulateGait(const GaitScenario& scenario, std::uint64_t seed) {
  ValidateScenario(scenario);
  Simulation sim = SimulateMounted(scenario, seed);
  if (IsModelB(scenario)) {
    const double tilt_deg = FunctionalAxisTiltDeg(scenario);
    sim.truth.functional_axis_tilt_deg = tilt_deg;
    for (double& offset_deg : sim.truth.offset_deg) offset_deg += tilt_deg;
  }
  return sim;
}

}  // namespace shankcal
