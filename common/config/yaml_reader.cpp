#include "common/config/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace usar::config {

std::string Errors::to_string() const {
  std::ostringstream out;
  for (const auto& p : problems_) {
    out << p.file;
    if (p.line > 0) out << ":" << p.line << ":" << p.column;
    out << ": " << (p.key.empty() ? "" : p.key + ": ") << p.message << "\n";
  }
  return out.str();
}

void Errors::throw_if_any(const std::string& what) const {
  if (!problems_.empty()) throw ConfigError(what + ":\n" + to_string());
}

YAML::Node load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open the file");
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

}  // namespace

std::optional<std::string> closest(const std::string& word, const std::set<std::string, std::less<>>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

MapReader::MapReader(YAML::Node node, std::string file, std::string path, Errors& errors)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), errors_(&errors) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    errors_->add({file_, node_.Mark().line + 1, node_.Mark().column + 1, path_,
                  "expected a mapping of keys, got " + describe(node_)});
    finished_ = true;
  }
}

MapReader::MapReader(MapReader&& o) noexcept
    : node_(std::move(o.node_)),
      file_(std::move(o.file_)),
      path_(std::move(o.path_)),
      errors_(o.errors_),
      asked_(std::move(o.asked_)),
      finished_(o.finished_) {
  o.finished_ = true;
}

MapReader::~MapReader() { finish(); }

std::string MapReader::path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

YAML::Node MapReader::child(std::string_view key) {
  asked_.emplace(key);
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

bool MapReader::has(std::string_view key) { return child(key).IsDefined(); }

Origin MapReader::origin(std::string_view key) const {
  if (node_ && node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key)
        return {file_, it->first.Mark().line + 1, it->first.Mark().column + 1};
  if (node_) return {file_, node_.Mark().line + 1, node_.Mark().column + 1};
  return {file_, 0, 0};
}

void MapReader::error(std::string_view key, const std::string& message) {
  const Origin o = origin(key);
  errors_->add({o.file, o.line, o.column, path(key), message});
}

bool MapReader::read_string(std::string_view key, std::string& out) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return false;
  if (!n.IsScalar()) {
    error(key, "expected a text value, got " + describe(n));
    return false;
  }
  out = n.Scalar();
  return true;
}

bool MapReader::read_number(std::string_view key, double& out) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return false;
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    error(key, "expected a number, got " + describe(n));
    return false;
  }
  out = v;
  return true;
}

void MapReader::get(std::string_view key, double& out, const Range& r) {
  double v = 0;
  if (!read_number(key, v)) return;
  if (!std::isfinite(v)) {
    error(key, format_number(v) + " is not a finite number");
    return;
  }
  if (v < r.min || v > r.max) {
    error(key, format_number(v) + " is out of range (allowed: " + format_number(r.min) + " .. " + format_number(r.max) +
                   (r.unit.empty() ? "" : " " + r.unit) + ")");
    return;
  }
  out = v;
}

void MapReader::get(std::string_view key, int& out, const IntRange& r) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    error(key, "expected a whole number, got " + describe(n));
    return;
  }
  const long long lo = std::max<long long>(r.min, std::numeric_limits<int>::min());
  const long long hi = std::min<long long>(r.max, std::numeric_limits<int>::max());
  if (v < lo || v > hi) {
    error(key, std::to_string(v) + " is out of range (allowed: " + std::to_string(lo) + " .. " + std::to_string(hi) + ")");
    return;
  }
  out = static_cast<int>(v);
}

void MapReader::get(std::string_view key, unsigned& out, const IntRange& r) {
  int tmp = 0;
  const bool present = has(key);
  IntRange ir{std::max<long long>(0, r.min), r.max};
  const std::size_t before = errors_->problems().size();
  get(key, tmp, ir);
  if (present && errors_->problems().size() == before) out = static_cast<unsigned>(tmp);
}

void MapReader::get(std::string_view key, bool& out) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    error(key, "expected true or false, got " + describe(n));
    return;
  }
  out = v;
}

void MapReader::get(std::string_view key, std::string& out) { read_string(key, out); }

void MapReader::get(std::string_view key, std::vector<std::string>& out) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) {
    error(key, "expected a list of text values, got " + describe(n));
    return;
  }
  std::vector<std::string> v;
  for (const auto& e : n) {
    if (!e.IsScalar()) {
      error(key, "expected a list of text values, but an element is " + describe(e));
      return;
    }
    v.push_back(e.Scalar());
  }
  out = std::move(v);
}

void MapReader::get(std::string_view key, std::vector<double>& out, const Range& r, std::optional<size_t> size) {
  YAML::Node n = child(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) {
    error(key, "expected a list of numbers, got " + describe(n));
    return;
  }
  std::vector<double> v;
  for (const auto& e : n) {
    double d = 0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, d) || !std::isfinite(d)) {
      error(key, "expected a list of finite numbers, but an element is " + describe(e));
      return;
    }
    if (d < r.min || d > r.max) {
      error(key, "element " + format_number(d) + " is out of range (allowed: " + format_number(r.min) + " .. " +
                     format_number(r.max) + (r.unit.empty() ? "" : " " + r.unit) + ")");
      return;
    }
    v.push_back(d);
  }
  if (size && v.size() != *size) {
    error(key, "expected exactly " + std::to_string(*size) + " numbers, got " + std::to_string(v.size()));
    return;
  }
  out = std::move(v);
}

void MapReader::get_param(std::string_view key, const ParamSpec& spec, double& out) {
  double v = 0;
  if (!read_number(key, v)) return;
  ParamSpec named = spec;
  named.name = std::string(key);
  const std::string e = check_param(named, v);
  if (!e.empty()) {
    // check_param starts with "<name> = "; the key is already in the location.
    const auto eq = e.find(" = ");
    error(key, eq == std::string::npos ? e : e.substr(eq + 3));
    return;
  }
  out = v;
}

std::optional<MapReader> MapReader::map(std::string_view key) {
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsMap()) {
    error(key, "expected a mapping of keys, got " + describe(n));
    return std::nullopt;
  }
  return MapReader(n, file_, path(key), *errors_);
}

std::vector<std::pair<std::string, MapReader>> MapReader::named_maps(std::string_view key) {
  std::vector<std::pair<std::string, MapReader>> out;
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsMap()) {
    error(key, "expected a mapping of names to settings, got " + describe(n));
    return out;
  }
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (it->second.IsNull()) {
      out.emplace_back(name, MapReader(YAML::Node(YAML::NodeType::Map), file_, path(key) + "." + name, *errors_));
    } else {
      out.emplace_back(name, MapReader(it->second, file_, path(key) + "." + name, *errors_));
    }
  }
  return out;
}

std::vector<MapReader> MapReader::list_of_maps(std::string_view key) {
  std::vector<MapReader> out;
  YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) {
    error(key, "expected a list, got " + describe(n));
    return out;
  }
  std::size_t i = 0;
  for (const auto& e : n) out.emplace_back(e, file_, path(key) + "[" + std::to_string(i++) + "]", *errors_);
  return out;
}

void MapReader::finish() {
  if (finished_) return;
  finished_ = true;
  if (!node_ || !node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (asked_.count(k) != 0) continue;
    std::string allowed;
    for (const auto& a : asked_) allowed += (allowed.empty() ? "" : ", ") + a;
    std::string msg = "unknown key '" + k + "'";
    if (auto c = closest(k, asked_)) msg += " (did you mean '" + *c + "'?)";
    msg += "; allowed here: " + (allowed.empty() ? std::string("no keys") : allowed);
    errors_->add({file_, it->first.Mark().line + 1, it->first.Mark().column + 1, path_, msg});
  }
}

}  // namespace usar::config
