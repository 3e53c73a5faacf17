#pragma once
// Internal to riskplan::mapping: the name rules and number formatting its messages share.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>

#include <Eigen/Core>

namespace riskplan::mapping::detail {

inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// A PPDDL name: a letter, then letters, digits, '_' or '-'.
inline bool ppddl_name(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

/// `x` with `digits` significant digits.
inline std::string fmt(double x, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// "(x, y, z)" with three significant digits.
inline std::string fmt_point(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3g, %.3g, %.3g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace riskplan::mapping::detail
