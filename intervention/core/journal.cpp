#include "intervention/core/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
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

// ---------------------------------------------------------------- JSON writing

void put_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

void put_double(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

void put_key(std::string& out, std::string_view k) {
  if (out.back() != '{') out += ',';
  put_string(out, k);
  out += ':';
}

// ---------------------------------------------------------------- JSON reading

struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject } type = Type::kNull;
  bool boolean = false;
  std::string text;  ///< number text or string value
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json* get(std::string_view key) const {
    for (const auto& [k, v] : members)
      if (k == key) return &v;
    return nullptr;
  }
};

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  bool parse(Json& out, std::string& error) {
    if (!value(out, 0)) {
      error = error_.empty() ? "malformed JSON" : error_;
      return false;
    }
    skip_ws();
    if (pos_ != s_.size()) {
      error = "unexpected text after the record at column " + std::to_string(pos_ + 1);
      return false;
    }
    return true;
  }

 private:
  static constexpr int kMaxDepth = 16;

  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n')) ++pos_;
  }
  bool fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at column " + std::to_string(pos_ + 1);
    return false;
  }
  bool literal(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) return fail("expected '" + std::string(word) + "'");
    pos_ += word.size();
    return true;
  }

  bool value(Json& out, int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    skip_ws();
    if (pos_ >= s_.size()) return fail("unexpected end of record");
    const char c = s_[pos_];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      out.type = Json::Type::kString;
      return string(out.text);
    }
    if (c == 't') {
      out.type = Json::Type::kBool;
      out.boolean = true;
      return literal("true");
    }
    if (c == 'f') {
      out.type = Json::Type::kBool;
      out.boolean = false;
      return literal("false");
    }
    if (c == 'n') {
      out.type = Json::Type::kNull;
      return literal("null");
    }
    return number(out);
  }

  bool number(Json& out) {
    const std::size_t start = pos_;
    if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) ++pos_;
    bool digits = false;
    while (pos_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.' ||
                                s_[pos_] == 'e' || s_[pos_] == 'E' || s_[pos_] == '-' || s_[pos_] == '+')) {
      digits = digits || std::isdigit(static_cast<unsigned char>(s_[pos_]));
      ++pos_;
    }
    if (!digits) return fail("expected a value");
    out.type = Json::Type::kNumber;
    out.text = std::string(s_.substr(start, pos_ - start));
    return true;
  }

  bool string(std::string& out) {
    ++pos_;  // opening quote
    out.clear();
    while (pos_ < s_.size()) {
      const char c = s_[pos_++];
      if (c == '"') return true;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) break;
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'u': {
          if (pos_ + 4 > s_.size()) return fail("truncated \\u escape");
          unsigned code = 0;
          for (int i = 0; i < 4; ++i) {
            const char h = s_[pos_++];
            code <<= 4;
            if (h >= '0' && h <= '9') code |= static_cast<unsigned>(h - '0');
            else if (h >= 'a' && h <= 'f') code |= static_cast<unsigned>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F') code |= static_cast<unsigned>(h - 'A' + 10);
            else return fail("bad \\u escape");
          }
          // We only write \u00xx for control characters; keep others as UTF-8.
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: return fail("bad escape");
      }
    }
    return fail("unterminated string");
  }

  bool array(Json& out, int depth) {
    out.type = Json::Type::kArray;
    ++pos_;
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == ']') {
      ++pos_;
      return true;
    }
    while (true) {
      Json item;
      if (!value(item, depth + 1)) return false;
      out.items.push_back(std::move(item));
      skip_ws();
      if (pos_ >= s_.size()) return fail("unterminated array");
      if (s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (s_[pos_] == ']') {
        ++pos_;
        return true;
      }
      return fail("expected ',' or ']'");
    }
  }

  bool object(Json& out, int depth) {
    out.type = Json::Type::kObject;
    ++pos_;
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == '}') {
      ++pos_;
      return true;
    }
    while (true) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '"') return fail("expected a member name");
      std::string key;
      if (!string(key)) return false;
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != ':') return fail("expected ':'");
      ++pos_;
      Json v;
      if (!value(v, depth + 1)) return false;
      out.members.emplace_back(std::move(key), std::move(v));
      skip_ws();
      if (pos_ >= s_.size()) return fail("unterminated object");
      if (s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (s_[pos_] == '}') {
        ++pos_;
        return true;
      }
      return fail("expected ',' or '}'");
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
  std::string error_;
};

// Field readers: each returns false and names the field when it is missing or mistyped.
class Fields {
 public:
  Fields(const Json& obj, std::string prefix, std::string& error) : obj_(obj), prefix_(std::move(prefix)), error_(error) {}

  bool str(std::string_view key, std::string& out) {
    const Json* v = obj_.get(key);
    if (v == nullptr || v->type != Json::Type::kString) return bad(key, "a string");
    out = v->text;
    return true;
  }
  bool u64(std::string_view key, std::uint64_t& out) {
    const Json* v = obj_.get(key);
    if (v == nullptr || v->type != Json::Type::kNumber) return bad(key, "a whole number");
    char* end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(v->text.c_str(), &end, 10);
    if (errno != 0 || end == nullptr || *end != '\0' || v->text[0] == '-') return bad(key, "a whole number >= 0");
    out = x;
    return true;
  }
  bool i64(std::string_view key, std::int64_t& out) {
    const Json* v = obj_.get(key);
    if (v == nullptr || v->type != Json::Type::kNumber) return bad(key, "a whole number");
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v->text.c_str(), &end, 10);
    if (errno != 0 || end == nullptr || *end != '\0') return bad(key, "a whole number");
    out = x;
    return true;
  }
  bool time(std::string_view key, SimTime& out) { return i64(key, out.ns); }

 private:
  bool bad(std::string_view key, const char* what) {
    error_ = "field '" + prefix_ + std::string(key) + "' is missing or not " + what;
    return false;
  }
  const Json& obj_;
  std::string prefix_;
  std::string& error_;
};

bool parse_double(const Json& v, double& out) {
  if (v.type == Json::Type::kNull) {
    out = std::nan("");
    return true;
  }
  if (v.type != Json::Type::kNumber) return false;
  char* end = nullptr;
  out = std::strtod(v.text.c_str(), &end);
  return end != nullptr && *end == '\0';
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
  if (a.type != Json::Type::kObject) {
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
  const Json* ev = a.get("evidence");
  if (ev == nullptr || ev->type != Json::Type::kArray) {
    error = "field 'alert.evidence' is missing or not a list";
    return false;
  }
  for (const Json& item : ev->items) {
    Evidence e;
    if (item.type != Json::Type::kArray || item.items.size() != 2 || item.items[0].type != Json::Type::kString ||
        !parse_double(item.items[1], e.value)) {
      error = "field 'alert.evidence' holds an entry that is not [name, number]";
      return false;
    }
    e.name = item.items[0].text;
    out.evidence.push_back(std::move(e));
  }
  const Json* by = a.get("escalated_by");
  if (by != nullptr) {
    if (by->type != Json::Type::kArray) {
      error = "field 'alert.escalated_by' is not a list";
      return false;
    }
    for (const Json& item : by->items) {
      if (item.type != Json::Type::kString) {
        error = "field 'alert.escalated_by' holds a non-string";
        return false;
      }
      out.escalated_by.push_back(item.text);
    }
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
  std::string j = "{";
  put_key(j, "v");
  j += "1";
  put_key(j, "seq");
  j += std::to_string(r.seq);
  put_key(j, "event");
  put_string(j, alert_event_name(e.kind));
  put_key(j, "at_ns");
  j += std::to_string(e.at.ns);
  put_key(j, "by");
  put_string(j, e.by);
  put_key(j, "note");
  put_string(j, e.note);
  put_key(j, "alert");
  j += "{";
  put_key(j, "id");
  j += std::to_string(a.id);
  put_key(j, "robot");
  put_string(j, a.robot_id);
  put_key(j, "recogniser");
  put_string(j, a.recogniser);
  put_key(j, "kind");
  put_string(j, a.kind);
  put_key(j, "severity");
  put_string(j, severity_name(a.severity));
  put_key(j, "state");
  put_string(j, alert_state_name(a.state));
  put_key(j, "message");
  put_string(j, a.message);
  put_key(j, "evidence");
  j += "[";
  for (std::size_t i = 0; i < a.evidence.size(); ++i) {
    if (i > 0) j += ',';
    j += '[';
    put_string(j, a.evidence[i].name);
    j += ',';
    put_double(j, a.evidence[i].value);
    j += ']';
  }
  j += "]";
  put_key(j, "raised_tick");
  j += std::to_string(a.raised_tick);
  put_key(j, "raised_at_ns");
  j += std::to_string(a.raised_at.ns);
  put_key(j, "acknowledged_at_ns");
  j += std::to_string(a.acknowledged_at.ns);
  put_key(j, "acknowledged_by");
  put_string(j, a.acknowledged_by);
  put_key(j, "resolved_at_ns");
  j += std::to_string(a.resolved_at.ns);
  put_key(j, "resolved_by");
  put_string(j, a.resolved_by);
  put_key(j, "escalations");
  j += std::to_string(a.escalations);
  put_key(j, "escalated_by");
  j += "[";
  for (std::size_t i = 0; i < a.escalated_by.size(); ++i) {
    if (i > 0) j += ',';
    put_string(j, a.escalated_by[i]);
  }
  j += "]}}";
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
  if (!Parser(json).parse(root, error)) {
    out.error = "bad JSON: " + error;
    return out;
  }
  if (root.type != Json::Type::kObject) {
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
  const Json* alert = root.get("alert");
  if (alert == nullptr) {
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
