#include "robot_controller/config/behaviour_yaml.h"

#include <yaml-cpp/yaml.h>

#include "common/config/yaml_reader.h"
#include "robot_controller/config/controller_config_yaml.h"

namespace usar::controller {

std::string behaviour_set_to_yaml(const std::string& active, const std::vector<BehaviourConfig>& behaviours) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "active" << YAML::Value << active;
  out << YAML::Key << "behaviours" << YAML::Value << YAML::BeginMap;
  for (const auto& b : behaviours) {
    out << YAML::Key << b.name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "schemas" << YAML::Value << YAML::BeginMap;
    for (const auto& s : b.schemas) {
      out << YAML::Key << s.name << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "type" << YAML::Value << s.type;
      out << YAML::Key << "gain" << YAML::Value << s.gain;
      if (!s.params.empty()) {
        out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
        for (const auto& p : s.params.values()) out << YAML::Key << p.name << YAML::Value << p.value;
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

bool load(const std::string& text, const std::string& source, YAML::Node& node, ParsedBehaviours& out) {
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    out.error = source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                ": YAML syntax error: " + e.msg;
    return false;
  }
  if (!node.IsMap()) {
    out.error = source + ": expected a YAML mapping" + (node.IsNull() ? " (the document is empty)" : "");
    return false;
  }
  return true;
}

void finish(config::Errors& errors, ParsedBehaviours& out) {
  out.ok = errors.empty();
  if (!out.ok) {
    out.error = errors.to_string();
    if (!out.error.empty() && out.error.back() == '\n') out.error.pop_back();
  }
}

}  // namespace

ParsedBehaviours parse_behaviour_set(const std::string& text, const std::string& source) {
  ParsedBehaviours out;
  YAML::Node node;
  if (!load(text, source, node, out)) return out;
  config::Errors errors;
  {
    config::MapReader m(node, source, "", errors);
    m.get("active", out.active);
    if (!m.has("active")) m.error("active", "a behaviour set names its active behaviour");
    if (!m.has("behaviours")) m.error("behaviours", "a behaviour set needs a 'behaviours' mapping");
    read_behaviours(m, out.behaviours);
  }
  finish(errors, out);
  return out;
}

ParsedBehaviours parse_behaviour(const std::string& text, const std::string& name, const std::string& source) {
  ParsedBehaviours out;
  YAML::Node node;
  if (!load(text, source, node, out)) return out;
  // {schemas: ...} names nothing: wrap it as {name: {schemas: ...}}.
  YAML::Node wrapped(YAML::NodeType::Map);
  if (node["schemas"]) {
    wrapped[name.empty() ? std::string("unnamed") : name] = node;
  } else {
    if (node.size() != 1) {
      out.error = source + ": expected one behaviour ({schemas: ...} or {<name>: {schemas: ...}}), got " +
                  std::to_string(node.size()) + " entries";
      return out;
    }
    wrapped = node;
  }
  YAML::Node doc(YAML::NodeType::Map);
  doc["behaviours"] = wrapped;
  config::Errors errors;
  {
    config::MapReader m(doc, source, "", errors);
    read_behaviours(m, out.behaviours);
  }
  finish(errors, out);
  return out;
}

}  // namespace usar::controller
