#pragma once

#include <string>
#include <vector>

#include "common/core/params.h"
#include "intervention/core/intervention_config.h"

namespace usar::intervention {

/// What a recogniser type is and which parameters it takes (with ranges).
struct RecogniserTypeInfo {
  std::string type;
  std::string description;
  Severity default_severity = Severity::kWarning;
  int default_raise_after = 1;
  int default_clear_after = 10;
  std::vector<ParamSpec> params;
};

/// Every registered recogniser type, in a stable order.
const std::vector<RecogniserTypeInfo>& recogniser_types();

/// The type named `type`, or nullptr.
const RecogniserTypeInfo* find_recogniser_type(const std::string& type);

/// The recognisers a profile gets unless it says otherwise: one of each type,
/// named after its type, at its defaults.
std::vector<RecogniserConfig> default_recognisers();

}  // namespace usar::intervention
