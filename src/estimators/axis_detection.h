// Which file axis is which (internal): the sensor frame S found from the data, for
// --axes auto. S.y runs along the shank, pointing up; S.z is the flexion axis, pointing to
// the subject's right, for either leg; S.x = S.y x S.z, forward when the offset is zero.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/calibration_model.h"
#include "shankcal/leg_frame.h"
#include "shankcal/recording.h"

namespace shankcal::internal {

struct AxisDetection {
  std::string spec;  // the mapping found, as --axes takes it ("-z,y,x")
  // The same as a rotation: row i is sensor axis i in file coordinates.
  Eigen::Matrix3d sensor_from_file = Eigen::Matrix3d::Identity();
  // |cos| of the angle between the leg axis chosen and the mean specific force (still
  // blocks, else walking ones: the shank's mean over a stride is about vertical). 0
  // without an accelerometer.
  double leg_alignment = 0.0;
  // |component| of the walking rate's principal axis on the flexion axis chosen.
  double flexion_alignment = 0.0;
  // Third standardised moment of the walking rate about S.z: the forward swing is a short
  // peak of 300-400 deg/s, stance a longer, slower return, so it is positive when S.z
  // points to the subject's right (0.9-1.1 on the shared shin recordings).
  double swing_skewness = 0.0;
  std::string leg_from;    // "still", "walking" or "gyro" (no accelerometer)
  std::string unresolved;  // what the data cannot tell ("" when all is known)
  int walking_blocks = 0, still_blocks = 0;
};

// From a recording read with the identity mapping (the file's own axes), in 1 s blocks:
// still ones (mean rate below 10 deg/s, each specific-force axis steadier than 0.3 m/s^2)
// give gravity; walking ones (RMS rate above 50 deg/s) the flexion axis and its sign.
// Without an accelerometer the leg axis is the one of the other two that turns more
// beside the flexion axis (the principal component taken out): rotation about the shank
// exceeds ab/adduction 1.9-8.3 times on every shared shin recording, though not in gait
// model A, whose two are alike. Its sign cannot be told: y points up or down, which turns
// the offset's sign. Throws UsageError naming --axes when the data cannot decide: fewer than 10
// walking blocks, a leg axis within 37 degrees of no file axis (alignment below 0.8), a
// flexion axis below 0.75 alignment or along the leg axis, a swing skewness below 0.3, or
// (without an accelerometer) the two other axes turning within 1.25 times of each other.
AxisDetection DetectAxes(const Recording& file_frame);

// The swing skewness about S.z of a recording in the sensor frame (given --axes): below
// -0.3, S.z points to the subject's left, and the leg frame comes out turned by 180
// degrees about y. 0 with fewer than 10 walking blocks.
double SwingSkewnessAboutZ(const Recording& sensor_frame);

// The specific force summed over the still and the walking 1 s blocks (as DetectAxes
// classifies them), so that several recordings (slices of one file) add up.
struct GravitySums {
  Eigen::Vector3d still = Eigen::Vector3d::Zero(), walking = Eigen::Vector3d::Zero();
  double still_samples = 0.0, walking_samples = 0.0;
  int still_blocks = 0, walking_blocks = 0;
  bool has_accel = false;

  void Add(const GravitySums& other);
  // The mean specific force's direction (up when still): over the still blocks when there
  // are 3 or more, else over the walking ones (the shank's mean over a stride is about
  // vertical); zero without either. `from`: "still", "walking" or "none".
  Eigen::Vector3d Direction(std::string* from) const;
};

// Zero sums for a recording without an accelerometer.
GravitySums SumGravity(const Recording& sensor_frame);

// The forward swing's evidence about the calibrated flexion axis u(theta(t), tilt): the
// third standardised moment of the bias-free rate about it over the walking 1 s blocks.
struct SwingEvidence {
  double skewness = 0.0;
  int walking_blocks = 0;
};
SwingEvidence SwingAboutFlexionAxis(const Recording& sensor_frame, const Calibration& calibration,
                                    double tilt_rad);

// The samples [begin, end) of one of a recording's 1 s blocks (which start at a sample and
// end at the first sample 1 s or more after it).
struct SampleRange {
  std::size_t begin = 0, end = 0;
};

// Sums over the samples of one kind of 1 s block (still or walking), for the axis
// detection and the swing's skewness.
struct BlockSums {
  double count = 0.0;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rate_outer = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rate2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate3 = Eigen::Vector3d::Zero();
  int blocks = 0;
};

// SwingSkewnessAboutZ of a recording whose 1 s blocks (SwingBlocks) come one at a time,
// in time order, each with its samples (`grid --low-memory`): the same number.
class SwingAboutZStream {
 public:
  void AddBlock(const Recording& sensor_frame, SampleRange block);
  double Skewness() const;

 private:
  BlockSums still_, walking_;
};

// The 1 s blocks that the swing above is measured on, from the times alone.
std::vector<SampleRange> SwingBlocks(const std::vector<double>& t_s);

// SwingBlocks as the times arrive: Cut(t_s, at_end, blocks) appends the blocks that the
// times so far close (with `at_end`, the last one too); call again with more appended.
class SwingBlockCutter {
 public:
  void Cut(const std::vector<double>& t_s, bool at_end, std::vector<SampleRange>& blocks);
  std::size_t open_begin() const { return begin_; }  // the first sample of no block yet

 private:
  std::size_t begin_ = 0, next_ = 1;  // the open block's first sample; the next to test
};

// Whether the swing above uses the block `range` of `sensor_frame` (walking: an RMS rate
// above 50 deg/s over at least 2 samples).
bool IsSwingBlock(const Recording& sensor_frame, SampleRange range);

// The same evidence from the blocks `walking` of `sensor_frame`, in time order: those of
// SwingBlocks for which IsSwingBlock holds (not tested again), with their samples (a
// recording that holds only some of its samples: `calibrate --low-memory`). The same
// numbers as the whole recording gives.
SwingEvidence SwingAboutFlexionAxis(const Recording& sensor_frame,
                                    const std::vector<SampleRange>& walking,
                                    const Calibration& calibration, double tilt_rad);

// The leg frame's half turn (leg_frame.h) from the swing (z_sign, when at least 10 walking
// blocks have |skewness| >= 0.3) and gravity (y_sign, when the mean specific force is
// within 37 degrees of the leg frame's y before the turn, R_x(-tilt) e_y in sensor
// coordinates); each sign that the data cannot tell stays +1, as --axes said, and is
// marked unresolved. `tilt_rad` is the tilt applied.
LegFrame DecideLegFrame(const SwingEvidence& swing, const GravitySums& gravity, double tilt_rad);

}  // namespace shankcal::internal
