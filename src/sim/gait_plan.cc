// Draws the daily-life schedule and builds the plan (gait_plan.h).
#include "sim/gait_plan.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "shankcal/angles.h"
#include "sim/sim_math.h"

namespace shankcal::sim {
namespace {

// Walking speed -> stride frequency and mid-swing peak rate of the shank.
double CadenceHz(double speed_m_s) {
  return std::clamp(0.8 + 0.3 * (speed_m_s - 0.8), 0.6, 1.25);
}
double PeakSwingRateRadS(double speed_m_s) {
  return std::clamp(300.0 + 100.0 * (speed_m_s - 0.8), 220.0, 470.0) * kDegToRad;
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

// How long a curve bout's heading rate takes to ramp up (and down), s.
double CurveRamp(double duration_s) { return std::min(2.0, 0.25 * duration_s); }

// Blend width at the boundary between a bout of activity a and one of b, s.
double TransitionWidth(Activity a, Activity b) {
  if (IsGait(a) != IsGait(b)) return 2.0;  // gait initiation / termination
  if (IsGait(a)) return 1.0;               // one gait type into another
  return 1.5;                              // sit-stand, start/stop fidgeting
}

}  // namespace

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

namespace {

// 0 before an edge at edge_s and 1 after it, easing over width_s centred on the edge.
double Edge(double t_s, double edge_s, double width_s) {
  if (width_s <= 0.0) return t_s >= edge_s ? 1.0 : 0.0;
  return Smootherstep((t_s - edge_s) / width_s + 0.5);
}

}  // namespace

double BoutMembership(const std::vector<BoutPlan>& plan, std::size_t j, double t_s) {
  const BoutPlan& b = plan[j];
  const double rise = j == 0 ? 1.0 : Edge(t_s, b.start_s, b.blend_start_s);
  const double fall = j + 1 == plan.size() ? 0.0 : Edge(t_s, b.end_s, b.blend_end_s);
  return rise - fall;
}

}  // namespace shankcal::sim
