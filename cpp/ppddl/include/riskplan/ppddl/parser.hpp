#pragma once
/// @file
/// Reading PPDDL 1.0 text (as mdpsim accepts it) into the AST of ast.hpp, with semantic checks.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/ppddl/ast.hpp"

namespace riskplan::ppddl {

/// PPDDL text with the name used in error messages (usually its path).
struct Source {
  std::string name;
  std::string text;
};

/// A checked domain and problem, with the warnings about sloppy input that was read anyway.
struct ParsedTask {
  Domain domain;
  Problem problem;
  std::vector<Diagnostic> warnings;
};

/// The deepest nesting of parentheses the parser accepts (deeper input is a ParseError, not a
/// stack overflow).
inline constexpr int max_nesting_depth = 1000;

/// The default of ParseOptions::max_file_bytes: 256 MiB, five times the largest PPDDL file the
/// probe of issue 18 tried (50 MB), far above any shipped one (under 2 MB).
inline constexpr std::size_t default_max_file_bytes = std::size_t{256} << 20;

/// Options of parse_files() and parse_sources().
struct ParseOptions {
  /// Largest PPDDL file parse_files() reads, in bytes (0: none): a larger file (or one that grows
  /// past it while read) is a ParseError naming the file, the size and this limit, before its text
  /// is held in memory.
  std::size_t max_file_bytes = default_max_file_bytes;
  /// Wall-clock budget of reading and checking, in seconds (0: none); ParseBudgetExceeded beyond.
  /// Planner::from_files gives reading its grounding budget when this is 0, and grounding what
  /// is left of it, so that one limit covers both.
  double time_limit_s = 0.0;
};

/// Thrown when reading exceeds ParseOptions::time_limit_s.
class ParseBudgetExceeded : public std::runtime_error {
 public:
  ParseBudgetExceeded(double limit_s, const std::string& stage);
  double limit_s;
  std::string stage;  ///< e.g. "reading 'p15.pddl'"
};

/// Reads and checks one domain and one problem held between the files (a file may hold both, in
/// either order, or only one of them).
/// @throws ParseError with file, line and column for syntax errors, semantic errors (undeclared
///   predicate, type, object or variable, wrong arity or argument type, bad probabilities,
///   duplicate actions, circular types), names that are not valid UTF-8, a missing or second
///   domain or problem, a problem naming another domain, and for files that cannot be read, are
///   not regular files (a directory, /dev/zero, a FIFO) or are larger than
///   ParseOptions::max_file_bytes (naming the file). Names quoted in messages are shortened to
///   about 200 bytes.
ParsedTask parse_files(const std::vector<std::string>& paths, const ParseOptions& options = {});

/// As parse_files, from text already in memory; Source::name is used in locations.
ParsedTask parse_sources(const std::vector<Source>& sources, const ParseOptions& options = {});

/// One token of PPDDL text. `text` points into the tokenized string.
struct Token {
  enum class Kind { LParen, RParen, Symbol, End };
  Kind kind = Kind::End;
  std::string_view text;
  int line = 1;    ///< 1-based
  int column = 1;  ///< 1-based, in bytes
};

/// Splits PPDDL text into parentheses and symbols (names, variables, keywords, numbers) in one
/// pass, dropping whitespace and `;` comments. The last token is always Kind::End. Never throws:
/// every byte that is not whitespace, a parenthesis or a comment belongs to a symbol.
/// Complexity: linear in the text length.
std::vector<Token> tokenize(std::string_view text);

/// Reads a PPDDL number exactly: an integer (`1`, `-3`), a decimal (`.8`, `0.95`) or a fraction
/// (`2/5`, `100/1000`), reduced to lowest terms. Returns false for anything else, including
/// values that do not fit in 64 bits and zero denominators.
bool parse_rational(std::string_view text, Rational& out);

}  // namespace riskplan::ppddl
