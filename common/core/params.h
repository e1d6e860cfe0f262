#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace usar {

/// What one tunable parameter accepts: the single place its name, default,
/// range and unit are written. Used to validate config, live edits and to
/// describe sliders to the console.
struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string unit;
  std::string description;
  bool integer = false;  ///< value must be a whole number
};

struct ParamValue {
  std::string name;
  double value = 0.0;
};

/// A set of named parameter values (small; linear lookup is fastest at this size).
class ParamSet {
 public:
  ParamSet() = default;
  /// Every spec at its default value.
  static ParamSet defaults(const std::vector<ParamSpec>& specs);

  /// Value of `name`, or nullopt.
  std::optional<double> get(const std::string& name) const;
  /// Value of `name`, or `fallback`.
  double get_or(const std::string& name, double fallback) const;
  /// Inserts or replaces.
  void set(const std::string& name, double value);
  bool erase(const std::string& name);
  const std::vector<ParamValue>& values() const { return values_; }
  bool empty() const { return values_.empty(); }

 private:
  std::vector<ParamValue> values_;
};

/// Finds a spec by name, or nullptr.
const ParamSpec* find_spec(const std::vector<ParamSpec>& specs, const std::string& name);

/// Checks one value against its spec; returns an empty string when valid, else
/// a sentence naming the value and the allowed range, e.g.
/// "gain = -5 is out of range (allowed: 0 .. 1000)".
std::string check_param(const ParamSpec& spec, double value);

/// Checks a whole set: unknown names and out-of-range values. Each error is
/// "<name>: <reason>". `what` names the owner for messages ("schema avoid").
std::vector<std::string> check_params(const std::vector<ParamSpec>& specs, const ParamSet& values);

/// "a, b, c": the allowed names, for error messages.
std::string spec_names(const std::vector<ParamSpec>& specs);

/// Formats a double compactly (no trailing zeros) for messages.
std::string format_number(double v);

}  // namespace usar
