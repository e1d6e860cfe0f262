#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace usar::cli {

/// A command line that cannot be used. The message names the flag (or
/// argument), says what is allowed, and ends with the program's synopsis.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A small command-line parser every program shares. Flags are registered
/// with a help line; `parse()` calls each flag's handler in command-line
/// order, so repeated flags (and flags that feed one list, like --set and
/// --domain) keep their order. A flag's value is always the next argument,
/// even if it starts with '-'. --help and -h print usage() and make parse()
/// return false.
class ArgParser {
 public:
  /// `synopsis`: the "usage: ..." line(s), repeated under every error;
  /// `description`: what the program does (shown by --help).
  explicit ArgParser(std::string synopsis, std::string description = "");

  /// A flag without a value.
  ArgParser& flag(const std::string& name, const std::string& help, std::function<void()> on_set);
  ArgParser& flag(const std::string& name, const std::string& help, bool& target);

  /// A flag with a value (`metavar` names it in the usage). A handler that
  /// throws std::invalid_argument refuses the value: its message is reported
  /// after the flag's name.
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::function<void(const std::string&)> on_value);
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help, std::string& target);
  /// A whole number (to_int).
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help, int& target);
  /// A real number (to_double).
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help, double& target);

  /// A flag with a value that may be given many times; each value is appended.
  ArgParser& repeated(const std::string& name, const std::string& metavar, const std::string& help,
                      std::vector<std::string>& target);

  /// Arguments that are not flags (not starting with '-'), in order; between
  /// `min` and `max` of them are allowed. Without this, any is an error. An
  /// empty `help` leaves them out of the usage.
  ArgParser& positionals(const std::string& metavar, const std::string& help, std::vector<std::string>& target,
                         std::size_t min = 0, std::size_t max = SIZE_MAX);

  /// Parses argv[1 .. argc). Returns false after printing usage() to stdout
  /// for --help / -h (the caller exits 0). Throws UsageError.
  bool parse(int argc, const char* const* argv) const;
  /// The same for the arguments after the program name.
  bool parse(const std::vector<std::string>& args) const;

  /// The synopsis, the description and one line per flag.
  std::string usage() const;
  const std::string& synopsis() const { return synopsis_; }

 private:
  struct Flag {
    std::string name, metavar, help;
    bool repeatable = false;
    std::function<void()> on_set;                     ///< a flag without a value
    std::function<void(const std::string&)> on_value;  ///< a flag with a value
  };
  ArgParser& add(Flag f);
  const Flag* find(const std::string& name) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::string synopsis_, description_;
  std::vector<Flag> flags_;
  std::vector<std::string>* positionals_ = nullptr;
  std::string positional_metavar_, positional_help_;
  std::size_t positional_min_ = 0, positional_max_ = 0;
};

/// Value conversions for handlers; each throws std::invalid_argument quoting
/// the text and saying what is allowed.
int to_int(const std::string& text);                 ///< a whole number
std::uint64_t to_unsigned(const std::string& text);  ///< a whole number >= 0
double to_double(const std::string& text);           ///< a finite number
/// A number in [lo, hi]: "'0.9' is not a number in [0, 0.5]".
double to_number_in(const std::string& text, double lo, double hi);
/// "a,b,,c" -> {"a", "b", "c"} (empty parts dropped).
std::vector<std::string> split_list(const std::string& text, char separator = ',');

}  // namespace usar::cli
