// A uniform cubic B-spline in R^Dim with integer-nanosecond time, so that evaluation
// times stay exact over multi-day recordings (a double in seconds loses microseconds
// after a few days; int64 nanoseconds last 292 years).
//
// Knot j's basis function peaks at t = start + (j - 1) * spacing. Segment i covers
// [start + i * spacing, start + (i + 1) * spacing) and blends knots i .. i + 3 with
//
//   b0 = (1 - s)^3 / 6,  b1 = (3 s^3 - 6 s^2 + 4) / 6,
//   b2 = (-3 s^3 + 3 s^2 + 3 s + 1) / 6,  b3 = s^3 / 6,     s = (t - t_i) / spacing.
//
// Only four knots touch any time, so Evaluate() also returns their index and weights:
// the value is linear in the knots, and those weights are its exact knot Jacobian.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace shankcal {

// The four knot weights at a time, and which knots they belong to.
struct SplineWeights {
  int first_knot = 0;
  Eigen::Vector4d weights = Eigen::Vector4d::Zero();
};

template <int Dim>
class UniformCubicBSpline {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  static constexpr int kOrder = 4;

  UniformCubicBSpline() = default;
  UniformCubicBSpline(std::int64_t start_ns, std::int64_t spacing_ns, std::vector<Vector> knots)
      : start_ns_(start_ns), spacing_ns_(spacing_ns), knots_(std::move(knots)) {
    if (spacing_ns_ <= 0) throw std::invalid_argument("spline knot spacing must be positive");
    if (knots_.size() < kOrder) throw std::invalid_argument("a cubic spline needs 4 knots");
  }

  // The fewest knots whose valid range covers [begin_ns, end_ns].
  static int KnotCountToCover(std::int64_t begin_ns, std::int64_t end_ns,
                              std::int64_t spacing_ns) {
    return static_cast<int>((end_ns - begin_ns) / spacing_ns) + kOrder;
  }

  std::int64_t start_ns() const { return start_ns_; }
  std::int64_t spacing_ns() const { return spacing_ns_; }
  // The valid time range is [start_ns, end_ns).
  std::int64_t end_ns() const {
    return start_ns_ + static_cast<std::int64_t>(knots_.size() - kOrder + 1) * spacing_ns_;
  }
  int knot_count() const { return static_cast<int>(knots_.size()); }
  std::int64_t knot_time_ns(int j) const {
    return start_ns_ + static_cast<std::int64_t>(j - 1) * spacing_ns_;
  }
  const std::vector<Vector>& knots() const { return knots_; }
  std::vector<Vector>& mutable_knots() { return knots_; }

  // Knot weights at t. Throws std::out_of_range outside [start_ns, end_ns).
  SplineWeights Weights(std::int64_t t_ns) const {
    const std::int64_t offset_ns = t_ns - start_ns_;
    if (offset_ns < 0 || t_ns >= end_ns()) {
      throw std::out_of_range("spline evaluated at t = " + std::to_string(t_ns) +
                              " ns, outside its range [" + std::to_string(start_ns_) + ", " +
                              std::to_string(end_ns()) + ")");
    }
    SplineWeights result;
    result.first_knot = static_cast<int>(offset_ns / spacing_ns_);
    // The remainder is exact in integers; only the fraction within the segment is a double.
    const double s = static_cast<double>(offset_ns % spacing_ns_) /
                     static_cast<double>(spacing_ns_);
    result.weights = BlendingWeights(s);
    return result;
  }

  Vector Evaluate(std::int64_t t_ns) const { return Blend(Weights(t_ns)); }

  // t held to the valid range: the spline is constant beyond its ends. The one place
  // that clamps, for the evaluations that extend a spline past the data it was fit to.
  std::int64_t ClampToRange(std::int64_t t_ns) const {
    return std::clamp(t_ns, start_ns_, end_ns() - 1);
  }
  SplineWeights WeightsClamped(std::int64_t t_ns) const { return Weights(ClampToRange(t_ns)); }
  Vector EvaluateClamped(std::int64_t t_ns) const { return Evaluate(ClampToRange(t_ns)); }

  // d value / dt, per second.
  Vector EvaluateRatePerSecond(std::int64_t t_ns) const {
    SplineWeights w = Weights(t_ns);
    const double s = static_cast<double>((t_ns - start_ns_) % spacing_ns_) /
                     static_cast<double>(spacing_ns_);
    w.weights = BlendingWeightRates(s) / (static_cast<double>(spacing_ns_) * 1e-9);
    return Blend(w);
  }

  Vector Blend(const SplineWeights& w) const {
    Vector value = Vector::Zero();
    for (int i = 0; i < kOrder; ++i) value += w.weights[i] * knots_[w.first_knot + i];
    return value;
  }

  static Eigen::Vector4d BlendingWeights(double s) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double one_minus = 1.0 - s;
    return Eigen::Vector4d(one_minus * one_minus * one_minus, 3.0 * s3 - 6.0 * s2 + 4.0,
                           -3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0, s3) /
           6.0;
  }

  // d BlendingWeights / ds.
  static Eigen::Vector4d BlendingWeightRates(double s) {
    const double s2 = s * s;
    const double one_minus = 1.0 - s;
    return Eigen::Vector4d(-3.0 * one_minus * one_minus, 9.0 * s2 - 12.0 * s,
                           -9.0 * s2 + 6.0 * s + 3.0, 3.0 * s2) /
           6.0;
  }

 private:
  std::int64_t start_ns_ = 0;
  std::int64_t spacing_ns_ = 1;
  std::vector<Vector> knots_;
};

inline std::int64_t SecondsToNs(double t_s) {
  return static_cast<std::int64_t>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5));
}
inline double NsToSeconds(std::int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

}  // namespace shankcal
