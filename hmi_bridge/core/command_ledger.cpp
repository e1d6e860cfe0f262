#include "hmi_bridge/core/command_ledger.h"

#include <nlohmann/json.hpp>

#include <cstring>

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

namespace {

constexpr std::size_t kDigestDigits = 16;
constexpr char kHex[] = "0123456789abcdef";

/// The 64 bits of 16 lower-case hex digits (command_digest()'s form); nothing for any other string.
std::optional<std::uint64_t> digest_bits(const std::string& d) {
  if (d.size() != kDigestDigits) return std::nullopt;
  std::uint64_t bits = 0;
  for (const char c : d) {
    const char* at = std::strchr(kHex, c);
    if (c == '\0' || at == nullptr) return std::nullopt;
    bits = (bits << 4) | static_cast<std::uint64_t>(at - kHex);
  }
  return bits;
}

}  // namespace

CommandLedger::StoredDigest::StoredDigest(const std::string& d) : bits_(digest_bits(d)) {
  if (!bits_ && !d.empty()) other_ = std::make_unique<std::string>(d);
}

bool CommandLedger::StoredDigest::operator==(const std::string& d) const {
  if (bits_) return digest_bits(d) == bits_;
  return other_ ? *other_ == d : d.empty();
}

std::string CommandLedger::StoredDigest::str() const {
  if (other_) return *other_;
  if (!bits_) return {};
  std::string d(kDigestDigits, '0');
  for (std::size_t i = 0; i < kDigestDigits; ++i) d[kDigestDigits - 1 - i] = kHex[(*bits_ >> (4 * i)) & 0xF];
  return d;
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
  if (!s.digest.empty() && !(s.digest == digest)) return {Seen::kOtherCommand, nullptr};
  if (s.verdict) return {Seen::kAnswered, s.verdict.get()};
  if (s.answered) return {Seen::kVerdictForgotten, nullptr};
  return {s.restored ? Seen::kUnanswered : Seen::kPending, nullptr};
}

bool CommandLedger::answer(const Reply& r) {
  auto it = slots_.find(Key{r.operator_id, r.command_id});
  if (it == slots_.end() || it->second.answered) return false;
  Slot& s = it->second;
  s.answered = true;
  s.verdict = std::make_unique<Reply>(r);
  s.verdict->interaction.clear();  // a replay is not counted: the kind is not needed again
  keep_verdict(it);
  ++verdicts_total_;
  answer_log_.push_back(&it->first);
  s.answer_seq = answer_log_base_ + answer_log_.size() - 1;
  while (answer_log_.size() > max_ids_) {
    if (const Key* k = answer_log_.front()) slots_.at(*k).answer_seq = 0;
    answer_log_.pop_front();
    ++answer_log_base_;
  }
  return true;
}

void CommandLedger::restore(const std::vector<Entry>& entries) {
  for (const Entry& e : entries) {
    Entry copy = e;
    if (copy.verdict) copy.answered = true;
    const auto s = insert(std::move(copy), true);
    if (s->second.verdict) keep_verdict(s);
  }
}

std::optional<CommandLedger::Entry> CommandLedger::find(const Key& k) const {
  auto it = slots_.find(k);
  if (it == slots_.end()) return std::nullopt;
  const Slot& s = it->second;
  Entry e{k.first, k.second, s.digest.str(), s.answered, std::nullopt};
  if (s.verdict) e.verdict = *s.verdict;
  return e;
}

std::size_t CommandLedger::verdicts_kept() const {
  std::size_t n = 0;
  for (const auto& [op, v] : with_verdict_) n += v.size();
  return n;
}

void CommandLedger::unlog(const Slot& s) {
  if (s.answer_seq >= answer_log_base_) answer_log_[s.answer_seq - answer_log_base_] = nullptr;
}

CommandLedger::Slots::iterator CommandLedger::insert(Entry e, bool restored) {
  Key k{std::move(e.operator_id), std::move(e.command_id)};
  if (auto old = slots_.find(k); old != slots_.end()) {  // a journal's later record of the same id wins
    if (auto v = with_verdict_.find(k.first); v != with_verdict_.end()) v->second.erase(old->second.ordinal);
    unlog(old->second);
    slots_.erase(old);
    for (auto it = order_.begin(); it != order_.end(); ++it)
      if (*it == k) {
        order_.erase(it);
        break;
      }
  }
  const auto it = slots_.emplace(k, Slot{}).first;
  Slot& s = it->second;
  s.digest = StoredDigest(e.digest);
  s.answered = e.answered;
  if (e.verdict) s.verdict = std::make_unique<Reply>(std::move(*e.verdict));
  s.ordinal = ++admitted_total_;
  s.restored = restored;
  order_.push_back(std::move(k));
  while (order_.size() > max_ids_) evict_oldest();
  return slots_.find(order_.back());
}

// The operator's newest verdicts stay, by admission order: the oldest one over the bound goes.
void CommandLedger::keep_verdict(Slots::iterator s) {
  auto& kept = with_verdict_[s->first.first];
  kept.emplace(s->second.ordinal, &s->first);
  while (kept.size() > verdicts_per_operator_) {
    slots_.at(*kept.begin()->second).verdict.reset();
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
  unlog(it->second);
  slots_.erase(it);
}

}  // namespace usar::bridge
