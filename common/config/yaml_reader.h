#pragma once

#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/core/params.h"

namespace usar::config {

/// Thrown when a configuration cannot be used. what() lists every problem,
/// one per line, as "file:line:column: key: message".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Problem {
  std::string file;
  int line = 0;    ///< 1-based; 0 = unknown
  int column = 0;  ///< 1-based
  std::string key; ///< dotted path, e.g. controller.behaviours.explore.schemas.avoid.gain
  std::string message;
};

/// Collects problems over a whole load so a user sees all of them at once.
class Errors {
 public:
  void add(Problem p) { problems_.push_back(std::move(p)); }
  bool empty() const { return problems_.empty(); }
  const std::vector<Problem>& problems() const { return problems_; }
  std::string to_string() const;
  /// Throws ConfigError("<what>:\n<problems>") if any problem was recorded.
  void throw_if_any(const std::string& what) const;

 private:
  std::vector<Problem> problems_;
};

struct Range {
  Range() = default;
  Range(double lo, double hi, std::string u = {}) : min(lo), max(hi), unit(std::move(u)) {}
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string unit;
};

struct IntRange {
  long long min = std::numeric_limits<long long>::min();
  long long max = std::numeric_limits<long long>::max();
};

/// Where a key's value came from.
struct Origin {
  std::string file;
  int line = 0;
  int column = 0;
};

/// Strict reader of one YAML mapping. Every key the code asks about (present or
/// not) becomes an allowed key; when the reader is finished (finish() or the
/// destructor) every key in the document that nobody asked about is reported
/// as unknown, with the allowed keys and the closest match. Values are checked
/// for type and range as they are read; problems go to the shared Errors, so a
/// reader never throws for bad content.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string file, std::string path, Errors& errors);
  ~MapReader();
  MapReader(MapReader&&) noexcept;
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;
  MapReader& operator=(MapReader&&) = delete;

  /// True if `key` is present (and marks it allowed).
  bool has(std::string_view key);

  void get(std::string_view key, double& out, const Range& range = {});
  void get(std::string_view key, int& out, const IntRange& range = {});
  void get(std::string_view key, unsigned& out, const IntRange& range = {0, std::numeric_limits<unsigned>::max()});
  void get(std::string_view key, bool& out);
  void get(std::string_view key, std::string& out);
  void get(std::string_view key, std::vector<std::string>& out);
  /// A list of numbers, each within `range`; `size` (if given) is the required length.
  void get(std::string_view key, std::vector<double>& out, const Range& range = {}, std::optional<size_t> size = {});

  /// An enumeration written as one of `names`.
  template <class E>
  void get_enum(std::string_view key, E& out, const std::vector<std::pair<std::string, E>>& names) {
    std::string s;
    if (!read_string(key, s)) return;
    for (const auto& [n, v] : names)
      if (n == s) {
        out = v;
        return;
      }
    std::string allowed;
    for (const auto& [n, v] : names) allowed += (allowed.empty() ? "" : ", ") + n;
    error(key, "'" + s + "' is not allowed (allowed: " + allowed + ")");
  }

  /// A parameter validated against its spec (range, integer-ness).
  void get_param(std::string_view key, const ParamSpec& spec, double& out);

  /// The nested mapping at `key`, if present (an error if it is not a mapping).
  std::optional<MapReader> map(std::string_view key);
  /// Every entry of a mapping whose keys are names chosen by the user (e.g.
  /// behaviours, recognisers): (name, reader of the value mapping).
  std::vector<std::pair<std::string, MapReader>> named_maps(std::string_view key);
  /// The elements of the sequence at `key` that are mappings.
  std::vector<MapReader> list_of_maps(std::string_view key);

  /// Records a problem about `key` (located at the key if present, else at this mapping).
  void error(std::string_view key, const std::string& message);
  /// Dotted path of `key` below this mapping.
  std::string path(std::string_view key) const;
  Origin origin(std::string_view key) const;
  const std::string& file() const { return file_; }
  Errors& errors() { return *errors_; }

  /// Reports unknown keys now (also done by the destructor).
  void finish();

 private:
  YAML::Node child(std::string_view key);
  bool read_string(std::string_view key, std::string& out);
  bool read_number(std::string_view key, double& out);

  YAML::Node node_;
  std::string file_;
  std::string path_;
  Errors* errors_;
  std::set<std::string, std::less<>> asked_;
  bool finished_ = false;
};

/// Parses a YAML file; throws ConfigError naming the file on a syntax error or if it cannot be read.
YAML::Node load_file(const std::string& file);

/// The allowed word closest to `word` by edit distance, if it is close enough to suggest.
std::optional<std::string> closest(const std::string& word, const std::set<std::string, std::less<>>& candidates);

}  // namespace usar::config
