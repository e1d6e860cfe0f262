#include "intervention/config/intervention_config_yaml.h"

#include <algorithm>

#include "intervention/core/recogniser_types.h"

namespace usar::intervention {

using config::IntRange;
using config::MapReader;

void read_intervention_config(MapReader& m, InterventionConfig& c) {
  m.get("memory_cycles", c.memory_cycles, IntRange{1, 1000});
  m.get("journal_path", c.journal_path);
  m.get("resolved_history", c.resolved_history, IntRange{0, 100000});
  m.get("journal_sync", c.journal_sync);
  m.get("journal_compact_kib", c.journal_compact_kib, IntRange{4, 1 << 30});
  m.get("lag_conflate_ticks", c.lag_conflate_ticks, IntRange{0, 100000});
  for (auto& [name, rm] : m.named_maps("recognisers")) {
    auto it = std::find_if(c.recognisers.begin(), c.recognisers.end(), [&n = name](const auto& r) { return r.name == n; });
    const bool is_new = it == c.recognisers.end();
    RecogniserConfig r;
    if (!is_new) r = *it;
    r.name = name;
    std::string type = r.type;
    rm.get("type", type);
    const RecogniserTypeInfo* info = find_recogniser_type(type);
    if (info == nullptr) {
      std::string known;
      for (const auto& t : recogniser_types()) known += (known.empty() ? "" : ", ") + t.type;
      rm.error("type", type.empty() ? "a new recogniser needs a type (allowed: " + known + ")"
                                    : "unknown recogniser type '" + type + "' (allowed: " + known + ")");
      continue;
    }
    if (type != r.type) {
      // New, or re-typed: start from that type's defaults.
      r.type = type;
      r.severity = info->default_severity;
      r.raise_after_cycles = info->default_raise_after;
      r.clear_after_cycles = info->default_clear_after;
      r.hold_off_s = info->default_hold_off_s;
      r.params = ParamSet::defaults(info->params);
    }
    rm.get("enabled", r.enabled);
    rm.get_enum<Severity>("severity", r.severity,
                          {{"info", Severity::kInfo}, {"warning", Severity::kWarning}, {"critical", Severity::kCritical}});
    rm.get("raise_after_cycles", r.raise_after_cycles, IntRange{1, 100000});
    rm.get("clear_after_cycles", r.clear_after_cycles, IntRange{1, 100000});
    rm.get("hold_off_s", r.hold_off_s, config::Range{0.0, 86400.0});
    if (auto pm = rm.map("params")) {
      for (const auto& spec : info->params) {
        double v = r.params.get_or(spec.name, spec.default_value);
        pm->get_param(spec.name, spec, v);
        r.params.set(spec.name, v);
      }
    }
    if (is_new)
      c.recognisers.push_back(std::move(r));
    else
      *it = std::move(r);
  }
}

}  // namespace usar::intervention
