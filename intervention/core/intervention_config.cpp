#include "intervention/core/intervention_config.h"

namespace usar::intervention {

const char* severity_name(Severity s) {
  switch (s) {
    case Severity::kInfo: return "info";
    case Severity::kWarning: return "warning";
    case Severity::kCritical: return "critical";
  }
  return "warning";
}

}  // namespace usar::intervention
