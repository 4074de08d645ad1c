// The Ceres problem of one offset solve (internal; the only place besides the covariance
// that builds one): the informative windows' STL bounds, stacked per knot set, and the
// offset's random-walk prior (problems/). The bias enters each bound at its estimate
// (bias_estimate.h): its parameter blocks are held constant, so the STL, which gait
// biases, never pulls on it.
//
// The cost functions read their window's current model (weight and moments) at every
// evaluation, so that each reweighting changes the bound without rebuilding the problem.
// The models live in an array sized once here, which never grows, so a cost function's
// pointer into it stays valid for the problem's life.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "calibration/parameter_layout.h"
#include "calibration/problems/priors.h"
#include "calibration/problems/window_stl_cost.h"
#include "shankcal/calibration_options.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

// A fixed-size array: sized at construction, never resized, so element addresses last.
template <typename T>
class FixedArray {
 public:
  FixedArray() = default;
  explicit FixedArray(std::size_t size) : data_(new T[size]()), size_(size) {}
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::size_t size() const { return size_; }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t size_ = 0;
};

class CalibrationProblem {
 public:
  // `layout` must outlive the problem: its knots are the parameter blocks.
  CalibrationProblem(ParameterLayout& layout, const CalibrationOptions& options);

  ceres::Problem& problem() { return *problem_; }
  // One per layout link, read by its window's cost at each evaluation.
  FixedArray<problems::WindowStlModel>& window_models() { return window_models_; }
  const FixedArray<problems::WindowStlModel>& window_models() const { return window_models_; }

  // Everything but the window terms (the offset prior) at the current parameters.
  double AuxiliaryCost();

 private:
  // Declared before problem_, so destroyed after the cost functions that point into it.
  FixedArray<problems::WindowStlModel> window_models_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ceres::ResidualBlockId> auxiliary_blocks_;
};

}  // namespace shankcal::internal
