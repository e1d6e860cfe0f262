#include "common/core/params.h"

#include <cmath>
#include <cstdio>

namespace usar {

ParamSet ParamSet::defaults(const std::vector<ParamSpec>& specs) {
  ParamSet s;
  for (const auto& spec : specs) s.set(spec.name, spec.default_value);
  return s;
}

std::optional<double> ParamSet::get(const std::string& name) const {
  for (const auto& v : values_)
    if (v.name == name) return v.value;
  return std::nullopt;
}

double ParamSet::get_or(const std::string& name, double fallback) const {
  auto v = get(name);
  return v ? *v : fallback;
}

void ParamSet::set(const std::string& name, double value) {
  for (auto& v : values_)
    if (v.name == name) {
      v.value = value;
      return;
    }
  values_.push_back({name, value});
}

bool ParamSet::erase(const std::string& name) {
  for (auto it = values_.begin(); it != values_.end(); ++it)
    if (it->name == name) {
      values_.erase(it);
      return true;
    }
  return false;
}

const ParamSpec* find_spec(const std::vector<ParamSpec>& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string check_param(const ParamSpec& spec, double value) {
  if (!std::isfinite(value)) return spec.name + " = " + format_number(value) + " is not a finite number";
  if (value < spec.min || value > spec.max)
    return spec.name + " = " + format_number(value) + " is out of range (allowed: " + format_number(spec.min) +
           " .. " + format_number(spec.max) + (spec.unit.empty() ? "" : " " + spec.unit) + ")";
  if (spec.integer && std::floor(value) != value)
    return spec.name + " = " + format_number(value) + " must be a whole number";
  return {};
}

std::string spec_names(const std::vector<ParamSpec>& specs) {
  std::string out;
  for (const auto& s : specs) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

std::vector<std::string> check_params(const std::vector<ParamSpec>& specs, const ParamSet& values) {
  std::vector<std::string> errors;
  for (const auto& v : values.values()) {
    const ParamSpec* spec = find_spec(specs, v.name);
    if (spec == nullptr) {
      errors.push_back("unknown parameter '" + v.name + "' (allowed: " + spec_names(specs) + ")");
      continue;
    }
    auto e = check_param(*spec, v.value);
    if (!e.empty()) errors.push_back(std::move(e));
  }
  return errors;
}

}  // namespace usar
