// One window's result of the paper's grid search (grid_search.h), as GRID.csv holds it.
#pragma once

namespace shankcal {

struct GridWindowResult {
  double t_center_s = 0.0;
  double grid_deg = 0.0;      // the STL minimiser in (-90, 90]
  double stl_min_rad = 0.0;   // STL at the minimiser
  double stl_mean_rad = 0.0;  // STL averaged over theta, sampled every 5 degrees
  // 1 - stl_min / stl_mean: near 1 for single-axis swinging, near 0 for motion without
  // a preferred axis (or no motion). Derived, kept for weighting.
  double single_axis_score() const {
    return stl_mean_rad > 0.0 ? 1.0 - stl_min_rad / stl_mean_rad : 0.0;
  }
};

}  // namespace shankcal
