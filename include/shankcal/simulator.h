// Synthetic shank gyro recordings with known truth, for tests, benchmarks and the
// paper's experiments (datasets/*.json).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/recording.h"

namespace shankcal {

// What the wearer is doing. Labels as written in TRUTH.csv.
enum class Activity { kWalk, kCurve, kTurn, kStairsUp, kStairsDown, kRest, kFidget };
const char* ActivityLabel(Activity activity);

// One bout of the scenario's schedule.
struct ActivityBout {
  Activity activity = Activity::kWalk;
  double duration_s = 60.0;
  // Walking speed for gait activities, m/s. Sets cadence and swing amplitude.
  double speed_m_s = 1.3;
  // Path radius for kCurve, m (the paper's Fig. 3 curve: about 65 m). Positive curves to
  // the left (counter-clockwise seen from above), negative to the right.
  double curve_radius_m = 65.0;
};

// Everything that defines a synthetic recording. The units are in the names; defaults
// give a healthy adult walking on level ground with a 100 Hz IMU.
struct GaitScenario {
  std::string name = "default";
  // Free text saying what the scenario reproduces (datasets/README.md). Default: empty.
  std::string description;
  double sample_rate_hz = 100.0;
  // The schedule, played in order. When `hours` > 0 the simulator instead draws a
  // daily-life schedule of that length (walking, curves, turns, stairs, rest, fidget).
  std::vector<ActivityBout> bouts;
  double hours = 0.0;

  // Mounting offset theta(t): initial value, linear drift, and re-seat steps.
  double offset_initial_deg = 12.0;
  double offset_drift_deg_per_h = 10.0 / 14.0;
  int reseat_steps = 0;          // number of sudden re-seats, at random rest times
  double reseat_step_deg = 4.0;  // typical magnitude (0.75-1.25 times this, sign random)

  // Gyro error model, sensor frame.
  double bias_initial_deg_s = 0.1;       // magnitude of the initial bias vector
  double bias_drift_deg_s = 0.05;        // amplitude of the slow, temperature-like drift
  double noise_density_deg_s = 0.05;     // white noise std per sample, deg/s

  // Gait realism.
  double stride_variability = 0.08;      // relative stride-to-stride variation
  // Amplitude of the off-axis (ab/adduction, axial rotation) rate vector; random phase
  // relative to the swing, drawn per stride (see simulator.cc).
  double off_axis_amplitude_deg_s = 25;
  double wobble_amplitude_deg_s = 8;     // soft-tissue wobble of the band
  double heel_strike_shock_deg_s = 40;   // peak of the heel-strike transient
  double stairs_axis_tilt_deg = 15;      // how far the stair swing axis leaves the level one

  // Sharp turns (kTurn bouts): heading change drawn uniformly in [min, max] deg, random
  // sign, while stepping. Defaults: 90 and 180 deg.
  double turn_angle_min_deg = 90.0;
  double turn_angle_max_deg = 180.0;
  // Chance that a rest bout is spent sitting (shank inclined, leg rotated) rather than
  // standing. Default: 0.6.
  double sitting_probability = 0.6;
  // Rate amplitude of each random-axis fidget component (0.5-3 Hz). Default: 30 deg/s.
  double fidget_amplitude_deg_s = 30.0;
  // Accelerometer white noise std per sample. Default: 0.02 m/s^2.
  double accel_noise_m_s2 = 0.02;

  // Which gait model moves the shank: "a" (default; symmetric off-axis motion with
  // random phase, so the STL optimum is the mount angle: src/sim/motion_model.h) or "b"
  // (written for testing: phase-locked, coning off-axis motion, continuous heading
  // drift; its STL optimum is tilted by a small angle that the simulator computes and
  // adds to TRUTH's offset_deg: src/sim/gait_model_b.h). Default: "a".
  std::string gait_model = "a";
  // Model B only: peak-ish rate of the slow heading drift while walking (gentle curves
  // on top of the schedule's), deg/s. Default: 3.0 deg/s.
  double gait_b_heading_drift_deg_s = 3.0;
  // Model B only: amplitude of the axial rotation locked to the swing (its coning with
  // the flexion gives the mean body rate on S.x), deg. Default: 6.5 deg.
  double gait_b_axial_coupling_deg = 6.5;
  // Model B only: amplitude of the ab/adduction locked to the swing, deg.
  // Default: 3.0 deg.
  double gait_b_abduction_coupling_deg = 3.0;
};

// Truth sampled on a regular grid (TRUTH.csv rows).
struct SimulationTruth {
  std::vector<double> t_s;
  // The offset that the STL criterion finds in level walking (see simulator.cc).
  // Continuous in time, not wrapped into (-90, 90].
  std::vector<double> offset_deg;
  std::vector<Eigen::Vector3d> bias_rad_s;
  std::vector<Activity> activity;
  // Model B only (empty for model A): the times at which each stride begins (stride
  // phase crosses a whole number; the heel strike), s, over the whole recording. Between
  // two of them in steady level walking the shank returns to its attitude apart from
  // the heading change.
  std::vector<double> stride_start_s;
  // Model B only (0 for model A): the functional-axis tilt c, deg, that TRUTH's
  // offset_deg includes (offset_deg = mount angle + c).
  double functional_axis_tilt_deg = 0.0;
};

struct Simulation {
  Recording recording;  // t, gyro (rad/s, sensor frame), accel
  SimulationTruth truth;
};

// Deterministic for a given scenario and seed.
Simulation SimulateGait(const GaitScenario& scenario, std::uint64_t seed);

// Reads a scenario JSON file (datasets/*.json). Throws InputError naming the file and
// the field on bad content.
GaitScenario LoadScenario(const std::string& path);

// What `shankcal simulate` and the Python module's simulate() are given beyond the seed:
// a scenario file and overrides of it, each unset by default.
struct ScenarioRequest {
  std::string scenario_path;            // empty: the default scenario
  double hours = -1.0;                  // a daily-life schedule of this many hours; < 0: unset
  double offset_initial_deg = NAN;      // NaN: the scenario's
  double offset_drift_deg_per_h = NAN;  // NaN: the scenario's
  int reseat_steps = -1;                // < 0: the scenario's
  std::string gait_model;               // "a" or "b"; empty: the scenario's
};

// The scenario file (or the default) with the request's overrides. Throws InputError for a
// bad scenario file and UsageError naming the option (--hours) for hours = 0, or when there
// is nothing to simulate (no file, no hours).
GaitScenario ResolveScenario(const ScenarioRequest& request);

// TRUTH.csv: t,offset_deg,bx,by,bz,activity, atomically (output_files.h).
void WriteTruthCsv(const std::string& path, const SimulationTruth& truth);

}  // namespace shankcal
