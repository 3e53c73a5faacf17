#pragma once
// Shared by the PPDDL reader (reader.cpp: syntax), the checker (checker.cpp: semantics) and
// parse_sources() (parser.cpp).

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

/// A problem as read, with where its `:domain` name was written (for the mismatch error).
struct ReadProblem {
  Problem problem;
  SourceLocation domain_name_location;
};

/// Reads the domains and problems of @p source (syntax only), appending them; warnings about
/// sloppy input that is read anyway go to @p warnings. @throws ParseError.
void read_source(const Source& source, std::vector<Diagnostic>& warnings, std::vector<Domain>& domains,
                 std::vector<ReadProblem>& problems);

/// Checks @p domain and @p problem together (declarations, types, arities, scopes,
/// probabilities). @throws ParseError naming the offending place.
void check_task(const Domain& domain, const Problem& problem, std::vector<Diagnostic>& warnings);

}  // namespace riskplan::ppddl::detail
