#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace usar::journal {

// An append-only journal of JSON records, one per line, each with a sequence
// number, shared by every service that keeps durable state (the intervention
// service's alerts, the bridge's victim registry):
//
//   <crc32> <json>\n
//   crc32  8 lowercase hex digits: CRC-32 (IEEE 802.3) of the JSON text
//   json   a JSON object with an unsigned "seq" member (numbered 1, 2, 3, ...
//          without gaps; a compaction continues the numbering)
//
// A file may begin with a mission header, {"v":1,"seq":N,"mission":"<id>"}:
// the mission the journal belongs to (see mission.h). Writes are one write()
// of a whole line, fdatasync()ed when asked, before the caller acknowledges
// anything (write-ahead), so a kill -9 loses at most the line being written;
// on replay a torn last line, a line whose checksum or JSON is wrong, are
// reported and skipped, never fatal. Compaction rewrites the file atomically:
// a temporary file, fsync, the old file kept as `<path>.1`, rename, fsync of
// the folder.

/// Records are JSON objects whose members keep the order they were written in.
using Json = nlohmann::ordered_json;

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `data`.
std::uint32_t crc32(std::string_view data);

/// One journal line for `record` (compact JSON; bytes that are not UTF-8 become U+FFFD), ending in '\n'.
std::string frame(const Json& record);

/// A line parsed back (without its '\n'). Never throws: on failure `error` says why.
struct Unframed {
  std::optional<Json> record;  ///< a JSON object with an unsigned "seq"
  std::uint64_t seq = 0;
  std::string error;
};
Unframed unframe(std::string_view line);

/// The mission id of a header record, or nothing if `record` is not a header.
std::optional<std::string> mission_of(const Json& record);

/// One good record of a journal file.
struct Entry {
  std::uint64_t line = 0;  ///< 1-based line number in the file
  std::uint64_t seq = 0;
  Json record;
};

/// What a journal file held.
struct Replay {
  bool exists = false;
  std::vector<Entry> entries;             ///< good records, in file order (headers included)
  std::optional<std::string> mission;     ///< the first header's mission id
  std::uint64_t last_seq = 0;             ///< highest sequence number seen
  std::vector<std::string> problems;      ///< "<file>:<line>: <what>; skipped"
  bool ends_mid_line = false;             ///< the file does not end with '\n' (torn last write)
  std::uint64_t bytes = 0;                ///< the file's size
};

/// Reads a journal. A missing file is an empty journal. Damaged lines are
/// reported in `problems` and skipped; only an unreadable file throws
/// std::runtime_error naming `what` ("the alert journal") and the path.
Replay read(const std::string& path, const std::string& what);

/// Replaces `path` with `bytes` atomically (see above); with `keep_backup` the
/// previous file stays whole as `<path>.1`. The folder must exist.
/// Throws std::runtime_error naming `what` and the path.
void replace_atomically(const std::string& path, const std::string& bytes, bool keep_backup, const std::string& what);

/// Moves a journal that belongs to another mission out of the way, to
/// `<path>.<mission>.old` (`unknown` for a journal without a header), so the
/// running mission starts clean and the old data stays on disk. Returns the new name.
std::string set_aside(const std::string& path, const std::optional<std::string>& mission);

/// The journal file open for appending: created, with its folder, if missing.
class Appender {
 public:
  /// `next_seq` continues the replayed journal's numbering; if `ends_mid_line`
  /// a newline is written first so the torn line stays isolated. With a
  /// non-empty `mission` an empty file gets its header first. Throws
  /// std::runtime_error naming `what` and the path if the file cannot be opened.
  Appender(std::string path, std::string what, bool sync, std::uint64_t next_seq, bool ends_mid_line,
           std::string mission = {});
  ~Appender();
  Appender(const Appender&) = delete;
  Appender& operator=(const Appender&) = delete;

  /// Sets the record's "seq" (in place if it has one) to the next number and
  /// appends it durably. Returns that number. Throws std::runtime_error on an I/O error.
  std::uint64_t append(Json record);
  /// Appends `records` (numbered in order) as one write and one flush. Returns
  /// the first's number (the next number if `records` is empty).
  std::uint64_t append_all(std::vector<Json> records);

  /// Rewrites the file as `records` (the state it must keep, renumbered from
  /// the next sequence number, after the mission header), atomically, and goes
  /// on appending to the new file. Throws std::runtime_error; the journal is
  /// then as it was and still open for appending.
  void compact(std::vector<Json> records);

  const std::string& path() const { return path_; }
  std::uint64_t next_seq() const { return next_seq_; }
  /// Bytes in the file now (headers and compacted records included).
  std::uint64_t bytes() const { return bytes_; }

 private:
  void open_for_append();
  void write_all(const std::string& bytes);

  std::string path_;
  std::string what_;
  bool sync_;
  std::uint64_t next_seq_;
  std::string mission_;
  std::uint64_t bytes_ = 0;
  int fd_ = -1;
};

}  // namespace usar::journal
