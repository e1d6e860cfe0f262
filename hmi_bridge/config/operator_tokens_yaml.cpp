#include "hmi_bridge/config/operator_tokens_yaml.h"

#include <map>

#include "common/config/yaml_reader.h"

namespace usar::bridge {

using config::MapReader;

Authenticator load_operator_tokens(const std::string& file) {
  YAML::Node node = config::load_file(file);  // throws ConfigError with file:line for syntax errors
  if (!node.IsMap()) throw config::ConfigError(file + ": expected a YAML mapping with the key 'operators'");
  config::Errors errors;
  std::map<std::string, TokenDigest> digests;
  std::map<TokenDigest, std::string> owner;
  {
    MapReader root(node, file, "", errors);
    if (!root.has("operators")) root.error("operators", "missing: map each operator id to {token_sha256: <64 hex>}");
    for (auto& [id, om] : root.named_maps("operators")) {
      if (auto why = invalid_operator_id(id)) {
        root.error("operators", "'" + id + "': " + *why);
        continue;
      }
      std::string hex;
      om.get("token_sha256", hex);
      const auto d = parse_token_digest(hex);
      if (!d) {
        om.error("token_sha256", hex.empty() ? "missing: the SHA-256 of the operator's token, 64 hex digits "
                                               "(./usar bridge-token add FILE " + id + ")"
                                             : "'" + hex + "' is not 64 hex digits (the SHA-256 of the token)");
        continue;
      }
      if (const auto [it, fresh] = owner.emplace(*d, id); !fresh) {
        om.error("token_sha256", "the same token as operator '" + it->second + "': give each operator its own");
        continue;
      }
      digests[id] = *d;
    }
    if (digests.empty() && errors.empty()) root.error("operators", "no operators: authentication would refuse everyone");
  }
  errors.throw_if_any("operator tokens " + file);
  return Authenticator(std::move(digests));
}

}  // namespace usar::bridge
