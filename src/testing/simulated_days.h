// Simulated recordings that several test files share.
#pragma once

#include <cstdint>

#include "shankcal/simulator.h"

namespace shankcal::testing {

// Half an hour of daily life (walking, rest, turns) whose offset starts at 9 degrees and
// drifts by 10 degrees an hour: short enough for a unit test, long enough for several
// knots, rest for the bias and a drift to follow.
inline Simulation SimulateHalfHourDay(std::uint64_t seed) {
  GaitScenario scenario;
  scenario.name = "half hour";
  scenario.hours = 0.5;
  scenario.offset_initial_deg = 9.0;
  scenario.offset_drift_deg_per_h = 10.0;
  return SimulateGait(scenario, seed);
}

}  // namespace shankcal::testing
