// Draws the re-seats and evaluates theta(t) (mounting_offset.h).
#include "sim/mounting_offset.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "shankcal/angles.h"
#include "sim/sim_math.h"

namespace shankcal::sim {

OffsetModel::OffsetModel(const GaitScenario& s, const std::vector<BoutPlan>& plan,
                         Random& rng)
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

double OffsetModel::OffsetRad(double t_s) const {
  double offset = initial_rad_ + drift_rad_s_ * t_s;
  for (const Reseat& r : reseats_) {
    if (t_s <= r.time_s) break;
    offset += r.step_rad * Smootherstep((t_s - r.time_s) / kReseatDuration_s);
  }
  return offset;
}

}  // namespace shankcal::sim
