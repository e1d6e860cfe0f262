#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace usar::sim::tools {

/// Minimal flag reading shared by usar_render and usar_worldgen.
class ArgReader {
 public:
  ArgReader(int argc, char** argv, std::string usage) : usage_(std::move(usage)) {
    for (int i = 1; i < argc; ++i) args_.emplace_back(argv[i]);
  }
  bool done() const { return i_ >= args_.size(); }
  const std::string& next() { return args_[i_++]; }
  std::string value(const std::string& flag) {
    if (done()) throw std::invalid_argument(flag + " needs a value\n" + usage_);
    return next();
  }
  double number(const std::string& flag, double lo, double hi) {
    const std::string v = value(flag);
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || d < lo || d > hi)
      throw std::invalid_argument(flag + ": '" + v + "' is not a number in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]");
    return d;
  }
  std::vector<double> numbers(const std::string& flag, double lo, double hi) {
    std::vector<double> out;
    std::string v = value(flag), part;
    for (std::size_t start = 0; start <= v.size();) {
      const std::size_t comma = v.find(',', start);
      part = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      const double d = std::strtod(part.c_str(), &end);
      if (part.empty() || *end != '\0' || d < lo || d > hi)
        throw std::invalid_argument(flag + ": '" + part + "' is not a number in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
      out.push_back(d);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return out;
  }
  [[noreturn]] void unknown(const std::string& arg) const {
    throw std::invalid_argument("unknown option '" + arg + "'\n" + usage_);
  }
  const std::string& usage() const { return usage_; }

 private:
  std::string usage_;
  std::vector<std::string> args_;
  std::size_t i_ = 0;
};

}  // namespace usar::sim::tools
