// Random numbers for the simulator, the same with every C++ standard library.
//
// std::normal_distribution and friends are implementation-defined, so the transforms
// are written out: results depend only on mt19937_64 (fully specified) and libm.
// Each stream is seeded from the scenario seed and the stream's id by SplitMix64.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace shankcal::sim {

inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Independent streams per purpose (schedule, strides, noise, ...), so that changing
// how often one part draws does not reshuffle the others.
// kGaitB* are model B's (gait_model_b.h); model A never draws from them.
enum class Stream : std::uint64_t {
  kPlan = 1, kStride, kEvent, kNoise, kBias, kSway, kGaitBStride, kGaitBEvent, kGaitBDrift
};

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

  // Three independent standard normals, drawn z first, then y, then x. That is the
  // order GCC gave Eigen::Vector3d(Normal(), Normal(), Normal()), whose arguments are
  // unsequenced, when the datasets' checksums were taken; written out, it no longer
  // depends on the compiler.
  Eigen::Vector3d NormalVector() {
    const double z = Normal();
    const double y = Normal();
    const double x = Normal();
    return Eigen::Vector3d(x, y, z);
  }

  // Uniform on the unit sphere: a normal vector, normalised.
  Eigen::Vector3d UnitVector() {
    for (;;) {
      const Eigen::Vector3d v = NormalVector();
      const double norm = v.norm();
      if (norm > 1e-6) return v / norm;
    }
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace shankcal::sim
