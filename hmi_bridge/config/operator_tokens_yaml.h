#pragma once

#include <string>

#include "hmi_bridge/core/operator_auth.h"

namespace usar::bridge {

/// Loads an operator token file (hmi.auth.tokens_file): `operators:` mapping each operator id
/// to `{token_sha256: <64 hex digits>}`. Throws config::ConfigError naming the file, line, key
/// and value (never a token: the file holds none) if anything is wrong.
Authenticator load_operator_tokens(const std::string& file);

}  // namespace usar::bridge
