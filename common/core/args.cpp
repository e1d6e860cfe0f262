#include "common/core/args.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace usar::cli {

ArgParser::ArgParser(std::string synopsis, std::string description)
    : synopsis_(std::move(synopsis)), description_(std::move(description)) {}

ArgParser& ArgParser::add(Flag f) {
  if (f.name.size() < 2 || f.name[0] != '-' || f.name == "--help" || f.name == "-h" || find(f.name) != nullptr)
    throw std::logic_error("ArgParser: flag '" + f.name + "' is not a new flag name");
  flags_.push_back(std::move(f));
  return *this;
}

ArgParser& ArgParser::flag(const std::string& name, const std::string& help, std::function<void()> on_set) {
  Flag f;
  f.name = name;
  f.help = help;
  f.on_set = std::move(on_set);
  return add(std::move(f));
}

ArgParser& ArgParser::flag(const std::string& name, const std::string& help, bool& target) {
  return flag(name, help, [&target] { target = true; });
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar, const std::string& help,
                             std::function<void(const std::string&)> on_value) {
  Flag f;
  f.name = name;
  f.metavar = metavar;
  f.help = help;
  f.on_value = std::move(on_value);
  return add(std::move(f));
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar, const std::string& help,
                             std::string& target) {
  return option(name, metavar, help, [&target](const std::string& v) { target = v; });
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar, const std::string& help,
                             int& target) {
  return option(name, metavar, help, [&target](const std::string& v) { target = to_int(v); });
}

ArgParser& ArgParser::option(const std::string& name, const std::string& metavar, const std::string& help,
                             double& target) {
  return option(name, metavar, help, [&target](const std::string& v) { target = to_double(v); });
}

ArgParser& ArgParser::repeated(const std::string& name, const std::string& metavar, const std::string& help,
                               std::vector<std::string>& target) {
  option(name, metavar, help, [&target](const std::string& v) { target.push_back(v); });
  flags_.back().repeatable = true;
  return *this;
}

ArgParser& ArgParser::positionals(const std::string& metavar, const std::string& help,
                                  std::vector<std::string>& target, std::size_t min, std::size_t max) {
  positionals_ = &target;
  positional_metavar_ = metavar;
  positional_help_ = help;
  positional_min_ = min;
  positional_max_ = std::max(min, max);
  return *this;
}

const ArgParser::Flag* ArgParser::find(const std::string& name) const {
  for (const Flag& f : flags_)
    if (f.name == name) return &f;
  return nullptr;
}

void ArgParser::fail(const std::string& what) const { throw UsageError(what + "\n" + synopsis_); }

bool ArgParser::parse(int argc, const char* const* argv) const {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return parse(args);
}

bool ArgParser::parse(const std::vector<std::string>& args) const {
  std::size_t positional_count = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("%s\n", usage().c_str());
      return false;
    }
    if (!arg.empty() && arg[0] == '-') {
      const Flag* f = find(arg);
      if (f == nullptr) {
        std::string allowed;
        for (const Flag& g : flags_) allowed += g.name + ", ";
        fail("unknown option '" + arg + "' (allowed: " + allowed + "--help)");
      }
      if (f->on_set) {
        f->on_set();
        continue;
      }
      if (i + 1 >= args.size()) fail(arg + " needs a value (" + f->metavar + ")");
      const std::string& value = args[++i];
      try {
        f->on_value(value);
      } catch (const UsageError&) {
        throw;
      } catch (const std::invalid_argument& e) {
        fail(arg + ": " + e.what());
      }
      continue;
    }
    if (positionals_ == nullptr) fail("unexpected argument '" + arg + "' (this program takes only options)");
    if (++positional_count > positional_max_)
      fail("unexpected argument '" + arg + "' (at most " + std::to_string(positional_max_) + ": " +
           positional_metavar_ + ")");
    positionals_->push_back(arg);
  }
  if (positional_count < positional_min_)
    fail("expected " + std::string(positional_min_ == positional_max_ ? "" : "at least ") +
         std::to_string(positional_min_) + (positional_min_ == 1 ? " argument (" : " arguments (") +
         positional_metavar_ + "), got " + std::to_string(positional_count));
  return true;
}

std::string ArgParser::usage() const {
  std::vector<std::pair<std::string, std::string>> rows;
  for (const Flag& f : flags_)
    rows.emplace_back(f.name + (f.metavar.empty() ? "" : " " + f.metavar) + (f.repeatable ? " ..." : ""), f.help);
  rows.emplace_back("-h, --help", "print this text and exit");
  std::size_t width = 0;
  for (const auto& [left, help] : rows) width = std::max(width, left.size());
  const bool show_positionals = positionals_ != nullptr && !positional_help_.empty();
  if (show_positionals) width = std::max(width, positional_metavar_.size());
  std::ostringstream out;
  out << synopsis_;
  if (!description_.empty()) out << "\n" << description_;
  auto row = [&](const std::string& left, const std::string& help) {
    out << "\n  " << left << std::string(width - left.size() + 2, ' ') << help;
  };
  if (show_positionals) {
    out << "\narguments:";
    row(positional_metavar_, positional_help_);
  }
  out << "\noptions:";
  for (const auto& [left, help] : rows) row(left, help);
  return out.str();
}

int to_int(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < INT_MIN || v > INT_MAX)
    throw std::invalid_argument("'" + text + "' is not a whole number");
  return static_cast<int>(v);
}

std::uint64_t to_unsigned(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0)
    throw std::invalid_argument("'" + text + "' is not a whole number >= 0");
  return v;
}

double to_double(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) throw std::invalid_argument("'" + text + "' is not a number");
  return v;
}

double to_number_in(const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi)) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
    throw std::invalid_argument("'" + text + "' is not a number in " + range);
  }
  return v;
}

std::vector<std::string> split_list(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, separator);)
    if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace usar::cli
