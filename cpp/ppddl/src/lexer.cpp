#include <cstdint>
#include <numeric>

#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl {

namespace {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
inline bool is_delimiter(char c) { return is_space(c) || c == '(' || c == ')' || c == ';'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// Parses a run of decimal digits into value, checking for overflow.
bool parse_digits(std::string_view digits, std::int64_t& value) {
  if (digits.empty()) return false;
  value = 0;
  for (char c : digits) {
    if (!is_digit(c)) return false;
    if (__builtin_mul_overflow(value, 10, &value)) return false;
    if (__builtin_add_overflow(value, static_cast<std::int64_t>(c - '0'), &value)) return false;
  }
  return true;
}

}  // namespace

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  tokens.reserve(text.size() / 4 + 1);
  const std::size_t n = text.size();
  std::size_t i = 0;
  int line = 1;
  std::size_t line_start = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++i;
      ++line;
      line_start = i;
      continue;
    }
    if (is_space(c)) {
      ++i;
      continue;
    }
    if (c == ';') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    Token token;
    token.line = line;
    token.column = static_cast<int>(i - line_start) + 1;
    if (c == '(' || c == ')') {
      token.kind = c == '(' ? Token::Kind::LParen : Token::Kind::RParen;
      token.text = text.substr(i, 1);
      ++i;
    } else {
      const std::size_t start = i;
      while (i < n && !is_delimiter(text[i])) ++i;
      token.kind = Token::Kind::Symbol;
      token.text = text.substr(start, i - start);
    }
    tokens.push_back(token);
  }
  Token end;
  end.kind = Token::Kind::End;
  end.line = line;
  end.column = static_cast<int>(n - line_start) + 1;
  tokens.push_back(end);
  return tokens;
}

bool parse_rational(std::string_view text, Rational& out) {
  bool negative = false;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  if (text.empty()) return false;
  std::int64_t num = 0;
  std::int64_t den = 1;
  const std::size_t slash = text.find('/');
  const std::size_t dot = text.find('.');
  if (slash != std::string_view::npos) {
    if (dot != std::string_view::npos) return false;
    if (!parse_digits(text.substr(0, slash), num) || !parse_digits(text.substr(slash + 1), den)) return false;
    if (den == 0) return false;
  } else if (dot != std::string_view::npos) {
    const std::string_view whole = text.substr(0, dot);
    std::string_view frac = text.substr(dot + 1);
    if (whole.empty() && frac.empty()) return false;
    if (!whole.empty() && !parse_digits(whole, num)) return false;
    // Trailing zeros add nothing but a larger denominator; drop them so `1.000000000000000000000`
    // still fits.
    while (!frac.empty() && frac.back() == '0') frac.remove_suffix(1);
    for (char c : frac) {
      if (!is_digit(c)) return false;
      if (__builtin_mul_overflow(num, 10, &num)) return false;
      if (__builtin_add_overflow(num, static_cast<std::int64_t>(c - '0'), &num)) return false;
      if (__builtin_mul_overflow(den, 10, &den)) return false;
    }
    // Validate a fraction made only of zeros (e.g. "1.00") too.
    for (char c : text.substr(dot + 1)) {
      if (!is_digit(c)) return false;
    }
  } else {
    if (!parse_digits(text, num)) return false;
  }
  const std::int64_t g = std::gcd(num, den);
  if (g > 1) {
    num /= g;
    den /= g;
  }
  out.num = negative ? -num : num;
  out.den = den;
  return true;
}

}  // namespace riskplan::ppddl
