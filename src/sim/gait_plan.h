// The plan: the scenario's schedule of bouts (as given, or a daily-life schedule drawn
// for `hours`), turned into timed bouts, each with the motion targets that the motion
// model blends across bout boundaries, its transition widths and its heading.
//
// Heading: a kTurn bout turns by turn_rad along a smootherstep over the bout; a kCurve
// bout turns at speed / radius, with the rate ramping up and down over its first and
// last CurveRamp seconds. Each bout starts at the heading the previous one ended on.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "shankcal/simulator.h"
#include "sim/random.h"

namespace shankcal::sim {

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
inline MotionTargets ZeroTargets() {
  MotionTargets z;
  z.cadence_hz = z.level_mix = z.off_axis_scale = 0.0;
  return z;
}

// One component of a fidget bout's rotation vector: a sinusoid about a fixed axis.
struct FidgetComponent {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double frequency_hz = 1.0;
  double angle_rad = 0.0;  // rate amplitude / (2 pi f)
  double phase_rad = 0.0;
};

// One bout of the plan, timed, with its targets and heading.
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

// True for the stepping activities (walk, curve, turn, stairs).
inline bool IsGait(Activity a) {
  return a == Activity::kWalk || a == Activity::kCurve || a == Activity::kTurn ||
         a == Activity::kStairsUp || a == Activity::kStairsDown;
}

// Heading change accumulated from the bout's start to tau seconds into it.
double HeadingWithin(const BoutPlan& bout, double tau);

// A daily-life schedule of `hours`: walking episodes (30 s - 10 min of straight walking,
// gentle curves, sharp turns and sometimes a flight of stairs) between rest bouts
// (1-20 min, sometimes broken by 10-60 s of fidgeting). Rest lengths are steered so
// that walking-type activity takes about 30% of the day.
std::vector<ActivityBout> DrawDailySchedule(double hours, Random& rng);

// How much bout j of `plan` is under way at t_s, in [0, 1]: its rise from the previous
// bout and its fall into the next, each eased over that boundary's blend width, so that
// the memberships of all bouts sum to one at every time.
double BoutMembership(const std::vector<BoutPlan>& plan, std::size_t j, double t_s);

// Turns the scenario's bouts into timed plans with motion targets and headings.
// Draws from `rng` for turn angles, stair swing tilts, rest postures and fidgets.
std::vector<BoutPlan> BuildPlan(const GaitScenario& scenario,
                                const std::vector<ActivityBout>& bouts, Random& rng);

}  // namespace shankcal::sim
