// libFuzzer target: any bytes given to the PPDDL reader either parse or raise ParseError. Anything
// else (a crash, another exception, a sanitizer report, a hang) is a bug. A successful parse is
// also written back and re-read, which must succeed and give a same() AST.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace riskplan::ppddl;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A NUL byte splits the input into a domain file and a problem file, so both the one-file and
  // the two-file paths are exercised.
  std::vector<Source> sources;
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) {
    sources.push_back(Source{"fuzz.pddl", text});
  } else {
    sources.push_back(Source{"fuzz-domain.pddl", text.substr(0, nul)});
    sources.push_back(Source{"fuzz-problem.pddl", text.substr(nul + 1)});
  }
  ParsedTask task;
  try {
    task = parse_sources(sources);
  } catch (const ParseError&) {
    return 0;
  }
  const std::string domain = write_domain(task.domain);
  const std::string problem = write_problem(task.problem);
  try {
    const ParsedTask again = parse_sources({Source{"written-domain", domain}, Source{"written-problem", problem}});
    if (!same(task.domain, again.domain) || !same(task.problem, again.problem)) std::abort();
  } catch (const ParseError&) {
    std::abort();  // what the writer prints must be readable
  }
  return 0;
}
