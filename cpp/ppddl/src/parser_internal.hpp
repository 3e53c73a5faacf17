#pragma once
// Shared by the PPDDL reader (reader.cpp: syntax), the checker (checker.cpp: semantics) and
// parse_sources() (parser.cpp).

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/ppddl/ast.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl::detail {

/// ASCII lower case (PPDDL names are case-insensitive).
inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

/// a == b ignoring the case of a (b is lower case).
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (x != b[i]) return false;
  }
  return true;
}

/// @p s, or its first ~@p max bytes (not splitting a UTF-8 sequence) and "... (N bytes)" when it is
/// longer: for input echoed in messages.
inline std::string shorten(std::string_view s, std::size_t max = 200) {
  if (s.size() <= max) return std::string(s);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return std::string(s.substr(0, cut)) + "... (" + std::to_string(s.size()) + " bytes)";
}

/// The offset of the first byte of @p s that is not part of valid UTF-8 (overlong forms,
/// surrogates and code points above U+10FFFF are invalid), or npos.
inline std::size_t invalid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c >= 0xC2 && c <= 0xDF) n = 1;
    else if (c >= 0xE0 && c <= 0xEF) n = 2, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) n = 3, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return i;
    if (i + n >= s.size()) return i;  // truncated sequence
    for (std::size_t k = 1; k <= n; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b & 0xC0) != 0x80) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

/// A number's first characters: a digit or '.', after an optional sign.
inline bool looks_numeric(std::string_view s) {
  if (s.empty()) return false;
  std::size_t i = 0;
  if (s[0] == '-' || s[0] == '+') {
    if (s.size() == 1) return false;
    i = 1;
  }
  return (s[i] >= '0' && s[i] <= '9') || s[i] == '.';
}

/// "(p a b ...)".
inline std::string atom_text(const Atom& a) {
  std::string out = "(" + a.predicate;
  for (const Term& t : a.args) out += " " + t.name;
  return out + ")";
}

/// "object", the type's name, or "(either t1 t2 ...)".
inline std::string join_types(const std::vector<std::string>& types) {
  if (types.empty()) return "object";
  if (types.size() == 1) return types[0];
  std::string out = "(either";
  for (const std::string& t : types) out += " " + t;
  return out + ")";
}

/// ParseOptions::time_limit_s while reading: check() looks at the clock every 4096 calls and
/// throws ParseBudgetExceeded past the limit.
class Deadline {
 public:
  explicit Deadline(double limit_s) : limit_s_(limit_s), start_(std::chrono::steady_clock::now()) {}
  void check(const std::string& stage) {
    if (limit_s_ <= 0 || (++calls_ & 4095) != 0) return;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() > limit_s_)
      throw ParseBudgetExceeded(limit_s_, stage);
  }

 private:
  double limit_s_;
  std::chrono::steady_clock::time_point start_;
  std::size_t calls_ = 0;
};

/// A problem as read, with where its `:domain` name was written (for the mismatch error).
struct ReadProblem {
  Problem problem;
  SourceLocation domain_name_location;
};

/// Reads the domains and problems of @p source (syntax only), appending them; warnings about
/// sloppy input that is read anyway go to @p warnings. @throws ParseError.
void read_source(const Source& source, std::vector<Diagnostic>& warnings, std::vector<Domain>& domains,
                 std::vector<ReadProblem>& problems, Deadline& deadline);

/// Checks @p domain and @p problem together (declarations, types, arities, scopes,
/// probabilities). @throws ParseError naming the offending place.
void check_task(const Domain& domain, const Problem& problem, std::vector<Diagnostic>& warnings, Deadline& deadline);

}  // namespace riskplan::ppddl::detail
