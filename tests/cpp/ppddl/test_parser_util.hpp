#pragma once
// Helpers shared by the parser and writer tests.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl::testing {

/// 1-based line and column of the first occurrence of needle in text (0, 0 when absent).
inline std::pair<int, int> position_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return {0, 0};
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<int>(at - line_start) + 1};
}

/// Parses the sources and returns the error (fails the test when there is none).
inline ParseError parse_error(const std::vector<Source>& sources) {
  try {
    parse_sources(sources);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ParseError";
  return ParseError(SourceLocation{}, "no error");
}

/// Expects a ParseError in the source named `file`, at the first occurrence of `at` in that
/// source's text, whose message contains `fragment`.
inline void expect_error_at(const std::vector<Source>& sources, const std::string& file, const std::string& at,
                            const std::string& fragment) {
  const ParseError e = parse_error(sources);
  std::string text;
  for (const Source& s : sources) {
    if (s.name == file) text = s.text;
  }
  const auto [line, column] = position_of(text, at);
  ASSERT_GT(line, 0) << "test bug: '" << at << "' not in " << file;
  EXPECT_EQ(e.location().file, file) << e.what();
  EXPECT_EQ(e.location().line, line) << e.what();
  EXPECT_EQ(e.location().column, column) << e.what();
  EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what() << "\n  wanted: " << fragment;
}

/// Counts the warnings whose message contains fragment.
inline std::size_t count_warnings(const ParsedTask& task, const std::string& fragment) {
  std::size_t n = 0;
  for (const Diagnostic& d : task.warnings) n += d.message.find(fragment) != std::string::npos;
  return n;
}

}  // namespace riskplan::ppddl::testing
