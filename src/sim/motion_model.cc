// Advances the band's motion sample by sample (motion_model.h).
#include "sim/motion_model.h"

#include <algorithm>
#include <cmath>

#include "shankcal/angles.h"
#include "sim/sim_math.h"

namespace shankcal::sim {
namespace {

// The stride draws eased from a (weight 0) to b (weight 1).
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

// A fidget bout's rotation vector at t_s, the sum of its components.
Eigen::Vector3d FidgetVector(const BoutPlan& b, double t_s) {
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

}  // namespace

Eigen::Vector3d HeelStrike::RotationVector(double t_s) const {
  const double tau = t_s - time_s;
  if (tau <= 0.0 || tau > 1.0) return Eigen::Vector3d::Zero();
  const double x = tau / kShockTime_s;
  const double shock = shock_rate_rad_s * kShockTime_s * x * std::exp(-x);
  const double omega = kTwoPi * wobble_hz;
  const double wobble = wobble_rate_rad_s / omega * std::exp(-tau / wobble_decay_s) *
                        std::sin(omega * tau);
  return shock * shock_axis + wobble * wobble_axis;
}

MotionModel::MotionModel(const GaitScenario& s, const std::vector<BoutPlan>& plan,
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

Eigen::Matrix3d MotionModel::Advance(double t_s) {
  while (bout_ + 1 < plan_.size() && t_s >= plan_[bout_ + 1].start_s) ++bout_;
  MotionTargets m = ZeroTargets();
  Eigen::Vector3d fidget = Eigen::Vector3d::Zero();
  const std::size_t first = bout_ > 0 ? bout_ - 1 : 0;
  const std::size_t last = std::min(bout_ + 1, plan_.size() - 1);
  for (std::size_t j = first; j <= last; ++j) {
    const double w = BoutMembership(plan_, j, t_s);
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

double MotionModel::HeelStrikeSpike(double t_s) const {
  const HeelStrike& h = strikes_[1];
  const double tau = t_s - h.time_s;
  if (tau < 0.0 || tau > 0.3) return 0.0;
  return h.spike_m_s2 * std::exp(-tau / 0.02) * std::cos(kTwoPi * 25.0 * tau);
}

double MotionModel::Sway(int axis, double t_s) const {
  double sum = 0.0;
  for (const SwayTerm& term : sway_[axis])
    sum += std::sin(term.omega * t_s + term.phase);
  return 0.5 * sum;
}

StrideDraw MotionModel::DrawStride() {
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

void MotionModel::StartHeelStrike(double t_s, const MotionTargets& m) {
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

}  // namespace shankcal::sim
