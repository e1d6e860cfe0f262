// usar_bridge_token: the operators' token file of the bridge (hmi.auth.tokens_file).
// `add` makes a fresh token for an operator, prints it once on stdout and keeps only its
// SHA-256 in the file; `remove` takes an operator out; `list` names them. The file is
// checked with the bridge's own loader before it replaces the old one.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/yaml_reader.h"
#include "common/core/args.h"
#include "hmi_bridge/config/operator_tokens_yaml.h"
#include "hmi_bridge/core/operator_auth.h"

namespace {

constexpr const char* kUsage =
    "usage: usar_bridge_token add FILE OPERATOR | remove FILE OPERATOR | list FILE";

YAML::Node load_or_new(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw std::runtime_error(file + ": cannot be read (" + ec.message() + ")");
    return YAML::Node(YAML::NodeType::Map);
  }
  (void)usar::bridge::load_operator_tokens(file);  // refuses to edit a file the bridge would refuse
  return usar::config::load_file(file);
}

void save(const std::string& file, const YAML::Node& root) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot write");
    out << "# Operators of the HMI bridge: operator id -> SHA-256 of the operator's bearer token\n"
           "# (hmi.auth.tokens_file; written by ./usar bridge-token, docs/security.md).\n"
        << root << "\n";
  }
  std::filesystem::permissions(tmp, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  try {
    (void)usar::bridge::load_operator_tokens(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::filesystem::rename(tmp, file);
}

int run(int argc, char** argv) {
  std::vector<std::string> pos;
  usar::cli::ArgParser args(kUsage, "Adds, removes and lists the operators of the bridge's token file.");
  args.positionals("COMMAND FILE [OPERATOR]", "add|remove|list, the token file, the operator id", pos, 2, 3);
  if (!args.parse(argc, argv)) return 0;
  const std::string& cmd = pos[0];
  const std::string& file = pos[1];
  if (cmd == "list") {
    if (pos.size() != 2) throw std::invalid_argument(std::string("list takes only FILE\n") + kUsage);
    (void)usar::bridge::load_operator_tokens(file);
    for (const auto& kv : usar::config::load_file(file)["operators"]) std::cout << kv.first.as<std::string>() << "\n";
    return 0;
  }
  if ((cmd != "add" && cmd != "remove") || pos.size() != 3)
    throw std::invalid_argument("'" + cmd + "' with " + std::to_string(pos.size() - 1) + " arguments is not a command\n" +
                                kUsage);
  const std::string& id = pos[2];
  if (auto why = usar::bridge::invalid_operator_id(id)) throw std::invalid_argument("operator '" + id + "': " + *why);
  YAML::Node root = load_or_new(file);
  YAML::Node ops = root["operators"];
  if (cmd == "remove") {
    if (!ops || !ops[id]) throw std::invalid_argument(file + ": no operator '" + id + "'");
    if (ops.size() == 1)
      throw std::invalid_argument(file + ": '" + id + "' is the last operator; delete the file and unset "
                                  "hmi.auth.tokens_file instead (the bridge then listens on loopback only)");
    ops.remove(id);
    save(file, root);
    std::cerr << "operator '" << id << "' removed from " << file << "; restart the bridge to apply\n";
    return 0;
  }
  const std::string token = usar::bridge::generate_token();
  YAML::Node entry(YAML::NodeType::Map);
  entry["token_sha256"] = usar::bridge::format_token_digest(usar::bridge::token_digest(token));
  root["operators"][id] = entry;
  save(file, root);
  std::cerr << "operator '" << id << "' has a new token in " << file
            << " (shown once, below; restart the bridge to apply)\n";
  std::cout << token << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "usar_bridge_token: " << e.what() << "\n";
    return 1;
  }
}
