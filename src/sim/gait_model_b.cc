// Model B's band motion, sample by sample (gait_model_b.h).
#include "sim/gait_model_b.h"

#include <algorithm>
#include <cmath>

#include "shankcal/angles.h"
#include "sim/sim_math.h"

namespace shankcal::sim {
namespace {

// Keyframes of the shank's sagittal angle (deg, positive: foot ahead of the knee) over
// a stride, heel strike at 0: stance rolls the shank back to toe-off near 0.62, the
// swing brings it forward past its landing angle, and it settles back before contact.
constexpr std::array<std::array<double, 2>, 9> kKeyframes{{{0.00, 20.0},
                                                           {0.10, 15.0},
                                                           {0.30, 2.0},
                                                           {0.50, -18.0},
                                                           {0.62, -32.0},
                                                           {0.72, -15.0},
                                                           {0.84, 20.0},
                                                           {0.92, 26.0},
                                                           {1.00, 20.0}}};

double KeyframeAngle(double p) {
  for (std::size_t i = 0; i + 1 < kKeyframes.size(); ++i) {
    const auto& a = kKeyframes[i];
    const auto& b = kKeyframes[i + 1];
    if (p <= b[0]) return a[1] + (b[1] - a[1]) * (p - a[0]) / (b[0] - a[0]);
  }
  return kKeyframes.back()[1];
}

// Off-axis envelope: 1.0 in mid-swing (phase 0.8), 0.6 in mid-stance.
double Envelope(double p) { return 0.8 - 0.2 * std::cos(kTwoPi * (p - 0.8)); }

// The swing-locked off-axis patterns (periodic, unit scale). q1 is in phase with the
// fundamental of the flexion rate; the second harmonics make them asymmetric.
double AxialPattern(double p, double phi1) {
  return Envelope(p) * (-std::sin(kTwoPi * p - phi1) + 0.35 * std::sin(2.0 * kTwoPi * p));
}
double AbductionPattern(double p, double phi1) {
  return Envelope(p) *
         (-std::sin(kTwoPi * (p + 0.03) - phi1) - 0.25 * std::cos(2.0 * kTwoPi * p));
}

StrideDrawB Blend(const StrideDrawB& a, const StrideDrawB& b, double w) {
  auto mix = [w](double x, double y) { return x + (y - x) * w; };
  StrideDrawB d;
  d.amplitude_scale = mix(a.amplitude_scale, b.amplitude_scale);
  d.cadence_scale = mix(a.cadence_scale, b.cadence_scale);
  d.coupling_scale = mix(a.coupling_scale, b.coupling_scale);
  d.phase_jitter = mix(a.phase_jitter, b.phase_jitter);
  return d;
}

}  // namespace

SwingShapeB::SwingShapeB() {
  // Fourier coefficients of the piecewise-linear keyframe curve (no mean), truncated.
  constexpr int kSamples = 1024;
  for (int i = 0; i < kSamples; ++i) {
    const double p = (i + 0.5) / kSamples;
    const double angle = KeyframeAngle(p);
    for (int h = 1; h <= kHarmonics; ++h) {
      cos_[h] += 2.0 / kSamples * angle * std::cos(kTwoPi * h * p);
      sin_[h] += 2.0 / kSamples * angle * std::sin(kTwoPi * h * p);
    }
  }
  double peak_rate = 0.0;
  for (int i = 0; i < 4096; ++i) {
    const double p = i / 4096.0;
    double rate = 0.0;
    for (int h = 1; h <= kHarmonics; ++h) {
      rate += kTwoPi * h *
              (-cos_[h] * std::sin(kTwoPi * h * p) + sin_[h] * std::cos(kTwoPi * h * p));
    }
    peak_rate = std::max(peak_rate, rate);
  }
  for (int h = 1; h <= kHarmonics; ++h) {
    cos_[h] /= peak_rate;
    sin_[h] /= peak_rate;
  }
  fundamental_phase_rad_ = std::atan2(sin_[1], cos_[1]);
}

double SwingShapeB::Angle(double phase) const {
  double angle = 0.0;
  for (int h = 1; h <= kHarmonics; ++h) {
    angle += cos_[h] * std::cos(kTwoPi * h * phase) + sin_[h] * std::sin(kTwoPi * h * phase);
  }
  return angle;
}

Eigen::Vector3d GaitModelB::Strike::RotationVector(double t_s) const {
  const double tau = t_s - time_s;
  if (tau <= 0.0 || tau > 1.0) return Eigen::Vector3d::Zero();
  const double omega = kTwoPi * wobble_hz;
  const double wobble =
      wobble_rate_rad_s / omega * std::exp(-tau / wobble_decay_s) * std::sin(omega * tau);
  // A short shock: the rate jumps to shock_rate and relaxes (and recoils) within ~30 ms.
  constexpr double kShock_s = 0.01;
  const double shock = shock_rate_rad_s * tau * std::exp(-tau / kShock_s);
  return wobble * wobble_axis + shock * shock_axis;
}

GaitModelB::GaitModelB(const GaitScenario& s, const std::vector<BoutPlan>& plan,
                       std::uint64_t seed)
    : scenario_(s),
      plan_(plan),
      stride_rng_(seed, Stream::kGaitBStride),
      event_rng_(seed, Stream::kGaitBEvent) {
  Random drift_rng(seed, Stream::kGaitBDrift);
  for (Sinusoid& d : drift_) {
    d.omega = kTwoPi * drift_rng.Uniform(0.004, 0.02);
    d.phase = drift_rng.Uniform(0.0, kTwoPi);
  }
  for (auto& axis : sway_) {
    for (Sinusoid& term : axis) {
      term.omega = kTwoPi * drift_rng.Uniform(0.15, 0.8);
      term.phase = drift_rng.Uniform(0.0, kTwoPi);
    }
  }
  phase_ = stride_rng_.Uniform();
  stride_[0] = DrawStride();
  stride_[1] = DrawStride();
}

double GaitModelB::HeadingDriftRate(double t_s) const {
  const double rate = scenario_.gait_b_heading_drift_deg_s * kDegToRad;
  return rate * (0.6 * std::sin(drift_[0].omega * t_s + drift_[0].phase) +
                 0.4 * std::sin(drift_[1].omega * t_s + drift_[1].phase));
}

Eigen::Matrix3d GaitModelB::Advance(double t_s) {
  while (bout_ + 1 < plan_.size() && t_s >= plan_[bout_ + 1].start_s) ++bout_;
  MotionTargets m = ZeroTargets();
  Eigen::Vector3d fidget = Eigen::Vector3d::Zero();
  const std::size_t first = bout_ > 0 ? bout_ - 1 : 0;
  const std::size_t last = std::min(bout_ + 1, plan_.size() - 1);
  for (std::size_t j = first; j <= last; ++j) {
    const double w = BoutMembership(plan_, j, t_s);
    if (w <= 0.0) continue;
    m.AddScaled(plan_[j].targets, w);
    if (plan_[j].activity != Activity::kFidget) continue;
    for (const FidgetComponent& c : plan_[j].fidget) {
      fidget += w * c.angle_rad *
                std::sin(kTwoPi * c.frequency_hz * t_s + c.phase_rad) * c.axis;
    }
  }

  if (has_time_) {
    const double dt = t_s - time_s_;
    const double previous_phase = phase_;
    phase_ += cadence_now_hz_ * dt;
    // Heading drift while stepping, by the midpoint rule with the previous gait weight.
    drift_heading_rad_ += gait_ * HeadingDriftRate(0.5 * (t_s + time_s_)) * dt;
    while (phase_ >= stride_index_ + 1.0) {
      stride_index_ += 1.0;
      const double crossing_s =
          time_s_ + (stride_index_ - previous_phase) / (phase_ - previous_phase) * dt;
      stride_[0] = stride_[1];
      stride_[1] = DrawStride();
      stride_start_s_.push_back(crossing_s);
      if (m.gait > 0.1) StartStrike(crossing_s, m.gait);
    }
  }
  gait_ = m.gait;
  const double p = phase_ - stride_index_;
  const StrideDrawB d = Blend(stride_[0], stride_[1], Smoothstep(p));
  cadence_now_hz_ = m.cadence_hz * d.cadence_scale;
  time_s_ = t_s;
  has_time_ = true;

  double flexion = m.flexion_rad, abduction = m.abduction_rad, axial = m.axial_rad;
  if (m.gait > 0.0) {
    const double cadence_hz = std::max(m.cadence_hz, 0.1);
    const double nominal_rad = m.peak_rate_rad_s / cadence_hz;
    const double amplitude_rad = nominal_rad * d.amplitude_scale;
    // X(p) - X(0) with the stride's own scale: back at the posture at every whole phase.
    flexion += m.gait * (amplitude_rad * (shape_.Angle(p) - shape_.Angle(0.0)) +
                         nominal_rad * shape_.Angle(0.0));
    const double phi1 = shape_.fundamental_phase_rad();
    const double j = d.phase_jitter;
    const double coupling = m.gait * m.off_axis_scale * d.coupling_scale;
    axial += coupling * scenario_.gait_b_axial_coupling_deg * kDegToRad *
             (AxialPattern(p + j, phi1) - AxialPattern(j, phi1));
    abduction += coupling * scenario_.gait_b_abduction_coupling_deg * kDegToRad *
                 (AbductionPattern(p + j, phi1) - AbductionPattern(j, phi1));
  }
  if (m.sway_rad > 0.0) {
    std::array<double, 3> sway{};
    for (int axis = 0; axis < 3; ++axis) {
      for (const Sinusoid& term : sway_[axis])
        sway[axis] += 0.5 * std::sin(term.omega * t_s + term.phase);
    }
    flexion += m.sway_rad * sway[0];
    abduction += m.sway_rad * sway[1];
    axial += 0.5 * m.sway_rad * sway[2];
  }

  const BoutPlan& bout = plan_[bout_];
  const double heading =
      bout.heading_start_rad + HeadingWithin(bout, t_s - bout.start_s) + drift_heading_rad_;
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
  if (transient.squaredNorm() > 0.0) world_from_band = world_from_band * ExpSO3(transient);
  return world_from_band;
}

double GaitModelB::HeelStrikeSpike(double t_s) const {
  const Strike& h = strikes_[1];
  const double tau = t_s - h.time_s;
  if (tau < 0.0 || tau > 0.3) return 0.0;
  return h.spike_m_s2 * std::exp(-tau / 0.015) * std::cos(kTwoPi * 30.0 * tau);
}

StrideDrawB GaitModelB::DrawStride() {
  const double v = scenario_.stride_variability;
  auto bounded = [this]() { return std::clamp(stride_rng_.Normal(), -2.5, 2.5); };
  StrideDrawB d;
  d.amplitude_scale = 1.0 + v * bounded();
  d.cadence_scale = 1.0 + v / 3.0 * bounded();
  d.coupling_scale = std::max(0.2, 1.0 + 1.5 * v * bounded());
  d.phase_jitter = 0.25 * v * bounded();  // 0.02 of a stride at the default
  return d;
}

void GaitModelB::StartStrike(double t_s, double gait) {
  Strike h;
  h.time_s = t_s;
  // The band rocks mostly about the shank and tilts forward; the shock is a slap about
  // an axis near the flexion axis.
  Eigen::Vector3d wobble(0.4, 1.0, 0.3);
  wobble += 0.25 * event_rng_.NormalVector();
  h.wobble_axis = wobble.normalized();
  Eigen::Vector3d shock(0.2, 0.3, 1.0);
  shock += 0.2 * event_rng_.NormalVector();
  h.shock_axis = shock.normalized();
  const double strength = gait * event_rng_.Uniform(0.7, 1.3);
  h.wobble_rate_rad_s = strength * scenario_.wobble_amplitude_deg_s * kDegToRad;
  h.wobble_hz = event_rng_.Uniform(10.0, 20.0);
  h.wobble_decay_s = event_rng_.Uniform(0.03, 0.07);
  h.shock_rate_rad_s = -strength * scenario_.heel_strike_shock_deg_s * kDegToRad;
  h.spike_m_s2 = strength * event_rng_.Uniform(12.0, 28.0);
  strikes_[0] = strikes_[1];
  strikes_[1] = h;
}

}  // namespace shankcal::sim
