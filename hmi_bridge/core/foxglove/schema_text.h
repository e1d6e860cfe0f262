#pragma once

#include <string>

namespace usar::bridge::foxglove {

/// The vendored JSON Schema of a Foxglove type (schemas/*.json, embedded at
/// build time); an empty string for an unknown type.
const std::string& schema_text(const std::string& type);

}  // namespace usar::bridge::foxglove
