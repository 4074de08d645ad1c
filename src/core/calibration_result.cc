// Labels of the calibration's result (include/shankcal/calibration_result.h).
#include "shankcal/calibration_result.h"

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

}  // namespace shankcal
