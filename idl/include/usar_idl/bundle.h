#pragma once

#include <string_view>

namespace usar::idl {

/// The text of every IDL file of the data model, concatenated in dependency
/// order with preprocessor lines (#include, include guards) removed: a single
/// self-contained OMG IDL document (what Foxglove's `omgidl` encoding expects).
std::string_view bundle();

}  // namespace usar::idl
