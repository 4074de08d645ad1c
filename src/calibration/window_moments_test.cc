// The majorize-minimize machinery of problems/window_moments.h, checked against the
// samples directly: the moments, the quadratic bound they encode, the majorizer property,
// the closed-form axis fit, and the monotone decrease of an MM iteration.
#include "calibration/problems/window_moments.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "calibration/problems/window_stl_cost.h"
#include "shankcal/angles.h"
#include "shankcal/grid_search.h"
#include "shankcal/stl.h"
#include "shankcal/uniform_bspline.h"
#include "shankcal/windows.h"
#include "testing/synthetic_swing.h"

namespace shankcal {
namespace {

// The calibration's default pseudo-Huber scale: 1 deg/s.
constexpr double kEpsilonRadS = 1.0 * kDegToRad;

// A window of `count` random rates (uniform in +-max_rate per axis) at irregular steps.
Recording RandomRecording(std::uint64_t seed, std::size_t count, double max_rate_rad_s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rate(-max_rate_rad_s, max_rate_rad_s);
  std::uniform_real_distribution<double> step(0.002, 0.03);
  Recording recording;
  double t = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    recording.t_s.push_back(t);
    recording.gyro_rad_s.emplace_back(rate(rng), rate(rng), rate(rng));
    t += step(rng);
  }
  return recording;
}

Window AllSteps(const Recording& recording) {
  Window window;
  window.first_step = 0;
  window.end_step = recording.size() - 1;
  window.t_start_s = recording.t_s.front();
  window.t_end_s = recording.t_s.back();
  return window;
}

double StepDt(const Recording& recording, std::size_t k) {
  return recording.t_s[k + 1] - recording.t_s[k];
}

// S(theta, b) = sum dt (sqrt(|w x u|^2 + eps^2) - eps), straight from the samples.
double DirectSmoothedStl(const Recording& recording, const Window& window, double theta_rad,
                         const Eigen::Vector3d& bias) {
  const Eigen::Vector3d u = FlexionAxis(theta_rad);
  double sum = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double x = (recording.gyro_rad_s[k] - bias).cross(u).squaredNorm();
    sum += StepDt(recording, k) * (std::sqrt(x + kEpsilonRadS * kEpsilonRadS) - kEpsilonRadS);
  }
  return sum;
}

// The majorizer's quadratic part: sum c_k dt_k |(g_k - b) x u(theta)|^2 with the weights
// c_k = 1 / (2 sqrt(|(g_k - b0) x u(theta0)|^2 + eps^2)) of the reweighting point.
double DirectBound(const Recording& recording, const Window& window, double theta_rad,
                   const Eigen::Vector3d& bias, double theta0_rad, const Eigen::Vector3d& bias0) {
  const Eigen::Vector3d u = FlexionAxis(theta_rad);
  const Eigen::Vector3d u0 = FlexionAxis(theta0_rad);
  double sum = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double x0 = (recording.gyro_rad_s[k] - bias0).cross(u0).squaredNorm();
    const double c = 1.0 / (2.0 * std::sqrt(x0 + kEpsilonRadS * kEpsilonRadS));
    sum += c * StepDt(recording, k) * (recording.gyro_rad_s[k] - bias).cross(u).squaredNorm();
  }
  return sum;
}

// A window's bias-corrected rates, flattened for sweeps over theta (180000 angles must stay
// fast in a debug build): with u = (sin, 0, cos), |w x u|^2 = |w|^2 - (w.u)^2.
struct FlatRates {
  std::vector<double> dt, wx, wz, norm2;
  FlatRates(const Recording& recording, const Window& window, const Eigen::Vector3d& bias) {
    for (std::size_t k = window.first_step; k < window.end_step; ++k) {
      const Eigen::Vector3d w = recording.gyro_rad_s[k] - bias;
      dt.push_back(StepDt(recording, k));
      wx.push_back(w.x());
      wz.push_back(w.z());
      norm2.push_back(w.squaredNorm());
    }
  }
  double CrossNorm2(std::size_t k, double sin_theta, double cos_theta) const {
    const double along = wx[k] * sin_theta + wz[k] * cos_theta;
    return norm2[k] - along * along;
  }
};

// The fine sweep: the angle in (-90, 90] deg, 0.001 deg steps, that minimises f(theta).
template <typename F>
double FineSweepArgminDeg(const F& f) {
  int best_index = 0;
  double best = INFINITY;
  for (int i = 1; i <= 180000; ++i) {
    const double value = f((-90.0 + 0.001 * i) * kDegToRad);
    if (value < best) {
      best = value;
      best_index = i;
    }
  }
  return -90.0 + 0.001 * best_index;
}

problems::WindowStlModel ModelFrom(const problems::WindowMoments& moments) {
  problems::WindowStlModel model;
  model.weight = 1.0;
  model.scatter_root = problems::SymmetricSquareRoot(moments.scatter);
  model.m0 = moments.m0;
  model.mean_rate_rad_s = moments.mean_rate_rad_s;
  return model;
}

// The bound as the calibration sees it: the squared norm of WindowStlCost's residual, all
// four theta knots at theta (their weights sum to one) and a constant bias b, plus the
// constant part the residual leaves out.
double CostBound(const problems::WindowStlModel& model, double theta_rad,
                 const Eigen::Vector3d& bias) {
  const problems::WindowStlCost cost(&model, UniformCubicBSpline<1>::BlendingWeights(0.37),
                                     {1.0});
  const double* parameters[5] = {&theta_rad, &theta_rad, &theta_rad, &theta_rad, bias.data()};
  Eigen::Matrix<double, problems::WindowStlCost::kResiduals, 1> residuals;
  EXPECT_TRUE(cost.Evaluate(parameters, residuals.data(), nullptr));
  return residuals.squaredNorm() + problems::WindowStlCost::ConstantCost(model);
}

// a - b modulo 180 degrees, in (-90, 90].
double WrappedDifferenceDeg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 180.0);
  if (d > 90.0) d -= 180.0;
  if (d <= -90.0) d += 180.0;
  return d;
}

Eigen::Vector3d RandomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  return Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
}

TEST(SymmetricSquareRoot, ReproducesRandomPsdMatricesOfEveryRank) {
  constexpr std::uint64_t kSeed = 0x5c7a11;
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double scale = std::pow(10.0, -3.0 + 6.0 * (trial % 10) / 9.0);  // 1e-3 .. 1e3
    for (int rank = 0; rank <= 3; ++rank) {
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      for (int r = 0; r < rank; ++r) {
        const Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
        c += scale * v * v.transpose();
      }
      const Eigen::Matrix3d root = problems::SymmetricSquareRoot(c);
      const double error = (root * root.transpose() - c).norm();
      EXPECT_LE(error, 1e-12 * c.norm()) << "rank " << rank << ", trial " << trial;
      EXPECT_LE((root - root.transpose()).norm(), 1e-12 * std::sqrt(c.norm()))
          << "rank " << rank << ", trial " << trial;
    }
  }
}

TEST(ReweightedMoments, MatchTheirDefinitionsOverTheSamples) {
  constexpr std::uint64_t kSeed = 0x303e47;
  std::mt19937_64 rng(kSeed);
  for (int trial = 0; trial < 5; ++trial) {
    const Recording recording =
        RandomRecording(kSeed + static_cast<std::uint64_t>(trial), 100, 3.0);
    const Window window = AllSteps(recording);
    const double theta0 = std::uniform_real_distribution<double>(-kPi / 2, kPi / 2)(rng);
    const Eigen::Vector3d bias0 = RandomVector(rng, 0.2);
    const problems::WindowMoments moments =
        problems::ReweightedMoments(recording, window, theta0, bias0, kEpsilonRadS);

    // Two-pass reference: m0 = sum c dt, m = sum c dt g / m0, C0 = sum c dt (g-m)(g-m)^T.
    const Eigen::Vector3d u0 = FlexionAxis(theta0);
    double m0 = 0.0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    std::vector<double> cdt;
    for (std::size_t k = window.first_step; k < window.end_step; ++k) {
      const double x0 = (recording.gyro_rad_s[k] - bias0).cross(u0).squaredNorm();
      cdt.push_back(StepDt(recording, k) / (2.0 * std::sqrt(x0 + kEpsilonRadS * kEpsilonRadS)));
      m0 += cdt.back();
      first += cdt.back() * recording.gyro_rad_s[k];
    }
    const Eigen::Vector3d mean = first / m0;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t k = window.first_step; k < window.end_step; ++k) {
      const Eigen::Vector3d d = recording.gyro_rad_s[k] - mean;
      scatter += cdt[k - window.first_step] * d * d.transpose();
    }
    EXPECT_NEAR(moments.m0, m0, 1e-12 * m0);
    EXPECT_LE((moments.mean_rate_rad_s - mean).norm(), 1e-12 * mean.norm());
    EXPECT_LE((moments.scatter - scatter).norm(), 1e-12 * scatter.norm());
    const double stl = DirectSmoothedStl(recording, window, theta0, bias0);
    EXPECT_NEAR(moments.smoothed_stl_rad, stl, 1e-12 * stl);
  }
}

TEST(WindowStlCost, SquaredNormIsTheBoundComputedFromTheSamples) {
  constexpr std::uint64_t kSeed = 0xb0a4d;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 5; ++trial) {
    const Recording recording =
        RandomRecording(kSeed + static_cast<std::uint64_t>(trial), 100, 3.0);
    const Window window = AllSteps(recording);
    const double theta0 = angle(rng);
    const Eigen::Vector3d bias0 = RandomVector(rng, 0.2);
    const problems::WindowStlModel model =
        ModelFrom(problems::ReweightedMoments(recording, window, theta0, bias0, kEpsilonRadS));
    for (int point = 0; point < 10; ++point) {
      // The reweighting point itself, then points anywhere.
      const double theta = point == 0 ? theta0 : angle(rng);
      const Eigen::Vector3d bias = point == 0 ? bias0 : RandomVector(rng, 1.0);
      const double expected = DirectBound(recording, window, theta, bias, theta0, bias0);
      const double actual = CostBound(model, theta, bias);
      const double relative = std::abs(actual - expected) / expected;
      EXPECT_LE(relative, 1e-9) << "trial " << trial << ", point " << point;
    }
  }
}

TEST(Majorizer, BoundsTheSmoothedStlNearAndFarWithEqualityAtTheReweightingPoint) {
  constexpr std::uint64_t kSeed = 0x3a7041;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi / 2, kPi / 2);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Recording recording =
        RandomRecording(kSeed + static_cast<std::uint64_t>(trial), 100, 3.0);
    const Window window = AllSteps(recording);
    const double theta0 = angle(rng);
    const Eigen::Vector3d bias0 = RandomVector(rng, 0.2);
    const problems::WindowMoments moments =
        problems::ReweightedMoments(recording, window, theta0, bias0, kEpsilonRadS);
    const problems::WindowStlModel model = ModelFrom(moments);
    const double s0 = DirectSmoothedStl(recording, window, theta0, bias0);
    const double bound0 = CostBound(model, theta0, bias0);
    EXPECT_NEAR(moments.smoothed_stl_rad, s0, 1e-12 * s0);

    // G(theta, b) = S0 + bound(theta, b) - bound0 majorizes S and touches it at the point.
    const double rounding = 1e-12 * (s0 + bound0);
    EXPECT_NEAR(s0 + CostBound(model, theta0, bias0) - bound0, s0, rounding);
    for (int point = 0; point < 40; ++point) {
      double theta;
      Eigen::Vector3d bias;
      if (point < 20) {  // near: within a degree and a few deg/s
        const double step = std::pow(10.0, -6.0 + 0.3 * point);  // 1e-6 .. ~0.5
        theta = theta0 + step * kDegToRad * normal(rng);
        bias = bias0 + step * kDegToRad * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      } else {  // far: any axis, biases up to 1 rad/s
        theta = angle(rng);
        bias = RandomVector(rng, 1.0);
      }
      const double s = DirectSmoothedStl(recording, window, theta, bias);
      const double bound = CostBound(model, theta, bias);
      const double majorizer = s0 + bound - bound0;
      EXPECT_LE(s, majorizer + 1e-12 * (s + s0 + bound + bound0))
          << "trial " << trial << ", point " << point << ": S = " << s
          << ", majorizer = " << majorizer;
    }
  }
}

// A majorizer that touches S at the reweighting point is also tangent there: the bound's
// gradient (from WindowStlCost's analytic Jacobian, 2 J^T r) equals S's gradient.
TEST(Majorizer, IsTangentToTheSmoothedStlAtTheReweightingPoint) {
  constexpr std::uint64_t kSeed = 0x7a46e47;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi / 2, kPi / 2);
  const Eigen::Vector4d theta_weights = UniformCubicBSpline<1>::BlendingWeights(0.37);
  for (int trial = 0; trial < 5; ++trial) {
    const Recording recording =
        RandomRecording(kSeed + static_cast<std::uint64_t>(trial), 100, 3.0);
    const Window window = AllSteps(recording);
    const double theta0 = angle(rng);
    const Eigen::Vector3d bias0 = RandomVector(rng, 0.2);
    const problems::WindowStlModel model =
        ModelFrom(problems::ReweightedMoments(recording, window, theta0, bias0, kEpsilonRadS));
    const problems::WindowStlCost cost(&model, theta_weights, {1.0});
    const double* parameters[5] = {&theta0, &theta0, &theta0, &theta0, bias0.data()};
    constexpr int kRows = problems::WindowStlCost::kResiduals;
    Eigen::Matrix<double, kRows, 1> r;
    Eigen::Matrix<double, kRows, 1> j_theta[4];
    Eigen::Matrix<double, kRows, 3, Eigen::RowMajor> j_bias;
    double* jacobians[5] = {j_theta[0].data(), j_theta[1].data(), j_theta[2].data(),
                            j_theta[3].data(), j_bias.data()};
    ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
    double bound_d_theta = 0.0;  // the knots' gradients sum to d/d theta (weights sum to 1)
    for (const auto& j : j_theta) bound_d_theta += 2.0 * j.dot(r);
    const Eigen::Vector3d bound_d_bias = 2.0 * j_bias.transpose() * r;

    const double h = 1e-5;  // central-difference error ~1e-10 here; 1e-6 and 1e-4 do worse
    const double s_d_theta = (DirectSmoothedStl(recording, window, theta0 + h, bias0) -
                              DirectSmoothedStl(recording, window, theta0 - h, bias0)) /
                             (2.0 * h);
    EXPECT_NEAR(bound_d_theta, s_d_theta, 1e-6 * std::abs(s_d_theta) + 1e-8);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(axis);
      const double s_d_bias = (DirectSmoothedStl(recording, window, theta0, bias0 + e) -
                               DirectSmoothedStl(recording, window, theta0, bias0 - e)) /
                              (2.0 * h);
      EXPECT_NEAR(bound_d_bias[axis], s_d_bias, 1e-6 * std::abs(s_d_bias) + 1e-8)
          << "bias axis " << axis;
    }
  }
}

TEST(FitWindowAxis, IsTheMinimiserAndCurvatureOfTheBoundOverTheAxis) {
  constexpr std::uint64_t kSeed = 0xf17a815;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> angle(-kPi / 2, kPi / 2);
  for (int trial = 0; trial < 4; ++trial) {
    const Recording recording =
        RandomRecording(kSeed + static_cast<std::uint64_t>(trial), 100, 3.0);
    const Window window = AllSteps(recording);
    const double theta0 = angle(rng);
    const Eigen::Vector3d bias0 = RandomVector(rng, 0.2);
    const problems::WindowMoments moments =
        problems::ReweightedMoments(recording, window, theta0, bias0, kEpsilonRadS);
    // The fit at the reweighting bias, and at another bias (the m0 (b - m) term).
    const Eigen::Vector3d bias =
        trial % 2 == 0 ? bias0 : Eigen::Vector3d(bias0 + RandomVector(rng, 0.5));
    const problems::WindowAxisFit fit = problems::FitWindowAxis(moments, bias);
    EXPECT_GT(fit.theta_rad, -kPi / 2);
    EXPECT_LE(fit.theta_rad, kPi / 2);

    // Brute force: the bound from the samples at every 0.001 degree over (-90, 90].
    const FlatRates rates(recording, window, bias);
    const FlatRates rates0(recording, window, bias0);
    const Eigen::Vector3d u0 = FlexionAxis(theta0);
    std::vector<double> cdt;  // c_k dt_k of the reweighting point
    for (std::size_t k = 0; k < rates0.dt.size(); ++k) {
      const double x0 = rates0.CrossNorm2(k, u0.x(), u0.z());
      cdt.push_back(rates0.dt[k] / (2.0 * std::sqrt(x0 + kEpsilonRadS * kEpsilonRadS)));
    }
    const double sweep_deg = FineSweepArgminDeg([&](double theta) {
      const double sin_theta = std::sin(theta), cos_theta = std::cos(theta);
      double bound = 0.0;
      for (std::size_t k = 0; k < cdt.size(); ++k) {
        bound += cdt[k] * rates.CrossNorm2(k, sin_theta, cos_theta);
      }
      return bound;
    });
    EXPECT_NEAR(WrappedDifferenceDeg(fit.theta_rad * kRadToDeg, sweep_deg), 0.0, 0.01)
        << "trial " << trial;

    const double h = 1e-3;
    const double second_difference =
        (DirectBound(recording, window, fit.theta_rad + h, bias, theta0, bias0) -
         2.0 * DirectBound(recording, window, fit.theta_rad, bias, theta0, bias0) +
         DirectBound(recording, window, fit.theta_rad - h, bias, theta0, bias0)) /
        (h * h);
    EXPECT_GT(fit.curvature, 0.0);
    EXPECT_NEAR(fit.curvature, second_difference, 1e-4 * second_difference)
        << "trial " << trial;
  }
}

// MM on swing windows, the bias held at its true value: each step takes the moments at the
// current axis and jumps to the bound's minimiser. S never increases, and the fixed point
// is the window's own optimum.
TEST(MajorizeMinimize, DecreasesTheSmoothedStlMonotonicallyToTheWindowOptimum) {
  constexpr std::uint64_t kSeed = 0x3333;
  constexpr int kMaxIterations = 200;
  testing::SwingOptions options;
  options.duration_s = 3.0;
  options.offset_deg = 12.0;
  options.bias_rad_s = Eigen::Vector3d(0.02, -0.015, 0.01);
  const Recording recording = testing::MakeSwingRecording(options, kSeed);
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  ASSERT_EQ(segmentation.windows.size(), 3u);
  const Eigen::Vector3d& bias = options.bias_rad_s;
  GridOptions grid;
  grid.bias_rad_s = bias;
  const std::vector<int> angles = SweepAnglesDeg(grid.step_deg);

  for (std::size_t w = 0; w < segmentation.windows.size(); ++w) {
    SCOPED_TRACE("window " + std::to_string(w));
    const Window& window = segmentation.windows[w];
    double theta = (options.offset_deg + 10.0) * kDegToRad;
    double stl = DirectSmoothedStl(recording, window, theta, bias);
    const double start_stl = stl;
    int iterations = 0;
    for (; iterations < kMaxIterations; ++iterations) {
      const problems::WindowMoments moments =
          problems::ReweightedMoments(recording, window, theta, bias, kEpsilonRadS);
      const double next = problems::FitWindowAxis(moments, bias).theta_rad;
      const double next_stl = DirectSmoothedStl(recording, window, next, bias);
      ASSERT_LE(next_stl, stl + 1e-12 * stl) << "iteration " << iterations;
      const double change_deg =
          std::abs(WrappedDifferenceDeg(next * kRadToDeg, theta * kRadToDeg));
      theta = next;
      stl = next_stl;
      if (change_deg < 1e-9) break;
    }
    EXPECT_LT(iterations, kMaxIterations) << "MM did not settle";
    EXPECT_LT(stl, start_stl);
    const double theta_deg = theta * kRadToDeg;

    // The fixed point is the minimiser of S itself (a fine sweep, 0.001 degree) ...
    const FlatRates rates(recording, window, bias);
    const double sweep_deg = FineSweepArgminDeg([&](double a) {
      const double sin_theta = std::sin(a), cos_theta = std::cos(a);
      double sum = 0.0;
      for (std::size_t k = 0; k < rates.dt.size(); ++k) {
        const double x = rates.CrossNorm2(k, sin_theta, cos_theta);
        sum += rates.dt[k] * (std::sqrt(x + kEpsilonRadS * kEpsilonRadS) - kEpsilonRadS);
      }
      return sum;
    });
    const double sweep_stl = DirectSmoothedStl(recording, window, sweep_deg * kDegToRad, bias);
    EXPECT_NEAR(WrappedDifferenceDeg(theta_deg, sweep_deg), 0.0, 0.002);
    EXPECT_LE(stl, sweep_stl + 1e-12 * sweep_stl);

    // ... and agrees with the paper's grid minimiser (arc STL, 1 degree steps) to about
    // the grid's own resolution.
    const std::vector<double> curve = WindowStlCurveRad(recording, window, grid);
    ASSERT_EQ(curve.size(), angles.size());
    std::size_t grid_best = 0;
    for (std::size_t i = 1; i < curve.size(); ++i) {
      if (curve[i] < curve[grid_best]) grid_best = i;
    }
    const double grid_deg = angles[grid_best];
    EXPECT_NEAR(WrappedDifferenceDeg(theta_deg, grid_deg), 0.0, 1.0)
        << "MM " << theta_deg << " deg after " << iterations << " iterations";
    // A sanity bound on the basin: per-window scatter with this much off-axis motion is a
    // few degrees (seeds 1-8 of this window: within 3.5 degrees of the truth).
    EXPECT_NEAR(WrappedDifferenceDeg(theta_deg, options.offset_deg), 0.0, 6.0);
  }
}

}  // namespace
}  // namespace shankcal
