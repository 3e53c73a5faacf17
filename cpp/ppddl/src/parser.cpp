// parse_sources() and parse_files(): the reader (reader.cpp) on each source, one domain and one
// problem among them, repeated declarations removed, then the checker (checker.cpp).

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "parser_internal.hpp"

namespace riskplan::ppddl {

namespace {

using detail::join_types;
using detail::ReadProblem;

/// Drops repeated declarations of a name with the same type (sloppy but harmless: mdpsim reads
/// them), so that every object and constant appears once for the grounder. A name declared again
/// with another type is an error.
void remove_repeated_names(std::vector<TypedName>& names, const std::vector<TypedName>* earlier, const char* what,
                           std::vector<Diagnostic>& warnings, detail::Deadline& deadline) {
  std::unordered_map<std::string, const TypedName*> first;
  if (earlier) {
    for (const TypedName& t : *earlier) first.emplace(t.name, &t);
  }
  std::vector<std::size_t> repeats;  // indices of the ignored repetitions, ascending
  const std::string stage = std::string("checking the ") + what + "s";
  for (std::size_t i = 0; i < names.size(); ++i) {
    deadline.check(stage);
    auto it = first.find(names[i].name);
    if (it == first.end()) {
      first.emplace(names[i].name, &names[i]);
      continue;
    }
    const TypedName& prior = *it->second;
    if (prior.types != names[i].types) {
      throw ParseError(names[i].location, std::string(what) + " '" + names[i].name + "' declared with type " +
                                              join_types(names[i].types) + ", but it has type " +
                                              join_types(prior.types) + " at " + prior.location.str());
    }
    warnings.push_back(Diagnostic{names[i].location, std::string(what) + " '" + names[i].name +
                                                         "' declared again (first at " + prior.location.str() +
                                                         "); the repetition is ignored"});
    repeats.push_back(i);
  }
  if (repeats.empty()) return;
  std::vector<TypedName> kept;
  kept.reserve(names.size() - repeats.size());
  std::size_t r = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (r < repeats.size() && repeats[r] == i) {
      ++r;
      continue;
    }
    kept.push_back(std::move(names[i]));
  }
  names = std::move(kept);
}

std::string source_names(const std::vector<Source>& sources) {
  std::string out;
  for (const Source& s : sources) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

/// What a file that is not a regular file is, for the message.
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void file_error(const std::string& path, const std::string& what) {
  throw ParseError(SourceLocation{path, 0, 0}, "cannot read file '" + detail::shorten(path) + "': " + what);
}

/// The text of the regular file @p path, at most @p limit bytes (0: any size).
std::string read_file(const std::string& path, std::size_t limit) {
  // stat() before opening: opening a FIFO would wait for a writer, and /dev/zero never ends.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    throw ParseError(SourceLocation{path, 0, 0},
                     "cannot open file '" + detail::shorten(path) + "': " + std::strerror(error));
  }
  if (!S_ISREG(st.st_mode)) file_error(path, std::string(file_kind(st.st_mode)) + ", not a PPDDL file");
  const auto too_large = [&](std::size_t size, bool at_least) {
    file_error(path, std::string(at_least ? "more than " : "") + std::to_string(size) +
                         " bytes, over the limit of " + std::to_string(limit) +
                         " bytes of a PPDDL file (ParseOptions.max_file_bytes, 0 for none)");
  };
  if (limit != 0 && static_cast<std::uintmax_t>(st.st_size) > limit) too_large(static_cast<std::size_t>(st.st_size), false);
  // C stdio rather than iostreams: a read error must be an error, not an exception of another type.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int error = errno;
    throw ParseError(SourceLocation{path, 0, 0},
                     "cannot open file '" + detail::shorten(path) + "': " + std::strerror(error));
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
    text.append(buffer, n);
    if (limit != 0 && text.size() > limit) {  // it grew while read
      std::fclose(f);
      too_large(limit, true);
    }
  }
  const bool failed = std::ferror(f) != 0;
  const int error = errno;
  std::fclose(f);
  if (failed) file_error(path, std::strerror(error));
  return text;
}

}  // namespace

ParseBudgetExceeded::ParseBudgetExceeded(double limit, const std::string& stage_name)
    : std::runtime_error([&] {
        std::ostringstream os;
        os << "reading the PPDDL files stopped at its time limit of " << limit << " s while " << stage_name
           << "; raise the time limit (ParseOptions.time_limit_s, or the grounding or search time limit that the "
              "planner passes on) or simplify the problem";
        return os.str();
      }()),
      limit_s(limit),
      stage(stage_name) {}

ParsedTask parse_sources(const std::vector<Source>& sources, const ParseOptions& options) {
  if (sources.empty()) throw ParseError(SourceLocation{"<no input>", 0, 0}, "no PPDDL sources given");
  if (!(options.time_limit_s >= 0)) throw std::invalid_argument("ParseOptions.time_limit_s must be >= 0");
  detail::Deadline deadline(options.time_limit_s);
  ParsedTask task;
  std::vector<Domain> domains;
  std::vector<ReadProblem> problems;
  for (const Source& source : sources) detail::read_source(source, task.warnings, domains, problems, deadline);
  if (domains.size() > 1) {
    throw ParseError(domains[1].location, "a second domain '" + domains[1].name + "' (the first, '" + domains[0].name +
                                              "', is at " + domains[0].location.str() + "); give exactly one domain");
  }
  if (problems.size() > 1) {
    throw ParseError(problems[1].problem.location, "a second problem '" + problems[1].problem.name +
                                                       "' (the first, '" + problems[0].problem.name + "', is at " +
                                                       problems[0].problem.location.str() + "); give exactly one problem");
  }
  if (domains.empty()) {
    const SourceLocation where = problems.empty() ? SourceLocation{sources[0].name, 1, 1} : problems[0].problem.location;
    throw ParseError(where, "no domain definition in " + source_names(sources));
  }
  if (problems.empty()) {
    throw ParseError(domains[0].location, "no problem definition in " + source_names(sources));
  }
  task.domain = std::move(domains[0]);
  task.problem = std::move(problems[0].problem);
  if (task.problem.domain_name != task.domain.name) {
    throw ParseError(problems[0].domain_name_location, "problem '" + task.problem.name + "' is for domain '" +
                                                           task.problem.domain_name + "', but the domain given is '" +
                                                           task.domain.name + "'");
  }
  remove_repeated_names(task.domain.constants, nullptr, "constant", task.warnings, deadline);
  remove_repeated_names(task.problem.objects, &task.domain.constants, "object", task.warnings, deadline);
  detail::check_task(task.domain, task.problem, task.warnings, deadline);
  return task;
}

ParsedTask parse_files(const std::vector<std::string>& paths, const ParseOptions& options) {
  std::vector<Source> sources;
  sources.reserve(paths.size());
  for (const std::string& path : paths) sources.push_back(Source{path, read_file(path, options.max_file_bytes)});
  if (sources.empty()) throw ParseError(SourceLocation{"<no input>", 0, 0}, "no PPDDL files given");
  return parse_sources(sources, options);
}

}  // namespace riskplan::ppddl
