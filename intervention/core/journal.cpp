#include "intervention/core/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace usar::intervention {

namespace {

// ---------------------------------------------------------------- CRC-32

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

// ---------------------------------------------------------------- JSON (nlohmann)

// Members keep the order they are written in, as the format documents them.
using Json = nlohmann::ordered_json;

// The deepest nesting a record may have; deeper input is refused before it is built.
constexpr int kMaxDepth = 16;

// Field readers: each returns false and names the field when it is missing or mistyped.
class Fields {
 public:
  Fields(const Json& obj, std::string prefix, std::string& error) : obj_(obj), prefix_(std::move(prefix)), error_(error) {}

  bool str(const char* key, std::string& out) {
    const Json* v = get(key);
    if (v == nullptr || !v->is_string()) return bad(key, "a string");
    out = v->get<std::string>();
    return true;
  }
  bool u64(const char* key, std::uint64_t& out) {
    const Json* v = get(key);
    if (v == nullptr || !v->is_number()) return bad(key, "a whole number");
    if (!v->is_number_unsigned()) return bad(key, "a whole number >= 0");
    out = v->get<std::uint64_t>();
    return true;
  }
  bool i64(const char* key, std::int64_t& out) {
    const Json* v = get(key);
    const bool fits = v != nullptr && (v->is_number_unsigned()
                                           ? v->get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX)
                                           : v->is_number_integer());
    if (!fits) return bad(key, "a whole number");
    out = v->get<std::int64_t>();
    return true;
  }
  bool time(const char* key, SimTime& out) { return i64(key, out.ns); }

 private:
  const Json* get(const char* key) const {
    const auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  bool bad(const char* key, const char* what) {
    error_ = "field '" + prefix_ + key + "' is missing or not " + what;
    return false;
  }
  const Json& obj_;
  std::string prefix_;
  std::string& error_;
};

// A number, or null for a NaN (JSON has no NaN; the writer turns it into null).
bool parse_double(const Json& v, double& out) {
  if (v.is_null()) {
    out = std::nan("");
    return true;
  }
  if (!v.is_number()) return false;
  out = v.get<double>();
  return true;
}

template <class E>
bool parse_enum(const std::string& s, E& out, const std::vector<std::pair<const char*, E>>& names) {
  for (const auto& [n, e] : names)
    if (s == n) {
      out = e;
      return true;
    }
  return false;
}

bool decode_alert(const Json& a, Alert& out, std::string& error) {
  if (!a.is_object()) {
    error = "field 'alert' is not an object";
    return false;
  }
  Fields f(a, "alert.", error);
  std::string severity, state;
  std::uint64_t tick = 0, escalations = 0;
  if (!f.u64("id", out.id) || !f.str("robot", out.robot_id) || !f.str("recogniser", out.recogniser) ||
      !f.str("kind", out.kind) || !f.str("severity", severity) || !f.str("state", state) ||
      !f.str("message", out.message) || !f.u64("raised_tick", tick) || !f.time("raised_at_ns", out.raised_at) ||
      !f.time("acknowledged_at_ns", out.acknowledged_at) || !f.str("acknowledged_by", out.acknowledged_by) ||
      !f.time("resolved_at_ns", out.resolved_at) || !f.str("resolved_by", out.resolved_by) ||
      !f.u64("escalations", escalations))
    return false;
  out.raised_tick = tick;
  out.escalations = static_cast<std::uint32_t>(escalations);
  if (out.id == 0) {
    error = "alert id 0 is not a valid id";
    return false;
  }
  if (!parse_enum<Severity>(severity, out.severity,
                            {{"info", Severity::kInfo}, {"warning", Severity::kWarning}, {"critical", Severity::kCritical}})) {
    error = "unknown severity '" + severity + "'";
    return false;
  }
  if (!parse_enum<AlertState>(state, out.state,
                              {{"raised", AlertState::kRaised},
                               {"acknowledged", AlertState::kAcknowledged},
                               {"resolved", AlertState::kResolved}})) {
    error = "unknown alert state '" + state + "'";
    return false;
  }
  const auto ev = a.find("evidence");
  if (ev == a.end() || !ev->is_array()) {
    error = "field 'alert.evidence' is missing or not a list";
    return false;
  }
  for (const Json& item : *ev) {
    Evidence e;
    if (!item.is_array() || item.size() != 2 || !item[0].is_string() || !parse_double(item[1], e.value)) {
      error = "field 'alert.evidence' holds an entry that is not [name, number]";
      return false;
    }
    e.name = item[0].get<std::string>();
    out.evidence.push_back(std::move(e));
  }
  const auto by = a.find("escalated_by");
  if (by != a.end()) {
    if (!by->is_array()) {
      error = "field 'alert.escalated_by' is not a list";
      return false;
    }
    for (const Json& item : *by) {
      if (!item.is_string()) {
        error = "field 'alert.escalated_by' holds a non-string";
        return false;
      }
      out.escalated_by.push_back(item.get<std::string>());
    }
  }
  return true;
}

// Parses one record's JSON text; on failure `error` says why (nesting deeper
// than kMaxDepth, or nlohmann's reason with its line and column).
bool parse_json(std::string_view text, Json& out, std::string& error) {
  bool too_deep = false;
  const Json::parser_callback_t limit = [&too_deep](int depth, Json::parse_event_t, Json&) {
    if (depth > kMaxDepth) too_deep = true;
    return !too_deep;  // a refused subtree is not built
  };
  try {
    out = Json::parse(text.begin(), text.end(), limit);
  } catch (const Json::parse_error& e) {
    if (!too_deep) {
      const std::string what = e.what();  // "[json.exception.parse_error.101] parse error at ..."
      const auto bracket = what.find("] ");
      error = bracket == std::string::npos ? what : what.substr(bracket + 2);
      return false;
    }
  }
  if (too_deep) {
    error = "nesting too deep (more than " + std::to_string(kMaxDepth) + " levels)";
    return false;
  }
  return true;
}

}  // namespace

std::uint32_t crc32(std::string_view data) {
  static const std::array<std::uint32_t, 256> kTable = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : data) c = kTable[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string encode_record(const JournalRecord& r) {
  const AlertEvent& e = r.event;
  const Alert& a = e.alert;
  Json evidence = Json::array();
  for (const Evidence& x : a.evidence) evidence.push_back(Json::array({x.name, x.value}));  // NaN, Inf: null
  const Json alert = {{"id", a.id},
                      {"robot", a.robot_id},
                      {"recogniser", a.recogniser},
                      {"kind", a.kind},
                      {"severity", severity_name(a.severity)},
                      {"state", alert_state_name(a.state)},
                      {"message", a.message},
                      {"evidence", std::move(evidence)},
                      {"raised_tick", a.raised_tick},
                      {"raised_at_ns", a.raised_at.ns},
                      {"acknowledged_at_ns", a.acknowledged_at.ns},
                      {"acknowledged_by", a.acknowledged_by},
                      {"resolved_at_ns", a.resolved_at.ns},
                      {"resolved_by", a.resolved_by},
                      {"escalations", a.escalations},
                      {"escalated_by", a.escalated_by}};
  const Json record = {{"v", 1},           {"seq", r.seq}, {"event", alert_event_name(e.kind)}, {"at_ns", e.at.ns},
                       {"by", e.by},       {"note", e.note}, {"alert", alert}};
  // Compact, UTF-8 as is; bytes that are not UTF-8 become U+FFFD rather than failing the write.
  const std::string j = record.dump(-1, ' ', false, Json::error_handler_t::replace);
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", crc32(j));
  return std::string(crc) + " " + j + "\n";
}

DecodedRecord decode_record(std::string_view line) {
  DecodedRecord out;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() < 10 || line[8] != ' ') {
    out.error = "not a journal record (expected '<crc32> <json>')";
    return out;
  }
  std::uint32_t want = 0;
  for (int i = 0; i < 8; ++i) {
    const char h = line[static_cast<std::size_t>(i)];
    want <<= 4;
    if (h >= '0' && h <= '9') want |= static_cast<std::uint32_t>(h - '0');
    else if (h >= 'a' && h <= 'f') want |= static_cast<std::uint32_t>(h - 'a' + 10);
    else if (h >= 'A' && h <= 'F') want |= static_cast<std::uint32_t>(h - 'A' + 10);
    else {
      out.error = "not a journal record (the checksum is not 8 hex digits)";
      return out;
    }
  }
  const std::string_view json = line.substr(9);
  const std::uint32_t got = crc32(json);
  if (got != want) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "checksum mismatch (recorded %08x, computed %08x): the record is damaged", want, got);
    out.error = buf;
    return out;
  }
  Json root;
  std::string error;
  if (!parse_json(json, root, error)) {
    out.error = "bad JSON: " + error;
    return out;
  }
  if (!root.is_object()) {
    out.error = "the record is not a JSON object";
    return out;
  }
  JournalRecord r;
  Fields f(root, "", error);
  std::uint64_t version = 0;
  std::string event;
  if (!f.u64("v", version) || !f.u64("seq", r.seq) || !f.str("event", event) || !f.time("at_ns", r.event.at) ||
      !f.str("by", r.event.by) || !f.str("note", r.event.note)) {
    out.error = error;
    return out;
  }
  if (version != 1) {
    out.error = "record version " + std::to_string(version) + " is not supported (this build reads version 1)";
    return out;
  }
  if (!parse_enum<AlertEventKind>(event, r.event.kind,
                                  {{"raised", AlertEventKind::kRaised},
                                   {"acknowledged", AlertEventKind::kAcknowledged},
                                   {"resolved", AlertEventKind::kResolved},
                                   {"escalated", AlertEventKind::kEscalated}})) {
    out.error = "unknown event '" + event + "'";
    return out;
  }
  const auto alert = root.find("alert");
  if (alert == root.end()) {
    out.error = "field 'alert' is missing";
    return out;
  }
  if (!decode_alert(*alert, r.event.alert, error)) {
    out.error = error;
    return out;
  }
  out.record = std::move(r);
  return out;
}

JournalReplay read_journal(const std::string& path) {
  JournalReplay out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read the alert journal '" + path + "': " + std::strerror(errno));
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  out.exists = true;
  std::map<std::uint64_t, std::pair<std::uint64_t, Alert>> newest;  // id -> (seq, alert)
  std::size_t start = 0;
  std::uint64_t line_no = 0;
  while (start < data.size()) {
    ++line_no;
    const std::size_t nl = data.find('\n', start);
    const bool complete = nl != std::string::npos;
    const std::string_view line(data.data() + start, (complete ? nl : data.size()) - start);
    start = complete ? nl + 1 : data.size();
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (!complete) {
      out.ends_mid_line = true;
      out.problems.push_back(where + "truncated record (" + std::to_string(line.size()) +
                             " bytes without a newline: the service stopped while writing it); skipped");
      break;
    }
    if (line.empty()) continue;
    DecodedRecord d = decode_record(line);
    if (!d.record) {
      out.problems.push_back(where + d.error + "; skipped");
      continue;
    }
    ++out.records;
    const JournalRecord& r = *d.record;
    out.last_seq = std::max(out.last_seq, r.seq);
    const Alert& a = r.event.alert;
    out.max_alert_id = std::max(out.max_alert_id, a.id);
    auto it = newest.find(a.id);
    if (it == newest.end() || it->second.first <= r.seq) newest[a.id] = {r.seq, a};
  }
  for (auto& [id, entry] : newest) out.alerts.push_back(std::move(entry.second));
  return out;
}

std::vector<Alert> journal_keep_set(const JournalReplay& replay, int resolved_history) {
  std::set<std::uint64_t> keep;
  std::vector<const Alert*> resolved;
  std::map<std::pair<std::string, std::string>, const Alert*> newest_of_track;
  for (const Alert& a : replay.alerts) {
    if (a.open())
      keep.insert(a.id);
    else
      resolved.push_back(&a);
    const Alert*& n = newest_of_track[{a.robot_id, a.recogniser}];
    if (n == nullptr || n->id < a.id) n = &a;
  }
  std::sort(resolved.begin(), resolved.end(), [](const Alert* x, const Alert* y) { return x->id > y->id; });
  for (std::size_t i = 0; i < resolved.size() && i < static_cast<std::size_t>(std::max(0, resolved_history)); ++i)
    keep.insert(resolved[i]->id);
  // The highest id is the newest alert of its own track, so it is kept here too.
  for (const auto& [track, a] : newest_of_track) keep.insert(a->id);
  std::vector<Alert> out;
  for (const Alert& a : replay.alerts)
    if (keep.count(a.id) != 0) out.push_back(a);
  std::sort(out.begin(), out.end(), [](const Alert& x, const Alert& y) { return x.id < y.id; });
  return out;
}

namespace {

// Writes all of `bytes` to `fd` (retrying short writes and EINTR); 0, or the errno of the failure.
int write_fully(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

void fsync_path(const std::filesystem::path& p, const std::string& what) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + what + " '" + p.string() + "': " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot flush " + what + " '" + p.string() + "': " + std::strerror(err));
}

}  // namespace

std::uint64_t compact_journal(const std::string& path, const std::vector<Alert>& keep, std::uint64_t first_seq) {
  namespace fs = std::filesystem;
  const fs::path target(path), tmp(path + ".tmp"), backup(path + ".1");
  std::string bytes;
  std::uint64_t seq = first_seq;
  for (const Alert& a : keep) {
    JournalRecord r;
    r.seq = seq++;
    r.event.kind = !a.open() ? AlertEventKind::kResolved
                   : a.state == AlertState::kAcknowledged ? AlertEventKind::kAcknowledged
                                                          : AlertEventKind::kRaised;
    r.event.at = !a.open() ? a.resolved_at : a.state == AlertState::kAcknowledged ? a.acknowledged_at : a.raised_at;
    r.event.by = "compaction";
    r.event.alert = a;
    bytes += encode_record(r);
  }
  {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
      throw std::runtime_error("cannot write the compacted alert journal '" + tmp.string() + "': " + std::strerror(errno));
    if (const int err = write_fully(fd, bytes); err != 0) {
      ::close(fd);
      throw std::runtime_error("cannot write the compacted alert journal '" + tmp.string() + "': " + std::strerror(err));
    }
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0)
      throw std::runtime_error("cannot flush the compacted alert journal '" + tmp.string() + "': " + std::strerror(err));
  }
  std::error_code ec;
  if (fs::exists(target, ec)) {
    fs::remove(backup, ec);
    if (::link(target.c_str(), backup.c_str()) != 0)  // the old journal stays whole under its second name
      throw std::runtime_error("cannot keep the old alert journal as '" + backup.string() + "': " + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0)
    throw std::runtime_error("cannot replace the alert journal '" + path + "': " + std::strerror(errno));
  fsync_path(target.has_parent_path() ? target.parent_path() : fs::path("."), "the alert journal's folder");
  return seq;
}

FileJournal::FileJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line)
    : path_(path), sync_(sync), next_seq_(next_seq) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open the alert journal '" + path + "' for appending: " + std::strerror(errno));
  if (ends_mid_line) write_all("\n");
}

FileJournal::~FileJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void FileJournal::write_all(const std::string& bytes) {
  if (const int err = write_fully(fd_, bytes); err != 0)
    throw std::runtime_error("cannot append to the alert journal '" + path_ + "': " + std::strerror(err));
  if (sync_ && ::fdatasync(fd_) != 0)
    throw std::runtime_error("cannot flush the alert journal '" + path_ + "' to disk: " + std::strerror(errno));
}

void FileJournal::append(const AlertEvent& e) {
  JournalRecord r;
  r.seq = next_seq_++;
  r.event = e;
  write_all(encode_record(r));
}

}  // namespace usar::intervention
