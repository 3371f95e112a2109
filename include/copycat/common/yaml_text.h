// Exact text forms for numbers and YAML metadata stored in checkpoints.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "copycat/common/check.h"

namespace copycat {

// "%a" hex-float text: round-trips a double exactly.
inline std::string HexDouble(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%a", x);
  return buf;
}

inline std::string HexDoubles(const double* x, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += (i ? " " : "") + HexDouble(x[i]);
  return out;
}

// Parses exactly `n` numbers from `text`; `what` names it in the error.
inline std::vector<double> ParseDoubles(const std::string& text, int n, const std::string& what) {
  std::vector<double> out(n);
  const char* p = text.c_str();
  for (int i = 0; i < n; ++i) {
    char* end = nullptr;
    out[i] = std::strtod(p, &end);
    COPYCAT_CHECK_ARG(end != p, what, ": expected ", n, " numbers, found ", i);
    p = end;
  }
  return out;
}

inline std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter em;
  em << node;
  return em.c_str();
}

}  // namespace copycat
