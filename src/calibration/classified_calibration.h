// Calibrate for windows classified beforehand (internal): `calibrate --low-memory` reads a
// week's rates block by block and keeps only the samples that the solve reads again
// (estimators/window_stream.h), so the calibration cannot classify its windows from the
// samples itself.
#pragma once

#include <vector>

#include "estimators/axis_detection.h"
#include "estimators/window_classification.h"
#include "shankcal/calibration.h"

namespace shankcal::internal {

// Calibrate(recording, segmentation, grid, options) with the windows' `classes` given.
// `swing_blocks`: the swing's walking blocks of `recording` (SwingAboutFlexionAxis), or
// null to find them in it (a whole recording). The recording needs only the samples of
// the windows that may inform the offset (MayInform) and of those blocks.
CalibrationResult CalibrateClassified(const Recording& recording,
                                      const Segmentation& segmentation,
                                      const std::vector<GridWindowResult>& grid,
                                      const WindowClasses& classes,
                                      const std::vector<SampleRange>* swing_blocks,
                                      const CalibrationOptions& options);

}  // namespace shankcal::internal
