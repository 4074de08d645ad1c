// Which file axis is which (src/estimators/axis_detection.h).
#include "estimators/axis_detection.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "shankcal/angles.h"
#include "shankcal/errors.h"

namespace shankcal::internal {
namespace {

constexpr double kBlockS = 1.0;
constexpr double kStillMeanRateDegS = 10.0;
constexpr double kStillAccelStdMS2 = 0.3;
constexpr double kWalkingRmsRateDegS = 50.0;
constexpr int kMinWalkingBlocks = 10;
constexpr int kMinStillBlocks = 3;
constexpr double kMinLegAlignment = 0.8;
constexpr double kMinFlexionAlignment = 0.75;
constexpr double kMinSwingSkewness = 0.3;
// Rotation about the shank over ab/adduction, RMS, beside the flexion axis: 1.9-8.3 on the
// 16 shared shin recordings with walking.
constexpr double kMinAxialRatio = 1.25;

void Refuse(const std::string& why) {
  throw UsageError("--axes auto: " + why + "; give the mapping with --axes (README, \"Bring "
                   "your own device\")");
}

// "x", "-y", ...: the signed file axis of a signed unit vector along one file axis.
std::string AxisName(const Eigen::Vector3d& v) {
  int axis = 0;
  v.cwiseAbs().maxCoeff(&axis);
  return std::string(v[axis] < 0.0 ? "-" : "") + "xyz"[axis];
}

// A 1 s block of n samples whose squared rates sum to rate2_sum is walking: its RMS rate
// is above kWalkingRmsRateDegS.
bool IsWalkingBlock(double rate2_sum, double n) {
  return std::sqrt(rate2_sum / n) > kWalkingRmsRateDegS * kDegToRad;
}

// Calls block(begin, end) for each 1 s block of samples [begin, end) of the times `t_s`:
// each from a sample to the first 1 s or more after it.
template <typename Block>
void ForEachBlockOfTimes(const std::vector<double>& t_s, const Block& block) {
  for (const SampleRange& range : SwingBlocks(t_s)) block(range.begin, range.end);
}

// The same over the samples of `r`.
template <typename Block>
void ForEachBlock(const Recording& r, const Block& block) {
  ForEachBlockOfTimes(r.t_s, block);
}

// Classifies the 1 s block [begin, end) of `r` and adds it to its sums: still, walking or
// neither.
void AddBlock(const Recording& r, std::size_t begin, std::size_t end, BlockSums& still,
              BlockSums& walking) {
  const bool has_accel = r.has_accel();
  const double n = static_cast<double>(end - begin);
  if (n < 2.0) return;
  double rate_sum = 0.0, rate2_sum = 0.0;
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero(), accel2_sum = Eigen::Vector3d::Zero();
  for (std::size_t k = begin; k < end; ++k) {
    const Eigen::Vector3d w = r.Gyro(k);  // once: it may be a float32 cast
    rate_sum += w.norm();
    rate2_sum += w.squaredNorm();
    if (has_accel) {
      accel_sum += r.accel_m_s2[k];
      accel2_sum += r.accel_m_s2[k].cwiseAbs2();
    }
  }
  const double accel_std =
      has_accel ? (accel2_sum / n - (accel_sum / n).cwiseAbs2()).cwiseMax(0.0).cwiseSqrt().maxCoeff()
                : 0.0;
  const bool is_still = rate_sum / n < kStillMeanRateDegS * kDegToRad &&
                        (!has_accel || accel_std < kStillAccelStdMS2);
  const bool is_walking = IsWalkingBlock(rate2_sum, n);
  if (!is_still && !is_walking) return;
  BlockSums& sums = is_still ? still : walking;
  ++sums.blocks;
  sums.count += n;
  sums.accel += accel_sum;
  if (!is_walking) return;
  for (std::size_t k = begin; k < end; ++k) {
    const Eigen::Vector3d w = r.Gyro(k);
    sums.rate_outer += w * w.transpose();
    sums.rate2 += w.cwiseAbs2();
    sums.rate3 += w.cwiseAbs2().cwiseProduct(w);
  }
}

// Sums the still and the walking 1 s blocks of `r`.
void SumBlocks(const Recording& r, BlockSums& still, BlockSums& walking) {
  ForEachBlock(r, [&](std::size_t begin, std::size_t end) {
    AddBlock(r, begin, end, still, walking);
  });
}

// The walking blocks' swing skewness about S.z; 0 with fewer than kMinWalkingBlocks.
double SkewnessAboutZ(const BlockSums& walking) {
  if (walking.blocks < kMinWalkingBlocks) return 0.0;
  const double m2 = walking.rate2.z() / walking.count;
  return m2 > 0.0 ? walking.rate3.z() / walking.count / std::pow(m2, 1.5) : 0.0;
}

}  // namespace

AxisDetection DetectAxes(const Recording& file_frame) {
  BlockSums still, walking;
  SumBlocks(file_frame, still, walking);
  const bool has_accel = file_frame.has_accel();
  AxisDetection out;
  out.walking_blocks = walking.blocks;
  out.still_blocks = still.blocks;
  if (walking.blocks < kMinWalkingBlocks) {
    Refuse("found " + std::to_string(walking.blocks) + " s of walking (an RMS rate above 50 " +
           "deg/s), fewer than the 10 s needed to tell the axes");
  }
  // The flexion axis: the walking rate's principal axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(walking.rate_outer / walking.count);
  const Eigen::Vector3d principal = eigen.eigenvectors().col(2);
  int flexion = 0;
  principal.cwiseAbs().maxCoeff(&flexion);
  out.flexion_alignment = std::abs(principal[flexion]);

  // The leg axis: along the mean specific force, or from the gyro alone.
  int leg = 0;
  double leg_sign = 1.0;
  if (has_accel) {
    const bool from_still = still.blocks >= kMinStillBlocks;
    const Eigen::Vector3d mean = (from_still ? still.accel / still.count : walking.accel / walking.count);
    if (!(mean.norm() > 0.0)) Refuse("the accelerometer reads zero");
    const Eigen::Vector3d up = mean.normalized();
    up.cwiseAbs().maxCoeff(&leg);
    leg_sign = up[leg] < 0.0 ? -1.0 : 1.0;
    out.leg_alignment = std::abs(up[leg]);
    out.leg_from = from_still ? "still" : "walking";
    char what[160];
    if (out.leg_alignment < kMinLegAlignment) {
      std::snprintf(what, sizeof what,
                    "gravity lies between the file's axes (%s; its largest part is %.2f of it, "
                    "under %.2f)", out.leg_from.c_str(), out.leg_alignment, kMinLegAlignment);
      Refuse(what);
    }
    if (leg == flexion) {
      Refuse("the walking rate's main axis is the leg axis (" + std::string(1, "xyz"[leg]) +
             "): is this a shank sensor?");
    }
  } else {
    // The rate beside the flexion axis's: with the principal component taken out, so that
    // the flexion rate leaking into x through the offset does not count.
    const Eigen::Matrix3d beside = walking.rate_outer / walking.count -
                                   eigen.eigenvalues()[2] * principal * principal.transpose();
    const int a = (flexion + 1) % 3, b = (flexion + 2) % 3;
    leg = beside(a, a) >= beside(b, b) ? a : b;
    const int other = leg == a ? b : a;
    const double ratio = std::sqrt(beside(leg, leg) / std::max(beside(other, other), 1e-12));
    if (ratio < kMinAxialRatio) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "without an accelerometer the leg axis is the one that turns more beside the "
                    "flexion axis, but %c and %c turn alike (%.2f times)",
                    "xyz"[leg], "xyz"[other], ratio);
      Refuse(what);
    }
    out.leg_from = "gyro";
    out.unresolved = "without an accelerometer the sign of y (up or down the leg) is not known: "
                     "it turns the offset's sign";
  }
  if (out.flexion_alignment < kMinFlexionAlignment) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "walking turns about no one file axis (the main axis is %.2f along its "
                  "largest, under %.2f)", out.flexion_alignment, kMinFlexionAlignment);
    Refuse(what);
  }
  const double m2 = walking.rate2[flexion] / walking.count;
  const double m3 = walking.rate3[flexion] / walking.count;
  const double skewness = m2 > 0.0 ? m3 / std::pow(m2, 1.5) : 0.0;
  if (std::abs(skewness) < kMinSwingSkewness) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "the swing's direction is not clear (skewness %.2f of the rate about %c, "
                  "under %.1f)", skewness, "xyz"[flexion], kMinSwingSkewness);
    Refuse(what);
  }
  Eigen::Vector3d y = Eigen::Vector3d::Zero(), z = Eigen::Vector3d::Zero();
  y[leg] = leg_sign;
  z[flexion] = skewness > 0.0 ? 1.0 : -1.0;
  out.swing_skewness = std::abs(skewness);
  const Eigen::Vector3d x = y.cross(z);
  out.spec = AxisName(x) + "," + AxisName(y) + "," + AxisName(z);
  out.sensor_from_file.row(0) = x.transpose();
  out.sensor_from_file.row(1) = y.transpose();
  out.sensor_from_file.row(2) = z.transpose();
  return out;
}

double SwingSkewnessAboutZ(const Recording& sensor_frame) {
  BlockSums still, walking;
  SumBlocks(sensor_frame, still, walking);
  return SkewnessAboutZ(walking);
}

void SwingAboutZStream::AddBlock(const Recording& sensor_frame, SampleRange block) {
  internal::AddBlock(sensor_frame, block.begin, block.end, still_, walking_);
}

double SwingAboutZStream::Skewness() const { return SkewnessAboutZ(walking_); }

void GravitySums::Add(const GravitySums& other) {
  still += other.still;
  walking += other.walking;
  still_samples += other.still_samples;
  walking_samples += other.walking_samples;
  still_blocks += other.still_blocks;
  walking_blocks += other.walking_blocks;
  has_accel = has_accel || other.has_accel;
}

Eigen::Vector3d GravitySums::Direction(std::string* from) const {
  const auto direction = [](const Eigen::Vector3d& sum) -> Eigen::Vector3d {
    return sum.norm() > 0.0 ? sum.normalized() : Eigen::Vector3d::Zero();
  };
  if (has_accel && still_blocks >= kMinStillBlocks) {
    if (from != nullptr) *from = "still";
    return direction(still);
  }
  if (has_accel && walking_blocks > 0) {
    if (from != nullptr) *from = "walking";
    return direction(walking);
  }
  if (from != nullptr) *from = "none";
  return Eigen::Vector3d::Zero();
}

GravitySums SumGravity(const Recording& sensor_frame) {
  GravitySums out;
  if (!sensor_frame.has_accel()) return out;
  BlockSums still, walking;
  SumBlocks(sensor_frame, still, walking);
  out.has_accel = true;
  out.still = still.accel;
  out.walking = walking.accel;
  out.still_samples = still.count;
  out.walking_samples = walking.count;
  out.still_blocks = still.blocks;
  out.walking_blocks = walking.blocks;
  return out;
}

namespace {

// Adds the swing of the walking block [begin, end) of `r` (IsSwingBlock) about the
// flexion axis to its moments (count, m2, m3).
void AddSwingBlock(const Recording& r, std::size_t begin, std::size_t end,
                   const Calibration& calibration, double tilt_rad, double& count, double& m2,
                   double& m3) {
  // The offset and the bias change slowly: one value per block.
  const double t_s = 0.5 * (r.t_s[begin] + r.t_s[end - 1]);
  const Eigen::Vector3d u = TiltedFlexionAxis(calibration.OffsetDeg(t_s) * kDegToRad, tilt_rad);
  const Eigen::Vector3d bias = calibration.BiasRadS(t_s);
  for (std::size_t k = begin; k < end; ++k) {
    const double rate = (r.Gyro(k) - bias).dot(u);
    m2 += rate * rate;
    m3 += rate * rate * rate;
  }
  count += static_cast<double>(end - begin);
}

SwingEvidence SwingFromMoments(double count, double m2, double m3, int walking_blocks) {
  SwingEvidence out;
  out.walking_blocks = walking_blocks;
  if (count > 0.0 && m2 > 0.0) out.skewness = (m3 / count) / std::pow(m2 / count, 1.5);
  return out;
}

}  // namespace

SwingEvidence SwingAboutFlexionAxis(const Recording& r, const Calibration& calibration,
                                    double tilt_rad) {
  double count = 0.0, m2 = 0.0, m3 = 0.0;
  int walking_blocks = 0;
  ForEachBlock(r, [&](std::size_t begin, std::size_t end) {
    if (!IsSwingBlock(r, {begin, end})) return;
    AddSwingBlock(r, begin, end, calibration, tilt_rad, count, m2, m3);
    ++walking_blocks;
  });
  return SwingFromMoments(count, m2, m3, walking_blocks);
}

void SwingBlockCutter::Cut(const std::vector<double>& t_s, bool at_end,
                           std::vector<SampleRange>& blocks) {
  for (; next_ < t_s.size(); ++next_) {
    if (t_s[next_] - t_s[begin_] >= kBlockS) {
      blocks.push_back({begin_, next_});
      begin_ = next_;
    }
  }
  if (at_end && begin_ < t_s.size()) {
    blocks.push_back({begin_, t_s.size()});
    begin_ = t_s.size();
  }
}

std::vector<SampleRange> SwingBlocks(const std::vector<double>& t_s) {
  std::vector<SampleRange> blocks;
  SwingBlockCutter().Cut(t_s, true, blocks);
  return blocks;
}

bool IsSwingBlock(const Recording& r, SampleRange range) {
  const double n = static_cast<double>(range.end - range.begin);
  if (n < 2.0) return false;
  double rate2_sum = 0.0;
  for (std::size_t k = range.begin; k < range.end; ++k) rate2_sum += r.Gyro(k).squaredNorm();
  return IsWalkingBlock(rate2_sum, n);
}

SwingEvidence SwingAboutFlexionAxis(const Recording& r, const std::vector<SampleRange>& walking,
                                    const Calibration& calibration, double tilt_rad) {
  double count = 0.0, m2 = 0.0, m3 = 0.0;
  for (const SampleRange& block : walking) {
    AddSwingBlock(r, block.begin, block.end, calibration, tilt_rad, count, m2, m3);
  }
  return SwingFromMoments(count, m2, m3, static_cast<int>(walking.size()));
}

LegFrame DecideLegFrame(const SwingEvidence& swing, const GravitySums& gravity, double tilt_rad) {
  LegFrame frame;
  frame.tilt_rad = tilt_rad;
  frame.swing_skewness = swing.skewness;
  frame.walking_blocks = swing.walking_blocks;
  frame.forward_resolved =
      swing.walking_blocks >= kMinWalkingBlocks && std::abs(swing.skewness) >= kMinSwingSkewness;
  if (frame.forward_resolved && swing.skewness < 0.0) frame.z_sign = -1;
  const Eigen::Vector3d up = gravity.Direction(&frame.gravity_from);
  // The leg frame's y before the turn, in sensor coordinates: R_x(-tilt) e_y.
  const Eigen::Vector3d leg_y(0.0, std::cos(tilt_rad), -std::sin(tilt_rad));
  frame.gravity_alignment = up.dot(leg_y);
  frame.up_resolved = std::abs(frame.gravity_alignment) >= kMinLegAlignment;
  if (frame.up_resolved && frame.gravity_alignment < 0.0) frame.y_sign = -1;
  return frame;
}

}  // namespace shankcal::internal
