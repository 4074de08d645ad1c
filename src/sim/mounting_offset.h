// The mounting offset theta(t), the rotation of the sensor about the shank in the band:
// an initial value, a linear drift (the band creeping through the day), and sudden
// re-seats, each a smootherstep of kReseatDuration_s placed at a random time inside a
// rest bout of at least 4 s, clear of the bout's transitions. TRUTH's offset_deg is
// this theta(t) (simulator.cc says why that is the angle the STL criterion finds).
#pragma once

#include <vector>

#include "shankcal/simulator.h"
#include "sim/gait_plan.h"
#include "sim/random.h"

namespace shankcal::sim {

// A re-seat: from time_s, theta moves by step_rad over kReseatDuration_s.
struct Reseat {
  double time_s;
  double step_rad;
};
inline constexpr double kReseatDuration_s = 0.5;

// theta(t) of one scenario.
class OffsetModel {
 public:
  // Draws the re-seats from `rng` (throws std::invalid_argument when reseat_steps > 0
  // and no rest bout is long enough).
  OffsetModel(const GaitScenario& s, const std::vector<BoutPlan>& plan, Random& rng);

  // theta(t_s), rad, continuous in time (not wrapped).
  double OffsetRad(double t_s) const;

 private:
  double initial_rad_;
  double drift_rad_s_;
  std::vector<Reseat> reseats_;  // sorted by time
};

}  // namespace shankcal::sim
