#include <cstdint>
#include <numeric>

#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl {

namespace {

enum class CharClass : unsigned char { Symbol, Space, Newline, Open, Close, Comment };

struct CharTable {
  CharClass table[256];
  constexpr CharTable() : table() {
    for (CharClass& c : table) c = CharClass::Symbol;
    table[static_cast<unsigned char>(' ')] = CharClass::Space;
    table[static_cast<unsigned char>('\t')] = CharClass::Space;
    table[static_cast<unsigned char>('\r')] = CharClass::Space;
    table[static_cast<unsigned char>('\f')] = CharClass::Space;
    table[static_cast<unsigned char>('\v')] = CharClass::Space;
    table[static_cast<unsigned char>('\n')] = CharClass::Newline;
    table[static_cast<unsigned char>('(')] = CharClass::Open;
    table[static_cast<unsigned char>(')')] = CharClass::Close;
    table[static_cast<unsigned char>(';')] = CharClass::Comment;
  }
};

constexpr CharTable char_table{};

inline CharClass char_class(char c) { return char_table.table[static_cast<unsigned char>(c)]; }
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
  tokens.reserve(text.size() / 6 + 16);
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  const char* p = begin;
  const char* line_start = begin;
  int line = 1;
  while (p < end) {
    const CharClass k = char_class(*p);
    if (k == CharClass::Space) {
      ++p;
      continue;
    }
    if (k == CharClass::Newline) {
      ++p;
      ++line;
      line_start = p;
      continue;
    }
    if (k == CharClass::Comment) {
      while (p < end && *p != '\n') ++p;
      continue;
    }
    Token token;
    token.line = line;
    token.column = static_cast<int>(p - line_start) + 1;
    const char* const start = p;
    if (k == CharClass::Open || k == CharClass::Close) {
      token.kind = k == CharClass::Open ? Token::Kind::LParen : Token::Kind::RParen;
      ++p;
    } else {
      token.kind = Token::Kind::Symbol;
      ++p;
      while (p < end && char_class(*p) == CharClass::Symbol) ++p;
    }
    token.text = std::string_view(start, static_cast<std::size_t>(p - start));
    tokens.push_back(token);
  }
  Token last;
  last.kind = Token::Kind::End;
  last.line = line;
  last.column = static_cast<int>(end - line_start) + 1;
  tokens.push_back(last);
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
