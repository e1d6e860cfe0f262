#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "intervention/core/alert_manager.h"

namespace usar::intervention {

// The alert journal: an append-only file with one record per alert event, so
// that a restarted service (even after kill -9) restores every open alert
// with its original id and times.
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

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `data`.
std::uint32_t crc32(std::string_view data);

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
};

/// Reads and replays a journal. A missing file is an empty journal. Damaged
/// lines are reported in `problems` and skipped; only an unreadable file throws.
JournalReplay read_journal(const std::string& path);

/// The alerts a compacted journal must keep for a restart to restore the same
/// state as replaying the whole of `replay` (AlertManager::restore): every
/// open alert, the newest `resolved_history` resolved ones, the newest alert
/// of each (robot, recogniser) (an operator's resolve keeps its condition
/// quiet until it clears) and the alert with the highest id (ids are never
/// reused). By id.
std::vector<Alert> journal_keep_set(const JournalReplay& replay, int resolved_history);

/// Rewrites the journal at `path` as one record per alert of `keep`, numbered
/// from `first_seq`, atomically: written to `<path>.tmp`, flushed to disk, the
/// old file kept as `<path>.1` (one generation), then renamed over `path` and
/// the folder flushed, so a crash at any point leaves a whole journal. Returns
/// the next sequence number. Throws std::runtime_error naming the path.
std::uint64_t compact_journal(const std::string& path, const std::vector<Alert>& keep, std::uint64_t first_seq);

/// Where the service writes alert events.
class AlertJournal {
 public:
  virtual ~AlertJournal() = default;
  /// Appends one event durably before it is published. Throws std::runtime_error on an I/O error.
  virtual void append(const AlertEvent& e) = 0;
};

/// The journal file: opened for appending (created, with its folder, if
/// missing). Each event is one write() of one whole line, followed by
/// fdatasync() when `sync` is set, so a killed process loses at most the line
/// being written and a power loss nothing acknowledged.
class FileJournal final : public AlertJournal {
 public:
  /// `next_seq` continues the replayed journal's numbering; if `ends_mid_line`
  /// a newline is written first so the torn line stays isolated. Throws
  /// std::runtime_error naming the path if the file cannot be opened.
  FileJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line);
  ~FileJournal() override;
  FileJournal(const FileJournal&) = delete;
  FileJournal& operator=(const FileJournal&) = delete;

  void append(const AlertEvent& e) override;
  const std::string& path() const { return path_; }

 private:
  void write_all(const std::string& bytes);

  std::string path_;
  bool sync_;
  std::uint64_t next_seq_;
  int fd_ = -1;
};

}  // namespace usar::intervention
