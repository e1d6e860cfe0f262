#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// 16 lower-case hex digits: the first 64 bits of the SHA-256 of the CBOR of `c`'s canonical
/// JSON (operator_command_json(): every field of its IDL struct; keys sorted) without its command
/// id, with its kind. The same command decoded from DDS or from a WebSocket message has the same
/// digest; a field added to the IDL and the JSON form is part of it.
std::string command_digest(const OperatorCommand& c);

/// The version of command_digest() the bridge journal's "commands" records name ("digests"): 2
/// since the digest is taken over operator_command_json(); records without one hold version 1
/// digests (a hand-written form), which this build cannot compute again: their ids restore with
/// an unknown digest (a re-send is a replay whatever its content, as before digests).
inline constexpr int kCommandDigestVersion = 2;

/// The operator API's idempotency keys (docs/operator-api.md, "Command ids"): which
/// (operator, command id) pairs the bridge remembers, the digest of the command each names, and
/// the verdict it got. Bounded: the newest `max_ids` ids (all operators; the oldest forgotten
/// first), of which the newest `verdicts_per_operator` answered ids of each operator keep their
/// verdict (by admission order, the oldest forgotten first); an older answered id is still
/// known as answered. No time limit: a mission's ids stay until pushed out by newer ones.
/// An id costs about 280 bytes when its verdict is not kept (the verdict, a Reply, is held apart
/// only while kept; the answer log holds references, not copies of the ids).
/// Not thread-safe.
class CommandLedger {
 public:
  using Key = std::pair<std::string, std::string>;  ///< (operator, command id)

  struct Entry {
    std::string operator_id;
    std::string command_id;
    std::string digest;            ///< command_digest(); "" = unknown (journals from before digests)
    bool answered = false;         ///< its reply went out (or was journaled to go out)
    std::optional<Reply> verdict;  ///< that reply, while kept
  };

  enum class Seen {
    kNew,               ///< not remembered: handle it (now remembered)
    kPending,           ///< admitted by this bridge, its verdict not given yet
    kAnswered,          ///< answered, `verdict` is the reply it got
    kVerdictForgotten,  ///< answered, the verdict no longer kept
    kUnanswered,        ///< admitted before a restart, no verdict journaled
    kOtherCommand,      ///< the id names another command (digests differ)
  };
  struct Admission {
    Seen seen = Seen::kNew;
    const Reply* verdict = nullptr;  ///< for kAnswered; valid until the next non-const call
  };

  explicit CommandLedger(std::size_t max_ids = 20000, std::size_t verdicts_per_operator = 1000);

  /// Looks (h.operator_id, h.command_id) up; remembers it with `digest` if new.
  Admission admit(const CommandHeader& h, const std::string& digest);
  /// Records `r` as the verdict of (r.operator_id, r.command_id) if that id is remembered and
  /// not answered yet; false otherwise.
  bool answer(const Reply& r);
  /// After a restart: `entries` oldest first, as decoded from the journal (the same bounds apply;
  /// unanswered ones become kUnanswered).
  void restore(const std::vector<Entry>& entries);

  /// What is remembered of id `k` (a copy), if it is.
  std::optional<Entry> find(const Key& k) const;
  /// The remembered ids, oldest first.
  const std::deque<Key>& window() const { return order_; }
  /// Ids admitted since construction (restored ones included): the journal's high-water mark.
  std::uint64_t admitted_total() const { return admitted_total_; }
  /// Ids answered, newest last (at most max_ids), each the id in window() (nullptr once the
  /// window forgot it): with verdicts_total(), what the journal appends.
  const std::deque<const Key*>& answer_log() const { return answer_log_; }
  std::uint64_t verdicts_total() const { return verdicts_total_; }
  std::size_t verdicts_kept() const;
  std::size_t verdicts_per_operator() const { return verdicts_per_operator_; }

 private:
  /// What is kept per id beside its key (the map's): no second copy of the ids, the verdict only
  /// while kept.
  /// A digest as kept: command_digest()'s 16 hex digits as their 64 bits; any other string
  /// ("" = unknown, or a journal's odd one) as is, apart.
  class StoredDigest {
   public:
    StoredDigest() = default;
    explicit StoredDigest(const std::string& d);
    bool empty() const { return !bits_ && !other_; }
    bool operator==(const std::string& d) const;
    std::string str() const;

   private:
    std::optional<std::uint64_t> bits_;
    std::unique_ptr<std::string> other_;
  };
  struct Slot {
    StoredDigest digest;
    std::unique_ptr<Reply> verdict;
    std::uint64_t ordinal = 0;      ///< admission number
    std::uint64_t answer_seq = 0;   ///< its place in the answer log (answer_log_base_ + index); 0: none
    bool answered = false;
    bool restored = false;
  };
  using Slots = std::map<Key, Slot>;
  Slots::iterator insert(Entry e, bool restored);
  void keep_verdict(Slots::iterator s);
  void evict_oldest();
  /// Takes `s` out of the answer log (its entry becomes nullptr).
  void unlog(const Slot& s);

  std::size_t max_ids_;
  std::size_t verdicts_per_operator_;
  Slots slots_;
  std::deque<Key> order_;
  std::uint64_t admitted_total_ = 0;
  std::deque<const Key*> answer_log_;  ///< keys of slots_ (map nodes stay put)
  std::uint64_t answer_log_base_ = 1;  ///< the answer_seq of answer_log_.front()
  std::uint64_t verdicts_total_ = 0;
  std::map<std::string, std::map<std::uint64_t, const Key*>> with_verdict_;  ///< operator -> ordinal -> id (slots_'s key)
};

}  // namespace usar::bridge
