#include "common/journal/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace usar::journal {

namespace {

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

// The deepest nesting a record may have; deeper input is refused before it is built.
constexpr int kMaxDepth = 16;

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

Json header(const std::string& mission) { return Json{{"v", 1}, {"seq", 0}, {"mission", mission}}; }

}  // namespace

std::uint32_t crc32(std::string_view data) {
  static const std::array<std::uint32_t, 256> kTable = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : data) c = kTable[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string frame(const Json& record) {
  const std::string j = record.dump(-1, ' ', false, Json::error_handler_t::replace);
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", crc32(j));
  return std::string(crc) + " " + j + "\n";
}

Unframed unframe(std::string_view line) {
  Unframed out;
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
  const auto seq = root.find("seq");
  if (seq == root.end() || !seq->is_number_unsigned()) {
    out.error = "field 'seq' is missing or not a whole number >= 0";
    return out;
  }
  out.seq = seq->get<std::uint64_t>();
  out.record = std::move(root);
  return out;
}

std::optional<std::string> mission_of(const Json& record) {
  const auto m = record.find("mission");
  if (m == record.end() || !m->is_string() || record.size() != 3) return std::nullopt;
  return m->get<std::string>();
}

Replay read(const std::string& path, const std::string& what) {
  Replay out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + what + " '" + path + "': " + std::strerror(errno));
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  out.exists = true;
  out.bytes = data.size();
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
    Unframed u = unframe(line);
    if (!u.record) {
      out.problems.push_back(where + u.error + "; skipped");
      continue;
    }
    out.last_seq = std::max(out.last_seq, u.seq);
    if (!out.mission) out.mission = mission_of(*u.record);
    out.entries.push_back({line_no, u.seq, std::move(*u.record)});
  }
  return out;
}

void replace_atomically(const std::string& path, const std::string& bytes, bool keep_backup, const std::string& what) {
  namespace fs = std::filesystem;
  // The temporary file is this process's own: two services that share a folder may
  // write the same mission file at once, and one's rename must not take the other's file.
  const fs::path target(path), tmp(path + ".tmp." + std::to_string(::getpid())), backup(path + ".1");
  std::error_code ec;
  {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot write " + what + " '" + tmp.string() + "': " + std::strerror(errno));
    if (const int err = write_fully(fd, bytes); err != 0) {
      ::close(fd);
      throw std::runtime_error("cannot write " + what + " '" + tmp.string() + "': " + std::strerror(err));
    }
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) throw std::runtime_error("cannot flush " + what + " '" + tmp.string() + "': " + std::strerror(err));
  }
  if (keep_backup && fs::exists(target, ec)) {
    fs::remove(backup, ec);
    if (::link(target.c_str(), backup.c_str()) != 0)  // the old file stays whole under its second name
      throw std::runtime_error("cannot keep the old " + what + " as '" + backup.string() + "': " + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0)
    throw std::runtime_error("cannot replace " + what + " '" + path + "': " + std::strerror(errno));
  fsync_path(target.has_parent_path() ? target.parent_path() : fs::path("."), "the folder of " + what);
}

std::string set_aside(const std::string& path, const std::optional<std::string>& mission) {
  std::string name = path + "." + (mission && !mission->empty() ? *mission : std::string("unknown")) + ".old";
  for (int i = 2; std::filesystem::exists(name); ++i)
    name = path + "." + (mission && !mission->empty() ? *mission : std::string("unknown")) + "." + std::to_string(i) +
           ".old";
  if (::rename(path.c_str(), name.c_str()) != 0)
    throw std::runtime_error("cannot set the journal '" + path + "' of another mission aside as '" + name +
                             "': " + std::strerror(errno));
  return name;
}

Appender::Appender(std::string path, std::string what, bool sync, std::uint64_t next_seq, bool ends_mid_line,
                   std::string mission)
    : path_(std::move(path)), what_(std::move(what)), sync_(sync), next_seq_(next_seq), mission_(std::move(mission)) {
  const std::filesystem::path p(path_);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  open_for_append();
  if (ends_mid_line) write_all("\n");
  if (bytes_ == 0 && !mission_.empty()) append(header(mission_));
}

Appender::~Appender() {
  if (fd_ >= 0) ::close(fd_);
}

void Appender::open_for_append() {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + what_ + " '" + path_ + "' for appending: " + std::strerror(errno));
  struct stat st {};
  bytes_ = ::fstat(fd, &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

void Appender::write_all(const std::string& bytes) {
  if (const int err = write_fully(fd_, bytes); err != 0)
    throw std::runtime_error("cannot append to " + what_ + " '" + path_ + "': " + std::strerror(err));
  bytes_ += bytes.size();
  if (sync_ && ::fdatasync(fd_) != 0)
    throw std::runtime_error("cannot flush " + what_ + " '" + path_ + "' to disk: " + std::strerror(errno));
}

std::uint64_t Appender::append(Json record) {
  const std::uint64_t seq = next_seq_;
  record["seq"] = seq;
  write_all(frame(record));
  ++next_seq_;
  return seq;
}

std::uint64_t Appender::append_all(std::vector<Json> records) {
  const std::uint64_t first = next_seq_;
  if (records.empty()) return first;
  std::string bytes;
  std::uint64_t seq = next_seq_;
  for (Json& r : records) {
    r["seq"] = seq++;
    bytes += frame(r);
  }
  write_all(bytes);
  next_seq_ = seq;
  return first;
}

void Appender::compact(std::vector<Json> records) {
  std::uint64_t seq = next_seq_;
  std::string bytes;
  if (!mission_.empty()) {
    Json h = header(mission_);
    h["seq"] = seq++;
    bytes += frame(h);
  }
  for (Json& r : records) {
    r["seq"] = seq++;
    bytes += frame(r);
  }
  replace_atomically(path_, bytes, true, what_);
  next_seq_ = seq;
  open_for_append();
}

}  // namespace usar::journal
