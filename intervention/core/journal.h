#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/journal/journal.h"
#include "intervention/core/alert_manager.h"

namespace usar::intervention {

// The alert journal: an append-only file with one record per alert event, so
// that a restarted service (even after kill -9) restores every open alert
// with its original id and times. The file is a shared journal
// (common/journal/journal.h: framing, sequence numbers, torn-line replay,
// atomic compaction, the mission header); this file is its alert records.
//
// One record per line:   <crc32> <json>\n
//   crc32  8 lowercase hex digits: CRC-32 (IEEE 802.3) of the JSON text
//   json   {"v":1,"seq":N,"event":"raised|acknowledged|resolved|escalated",
//           "at_ns":T,"by":"...","note":"...","alert":{...the whole alert after the event...}}
// Every record carries the whole alert, so replay keeps the newest record of
// each alert id and a lost or damaged record costs at most that one change.
// A line whose checksum, syntax or fields are wrong, and a last line without
// its newline (the process died while writing it), are reported and skipped.
// The JSON is written and read with nlohmann_json (members in the order
// above, numbers exact: 64-bit integers as integers, doubles round-tripping,
// NaN as null; text that is not UTF-8 is written as U+FFFD). Journals of the
// earlier hand-written encoder (doubles as %.17g) read the same.

using journal::crc32;

struct JournalRecord {
  std::uint64_t seq = 0;
  AlertEvent event;
};

/// One journal line for `r`, ending in '\n'.
std::string encode_record(const JournalRecord& r);

/// Parses one line (without its '\n'). Never throws: on failure `error` says why.
struct DecodedRecord {
  std::optional<JournalRecord> record;
  std::string error;
};
DecodedRecord decode_record(std::string_view line);

/// What a journal file held.
struct JournalReplay {
  bool exists = false;
  std::vector<Alert> alerts;          ///< the newest state of every alert, by id
  std::uint64_t records = 0;          ///< good records
  std::uint64_t last_seq = 0;         ///< highest sequence number seen
  std::uint64_t max_alert_id = 0;     ///< highest alert id seen (ids are never reused)
  std::vector<std::string> problems;  ///< "<file>:<line>: <what>; skipped"
  bool ends_mid_line = false;         ///< the file does not end with '\n' (torn last write)
  std::optional<std::string> mission; ///< the mission its header names (none: a journal from before missions)
  std::uint64_t bytes = 0;            ///< the file's size
};

/// Reads and replays a journal. A missing file is an empty journal. Damaged
/// lines are reported in `problems` and skipped; only an unreadable file throws.
JournalReplay read_journal(const std::string& path);

/// Drops the alerts of robots that are not in `robots` (the running world's)
/// from `replay`, so they are neither restored nor kept; returns one line per robot dropped.
std::vector<std::string> drop_foreign_robots(JournalReplay& replay, const std::vector<std::string>& robots);

/// The alerts a compacted journal must keep for a restart to restore the same
/// state as replaying the whole of `replay` (AlertManager::restore): every
/// open alert, the newest `resolved_history` resolved ones, the newest alert
/// of each (robot, recogniser) (an operator's resolve keeps its condition
/// quiet until it clears) and the alert with the highest id (ids are never
/// reused). By id.
std::vector<Alert> journal_keep_set(const JournalReplay& replay, int resolved_history);
/// The same for the alerts a running service holds.
std::vector<Alert> journal_keep_set(const std::vector<Alert>& alerts, int resolved_history);

/// Rewrites the journal at `path` as one record per alert of `keep`, numbered
/// from `first_seq`, atomically: written to `<path>.tmp`, flushed to disk, the
/// old file kept as `<path>.1` (one generation), then renamed over `path` and
/// the folder flushed, so a crash at any point leaves a whole journal. Returns
/// the next sequence number. A non-empty `mission` is written as the header
/// first. Throws std::runtime_error naming the path.
std::uint64_t compact_journal(const std::string& path, const std::vector<Alert>& keep, std::uint64_t first_seq,
                              const std::string& mission = {});

/// Where the service writes alert events.
class AlertJournal {
 public:
  virtual ~AlertJournal() = default;
  /// Appends one event durably before it is published. Throws std::runtime_error on an I/O error.
  virtual void append(const AlertEvent& e) = 0;
  /// Bytes the journal holds now (0 if it does not know): the service compacts past a threshold.
  virtual std::uint64_t size_bytes() const { return 0; }
  /// Rewrites the journal as `keep` (journal_keep_set) atomically. Throws std::runtime_error.
  virtual void compact(const std::vector<Alert>& keep) { (void)keep; }
};

/// The journal file: opened for appending (created, with its folder, if
/// missing). Each event is one write() of one whole line, followed by
/// fdatasync() when `sync` is set, so a killed process loses at most the line
/// being written and a power loss nothing acknowledged.
class FileJournal final : public AlertJournal {
 public:
  /// `next_seq` continues the replayed journal's numbering; if `ends_mid_line`
  /// a newline is written first so the torn line stays isolated; a new file
  /// starts with the header of a non-empty `mission`. Throws
  /// std::runtime_error naming the path if the file cannot be opened.
  FileJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line,
              const std::string& mission = {});

  void append(const AlertEvent& e) override;
  std::uint64_t size_bytes() const override { return file_.bytes(); }
  /// Atomic: a crash at any point leaves the old or the new journal, whole; appending continues in the new one.
  void compact(const std::vector<Alert>& keep) override;
  const std::string& path() const { return file_.path(); }
  std::uint64_t next_seq() const { return file_.next_seq(); }

 private:
  journal::Appender file_;
};

}  // namespace usar::intervention
