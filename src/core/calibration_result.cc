// Labels of the calibration's result (include/shankcal/calibration_result.h).
#include "shankcal/calibration_result.h"

#include <string>

namespace shankcal {

const char* WindowRoleLabel(WindowRole role) {
  switch (role) {
    case WindowRole::kRest: return "rest";
    case WindowRole::kInformative: return "informative";
    case WindowRole::kUninformative: return "uninformative";
    case WindowRole::kSaturated: return "saturated";
  }
  return "unknown";
}

std::string BiasSourceText(const CalibrationResult& result) {
  const std::string rest = "from " + std::to_string(result.rest_windows) + " rest window" +
                           (result.rest_windows == 1 ? "" : "s");
  const auto& source = result.bias_source;
  if (source[0] == source[1] && source[1] == source[2]) {
    if (source[0] == "rest") return rest;
    if (source[0] == "quiet") {
      // Weaker than rest: each pause's mean is the bias to its net turn over its length.
      return "from " + std::to_string(result.quiet_windows) + " windows of " +
             std::to_string(result.quiet_pauses) + " quiet pause" +
             (result.quiet_pauses == 1 ? "" : "s") +
             " (no rest windows: standing or sitting with sway, each pause's mean the bias "
             "to its net turn over its length)";
    }
    // Without rest nothing in the recording measures it: say so, and why walking cannot.
    return result.rest_windows == 0
               ? "from the zero-mean prior: the recording has no rest windows, and walking "
                 "does not show the bias (gait biases the STL; gravity in motion is not used)"
               : "from the zero-mean prior: its " + std::to_string(result.rest_windows) +
                     " rest window" + (result.rest_windows == 1 ? " says" : "s say") +
                     " too little";
  }
  std::string text;
  for (const char* wanted : {"rest", "prior"}) {
    std::string axes;
    for (int axis = 0; axis < 3; ++axis) {
      if (source[axis] != wanted) continue;
      if (!axes.empty()) axes += ", ";
      axes += "xyz"[axis];
    }
    if (axes.empty()) continue;
    if (!text.empty()) text += "; ";
    text += axes + (std::string(wanted) == "rest" ? " " + rest : " from the zero-mean prior");
  }
  return text;
}

}  // namespace shankcal
