// Draws and evaluates the gyro bias (error_models.h).
#include "sim/error_models.h"

#include <cmath>

#include "shankcal/angles.h"
#include "sim/sim_math.h"

namespace shankcal::sim {

BiasModel::BiasModel(const GaitScenario& s, Random& rng) {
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

Eigen::Vector3d BiasModel::BiasRadS(double t_s) const {
  return initial_ + warmup_ * (1.0 - std::exp(-t_s / warmup_time_s_)) +
         swing_[0] *
             (std::sin(swing_omega_[0] * t_s + swing_phase_[0]) - swing_start_[0]) +
         swing_[1] *
             (std::sin(swing_omega_[1] * t_s + swing_phase_[1]) - swing_start_[1]);
}

}  // namespace shankcal::sim
