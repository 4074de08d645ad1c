// Synthetic shank gyro recordings with known truth.
//
// Model
// -----
// World frame W: y is the vertical (up); heading is a rotation about it. Leg frame L:
// x forward, y along the shank (up), z the flexion axis (pointing to the wearer's
// right, so a positive z rate swings the foot forward). Band frame B: the leg frame
// carried by the soft tissue under the band (heel-strike shock and wobble). Sensor S:
// sensor_from_band = R_y(theta), so the flexion axis reads u(theta) in S.
//
//   world_from_band(t) = R_y(heading) * Q * R_z(flexion) * Q^T * R_x(abduction)
//                        * R_y(axial) * Exp(fidget) * Exp(shock) * Exp(wobble)
//   world_from_sensor(t) = world_from_band(t) * R_y(theta(t))^T
//
// Q = R_y(swing tilt) is the identity on level ground and turns the stair swing axis
// away from the level one. Every sample time gets its orientation, and the gyro sample
// is the constant body rate that carries one orientation to the next,
// w_k = Log(S_k^T S_{k+1}) / dt_k, so R_{k+1} = R_k Exp(w_k dt_k) holds exactly (the
// design's integration model), re-seats of theta included. Then the bias and white
// noise are added.
//
// Why the truth offset is theta(t) itself
// ---------------------------------------
// TRUTH offset_deg is meant to be the offset that the STL criterion finds in level
// walking. The gait is designed so that this is the mounting angle: in level walking
// every off-axis motion is symmetric, in distribution, under the half-turn about the
// flexion axis, (x, y, z) -> (-x, -y, z) in L. That half-turn maps STL(theta + d) onto
// STL(theta - d), so the expected STL is even about theta and the functional swing axis
// is the mount axis. Concretely:
//  - ab/adduction and axial rotation are per-stride Fourier terms (1st and 2nd
//    harmonic of the stride) with zero-mean Gaussian cosine and sine coefficients: a
//    random phase relative to the swing, zero mean over a stride, and an equal chance
//    of either sign. There is deliberately no fixed coupling between axial rotation and
//    swing, which would tilt the functional axis by a few degrees.
//  - heel-strike shock and band wobble turn about axes drawn uniformly on the sphere.
// Each window still sees one draw of these motions, which scatters the per-window
// minimiser (tests/simulator_test.cc measures it); only the median sits on theta.
// Curves, turns and stairs are not level walking: their windows may read otherwise,
// stairs by about stairs_axis_tilt_deg by design.

#include "shankcal/angles.h"
#include "shankcal/simulator.h"

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace shankcal {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kGravity_m_s2 = 9.81;
constexpr double kTruthRate_hz = 10.0;  // TRUTH rows every 0.1 s

// ---- Random numbers ---------------------------------------------------------------
// std::normal_distribution and friends are implementation-defined, so the transforms
// are written out: results depend only on mt19937_64 (fully specified) and libm.

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Independent streams per purpose (schedule, strides, noise, ...), so that changing
// how often one part draws does not reshuffle the others.
enum class Stream : std::uint64_t { kPlan = 1, kStride, kEvent, kNoise, kBias, kSway };

class Random {
 public:
  Random(std::uint64_t seed, Stream stream)
      : engine_(SplitMix64(seed ^ SplitMix64(static_cast<std::uint64_t>(stream)))) {}

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double LogUniform(double lo, double hi) {
    return lo * std::exp(std::log(hi / lo) * Uniform());
  }
  double Sign() { return (engine_() >> 63) != 0 ? 1.0 : -1.0; }
  bool Chance(double probability) { return Uniform() < probability; }

  // Standard normal by the Marsaglia polar method (no trigonometry).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x = 0.0, y = 0.0, r2 = 0.0;
    do {
      x = 2.0 * Uniform() - 1.0;
      y = 2.0 * Uniform() - 1.0;
      r2 = x * x + y * y;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = y * scale;
    has_spare_ = true;
    return x * scale;
  }

  Eigen::Vector3d UnitVector() {
    for (;;) {
      const Eigen::Vector3d v(Normal(), Normal(), Normal());
      const double norm = v.norm();
      if (norm > 1e-6) return v / norm;
    }
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// ---- Small rotation helpers ---------------------------------------------------------

Eigen::Matrix3d RotX(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Eigen::Matrix3d RotY(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Eigen::Matrix3d RotZ(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector) {
  const double angle2 = rotation_vector.squaredNorm();
  double sin_term = 0.0, cos_term = 0.0;  // sin(a)/a and (1 - cos a)/a^2
  if (angle2 < 1e-10) {
    sin_term = 1.0 - angle2 / 6.0;
    cos_term = 0.5 - angle2 / 24.0;
  } else {
    const double angle = std::sqrt(angle2);
    sin_term = std::sin(angle) / angle;
    cos_term = (1.0 - std::cos(angle)) / angle2;
  }
  Eigen::Matrix3d k;
  k << 0, -rotation_vector.z(), rotation_vector.y(), rotation_vector.z(), 0,
      -rotation_vector.x(), -rotation_vector.y(), rotation_vector.x(), 0;
  return Eigen::Matrix3d::Identity() + sin_term * k + cos_term * (k * k);
}

// Rotation vector of r. Accurate for the small per-sample steps it is used on (and for
// any angle short of pi).
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d twice_sin_axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0),
                                       r(1, 0) - r(0, 1));
  const double sin_angle = 0.5 * twice_sin_axis.norm();
  const double cos_angle = 0.5 * (r.trace() - 1.0);
  const double angle = std::atan2(sin_angle, cos_angle);
  const double scale =
      angle < 1e-5 ? 0.5 * (1.0 + angle * angle / 6.0) : 0.5 * angle / sin_angle;
  return scale * twice_sin_axis;
}

// 0 -> 0 and 1 -> 1 with zero first and second derivatives at both ends.
double Smootherstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

double Smoothstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

// ---- Stride templates ---------------------------------------------------------------

// Shape of the shank's sagittal angular rate over one stride (heel strike at phase 0,
// toe-off near 0.6), in fractions of the mid-swing peak: a short dip as the foot lands,
// a slow negative rate while the shank rotates over the stance foot, a faster negative
// trough as the knee flexes before toe-off, and the large positive mid-swing peak.
struct StrideShape {
  double swing_peak_phase;
  double swing_width;      // Gaussian sigma, stride fractions
  double heel_dip;         // fraction of the peak
  double preswing_trough;  // fraction of the peak
  double preswing_phase;
  double preswing_width;
};

constexpr StrideShape kLevelShape{0.80, 0.065, 0.20, 0.40, 0.56, 0.045};
constexpr StrideShape kStairsUpShape{0.82, 0.075, 0.10, 0.30, 0.60, 0.050};
constexpr StrideShape kStairsDownShape{0.78, 0.060, 0.35, 0.50, 0.55, 0.040};

// Sagittal angle over one stride, tabulated once and read by cubic Hermite
// interpolation (C1, so the derived rate has no steps). Units: the peak of
// d(angle)/d(phase) is 1, so angle * peak_rate / cadence is an angle in radians whose
// rate peaks at peak_rate.
class StrideTemplate {
 public:
  explicit StrideTemplate(const StrideShape& shape) {
    // The rate on a fine grid, made zero-mean by the stance level (the shank angle is
    // periodic), then integrated with the trapezoid rule, which closes exactly.
    constexpr int kFine = kNodes * kRefine;
    std::vector<double> swing(kFine), dip(kFine), trough(kFine), stance(kFine);
    double swing_sum = 0, dip_sum = 0, trough_sum = 0, stance_sum = 0;
    for (int i = 0; i < kFine; ++i) {
      const double p = static_cast<double>(i) / kFine;
      swing[i] = PeriodicGaussian(p, shape.swing_peak_phase, shape.swing_width);
      dip[i] = PeriodicGaussian(p, 0.02, 0.015);
      trough[i] = PeriodicGaussian(p, shape.preswing_phase, shape.preswing_width);
      stance[i] = Smoothstep((p - 0.02) / 0.06) *
                  (1.0 - Smoothstep((p - shape.preswing_phase + 0.03) / 0.06));
      swing_sum += swing[i];
      dip_sum += dip[i];
      trough_sum += trough[i];
      stance_sum += stance[i];
    }
    const double stance_level =
        (swing_sum - shape.heel_dip * dip_sum - shape.preswing_trough * trough_sum) /
        stance_sum;
    std::vector<double> rate(kFine);
    double max_rate = 0.0;
    for (int i = 0; i < kFine; ++i) {
      rate[i] = swing[i] - shape.heel_dip * dip[i] - shape.preswing_trough * trough[i] -
                stance_level * stance[i];
      max_rate = std::max(max_rate, rate[i]);
    }
    double mean_rate = 0.0;
    for (double r : rate) mean_rate += r;
    mean_rate /= kFine;
    std::vector<double> angle(kFine + 1, 0.0);
    const double step = 1.0 / kFine;
    for (int i = 0; i < kFine; ++i) {
      const double r0 = rate[i] - mean_rate, r1 = rate[(i + 1) % kFine] - mean_rate;
      angle[i + 1] = angle[i] + 0.5 * (r0 + r1) * step;
    }
    double mean_angle = 0.0;
    for (int i = 0; i < kFine; ++i) mean_angle += angle[i];
    mean_angle /= kFine;
    for (int node = 0; node <= kNodes; ++node) {
      const int i = (node * kRefine) % kFine;
      angle_[node] = (angle[i] - mean_angle) / max_rate;
      rate_[node] = (rate[i] - mean_rate) / max_rate;
    }
  }

  double Angle(double phase) const {
    const double x = (phase - std::floor(phase)) * kNodes;
    const int i = std::min(static_cast<int>(x), kNodes - 1);
    const double s = x - i, h = 1.0 / kNodes;
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * angle_[i] + (s3 - 2 * s2 + s) * h * rate_[i] +
           (-2 * s3 + 3 * s2) * angle_[i + 1] + (s3 - s2) * h * rate_[i + 1];
  }

 private:
  static constexpr int kNodes = 512;
  static constexpr int kRefine = 16;

  static double PeriodicGaussian(double p, double mean, double sigma) {
    double sum = 0.0;
    for (int wrap = -1; wrap <= 1; ++wrap) {
      const double z = (p - mean + wrap) / sigma;
      sum += std::exp(-0.5 * z * z);
    }
    return sum;
  }

  std::array<double, kNodes + 1> angle_{};
  std::array<double, kNodes + 1> rate_{};
};

// Walking speed -> stride frequency and mid-swing peak rate of the shank.
double CadenceHz(double speed_m_s) {
  return std::clamp(0.8 + 0.3 * (speed_m_s - 0.8), 0.6, 1.25);
}
double PeakSwingRateRadS(double speed_m_s) {
  return std::clamp(300.0 + 100.0 * (speed_m_s - 0.8), 220.0, 470.0) * kDegToRad;
}

// ---- The plan: bouts with their motion targets ------------------------------------

// Everything that is blended smoothly across bout boundaries. Gait fields of non-gait
// bouts copy a neighbouring gait bout, so that only `gait` ramps at a gait start/stop.
struct MotionTargets {
  double gait = 0.0;  // 1 while stepping
  double cadence_hz = 0.9;
  double peak_rate_rad_s = 0.0;
  double level_mix = 1.0, up_mix = 0.0, down_mix = 0.0;  // stride template weights
  double swing_tilt_rad = 0.0;
  double off_axis_scale = 1.0;
  double flexion_rad = 0.0, abduction_rad = 0.0, axial_rad = 0.0;  // posture
  double sway_rad = 0.0;

  void AddScaled(const MotionTargets& o, double w) {
    gait += w * o.gait;
    cadence_hz += w * o.cadence_hz;
    peak_rate_rad_s += w * o.peak_rate_rad_s;
    level_mix += w * o.level_mix;
    up_mix += w * o.up_mix;
    down_mix += w * o.down_mix;
    swing_tilt_rad += w * o.swing_tilt_rad;
    off_axis_scale += w * o.off_axis_scale;
    flexion_rad += w * o.flexion_rad;
    abduction_rad += w * o.abduction_rad;
    axial_rad += w * o.axial_rad;
    sway_rad += w * o.sway_rad;
  }
  void CopyGaitFields(const MotionTargets& o) {
    cadence_hz = o.cadence_hz;
    peak_rate_rad_s = o.peak_rate_rad_s;
    level_mix = o.level_mix;
    up_mix = o.up_mix;
    down_mix = o.down_mix;
    swing_tilt_rad = o.swing_tilt_rad;
    off_axis_scale = o.off_axis_scale;
  }
};

// Targets with every field zero, to accumulate weighted sums into.
MotionTargets ZeroTargets() {
  MotionTargets z;
  z.cadence_hz = z.level_mix = z.off_axis_scale = 0.0;
  return z;
}

struct FidgetComponent {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double frequency_hz = 1.0;
  double angle_rad = 0.0;  // rate amplitude / (2 pi f)
  double phase_rad = 0.0;
};

struct BoutPlan {
  Activity activity = Activity::kWalk;
  double start_s = 0.0, end_s = 0.0;
  double speed_m_s = 1.3;
  MotionTargets targets;
  // Transition widths at the start and end boundary; 0 means a hard edge (first start,
  // last end: never crossed).
  double blend_start_s = 0.0, blend_end_s = 0.0;
  double heading_start_rad = 0.0;
  double turn_rad = 0.0;          // kTurn: total heading change
  double curve_rate_rad_s = 0.0;  // kCurve: heading rate, speed / radius
  std::array<FidgetComponent, 3> fidget{};

  double duration_s() const { return end_s - start_s; }
};

bool IsGait(Activity a) {
  return a == Activity::kWalk || a == Activity::kCurve || a == Activity::kTurn ||
         a == Activity::kStairsUp || a == Activity::kStairsDown;
}

// Integral of a trapezoid profile (linear ramps of `ramp_s` at both ends, 1 between)
// from 0 to tau over a bout of `duration_s`: curves ease in and out.
double RampedTime(double tau, double duration_s, double ramp_s) {
  tau = std::clamp(tau, 0.0, duration_s);
  if (ramp_s <= 0.0) return tau;
  if (tau < ramp_s) return tau * tau / (2.0 * ramp_s);
  if (tau <= duration_s - ramp_s) return tau - 0.5 * ramp_s;
  const double left = duration_s - tau;
  return duration_s - ramp_s - left * left / (2.0 * ramp_s);
}

double CurveRamp(double duration_s) { return std::min(2.0, 0.25 * duration_s); }

// Heading change accumulated from the bout's start to tau seconds into it.
double HeadingWithin(const BoutPlan& bout, double tau) {
  switch (bout.activity) {
    case Activity::kTurn:
      return bout.turn_rad * Smootherstep(tau / bout.duration_s());
    case Activity::kCurve:
      return bout.curve_rate_rad_s *
             RampedTime(tau, bout.duration_s(), CurveRamp(bout.duration_s()));
    default:
      return 0.0;
  }
}

double TransitionWidth(Activity a, Activity b) {
  if (IsGait(a) != IsGait(b)) return 2.0;  // gait initiation / termination
  if (IsGait(a)) return 1.0;               // one gait type into another
  return 1.5;                              // sit-stand, start/stop fidgeting
}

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
}

// A daily-life schedule of `hours`: walking episodes (30 s - 10 min of straight walking,
// gentle curves, sharp turns and sometimes a flight of stairs) between rest bouts
// (1-20 min, sometimes broken by 10-60 s of fidgeting). Rest lengths are steered so
// that walking-type activity takes about 30% of the day.
std::vector<ActivityBout> DrawDailySchedule(double hours, Random& rng) {
  const double total_s = hours * 3600.0;
  constexpr double kTargetWalkingFraction = 0.30;
  std::vector<ActivityBout> bouts;
  double t = 0.0, walking_s = 0.0;
  auto add = [&](Activity activity, double duration_s, double speed_m_s,
                 double radius_m) {
    ActivityBout b;
    b.activity = activity;
    b.duration_s = duration_s;
    b.speed_m_s = speed_m_s;
    b.curve_radius_m = radius_m;
    bouts.push_back(b);
    t += duration_s;
    if (IsGait(activity)) walking_s += duration_s;
  };
  auto rest_length = [&](double lo_s, double hi_s) {
    double d = rng.LogUniform(lo_s, hi_s);
    const double fraction = t > 0.0 ? walking_s / t : kTargetWalkingFraction;
    d *= std::exp(3.0 * (fraction - kTargetWalkingFraction) / kTargetWalkingFraction);
    return std::clamp(d, lo_s, hi_s);
  };

  add(Activity::kRest, rng.Uniform(60.0, 180.0), 1.3, 65.0);  // putting the band on
  while (t < total_s) {
    // One walking episode at a typical speed for this errand.
    const double episode_s = rng.LogUniform(30.0, 600.0);
    const double episode_speed = rng.Uniform(0.8, 1.8);
    const double episode_end = t + episode_s;
    bool had_stairs = false;
    Activity previous = Activity::kRest;
    while (t < episode_end && t < total_s) {
      const double speed = std::clamp(episode_speed + 0.08 * rng.Normal(), 0.6, 2.0);
      const double left_s = episode_end - t;
      const double pick = rng.Uniform();
      if (!had_stairs && pick < 0.12 && left_s > 20.0) {
        had_stairs = true;
        add(rng.Chance(0.5) ? Activity::kStairsUp : Activity::kStairsDown,
            rng.Uniform(10.0, 40.0), std::min(speed, 1.2), 65.0);
      } else if (pick < 0.35) {
        add(Activity::kCurve, std::min(left_s, rng.Uniform(10.0, 60.0)) + 2.0, speed,
            rng.Sign() * rng.LogUniform(15.0, 100.0));
      } else if (pick < 0.55 && IsGait(previous) && previous != Activity::kTurn) {
        add(Activity::kTurn, rng.Uniform(1.0, 2.0), speed, 65.0);
      } else {
        add(Activity::kWalk, std::min(left_s, rng.Uniform(10.0, 90.0)) + 2.0, speed,
            65.0);
      }
      previous = bouts.back().activity;
    }
    if (t >= total_s) break;
    add(Activity::kRest, rest_length(60.0, 1200.0), 1.3, 65.0);
    if (t < total_s && rng.Chance(0.35)) {
      add(Activity::kFidget, rng.Uniform(10.0, 60.0), 1.3, 65.0);
      if (t < total_s) add(Activity::kRest, rest_length(60.0, 600.0), 1.3, 65.0);
    }
  }
  // Cut the day at `hours`; a sliver left at the end joins the bout before it.
  double excess_s = t - total_s;
  while (excess_s > 0.0 && !bouts.empty()) {
    const double cut = std::min(excess_s, bouts.back().duration_s);
    bouts.back().duration_s -= cut;
    excess_s -= cut;
    if (bouts.back().duration_s < 3.0 && bouts.size() > 1) {
      const double sliver = bouts.back().duration_s;
      bouts.pop_back();
      bouts.back().duration_s += sliver;
    }
  }
  return bouts;
}

// Turns the scenario's bouts into timed plans with motion targets and headings.
std::vector<BoutPlan> BuildPlan(const GaitScenario& scenario,
                                const std::vector<ActivityBout>& bouts, Random& rng) {
  const double tilt_rad = scenario.stairs_axis_tilt_deg * kDegToRad;
  std::vector<BoutPlan> plan;
  plan.reserve(bouts.size());
  double t = 0.0;
  MotionTargets last_rest_posture = ZeroTargets();  // standing upright
  for (const ActivityBout& b : bouts) {
    BoutPlan p;
    p.activity = b.activity;
    p.start_s = t;
    t += b.duration_s;
    p.end_s = t;
    p.speed_m_s = b.speed_m_s;
    MotionTargets& m = p.targets;
    m = ZeroTargets();
    if (IsGait(b.activity)) {
      m.gait = 1.0;
      m.cadence_hz = CadenceHz(b.speed_m_s);
      m.peak_rate_rad_s = PeakSwingRateRadS(b.speed_m_s);
      m.level_mix = 1.0;
      m.off_axis_scale = 1.0;
      m.flexion_rad = -5.0 * kDegToRad;  // the shank leans back on average in gait
      switch (b.activity) {
        case Activity::kTurn:
          m.cadence_hz *= 0.95;
          m.peak_rate_rad_s *= 0.8;
          m.off_axis_scale = 1.5;
          p.turn_rad =
              rng.Sign() *
              rng.Uniform(scenario.turn_angle_min_deg, scenario.turn_angle_max_deg) *
              kDegToRad;
          break;
        case Activity::kCurve:
          p.curve_rate_rad_s = b.speed_m_s / b.curve_radius_m;
          break;
        case Activity::kStairsUp:
        case Activity::kStairsDown: {
          const bool up = b.activity == Activity::kStairsUp;
          m.cadence_hz *= up ? 0.9 : 0.95;
          m.peak_rate_rad_s *= up ? 0.85 : 0.95;
          m.level_mix = 0.0;
          (up ? m.up_mix : m.down_mix) = 1.0;
          // The wearer's stair habit (toe-out) turns the swing axis the same way on
          // every flight, by about stairs_axis_tilt_deg.
          m.swing_tilt_rad = tilt_rad * rng.Uniform(0.8, 1.2);
          m.off_axis_scale = 1.3;
          break;
        }
        default:
          break;
      }
    } else if (b.activity == Activity::kRest) {
      if (rng.Chance(scenario.sitting_probability)) {
        m.flexion_rad = rng.Uniform(5.0, 25.0) * kDegToRad;  // foot ahead of the knee
        m.abduction_rad = 4.0 * kDegToRad * rng.Normal();
        m.axial_rad = 10.0 * kDegToRad * rng.Normal();
        m.sway_rad = 0.1 * kDegToRad;
      } else {
        m.flexion_rad = 2.0 * kDegToRad * rng.Normal();
        m.abduction_rad = 1.0 * kDegToRad * rng.Normal();
        m.axial_rad = 3.0 * kDegToRad * rng.Normal();
        m.sway_rad = 0.3 * kDegToRad;  // postural sway
      }
      last_rest_posture = m;
    } else {  // kFidget: restless leg in the posture of the rest before it
      m.flexion_rad = last_rest_posture.flexion_rad;
      m.abduction_rad = last_rest_posture.abduction_rad;
      m.axial_rad = last_rest_posture.axial_rad;
      m.sway_rad = last_rest_posture.sway_rad;
      for (FidgetComponent& c : p.fidget) {
        c.axis = rng.UnitVector();
        c.frequency_hz = rng.Uniform(0.5, 3.0);
        c.angle_rad = scenario.fidget_amplitude_deg_s * kDegToRad *
                      rng.Uniform(0.5, 1.5) / (kTwoPi * c.frequency_hz);
        c.phase_rad = rng.Uniform(0.0, kTwoPi);
      }
    }
    plan.push_back(p);
  }

  // Non-gait bouts carry the gait fields of the nearest gait bout before (else after).
  const MotionTargets* gait_source = nullptr;
  for (const BoutPlan& p : plan) {
    if (IsGait(p.activity)) {
      gait_source = &p.targets;
      break;
    }
  }
  for (BoutPlan& p : plan) {
    if (IsGait(p.activity)) {
      gait_source = &p.targets;
    } else if (gait_source != nullptr) {
      p.targets.CopyGaitFields(*gait_source);
    } else {
      p.targets.cadence_hz = 0.9;
    }
  }

  for (std::size_t i = 0; i + 1 < plan.size(); ++i) {
    const double width =
        std::min(TransitionWidth(plan[i].activity, plan[i + 1].activity),
                 0.5 * std::min(plan[i].duration_s(), plan[i + 1].duration_s()));
    plan[i].blend_end_s = width;
    plan[i + 1].blend_start_s = width;
  }
  double heading = 0.0;
  for (BoutPlan& p : plan) {
    p.heading_start_rad = heading;
    heading = std::remainder(heading + HeadingWithin(p, p.duration_s()), kTwoPi);
  }
  return plan;
}

// ---- Mounting offset and bias -----------------------------------------------------

struct Reseat {
  double time_s;
  double step_rad;
};
constexpr double kReseatDuration_s = 0.5;

class OffsetModel {
 public:
  OffsetModel(const GaitScenario& s, const std::vector<BoutPlan>& plan, Random& rng)
      : initial_rad_(s.offset_initial_deg * kDegToRad),
        drift_rad_s_(s.offset_drift_deg_per_h * kDegToRad / 3600.0) {
    if (s.reseat_steps == 0) return;
    std::vector<std::size_t> rests;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      if (plan[i].activity == Activity::kRest && plan[i].duration_s() >= 4.0) {
        rests.push_back(i);
      }
    }
    if (rests.empty()) {
      throw std::invalid_argument(
          "GaitScenario: reseat_steps > 0 needs a rest bout of at least 4 s");
    }
    // Distinct rest bouts while they last (partial Fisher-Yates), then repeats.
    for (int k = 0; k < s.reseat_steps; ++k) {
      const std::size_t slot = static_cast<std::size_t>(k) % rests.size();
      const std::size_t pick =
          slot + static_cast<std::size_t>(rng.Uniform() *
                                          static_cast<double>(rests.size() - slot));
      std::swap(rests[slot], rests[std::min(pick, rests.size() - 1)]);
      const BoutPlan& bout = plan[rests[slot]];
      // Clear of the transitions at the bout's edges (at most a quarter of the bout).
      const double margin = std::min(0.3 * bout.duration_s(), 2.5);
      const double time_s =
          rng.Uniform(bout.start_s + margin, bout.end_s - margin - kReseatDuration_s);
      const double step_rad =
          rng.Sign() * s.reseat_step_deg * rng.Uniform(0.75, 1.25) * kDegToRad;
      reseats_.push_back({time_s, step_rad});
    }
    std::sort(reseats_.begin(), reseats_.end(),
              [](const Reseat& a, const Reseat& b) { return a.time_s < b.time_s; });
  }

  double OffsetRad(double t_s) const {
    double offset = initial_rad_ + drift_rad_s_ * t_s;
    for (const Reseat& r : reseats_) {
      if (t_s <= r.time_s) break;
      offset += r.step_rad * Smootherstep((t_s - r.time_s) / kReseatDuration_s);
    }
    return offset;
  }

 private:
  double initial_rad_;
  double drift_rad_s_;
  std::vector<Reseat> reseats_;
};

// Sensor-frame bias: the initial vector (of magnitude bias_initial_deg_s), a warm-up
// settling over the first tens of minutes and two slow, temperature-like swings with
// periods of hours. The drift terms start at zero, so bias(0) is the initial vector.
class BiasModel {
 public:
  BiasModel(const GaitScenario& s, Random& rng) {
    const double initial = s.bias_initial_deg_s * kDegToRad;
    const double drift = s.bias_drift_deg_s * kDegToRad;
    initial_ = initial * rng.UnitVector();
    warmup_ = 0.5 * drift * rng.UnitVector();
    warmup_time_s_ = rng.Uniform(10.0, 30.0) * 60.0;
    for (int i = 0; i < 2; ++i) {
      swing_[i] = drift * rng.Uniform(0.5, 1.0) * rng.UnitVector();
      const double period_h = i == 0 ? rng.Uniform(2.0, 8.0) : rng.Uniform(1.0, 3.0);
      swing_omega_[i] = kTwoPi / (period_h * 3600.0);
      swing_phase_[i] = rng.Uniform(0.0, kTwoPi);
      swing_start_[i] = std::sin(swing_phase_[i]);
    }
  }

  Eigen::Vector3d BiasRadS(double t_s) const {
    return initial_ + warmup_ * (1.0 - std::exp(-t_s / warmup_time_s_)) +
           swing_[0] *
               (std::sin(swing_omega_[0] * t_s + swing_phase_[0]) - swing_start_[0]) +
           swing_[1] *
               (std::sin(swing_omega_[1] * t_s + swing_phase_[1]) - swing_start_[1]);
  }

 private:
  Eigen::Vector3d initial_, warmup_;
  double warmup_time_s_ = 1200.0;
  std::array<Eigen::Vector3d, 2> swing_;
  std::array<double, 2> swing_omega_{}, swing_phase_{}, swing_start_{};
};

// ---- The motion generator -----------------------------------------------------------

// Per-stride draws: stride-to-stride variability of the swing and the off-axis
// Fourier coefficients (unit normals, scaled at use). Index 0/1: harmonic 1/2.
struct StrideDraw {
  double amplitude_scale = 1.0;
  double cadence_scale = 1.0;
  std::array<double, 2> abduction_cos{}, abduction_sin{}, axial_cos{}, axial_sin{};
};

StrideDraw Blend(const StrideDraw& a, const StrideDraw& b, double weight) {
  auto mix = [weight](double x, double y) { return x + (y - x) * weight; };
  StrideDraw d;
  d.amplitude_scale = mix(a.amplitude_scale, b.amplitude_scale);
  d.cadence_scale = mix(a.cadence_scale, b.cadence_scale);
  for (int h = 0; h < 2; ++h) {
    d.abduction_cos[h] = mix(a.abduction_cos[h], b.abduction_cos[h]);
    d.abduction_sin[h] = mix(a.abduction_sin[h], b.abduction_sin[h]);
    d.axial_cos[h] = mix(a.axial_cos[h], b.axial_cos[h]);
    d.axial_sin[h] = mix(a.axial_sin[h], b.axial_sin[h]);
  }
  return d;
}

// A heel strike's transient on the band: a one-sided shock (rate jumps to its peak and
// relaxes) and a damped 10-20 Hz wobble, each about a random axis.
struct HeelStrike {
  double time_s = -1e9;
  Eigen::Vector3d shock_axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d wobble_axis = Eigen::Vector3d::UnitX();
  double shock_rate_rad_s = 0.0;
  double wobble_rate_rad_s = 0.0;
  double wobble_hz = 15.0;
  double wobble_decay_s = 0.06;
  double spike_m_s2 = 0.0;  // accelerometer spike along the shank

  static constexpr double kShockTime_s = 0.015;

  // Rotation vector of the band relative to the leg, tau seconds after the strike.
  Eigen::Vector3d RotationVector(double t_s) const {
    const double tau = t_s - time_s;
    if (tau <= 0.0 || tau > 1.0) return Eigen::Vector3d::Zero();
    const double x = tau / kShockTime_s;
    const double shock = shock_rate_rad_s * kShockTime_s * x * std::exp(-x);
    const double omega = kTwoPi * wobble_hz;
    const double wobble = wobble_rate_rad_s / omega * std::exp(-tau / wobble_decay_s) *
                          std::sin(omega * tau);
    return shock * shock_axis + wobble * wobble_axis;
  }
};

class MotionModel {
 public:
  MotionModel(const GaitScenario& s, const std::vector<BoutPlan>& plan,
              std::uint64_t seed)
      : scenario_(s),
        plan_(plan),
        level_(kLevelShape),
        stairs_up_(kStairsUpShape),
        stairs_down_(kStairsDownShape),
        stride_rng_(seed, Stream::kStride),
        event_rng_(seed, Stream::kEvent) {
    Random sway_rng(seed, Stream::kSway);
    for (auto& axis : sway_) {
      for (SwayTerm& term : axis) {
        term.omega = kTwoPi * sway_rng.Uniform(0.1, 0.6);
        term.phase = sway_rng.Uniform(0.0, kTwoPi);
      }
    }
    phase_ = stride_rng_.Uniform();
    stride_[0] = DrawStride();
    stride_[1] = DrawStride();
  }

  // Moves to time t_s (non-decreasing) and returns world_from_band.
  Eigen::Matrix3d Advance(double t_s) {
    while (bout_ + 1 < plan_.size() && t_s >= plan_[bout_ + 1].start_s) ++bout_;
    MotionTargets m = ZeroTargets();
    Eigen::Vector3d fidget = Eigen::Vector3d::Zero();
    const std::size_t first = bout_ > 0 ? bout_ - 1 : 0;
    const std::size_t last = std::min(bout_ + 1, plan_.size() - 1);
    for (std::size_t j = first; j <= last; ++j) {
      const double w = Membership(j, t_s);
      if (w <= 0.0) continue;
      m.AddScaled(plan_[j].targets, w);
      if (plan_[j].activity == Activity::kFidget)
        fidget += w * FidgetVector(plan_[j], t_s);
    }
    gait_ = m.gait;

    // Stride phase runs at the cadence of the previous sample, always (the stride
    // draws stay in step even through rest); heel strikes start at whole phases.
    if (has_time_) phase_ += cadence_now_hz_ * (t_s - time_s_);
    while (phase_ >= stride_index_ + 1.0) {
      stride_index_ += 1.0;
      stride_[0] = stride_[1];
      stride_[1] = DrawStride();
      if (m.gait > 0.1) StartHeelStrike(t_s, m);
    }
    // Each stride's draws ease into the next stride's over the stride.
    const StrideDraw stride =
        Blend(stride_[0], stride_[1], Smoothstep(phase_ - stride_index_));
    cadence_now_hz_ = m.cadence_hz * stride.cadence_scale;
    time_s_ = t_s;
    has_time_ = true;

    double flexion = m.flexion_rad;
    double abduction = m.abduction_rad;
    double axial = m.axial_rad;
    if (m.gait > 0.0) {
      double shape = 0.0;
      if (m.level_mix > 0.0) shape += m.level_mix * level_.Angle(phase_);
      if (m.up_mix > 0.0) shape += m.up_mix * stairs_up_.Angle(phase_);
      if (m.down_mix > 0.0) shape += m.down_mix * stairs_down_.Angle(phase_);
      const double cadence_hz = std::max(m.cadence_hz, 0.1);
      const double amplitude_rad =
          m.peak_rate_rad_s / cadence_hz * stride.amplitude_scale;
      flexion += m.gait * amplitude_rad * shape;

      // Off-axis motion: two harmonics of the stride with per-stride random phase.
      // off_axis_amplitude is the amplitude of the off-axis rate vector (ab/adduction,
      // axial rotation), so the pair has the RMS of a sinusoid of that amplitude,
      // amplitude / sqrt(2): amplitude / 2 per axis, amplitude / (2 sqrt 2) per harmonic.
      // With unit-normal coefficients, harmonic h has a rate RMS of 2 pi h f per unit
      // of scale.
      const double off_axis_rad_s =
          m.gait * m.off_axis_scale * scenario_.off_axis_amplitude_deg_s * kDegToRad;
      const double harmonic_rms_rad_s = off_axis_rad_s / (2.0 * std::sqrt(2.0));
      const double cos1 = std::cos(kTwoPi * phase_), sin1 = std::sin(kTwoPi * phase_);
      const std::array<double, 2> cosines{cos1, cos1 * cos1 - sin1 * sin1};
      const std::array<double, 2> sines{sin1, 2.0 * sin1 * cos1};
      for (int h = 0; h < 2; ++h) {
        const double scale = harmonic_rms_rad_s / (kTwoPi * (h + 1) * cadence_hz);
        abduction += scale * (stride.abduction_cos[h] * cosines[h] +
                              stride.abduction_sin[h] * sines[h]);
        axial +=
            scale * (stride.axial_cos[h] * cosines[h] + stride.axial_sin[h] * sines[h]);
      }
    }
    if (m.sway_rad > 0.0) {
      flexion += m.sway_rad * Sway(0, t_s);
      abduction += m.sway_rad * Sway(1, t_s);
      axial += 0.5 * m.sway_rad * Sway(2, t_s);
    }

    const BoutPlan& bout = plan_[bout_];
    const double heading =
        bout.heading_start_rad + HeadingWithin(bout, t_s - bout.start_s);
    Eigen::Matrix3d world_from_band = RotY(heading);
    if (m.swing_tilt_rad != 0.0) {
      const Eigen::Matrix3d tilt = RotY(m.swing_tilt_rad);
      world_from_band = world_from_band * tilt * RotZ(flexion) * tilt.transpose();
    } else {
      world_from_band = world_from_band * RotZ(flexion);
    }
    world_from_band = world_from_band * RotX(abduction) * RotY(axial);
    if (fidget.squaredNorm() > 0.0) world_from_band = world_from_band * ExpSO3(fidget);
    const Eigen::Vector3d transient =
        strikes_[0].RotationVector(t_s) + strikes_[1].RotationVector(t_s);
    if (transient.squaredNorm() > 0.0)
      world_from_band = world_from_band * ExpSO3(transient);
    return world_from_band;
  }

  double gait_weight() const { return gait_; }
  // Accelerometer spike of the latest heel strike at time t_s, along the shank (m/s^2).
  double HeelStrikeSpike(double t_s) const {
    const HeelStrike& h = strikes_[1];
    const double tau = t_s - h.time_s;
    if (tau < 0.0 || tau > 0.3) return 0.0;
    return h.spike_m_s2 * std::exp(-tau / 0.02) * std::cos(kTwoPi * 25.0 * tau);
  }

 private:
  struct SwayTerm {
    double omega = 1.0, phase = 0.0;
  };

  double Membership(std::size_t j, double t_s) const {
    const BoutPlan& b = plan_[j];
    const double rise = j == 0 ? 1.0 : Edge(t_s, b.start_s, b.blend_start_s);
    const double fall = j + 1 == plan_.size() ? 0.0 : Edge(t_s, b.end_s, b.blend_end_s);
    return rise - fall;
  }
  static double Edge(double t_s, double edge_s, double width_s) {
    if (width_s <= 0.0) return t_s >= edge_s ? 1.0 : 0.0;
    return Smootherstep((t_s - edge_s) / width_s + 0.5);
  }

  static Eigen::Vector3d FidgetVector(const BoutPlan& b, double t_s) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    // A slow swell, so the fidgeting comes in bursts rather than a steady buzz.
    const double swell =
        0.6 + 0.4 * std::sin(kTwoPi * 0.15 * t_s + b.fidget[0].phase_rad);
    for (const FidgetComponent& c : b.fidget) {
      v += swell * c.angle_rad * std::sin(kTwoPi * c.frequency_hz * t_s + c.phase_rad) *
           c.axis;
    }
    return v;
  }

  double Sway(int axis, double t_s) const {
    double sum = 0.0;
    for (const SwayTerm& term : sway_[axis])
      sum += std::sin(term.omega * t_s + term.phase);
    return 0.5 * sum;
  }

  StrideDraw DrawStride() {
    StrideDraw d;
    const double v = scenario_.stride_variability;
    // Clamped at 2.5 sigma: a stride is never wildly off its neighbours.
    auto bounded = [this]() { return std::clamp(stride_rng_.Normal(), -2.5, 2.5); };
    d.amplitude_scale = 1.0 + v * bounded();
    d.cadence_scale = 1.0 + v / 3.0 * bounded();
    for (int h = 0; h < 2; ++h) {
      d.abduction_cos[h] = stride_rng_.Normal();
      d.abduction_sin[h] = stride_rng_.Normal();
      d.axial_cos[h] = stride_rng_.Normal();
      d.axial_sin[h] = stride_rng_.Normal();
    }
    return d;
  }

  void StartHeelStrike(double t_s, const MotionTargets& m) {
    HeelStrike h;
    h.time_s = t_s;
    h.shock_axis = event_rng_.UnitVector();
    h.wobble_axis = event_rng_.UnitVector();
    const double strength =
        m.gait * event_rng_.Uniform(0.6, 1.4) * (1.0 + 0.5 * m.down_mix);
    h.shock_rate_rad_s = strength * scenario_.heel_strike_shock_deg_s * kDegToRad;
    h.wobble_rate_rad_s = strength * scenario_.wobble_amplitude_deg_s * kDegToRad;
    h.wobble_hz = event_rng_.Uniform(10.0, 20.0);
    h.wobble_decay_s = event_rng_.Uniform(0.04, 0.08);
    h.spike_m_s2 = strength * event_rng_.Uniform(15.0, 30.0);
    strikes_[0] = strikes_[1];
    strikes_[1] = h;
  }

  const GaitScenario& scenario_;
  const std::vector<BoutPlan>& plan_;
  StrideTemplate level_, stairs_up_, stairs_down_;
  Random stride_rng_, event_rng_;
  std::array<std::array<SwayTerm, 2>, 3> sway_{};
  std::array<StrideDraw, 2> stride_{};   // the current stride and the next
  std::array<HeelStrike, 2> strikes_{};  // the previous and the latest
  std::size_t bout_ = 0;
  double phase_ = 0.0, stride_index_ = 0.0;
  double cadence_now_hz_ = 0.9;
  double time_s_ = 0.0;
  bool has_time_ = false;
  double gait_ = 0.0;
};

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

Simulation SimulateGait(const GaitScenario& scenario, std::uint64_t seed) {
  ValidateScenario(scenario);
  Random plan_rng(seed, Stream::kPlan);
  const std::vector<ActivityBout> bouts =
      scenario.hours > 0.0 ? DrawDailySchedule(scenario.hours, plan_rng) : scenario.bouts;
  const std::vector<BoutPlan> plan = BuildPlan(scenario, bouts, plan_rng);
  const OffsetModel offset(scenario, plan, plan_rng);
  Random bias_rng(seed, Stream::kBias);
  const BiasModel bias(scenario, bias_rng);
  Random noise_rng(seed, Stream::kNoise);
  MotionModel motion(scenario, plan, seed);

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
    rec.gyro_rad_s[k] =
        rate + bias.BiasRadS(t) +
        gyro_noise_rad_s *
            Eigen::Vector3d(noise_rng.Normal(), noise_rng.Normal(), noise_rng.Normal());

    // Rough specific force: gravity, the shank's rotation about the knee (tangential
    // and centripetal), and the heel-strike spike along the shank.
    const Eigen::Vector3d rate_change =
        k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d((rate - previous_rate) / dt);
    Eigen::Vector3d accel = world_from_sensor.transpose() * up_world +
                            rate_change.cross(sensor_from_knee_m) +
                            rate.cross(rate.cross(sensor_from_knee_m));
    accel.y() += motion.HeelStrikeSpike(t) * std::min(gait_weight, 1.0);
    rec.accel_m_s2[k] =
        accel + accel_noise * Eigen::Vector3d(noise_rng.Normal(), noise_rng.Normal(),
                                              noise_rng.Normal());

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

}  // namespace shankcal
