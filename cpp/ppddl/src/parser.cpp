// parse_sources() and parse_files(): the reader (reader.cpp) on each source, one domain and one
// problem among them, repeated declarations removed, then the checker (checker.cpp).

#include <cerrno>
#include <cstdio>
#include <cstring>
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
                           std::vector<Diagnostic>& warnings) {
  std::unordered_map<std::string, const TypedName*> first;
  if (earlier) {
    for (const TypedName& t : *earlier) first.emplace(t.name, &t);
  }
  std::vector<std::size_t> repeats;  // indices of the ignored repetitions, ascending
  for (std::size_t i = 0; i < names.size(); ++i) {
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

}  // namespace

ParsedTask parse_sources(const std::vector<Source>& sources) {
  if (sources.empty()) throw ParseError(SourceLocation{"<no input>", 0, 0}, "no PPDDL sources given");
  ParsedTask task;
  std::vector<Domain> domains;
  std::vector<ReadProblem> problems;
  for (const Source& source : sources) detail::read_source(source, task.warnings, domains, problems);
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
  remove_repeated_names(task.domain.constants, nullptr, "constant", task.warnings);
  remove_repeated_names(task.problem.objects, &task.domain.constants, "object", task.warnings);
  detail::check_task(task.domain, task.problem, task.warnings);
  return task;
}

ParsedTask parse_files(const std::vector<std::string>& paths) {
  std::vector<Source> sources;
  sources.reserve(paths.size());
  for (const std::string& path : paths) {
    // C stdio rather than iostreams: reading a directory must be an error, not an exception of
    // another type.
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw ParseError(SourceLocation{path, 0, 0}, "cannot open file '" + path + "': " + std::strerror(errno));
    std::string text;
    char buffer[1 << 16];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    const int error = errno;
    std::fclose(f);
    if (failed) {
      throw ParseError(SourceLocation{path, 0, 0}, "cannot read file '" + path + "': " + std::strerror(error));
    }
    sources.push_back(Source{path, std::move(text)});
  }
  if (sources.empty()) throw ParseError(SourceLocation{"<no input>", 0, 0}, "no PPDDL files given");
  return parse_sources(sources);
}

}  // namespace riskplan::ppddl
