#include "robot_controller/core/behaviour.h"

#include <algorithm>
#include <stdexcept>

#include "common/core/rng.h"
#include "robot_controller/core/schema_types.h"

namespace usar::controller {

namespace {

std::uint64_t schema_seed(std::uint64_t seed, const std::string& behaviour, const std::string& schema) {
  return derive_seed(derive_seed(seed, behaviour.c_str()), schema.c_str());
}

std::string join(const std::vector<std::string>& v, const char* sep = "; ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace

Behaviour::Behaviour(const BehaviourConfig& cfg, std::uint64_t seed) : name_(cfg.name), seed_(seed) {
  slots_.reserve(kMaxSchemasPerBehaviour);
  for (const auto& s : cfg.schemas) {
    const auto problems = check_schema(s);
    if (!problems.empty()) throw std::invalid_argument("behaviour '" + name_ + "', schema '" + s.name + "': " + join(problems));
    slots_.push_back({s, make_schema(s.type, s.params, schema_seed(seed_, name_, s.name))});
  }
}

BehaviourConfig Behaviour::config() const {
  BehaviourConfig b;
  b.name = name_;
  for (const auto& s : slots_) b.schemas.push_back(s.config);
  return b;
}

ActionVector Behaviour::evaluate(const SchemaContext& ctx, std::vector<SchemaOutput>& out) {
  ActionVector sum;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const ActionVector v = slots_[i].schema->update(ctx).scaled(slots_[i].config.gain);
    SchemaOutput& o = out[i];
    o.name.assign(slots_[i].config.name);
    o.type.assign(slots_[i].config.type);
    o.gain = slots_[i].config.gain;
    o.vector = v;
    if (v.is_finite()) sum += v;
  }
  return sum;
}

Behaviour::Slot* Behaviour::find(const std::string& name) {
  for (auto& s : slots_)
    if (s.config.name == name) return &s;
  return nullptr;
}

EditResult Behaviour::add_schema(const std::string& name, const std::string& type) {
  if (!valid_name(name)) return EditResult::refused("schema name '" + name + "' is not 1-64 of [A-Za-z0-9_-]");
  if (find(name) != nullptr)
    return EditResult::refused("behaviour '" + name_ + "' already has a schema named '" + name + "'");
  if (find_schema_type(type) == nullptr)
    return EditResult::refused("unknown schema type '" + type + "' (allowed: " + schema_type_names() + ")");
  if (size() >= kMaxSchemasPerBehaviour)
    return EditResult::refused("behaviour '" + name_ + "' already has the most schemas allowed (" +
                               std::to_string(kMaxSchemasPerBehaviour) + ")");
  SchemaConfig s = default_schema(name, type);
  slots_.push_back({s, make_schema(type, s.params, schema_seed(seed_, name_, name))});
  return EditResult::accepted();
}

EditResult Behaviour::remove_schema(const std::string& name) {
  auto it = std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.config.name == name; });
  if (it == slots_.end()) {
    std::vector<std::string> names;
    for (const auto& s : slots_) names.push_back(s.config.name);
    return EditResult::refused("behaviour '" + name_ + "' has no schema '" + name + "' (it has: " +
                               (names.empty() ? std::string("none") : join(names, ", ")) + ")");
  }
  slots_.erase(it);
  return EditResult::accepted();
}

EditResult Behaviour::set_param(const std::string& schema, const std::string& param, double value) {
  Slot* s = find(schema);
  if (s == nullptr) {
    std::vector<std::string> names;
    for (const auto& x : slots_) names.push_back(x.config.name);
    return EditResult::refused("behaviour '" + name_ + "' has no schema '" + schema + "' (it has: " +
                               (names.empty() ? std::string("none") : join(names, ", ")) + ")");
  }
  const SchemaTypeInfo* info = find_schema_type(s->config.type);
  const ParamSpec* spec = param == "gain" ? &info->gain : find_spec(info->params, param);
  if (spec == nullptr)
    return EditResult::refused("schema '" + schema + "' (" + s->config.type + ") has no parameter '" + param +
                               "' (allowed: gain" + (info->params.empty() ? "" : ", " + spec_names(info->params)) + ")");
  if (auto e = check_param(*spec, value); !e.empty()) return EditResult::refused("schema '" + schema + "': " + e);
  if (param == "gain") {
    s->config.gain = value;
  } else {
    s->config.params.set(param, value);
    s->schema->set_param(param, value);
  }
  return EditResult::accepted();
}

BehaviourSet::BehaviourSet(const std::vector<BehaviourConfig>& behaviours, const std::string& active,
                           std::uint64_t seed, std::vector<std::string> required)
    : seed_(seed), required_(std::move(required)) {
  const auto problems = check(behaviours, active, required_);
  if (!problems.empty()) throw std::invalid_argument("invalid behaviour set: " + join(problems));
  behaviours_.reserve(kMaxBehaviours);
  for (const auto& b : behaviours) behaviours_.push_back(std::make_unique<Behaviour>(b, seed_));
  for (std::size_t i = 0; i < behaviours_.size(); ++i)
    if (behaviours_[i]->name() == active) active_ = i;
}

std::vector<std::string> BehaviourSet::check(const std::vector<BehaviourConfig>& behaviours, const std::string& active,
                                             const std::vector<std::string>& required) {
  std::vector<std::string> problems;
  if (behaviours.empty()) problems.push_back("a behaviour set needs at least one behaviour");
  if (static_cast<int>(behaviours.size()) > kMaxBehaviours)
    problems.push_back("at most " + std::to_string(kMaxBehaviours) + " behaviours are allowed");
  for (std::size_t i = 0; i < behaviours.size(); ++i) {
    const auto& b = behaviours[i];
    if (!valid_name(b.name)) problems.push_back("behaviour name '" + b.name + "' is not 1-64 of [A-Za-z0-9_-]");
    for (std::size_t j = 0; j < i; ++j)
      if (behaviours[j].name == b.name) problems.push_back("behaviour '" + b.name + "' is defined twice");
    if (static_cast<int>(b.schemas.size()) > kMaxSchemasPerBehaviour)
      problems.push_back("behaviour '" + b.name + "' has more than " + std::to_string(kMaxSchemasPerBehaviour) + " schemas");
    for (std::size_t k = 0; k < b.schemas.size(); ++k) {
      for (const auto& e : check_schema(b.schemas[k])) problems.push_back("behaviour '" + b.name + "', schema '" + b.schemas[k].name + "': " + e);
      for (std::size_t j = 0; j < k; ++j)
        if (b.schemas[j].name == b.schemas[k].name)
          problems.push_back("behaviour '" + b.name + "' has two schemas named '" + b.schemas[k].name + "'");
    }
  }
  auto has = [&](const std::string& n) {
    return std::any_of(behaviours.begin(), behaviours.end(), [&](const auto& b) { return b.name == n; });
  };
  if (!behaviours.empty() && !has(active)) problems.push_back("the active behaviour '" + active + "' is not defined");
  for (const auto& r : required)
    if (!has(r)) problems.push_back("behaviour '" + r + "' is required (the FSM's approach state runs it)");
  return problems;
}

Behaviour* BehaviourSet::find(const std::string& name) {
  for (auto& b : behaviours_)
    if (b->name() == name) return b.get();
  return nullptr;
}

std::vector<BehaviourConfig> BehaviourSet::configs() const {
  std::vector<BehaviourConfig> out;
  for (const auto& b : behaviours_) out.push_back(b->config());
  return out;
}

std::vector<std::string> BehaviourSet::names() const {
  std::vector<std::string> out;
  for (const auto& b : behaviours_) out.push_back(b->name());
  return out;
}

std::string BehaviourSet::known() const { return join(names(), ", "); }

EditResult BehaviourSet::switch_to(const std::string& name) {
  for (std::size_t i = 0; i < behaviours_.size(); ++i)
    if (behaviours_[i]->name() == name) {
      if (i == active_) return EditResult::accepted();  // already active: nothing changes
      active_ = i;
      return done(EditResult::accepted());
    }
  return EditResult::refused("no behaviour '" + name + "' (defined: " + known() + ")");
}

EditResult BehaviourSet::add_behaviour(const BehaviourConfig& b) {
  if (find(b.name) != nullptr) return EditResult::refused("behaviour '" + b.name + "' already exists");
  if (static_cast<int>(behaviours_.size()) >= kMaxBehaviours)
    return EditResult::refused("a robot holds at most " + std::to_string(kMaxBehaviours) + " behaviours");
  std::vector<BehaviourConfig> one{b};
  const auto problems = check(one, b.name, {});
  if (!problems.empty()) return EditResult::refused(join(problems));
  behaviours_.push_back(std::make_unique<Behaviour>(b, seed_));
  return done(EditResult::accepted());
}

EditResult BehaviourSet::remove_behaviour(const std::string& name) {
  for (std::size_t i = 0; i < behaviours_.size(); ++i) {
    if (behaviours_[i]->name() != name) continue;
    if (i == active_)
      return EditResult::refused("behaviour '" + name + "' is active; switch to another behaviour before removing it");
    if (std::find(required_.begin(), required_.end(), name) != required_.end())
      return EditResult::refused("behaviour '" + name + "' is required: the FSM's approach state runs it");
    const std::string active_name = behaviours_[active_]->name();
    behaviours_.erase(behaviours_.begin() + static_cast<std::ptrdiff_t>(i));
    for (std::size_t k = 0; k < behaviours_.size(); ++k)
      if (behaviours_[k]->name() == active_name) active_ = k;
    return done(EditResult::accepted());
  }
  return EditResult::refused("no behaviour '" + name + "' (defined: " + known() + ")");
}

EditResult BehaviourSet::add_schema(const std::string& behaviour, const std::string& schema, const std::string& type) {
  Behaviour* b = find(behaviour);
  if (b == nullptr) return EditResult::refused("no behaviour '" + behaviour + "' (defined: " + known() + ")");
  return done(b->add_schema(schema, type));
}

EditResult BehaviourSet::remove_schema(const std::string& behaviour, const std::string& schema) {
  Behaviour* b = find(behaviour);
  if (b == nullptr) return EditResult::refused("no behaviour '" + behaviour + "' (defined: " + known() + ")");
  return done(b->remove_schema(schema));
}

EditResult BehaviourSet::set_param(const std::string& behaviour, const std::string& schema, const std::string& param,
                                   double value) {
  Behaviour* b = find(behaviour);
  if (b == nullptr) return EditResult::refused("no behaviour '" + behaviour + "' (defined: " + known() + ")");
  return done(b->set_param(schema, param, value));
}

EditResult BehaviourSet::replace(const std::vector<BehaviourConfig>& behaviours, const std::string& active) {
  const auto problems = check(behaviours, active, required_);
  if (!problems.empty()) return EditResult::refused(join(problems));
  std::vector<std::unique_ptr<Behaviour>> fresh;
  fresh.reserve(kMaxBehaviours);
  for (const auto& b : behaviours) fresh.push_back(std::make_unique<Behaviour>(b, seed_));
  behaviours_ = std::move(fresh);
  for (std::size_t i = 0; i < behaviours_.size(); ++i)
    if (behaviours_[i]->name() == active) active_ = i;
  return done(EditResult::accepted());
}

}  // namespace usar::controller
