// Search benchmark: parse + ground + solve of the paper's seed problems (data/seed-ppddl)
// by heuristic search, against the paper planner's published planning time (Table II); or of
// IPPC problems (--ippc), typically stopped by an expansion limit (--expansion-limit) so that
// the anytime result (incumbent, closure completion, rollouts, replanner) is measured too.
//
//   search_bench [options]
//     --data DIR         seed problems folder (default: the repository's data/seed-ppddl)
//     --problems A,B     only these problems (e.g. 40states,50states; default all)
//     --ippc F/P,...     IPPC problems instead, as folder/problem file under data/ippc (e.g.
//                        ippc2006-blocksworld/p07.pddl; the folder's domain.pddl is added unless
//                        the problem file holds its domain)
//     --expansion-limit N  anytime stop after N expansions (0: none, the default), with no
//                        incumbent time limit, so that the results do not depend on the machine
//     --rollouts R       Monte Carlo runs of an anytime stop's incumbent (default 1000)
//     --gammas G,...     gammas (default 1,0.9); each is solved by a fresh planner
//     --repeats R        each measurement is repeated R times, the minimum is reported (default 10)
//     --heuristic H      lmcut (default), hmax, zero, ...
//     --algorithm A      ilao (default) or lrtdp
//     --deep-passes      ILAO* passes go on into newly expanded states (SearchOptions::deep_passes)
//     --method M         search (default) or auto
//     --json             one JSON document instead of the table
//
// Times are CPU time of this process (getrusage RUSAGE_SELF, user + system), so that other
// load on the machine does not count. Per stage the minimum over the repetitions is reported;
// "total" is the minimum over repetitions of parse + ground + solve of one repetition. Each
// repetition parses and grounds afresh (no cache survives between repetitions), and the heuristic
// set-up (relaxed task) is part of the solve stage. A problem whose files do not parse or ground
// (15states names an undeclared object) is listed as rejected; any other error fails the run.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace mdp = riskplan::mdp;
namespace ppddl = riskplan::ppddl;

namespace {

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);)
    if (!part.empty()) out.push_back(part);
  return out;
}

/// The paper's Table II: planning time (s) and plan length per problem (15states: no length).
struct PaperRow {
  double time_s;
  int plan_length;  // -1: not published
};
const std::map<std::string, PaperRow>& paper() {
  static const std::map<std::string, PaperRow> rows{
      {"3states", {0.05, 5}},   {"4states", {0.06, 5}},   {"5states", {0.11, 6}},
      {"6states", {0.10, 17}},  {"10states", {0.11, 13}}, {"15states", {0.14, -1}},
      {"20states", {0.08, 17}}, {"40states", {0.16, 66}}, {"50states", {0.21, 86}}};
  return rows;
}

struct Options {
  std::string data = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl";
  std::vector<std::string> problems;
  std::vector<std::string> ippc;  // folder/problem under data/ippc (instead of the seed problems)
  std::size_t expansion_limit = 0;
  std::size_t rollouts = 1000;
  std::vector<double> gammas{1.0, 0.9};
  int repeats = 10;
  ppddl::HeuristicKind heuristic = ppddl::HeuristicKind::LmCut;
  mdp::SearchAlgorithm algorithm = mdp::SearchAlgorithm::ILao;
  ppddl::SolveMethod method = ppddl::SolveMethod::Search;
  bool deep_passes = false;
  bool json = false;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "search_bench: %s\nsee the comment at the top of benchmarks/cpp/search_bench.cpp\n",
               why.c_str());
  std::exit(2);
}

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("missing value after " + a);
      return argv[++i];
    };
    try {
      if (a == "--data") o.data = value();
      else if (a == "--problems") o.problems = split(value(), ',');
      else if (a == "--ippc") o.ippc = split(value(), ',');
      else if (a == "--expansion-limit") o.expansion_limit = std::stoul(value());
      else if (a == "--rollouts") o.rollouts = std::stoul(value());
      else if (a == "--gammas") {
        o.gammas.clear();
        for (const auto& g : split(value(), ',')) o.gammas.push_back(std::stod(g));
      } else if (a == "--repeats") o.repeats = std::max(1, std::stoi(value()));
      else if (a == "--heuristic") o.heuristic = ppddl::heuristic_kind_from_string(value());
      else if (a == "--algorithm") {
        const std::string v = value();
        if (v == "ilao") o.algorithm = mdp::SearchAlgorithm::ILao;
        else if (v == "lrtdp") o.algorithm = mdp::SearchAlgorithm::Lrtdp;
        else usage("unknown algorithm " + v);
      } else if (a == "--method") {
        const std::string v = value();
        if (v == "search") o.method = ppddl::SolveMethod::Search;
        else if (v == "auto") o.method = ppddl::SolveMethod::Auto;
        else usage("unknown method " + v);
      } else if (a == "--json") o.json = true;
      else if (a == "--deep-passes") o.deep_passes = true;
      else usage("unknown option " + a);
    } catch (const std::invalid_argument& e) {
      usage(e.what());
    }
  }
  if (!o.ippc.empty()) {
    if (!o.problems.empty()) usage("--problems and --ippc exclude each other");
    o.problems = o.ippc;  // in the order given
    return o;
  }
  if (o.problems.empty())
    for (const auto& [name, row] : paper()) o.problems.push_back(name);
  std::sort(o.problems.begin(), o.problems.end(), [](const std::string& a, const std::string& b) {
    return std::atoi(a.c_str()) < std::atoi(b.c_str());
  });
  return o;
}

struct Row {
  std::string problem;
  double gamma = 1;
  double parse_s = std::numeric_limits<double>::infinity(), ground_s = parse_s, solve_s = parse_s, total_s = parse_s;
  std::size_t expanded = 0, generated = 0, plan_length = 0;
  double goal_probability = 0, expected_cost = 0, certainty_equivalent = 0;
  double lower_bound = 0, upper_bound = 0;  // the search's sound bracket at the initial state
  std::size_t transition_updates = 0;
  std::string status;  // mdp::to_string(SearchStatus)
  mdp::RolloutEstimate estimate;  // anytime stops: the incumbent's Monte Carlo figures
  bool feasible = false;
  bool rejected = false;  // the input does not parse or ground (15states: an undeclared object)
  std::string error;
};

std::vector<std::string> seed_files(const Options& o, const std::string& problem) {
  const std::filesystem::path dir = std::filesystem::path(o.data) / problem;
  return {(dir / "SonarAUVDomain.pddl").string(), (dir / "SonarAUVProblem.pddl").string()};
}

/// The files of IPPC problem "folder/problem": the folder's domain.pddl and the problem, or the
/// problem alone when it holds its domain (some IPPC 2008 folders).
std::vector<std::string> ippc_files(const std::string& problem) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(RISKPLAN_DATA_DIR) / "ippc" / problem;
  const fs::path domain = file.parent_path() / "domain.pddl";
  std::ifstream in(file);
  if (!in) usage("cannot read IPPC problem " + file.string());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (auto& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool own_domain = text.find("(domain") < text.find("(problem");
  if (own_domain || !fs::exists(domain)) return {file.string()};
  return {domain.string(), file.string()};
}

Row measure(const Options& o, const std::string& problem, double gamma) {
  Row row;
  row.problem = problem;
  row.gamma = gamma;
  const std::vector<std::string> files = o.ippc.empty() ? seed_files(o, problem) : ippc_files(problem);
  ppddl::PlannerOptions po;
  if (o.expansion_limit > 0) {
    po.search.anytime = true;
    po.search.expansion_limit = o.expansion_limit;
    po.search.rollouts = o.rollouts;
    po.search.incumbent_time_limit_s = 0;
  }
  po.method = o.method;
  po.heuristic = o.heuristic;
  po.search.algorithm = o.algorithm;
  po.search.deep_passes = o.deep_passes;
  bool first = true;
  for (int r = 0; r < o.repeats; ++r) {
    try {
      const double t0 = cpu_seconds();
      ppddl::ParsedTask task = ppddl::parse_files(files);
      const double t1 = cpu_seconds();
      ppddl::Planner planner(std::move(task), po);
      const double t2 = cpu_seconds();
      const ppddl::PlanResult res = planner.solve(gamma);
      const double t3 = cpu_seconds();
      row.parse_s = std::min(row.parse_s, t1 - t0);
      row.ground_s = std::min(row.ground_s, t2 - t1);
      row.solve_s = std::min(row.solve_s, t3 - t2);
      row.total_s = std::min(row.total_s, t3 - t0);
      if (first) {
        row.feasible = res.feasible;
        row.expanded = res.actions;
        row.generated = res.states;
        row.plan_length = res.plan.size();
        row.goal_probability = res.goal_probability;
        row.expected_cost = res.expected_cost;
        row.certainty_equivalent = res.certainty_equivalent;
        row.lower_bound = res.lower_bound;
        row.upper_bound = res.upper_bound;
        row.transition_updates = res.transitions;
        row.status = mdp::to_string(res.status);
        row.estimate = res.estimate;
        first = false;
      } else if (res.actions != row.expanded || res.plan.size() != row.plan_length ||
                 !(res.estimate.expected_cost == row.estimate.expected_cost ||
                   (std::isnan(res.estimate.expected_cost) && std::isnan(row.estimate.expected_cost)))) {
        row.error = "results differ between repetitions";
      }
    } catch (const ppddl::ParseError& e) {
      row.rejected = true;
      row.error = e.what();
      break;
    } catch (const std::exception& e) {
      row.error = e.what();
      break;
    }
  }
  return row;
}

/// @p v in JSON: printed with @p fmt, null when not finite (NaN figures of an estimated policy,
/// an unknown upper bound).
std::string json_number(double v, const char* fmt = "%.17g") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// The figures of an anytime stop's estimate as a JSON object ("null" without runs).
std::string estimate_json(const mdp::RolloutEstimate& e) {
  if (e.runs == 0) return "null";
  return "{\"runs\": " + std::to_string(e.runs) + ", \"policy\": \"" + e.policy +
         "\", \"goal_probability\": " + json_number(e.goal_probability) + ", \"goal_probability_ci\": [" +
         json_number(e.goal_probability_ci.low) + ", " + json_number(e.goal_probability_ci.high) +
         "], \"expected_cost\": " + json_number(e.expected_cost) + ", \"expected_cost_ci\": [" +
         json_number(e.expected_cost_ci.low) + ", " + json_number(e.expected_cost_ci.high) +
         "], \"online_expansions\": " + std::to_string(e.online_expansions) +
         ", \"replans\": " + std::to_string(e.replans) + "}";
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_args(argc, argv);
  std::vector<Row> rows;
  for (const auto& p : o.problems)
    for (double g : o.gammas) rows.push_back(measure(o, p, g));
  bool ok = true;
  if (o.json) {
    std::printf("{\n  \"clock\": \"getrusage RUSAGE_SELF user+sys, min of %d\",\n  \"heuristic\": \"%s\",\n  \"rows\": [\n",
                o.repeats, ppddl::to_string(o.heuristic).c_str());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      const auto it = paper().find(r.problem);
      const double pt = it != paper().end() ? it->second.time_s : 0.0;
      const int pl = it != paper().end() ? it->second.plan_length : -1;
      std::printf(
          "    {\"problem\": \"%s\", \"gamma\": %.6g, \"parse_s\": %s, \"ground_s\": %s, \"solve_s\": %s, "
          "\"total_s\": %s, \"states_expanded\": %zu, \"states_generated\": %zu, \"plan_length\": %zu, "
          "\"paper_plan_length\": %d, \"goal_probability\": %s, \"expected_cost\": %s, "
          "\"certainty_equivalent\": %s, \"lower_bound\": %s, \"upper_bound\": %s, "
          "\"transition_updates\": %zu, \"feasible\": %s, \"paper_time_s\": %.3f, \"speedup_vs_paper\": %s, "
          "\"rejected\": %s, \"error\": \"%s\", \"status\": \"%s\", \"estimate\": %s}%s\n",
          r.problem.c_str(), r.gamma, json_number(r.parse_s, "%.6f").c_str(), json_number(r.ground_s, "%.6f").c_str(),
          json_number(r.solve_s, "%.6f").c_str(), json_number(r.total_s, "%.6f").c_str(), r.expanded, r.generated, r.plan_length, pl,
          json_number(r.goal_probability, "%.12g").c_str(), json_number(r.expected_cost, "%.12g").c_str(),
          json_number(r.certainty_equivalent, "%.12g").c_str(), json_number(r.lower_bound).c_str(),
          json_number(r.upper_bound).c_str(),
          r.transition_updates, r.feasible ? "true" : "false", pt,
          pt > 0 && r.error.empty() ? json_number(pt / r.total_s, "%.3f").c_str() : "null", r.rejected ? "true" : "false",
          json_escape(r.error).c_str(), r.status.c_str(), estimate_json(r.estimate).c_str(), i + 1 < rows.size() ? "," : "");
      ok = ok && (r.error.empty() || r.rejected);
    }
    std::printf("  ]\n}\n");
  } else {
    std::printf("CPU time (getrusage user+sys), min of %d repetitions; heuristic %s\n", o.repeats,
                ppddl::to_string(o.heuristic).c_str());
    std::printf("%-9s %5s %8s %8s %8s %8s %8s %7s %5s %6s %8s %9s %s\n", "problem", "gamma", "parse_ms", "ground_ms",
                "solve_ms", "total_ms", "expanded", "plan", "paper", "P(goal)", "paper_ms", "speedup",
                "status [estimate: runs, policy, E[cost] and its 95% interval]");
    for (const Row& r : rows) {
      const auto it = paper().find(r.problem);
      const double pt = it != paper().end() ? it->second.time_s : 0.0;
      const int pl = it != paper().end() ? it->second.plan_length : -1;
      if (!r.error.empty()) {
        std::printf("%-9s %5.3g %s: %s\n", r.problem.c_str(), r.gamma, r.rejected ? "input rejected" : "error",
                    r.error.c_str());
        ok = ok && r.rejected;
        continue;
      }
      std::printf("%-9s %5.3g %8.2f %8.2f %8.2f %8.2f %8zu %7zu %5s %6.4f %8.0f %8.1fx %s", r.problem.c_str(), r.gamma,
                  1e3 * r.parse_s, 1e3 * r.ground_s, 1e3 * r.solve_s, 1e3 * r.total_s, r.expanded, r.plan_length,
                  pl < 0 ? "-" : std::to_string(pl).c_str(), r.goal_probability, 1e3 * pt,
                  pt > 0 ? pt / r.total_s : 0.0, r.status.c_str());
      const mdp::RolloutEstimate& e = r.estimate;
      if (e.runs > 0)
        std::printf(" [%zu %s %.6g [%.6g, %.6g]]", e.runs, e.policy.c_str(), e.expected_cost, e.expected_cost_ci.low,
                    e.expected_cost_ci.high);
      std::printf("\n");
    }
  }
  return ok ? 0 : 1;
}
