#include "hmi_bridge/core/command_ledger.h"

#include <nlohmann/json.hpp>

#include "hmi_bridge/core/json_commands.h"
#include "hmi_bridge/core/operator_auth.h"

namespace usar::bridge {

std::string command_digest(const OperatorCommand& c) {
  // The command's canonical JSON (json_commands: every IDL field; nlohmann::json, not the
  // journal's ordered_json, so objects are sorted by key), its id left out, its kind added.
  nlohmann::json canonical = operator_command_json(c);
  canonical.erase("command_id");
  canonical["kind"] = kind_name(kind_of(c));
  // As CBOR (RFC 8949): keys in order, doubles exact (NaN and Inf too, refused later by
  // validation), strings as their bytes. dump() would throw on a string that is not UTF-8 (a
  // CDR client may send one; found by fuzz_operator_cdr): here it has its own digest like any other.
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(canonical);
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
