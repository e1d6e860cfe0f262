#include "intervention/core/recogniser_types.h"

#include <functional>
#include <stdexcept>

#include "intervention/core/recognisers/confused.h"
#include "intervention/core/recognisers/controller_offline.h"
#include "intervention/core/recognisers/operator_neglect.h"
#include "intervention/core/recognisers/safe_stop.h"
#include "intervention/core/recognisers/stuck.h"
#include "intervention/core/recognisers/victim_spotted.h"

namespace usar::intervention {

namespace {

using Factory = std::function<std::unique_ptr<Recogniser>(const ParamSet&)>;

struct Registered {
  RecogniserTypeInfo info;
  Factory make;
};

template <class R>
Registered entry() {
  return {R::type_info(), [](const ParamSet& p) { return std::make_unique<R>(p); }};
}

// The knowledge base. A new recogniser type: one class in recognisers/, one line here.
const std::vector<Registered>& registry() {
  static const std::vector<Registered> kRegistry = {
      entry<StuckRecogniser>(),
      entry<ConfusedRecogniser>(),
      entry<VictimSpottedRecogniser>(),
      entry<ControllerOfflineRecogniser>(),
      entry<SafeStopRecogniser>(),
      entry<OperatorNeglectRecogniser>(),
  };
  return kRegistry;
}

const Registered* find(const std::string& type) {
  for (const auto& r : registry())
    if (r.info.type == type) return &r;
  return nullptr;
}

}  // namespace

const std::vector<RecogniserTypeInfo>& recogniser_types() {
  static const std::vector<RecogniserTypeInfo> kTypes = [] {
    std::vector<RecogniserTypeInfo> out;
    for (const auto& r : registry()) out.push_back(r.info);
    return out;
  }();
  return kTypes;
}

const RecogniserTypeInfo* find_recogniser_type(const std::string& type) {
  for (const auto& t : recogniser_types())
    if (t.type == type) return &t;
  return nullptr;
}

std::vector<RecogniserConfig> default_recognisers() {
  std::vector<RecogniserConfig> out;
  for (const auto& t : recogniser_types()) {
    RecogniserConfig r;
    r.name = t.type;
    r.type = t.type;
    r.severity = t.default_severity;
    r.raise_after_cycles = t.default_raise_after;
    r.clear_after_cycles = t.default_clear_after;
    r.hold_off_s = t.default_hold_off_s;
    r.params = ParamSet::defaults(t.params);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::string> check_recogniser(const RecogniserConfig& cfg) {
  std::vector<std::string> problems;
  const RecogniserTypeInfo* info = find_recogniser_type(cfg.type);
  if (info == nullptr) {
    std::string known;
    for (const auto& t : recogniser_types()) known += (known.empty() ? "" : ", ") + t.type;
    problems.push_back("recogniser '" + cfg.name + "': unknown type '" + cfg.type + "' (allowed: " + known + ")");
    return problems;
  }
  for (auto& e : check_params(info->params, cfg.params)) problems.push_back("recogniser '" + cfg.name + "': " + e);
  if (cfg.raise_after_cycles < 1)
    problems.push_back("recogniser '" + cfg.name + "': raise_after_cycles = " + std::to_string(cfg.raise_after_cycles) +
                       " is out of range (allowed: 1 .. 100000)");
  if (cfg.clear_after_cycles < 1)
    problems.push_back("recogniser '" + cfg.name + "': clear_after_cycles = " + std::to_string(cfg.clear_after_cycles) +
                       " is out of range (allowed: 1 .. 100000)");
  if (!(cfg.hold_off_s >= 0.0 && cfg.hold_off_s <= 86400.0))
    problems.push_back("recogniser '" + cfg.name + "': hold_off_s = " + format_number(cfg.hold_off_s) +
                       " is out of range (allowed: 0 .. 86400 s)");
  return problems;
}

std::unique_ptr<Recogniser> make_recogniser(const RecogniserConfig& cfg) {
  const auto problems = check_recogniser(cfg);
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    throw std::invalid_argument(all);
  }
  // Unnamed parameters take their defaults.
  const Registered* r = find(cfg.type);
  ParamSet params = ParamSet::defaults(r->info.params);
  for (const auto& v : cfg.params.values()) params.set(v.name, v.value);
  return r->make(params);
}

}  // namespace usar::intervention
