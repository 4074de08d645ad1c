// The band's tilt about the sensor's x at a calibrated offset (internal): the diagnostic
// that OUT.json's "tilt" reports whether or not the tilt was estimated jointly
// (shankcal/leg_frame.h has the model).
//
// At the calibration's theta(t), b(t) and weights lambda_w, each used window's majorized
// bound is tr C_w - f_w(tilt), with C_w = C0 + m0 (b - m)(b - m)^T (problems/window_moments.h)
// and, for u = (s, sin(tilt) c, cos(tilt) c), s = sin theta_w, c = cos theta_w,
//
//   f_w(tilt) = u^T C_w u = const + 2 s c (C_xy sin tilt + C_xz cos tilt)
//                         + c^2 (C_yz sin 2 tilt + (C_zz - C_yy) / 2 cos 2 tilt),
//
// a trigonometric polynomial. The recording-wide tilt maximises sum_w lambda_w f_w (a 0.1
// degree grid over +-45 degrees, then Newton), the weights c_k refreshed at it (majorize-
// minimize, 4 rounds); each window's own, its f_w alone.
#pragma once

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

// The diagnostic at `result`'s offset, bias and objective weights. With `joint_tilt_rad`
// (the solve's estimate, when estimated), the recording-wide tilt is that one, and the
// windows' own are found at it.
TiltReport EstimateTiltAtOffset(const Recording& recording, const Segmentation& segmentation,
                                const CalibrationResult& result, const CalibrationOptions& options,
                                const double* joint_tilt_rad);

}  // namespace shankcal::internal
