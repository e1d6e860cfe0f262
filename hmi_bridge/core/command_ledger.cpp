#include "hmi_bridge/core/command_ledger.h"

#include <nlohmann/json.hpp>

#include "common/core/overloaded.h"
#include "hmi_bridge/core/operator_auth.h"

namespace usar::bridge {

namespace {

// nlohmann::json, not the journal's ordered_json: objects sorted by key, one text per command.
using SortedJson = nlohmann::json;

SortedJson header_json(const CommandHeader& h, const char* kind) {
  return SortedJson{{"kind", kind}, {"operator", h.operator_id}, {"robot", h.robot_id}};
}

}  // namespace

std::string command_digest(const OperatorCommand& c) {
  const SortedJson canonical = std::visit(
      Overloaded{
          [](const SelectCommand& x) { return header_json(x.h, "select"); },
          [](const JoystickCommand& x) {
            SortedJson j = header_json(x.h, "joystick");
            j["forward"] = x.forward;
            j["left"] = x.left;
            j["released"] = x.released;
            return j;
          },
          [](const WaypointCommand& x) {
            SortedJson j = header_json(x.h, "waypoint");
            SortedJson pts = SortedJson::array();
            for (const Vec2& p : x.points) pts.push_back(SortedJson::array({p.x(), p.y()}));
            j["action"] = static_cast<int>(x.action);
            j["points"] = std::move(pts);
            j["gain"] = x.gain;
            return j;
          },
          [](const BehaviourCommand& x) {
            SortedJson j = header_json(x.h, "behaviour");
            j["action"] = static_cast<int>(x.action);
            j["behaviour"] = x.behaviour;
            j["schema"] = x.schema;
            j["schema_type"] = x.schema_type;
            j["param"] = x.param;
            j["value"] = x.value;
            j["document"] = x.document;
            return j;
          },
          [](const ModeCommand& x) {
            SortedJson j = header_json(x.h, "mode");
            j["action"] = static_cast<int>(x.action);
            j["mode"] = static_cast<int>(x.mode);
            j["autonomy_weight"] = x.autonomy_weight;
            j["override_on"] = x.override_on;
            return j;
          },
          [](const EstopCommand& x) {
            SortedJson j = header_json(x.h, "estop");
            j["engage"] = x.engage;
            return j;
          },
          [](const LabelCommand& x) {
            SortedJson j = header_json(x.h, "label");
            j["victim_id"] = x.victim_id;
            j["label"] = static_cast<int>(x.label);
            return j;
          },
          [](const AlertCommand& x) {
            SortedJson j = header_json(x.h, "alert");
            j["alert_id"] = x.alert_id;
            j["acknowledge"] = x.acknowledge;
            j["note"] = x.note;
            return j;
          }},
      c);
  // The sorted JSON as CBOR (RFC 8949): keys in order, doubles exact (NaN and Inf too, refused later
  // by validation), strings as their bytes. dump() would throw on a string that is not UTF-8 (a
  // CDR client may send one; found by fuzz_operator_cdr): here it has its own digest like any other.
  const std::vector<std::uint8_t> bytes = SortedJson::to_cbor(canonical);
  return format_token_digest(token_digest(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size())))
      .substr(0, 16);
}

CommandLedger::CommandLedger(std::size_t max_ids, std::size_t verdicts_per_operator)
    : max_ids_(max_ids), verdicts_per_operator_(verdicts_per_operator) {}

CommandLedger::Admission CommandLedger::admit(const CommandHeader& h, const std::string& digest) {
  auto it = slots_.find(Key{h.operator_id, h.command_id});
  if (it == slots_.end()) {
    insert(Entry{h.operator_id, h.command_id, digest, false, std::nullopt}, false);
    return {Seen::kNew, nullptr};
  }
  const Slot& s = it->second;
  if (!s.entry.digest.empty() && s.entry.digest != digest) return {Seen::kOtherCommand, nullptr};
  if (s.entry.verdict) return {Seen::kAnswered, &*s.entry.verdict};
  if (s.entry.answered) return {Seen::kVerdictForgotten, nullptr};
  return {s.restored ? Seen::kUnanswered : Seen::kPending, nullptr};
}

bool CommandLedger::answer(const Reply& r) {
  auto it = slots_.find(Key{r.operator_id, r.command_id});
  if (it == slots_.end() || it->second.entry.answered) return false;
  Slot& s = it->second;
  s.entry.answered = true;
  s.entry.verdict = r;
  s.entry.verdict->interaction.clear();  // a replay is not counted: the kind is not needed again
  keep_verdict(s);
  ++verdicts_total_;
  answer_log_.push_back(it->first);
  while (answer_log_.size() > max_ids_) answer_log_.pop_front();
  return true;
}

void CommandLedger::restore(const std::vector<Entry>& entries) {
  for (const Entry& e : entries) {
    Entry copy = e;
    if (copy.verdict) copy.answered = true;
    Slot& s = insert(std::move(copy), true);
    if (s.entry.verdict) keep_verdict(s);
  }
}

const CommandLedger::Entry* CommandLedger::find(const Key& k) const {
  auto it = slots_.find(k);
  return it == slots_.end() ? nullptr : &it->second.entry;
}

std::size_t CommandLedger::verdicts_kept() const {
  std::size_t n = 0;
  for (const auto& [op, v] : with_verdict_) n += v.size();
  return n;
}

CommandLedger::Slot& CommandLedger::insert(Entry e, bool restored) {
  Key k{e.operator_id, e.command_id};
  if (auto old = slots_.find(k); old != slots_.end()) {  // a journal's later record of the same id wins
    if (auto v = with_verdict_.find(k.first); v != with_verdict_.end()) v->second.erase(old->second.ordinal);
    slots_.erase(old);
    for (auto it = order_.begin(); it != order_.end(); ++it)
      if (*it == k) {
        order_.erase(it);
        break;
      }
  }
  Slot& s = slots_[k];
  s.entry = std::move(e);
  s.ordinal = ++admitted_total_;
  s.restored = restored;
  order_.push_back(std::move(k));
  while (order_.size() > max_ids_) evict_oldest();
  return slots_.at(order_.back());
}

// The operator's newest verdicts stay, by admission order: the oldest one over the bound goes.
void CommandLedger::keep_verdict(Slot& s) {
  auto& kept = with_verdict_[s.entry.operator_id];
  kept.emplace(s.ordinal, Key{s.entry.operator_id, s.entry.command_id});
  while (kept.size() > verdicts_per_operator_) {
    slots_.at(kept.begin()->second).entry.verdict.reset();
    kept.erase(kept.begin());
  }
}

void CommandLedger::evict_oldest() {
  const Key k = order_.front();
  order_.pop_front();
  auto it = slots_.find(k);
  if (it == slots_.end()) return;
  if (auto v = with_verdict_.find(k.first); v != with_verdict_.end()) {
    v->second.erase(it->second.ordinal);
    if (v->second.empty()) with_verdict_.erase(v);
  }
  slots_.erase(it);
}

}  // namespace usar::bridge
