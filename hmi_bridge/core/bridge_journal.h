#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "common/journal/journal.h"
#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/interaction_counter.h"
#include "hmi_bridge/core/reply_tracker.h"
#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge {

// The bridge's journal: the mission's product (the victim registry: which
// objects are victims, their labels, who labelled them), the operators'
// interaction counts and the command-id window, on the shared journal
// (common/journal/journal.h: framing, sequence numbers, torn-line replay,
// atomic compaction, the mission header). Records, each the whole state of one thing:
//
//   {"v":1,"seq":N,"kind":"victim","id":3,"x":..,"y":..,"label":"real","label_source":"operator",
//    "labelled_by":"alice","first_seen_by":"robot_2","first_seen_ns":..,"labelled_at_ns":..,"sightings":7}
//   {"v":1,"seq":N,"kind":"counts","operator":"alice","rejected":1,"entries":[["robot_1","waypoint",4],...]}
//   {"v":1,"seq":N,"kind":"commands","digests":2,"ids":[["alice","cmd-17","3f09c1d2aa41e0b7"],...]}
//       (admitted ids, oldest first, with their command's digest of version "digests"
//       (kCommandDigestVersion; absent: 1, restored as unknown); a 4th element 1: answered, its
//       verdict no longer kept; journals from before digests hold [operator, id])
//   {"v":1,"seq":N,"kind":"verdicts","replies":[["alice","cmd-17",true,"waypoint","robot_2","",""],...]}
//       (the replies the ids got: operator, id, accepted, kind, robot, reason, detail; [operator,
//       id]: answered, the verdict not kept)
//
// Write-ahead: record() journals what a command changed, durably, before its
// reply or record goes out, so nothing acknowledged is lost to a kill -9.

/// What the journal restores.
struct BridgeState {
  std::vector<VictimRecord> victims;                  ///< by id
  std::vector<InteractionCounter::Snapshot> counts;   ///< by operator
  std::vector<CommandLedger::Entry> command_ids;      ///< oldest first, with their digests and verdicts
};

/// A journal decoded: the newest record of each victim and operator, the command ids in order.
struct BridgeReplay {
  BridgeState state;
  std::uint64_t records = 0;           ///< good records (the header excluded)
  std::vector<std::string> problems;   ///< the journal's damaged lines and records this build cannot read
};
BridgeReplay decode_bridge_journal(const journal::Replay& raw, const std::string& path);

/// Drops victims first seen by robots that are not in `robots` (the running
/// world's); returns one line per robot dropped (journal::drop_foreign_robots).
std::vector<std::string> drop_foreign_robots(BridgeState& state, const std::vector<std::string>& robots);

/// "real", "negative", "unknown".
const char* victim_label_name(VictimLabel l);

/// The journal file, appended to by record(). Not thread-safe: CommandPath calls it under its lock.
class BridgeJournal {
 public:
  /// Continues the replayed file (`next_seq`, `ends_mid_line`), knowing it
  /// holds `restored`; compacts once the file holds more than `compact_kib`.
  /// Throws std::runtime_error naming the path if it cannot be opened.
  BridgeJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line,
                const std::string& mission, int compact_kib, const BridgeState& restored,
                std::uint64_t restored_ids_total, std::uint64_t restored_verdicts_total = 0);

  /// Journals, as one durable write, what changed since the last call: new
  /// or relabelled victims of `registry`, the counts of operators whose counts
  /// changed, the command ids admitted and the verdicts given since; then compacts if due. Returns the
  /// records written. Throws std::runtime_error on an I/O error (the state is
  /// then journaled again at the next call).
  std::size_t record(const CommandGateway& gateway, const VictimRegistry& registry);

  /// Rewrites the file as the whole state (atomically) and goes on appending to it.
  void compact(const CommandGateway& gateway, const VictimRegistry& registry);

  std::uint64_t bytes() const { return file_.bytes(); }
  std::uint64_t next_seq() const { return file_.next_seq(); }
  std::uint64_t compactions() const { return compactions_; }

 private:
  using VictimKey = std::tuple<VictimLabel, std::string, std::string, std::int64_t, std::uint64_t>;  ///< label, source, by, at, revision
  using CountsKey = std::tuple<std::uint64_t, std::uint64_t, std::size_t>;           ///< total, rejected, entries

  journal::Appender file_;
  std::uint64_t compact_at_;
  std::uint64_t threshold_;
  std::map<std::uint32_t, VictimKey> victims_;      ///< as journaled
  std::map<std::string, CountsKey> counts_;         ///< as journaled
  std::uint64_t ids_journaled_ = 0;                 ///< tracker.admitted_total() as journaled
  std::uint64_t verdicts_journaled_ = 0;            ///< ledger.verdicts_total() as journaled
  std::uint64_t compactions_ = 0;
};

}  // namespace usar::bridge
