// Solver benchmark driver: per-solve time, transition updates and updates/s of the explicit
// solvers, and the time of a gamma sweep, on PPDDL models given on the command line.
//
//   solver_bench [options] MODEL...
//     MODEL            comma-separated PPDDL files (e.g. dir/domain.pddl,dir/p01.pddl), or a
//                      folder whose *.pddl files hold one domain and one problem
//     --gammas G,...   gammas of the single solves (default 1,0.9)
//     --repeats R      each single solve is timed R times, the best is reported (default 3)
//     --sweep N        sweep of N gammas uniform in [0.4, 1) from seed 1 (default 100, 0 = none)
//     --sweep-range LO,HI   range of the sweep gammas (default 0.4,1)
//     --epsilon E      SolveOptions.epsilon (default 1e-9, the Planner's default)
//     --time-limit S   SolveOptions.time_limit_s of the single solves (default 0: none)
//     --unit-costs     count actions (CostModel::Unit)
//     --state-limit N  explicit state limit (default 3000000)
//     --maxprob        dead ends in MaxProb mode (default Penalty)
//     --planner        also time Planner::solve_all on the sweep gammas with threads = 1
//     --no-cold-sweep  skip the sweep of cold solves
//     --stats          print the SCC structure of the model
//     --prepared-only  time only solves on a PreparedMdp (the form sweeps and the Planner use)
//     --plain-only     time only solves on the ExplicitMdp (the form solve_mdp and Storm's comparison use)
//     --planner-sweep  also time parse + ground + Planner::sweep of the sweep gammas (threads 2)
//     --json           print one JSON document (every figure below) instead of the human lines
//     --small          the per-solve micro-benchmark: fixed per-solve cost on small models (the
//                      MODELs, default: ippc2006 tireworld p01-p03 and the seed problems, plus a
//                      synthetic sysadmin ring of 8 machines, 256 states with 256 outcomes per
//                      action); median CPU time of --repeats solves (default 200) per model, gamma
//                      and form (plain, prepared)
//
// With no MODEL, the throughput models, unit costs, epsilon 1e-6: ippc2006 tireworld p05 (the
// largest ground IPPC model with small SCCs) at the --gammas, and blocksworld p01 (one 103k-state
// SCC, the large-block policy iteration; at gamma = 0.9 half of it is proven infinite by the
// divergence certificate), both at the --gammas; and, with the costs of its domain and epsilon
// 1e-9 (the CLI's defaults), mdp-lib's exploding blocksworld p03 with its fix to put-on-block
// (1,966,479 states in 12,888 blocks up to 6,934 states, whose solve swept one block until a
// limit before the solver ended blocks at the values' floating-point resolution) at gamma 1.
//
// Times are CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), so that other load on the
// machine does not count; the best of --repeats is reported, wall time alongside. Updates/s =
// SolveResult::transition_updates / CPU seconds: the transitions processed by Bellman-type
// operators (value-iteration sweeps, the exit constants of a block, singleton backups, policy
// improvement and certificate checks); factorizations and the final policy figures are timed
// but count no updates. --planner-sweep reports process CPU (all threads) and wall.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/mdp/graph.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/ppddl/planner.hpp"

namespace mdp = riskplan::mdp;
namespace ppddl = riskplan::ppddl;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double thread_cpu() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double process_cpu() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}
/// CPU and wall seconds of one timed region.
struct Timed {
  double cpu = 1e300, wall = 1e300;
  void keep_best(double c, double w) {
    cpu = std::min(cpu, c);
    wall = std::min(wall, w);
  }
};

/// Collected figures, printed as JSON with --json.
std::vector<std::string> json_entries;
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}
std::string jnum(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);)
    if (!part.empty()) out.push_back(part);
  return out;
}

std::vector<std::string> model_files(const std::string& arg) {
  namespace fs = std::filesystem;
  if (fs::is_directory(arg)) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(arg))
      if (e.path().extension() == ".pddl") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
  }
  return split(arg, ',');
}

struct Options {
  std::vector<std::string> models;
  std::vector<double> gammas{1.0, 0.9};
  int repeats = 3;
  std::size_t sweep = 100;
  double sweep_lo = 0.4, sweep_hi = 1.0;
  double epsilon = 1e-9;
  double time_limit_s = 0;
  bool unit_costs = false, maxprob = false, planner = false, cold_sweep = true, stats = false, prepared_only = false,
       plain_only = false;
  bool planner_sweep = false, json = false, defaults = false, small = false;
  bool repeats_given = false, epsilon_given = false;
  std::vector<std::vector<double>> model_gammas;  // per model, overriding gammas (defaults)
  std::vector<int> model_unit_costs;              // per model, overriding unit_costs (defaults)
  std::size_t state_limit = 3'000'000;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "solver_bench: %s\nsee the comment at the top of benchmarks/cpp/solver_bench.cpp\n", why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  bool eps_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--gammas") {
      o.gammas.clear();
      for (const auto& g : split(next(), ',')) o.gammas.push_back(std::stod(g));
    } else if (a == "--repeats") {
      o.repeats = std::max(1, std::stoi(next()));
      o.repeats_given = true;
    } else if (a == "--sweep") {
      o.sweep = std::stoul(next());
    } else if (a == "--sweep-range") {
      const auto r = split(next(), ',');
      if (r.size() != 2) usage("--sweep-range needs LO,HI");
      o.sweep_lo = std::stod(r[0]);
      o.sweep_hi = std::stod(r[1]);
    } else if (a == "--time-limit") {
      o.time_limit_s = std::stod(next());
    } else if (a == "--epsilon") {
      o.epsilon = std::stod(next());
      eps_given = true;
    } else if (a == "--unit-costs") {
      o.unit_costs = true;
    } else if (a == "--maxprob") {
      o.maxprob = true;
    } else if (a == "--planner") {
      o.planner = true;
    } else if (a == "--prepared-only") {
      o.prepared_only = true;
    } else if (a == "--plain-only") {
      o.plain_only = true;
    } else if (a == "--planner-sweep") {
      o.planner_sweep = true;
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--small") {
      o.small = true;
    } else if (a == "--stats") {
      o.stats = true;
    } else if (a == "--no-cold-sweep") {
      o.cold_sweep = false;
    } else if (a == "--state-limit") {
      o.state_limit = std::stoul(next());
    } else if (a.size() > 1 && a[0] == '-') {
      usage(("unknown option " + a).c_str());
    } else {
      o.models.push_back(a);
    }
  }
  if (o.small) {
    if (!o.repeats_given) o.repeats = 200;
    if (o.models.empty()) {
      const std::string d = std::string(RISKPLAN_DATA_DIR) + "/";
      for (const char* p : {"p01", "p02", "p03"})
        o.models.push_back(d + "ippc/ippc2006-tireworld/domain.pddl," + d + "ippc/ippc2006-tireworld/" + p + ".pddl");
      for (const char* p : {"3states", "5states", "10states", "15states", "20states"}) o.models.push_back(d + "seed-ppddl/" + p);
      o.models.push_back("sysadmin");
    }
    return o;
  }
  if (o.models.empty()) {
    const std::string d = std::string(RISKPLAN_DATA_DIR) + "/ippc/";
    o.models = {d + "ippc2006-tireworld/domain.pddl," + d + "ippc2006-tireworld/p05.pddl",
                d + "ippc2006-blocksworld/domain.pddl," + d + "ippc2006-blocksworld/p01.pddl",
                d + "mdplib-ex-blocksworld-fixed/domain.pddl," + d + "mdplib-ex-blocksworld-fixed/p03.pddl"};
    o.model_gammas = {o.gammas, o.gammas, {1.0}};
    o.model_unit_costs = {1, 1, 0};
    o.unit_costs = true;
    o.defaults = true;
    if (!eps_given) o.epsilon = 1e-6;
    o.epsilon_given = eps_given;
  }
  return o;
}

ppddl::PlannerOptions planner_options(const Options& o) {
  ppddl::PlannerOptions po;
  po.ground.state_limit = o.state_limit;
  if (o.unit_costs) po.ground.costs = ppddl::CostModel::Unit;
  po.method = ppddl::SolveMethod::Explicit;
  po.threads = 1;
  po.solve.epsilon = o.epsilon;
  if (o.maxprob) po.solve.dead_ends = mdp::DeadEndMode::MaxProb;
  return po;
}

mdp::SolveOptions solve_options(const Options& o, double gamma) {
  mdp::SolveOptions so;
  so.gamma = gamma;
  so.epsilon = o.epsilon;
  so.time_limit_s = o.time_limit_s;
  if (o.maxprob) so.dead_ends = mdp::DeadEndMode::MaxProb;
  return so;
}

/// Time of a sweep over @p gammas (sorted descending), warm-starting each solve from the previous
/// one within fixed chunks of @p chunk gammas (0: every solve cold); the Planner uses chunks of 8.
struct SweepFigures {
  Timed time;
  std::uint64_t updates = 0;
  std::size_t infeasible = 0;
  double max_gap = 0;
};

template <class SolveFn>
SweepFigures sweep_chunked(SolveFn solve_fn, const Options& o, const std::vector<double>& gammas, std::size_t chunk) {
  SweepFigures f;
  mdp::SolveResult prev, cur;
  const auto t0 = Clock::now();
  const double c0 = thread_cpu();
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    const bool warm = chunk > 0 && i % chunk != 0;
    cur = solve_fn(solve_options(o, gammas[i]), warm ? &prev : nullptr);
    f.updates += cur.transition_updates;
    if (!cur.feasible) ++f.infeasible;
    else f.max_gap = std::max(f.max_gap, cur.upper_bound - cur.lower_bound);
    std::swap(prev, cur);
  }
  f.time.keep_best(thread_cpu() - c0, since(t0));
  return f;
}

void report_sweep(const Options& o, const std::string& model, const char* what, const SweepFigures& f, std::size_t n) {
  if (o.json) {
    json_entries.push_back("{\"kind\": \"solver_sweep\", \"model\": " + jstr(model) + ", \"variant\": " + jstr(what) +
                           ", \"gammas\": " + std::to_string(n) + ", \"cpu_s\": " + jnum(f.time.cpu) +
                           ", \"wall_s\": " + jnum(f.time.wall) + ", \"transition_updates\": " + std::to_string(f.updates) +
                           ", \"infeasible\": " + std::to_string(f.infeasible) + ", \"max_gap\": " + jnum(f.max_gap) + "}");
    return;
  }
  std::printf("  sweep %-24s %zu gammas: %9.2f ms CPU (%7.3f ms/gamma, wall %9.2f ms), %12llu updates, %zu infeasible, max gap %.3g\n",
              what, n, 1e3 * f.time.cpu, 1e3 * f.time.cpu / std::max<std::size_t>(1, n), 1e3 * f.time.wall,
              static_cast<unsigned long long>(f.updates), f.infeasible, f.max_gap);
}

void print_stats(const mdp::ExplicitMdp& m) {
  const auto p0 = mdp::prob0_max(m);
  std::vector<std::uint8_t> fixed(m.num_states());
  for (std::size_t s = 0; s < m.num_states(); ++s) fixed[s] = m.is_goal(static_cast<mdp::StateId>(s)) || p0[s];
  const auto scc = mdp::strongly_connected_components(m, nullptr, &fixed);
  std::size_t singles = 0, self_loops = 0, blocks = 0, block_states = 0, largest = 0, block_transitions = 0;
  for (std::size_t c = 0; c < scc.num_components(); ++c) {
    const std::size_t size = scc.begin[c + 1] - scc.begin[c];
    if (size == 1) {
      const auto s = scc.states[scc.begin[c]];
      ++singles;
      bool self = false;
      for (auto t = m.choice_begin[m.state_begin[s]]; t < m.choice_begin[m.state_begin[s + 1]]; ++t) self |= m.target[t] == s;
      self_loops += self;
    } else {
      ++blocks;
      block_states += size;
      largest = std::max(largest, size);
      for (std::size_t i = scc.begin[c]; i < scc.begin[c + 1]; ++i) {
        const auto s = scc.states[i];
        block_transitions += m.choice_begin[m.state_begin[s + 1]] - m.choice_begin[m.state_begin[s]];
      }
    }
  }
  std::printf("  SCCs: %zu singletons (%zu with self-loops), %zu cyclic blocks with %zu states and %zu transitions "
              "(largest %zu states)\n", singles, self_loops, blocks, block_states, block_transitions, largest);
}

void report_solve(const Options& o, const std::string& model, const mdp::ExplicitMdp& m, const char* variant, double g,
                  const Timed& t, const mdp::SolveResult& r) {
  const double rate = r.transition_updates / t.cpu;
  const double kernel = r.sweep_seconds > 0 ? r.sweep_updates / r.sweep_seconds : 0.0;
  if (o.json) {
    json_entries.push_back(
        "{\"kind\": \"solve\", \"model\": " + jstr(model) + ", \"variant\": " + jstr(variant) + ", \"gamma\": " + jnum(g) +
        ", \"criterion\": " + jstr(g == 1.0 ? "expected_cost" : "exp_utility") + ", \"states\": " +
        std::to_string(m.num_states()) + ", \"transitions\": " + std::to_string(m.num_transitions()) +
        ", \"cpu_s\": " + jnum(t.cpu) + ", \"wall_s\": " + jnum(t.wall) +
        ", \"transition_updates\": " + std::to_string(r.transition_updates) + ", \"updates_per_cpu_s\": " + jnum(rate) +
        ", \"sweep_updates\": " + std::to_string(r.sweep_updates) + ", \"sweep_seconds\": " + jnum(r.sweep_seconds) +
        ", \"sweep_updates_per_s\": " + jnum(kernel) +
        ", \"sweeps\": " + std::to_string(r.sweeps) + ", \"lower_bound\": " + jnum(r.lower_bound) +
        ", \"upper_bound\": " + jnum(r.upper_bound) + ", \"feasible\": " + (r.feasible ? "true" : "false") + "}");
    return;
  }
  std::printf("  %-9s gamma %-5g %9.3f ms CPU (wall %9.3f)  %11llu updates  %7.2f M updates/s  %6zu sweeps  [%.12g, %.12g]%s%s\n",
              variant, g, 1e3 * t.cpu, 1e3 * t.wall, static_cast<unsigned long long>(r.transition_updates), rate / 1e6,
              r.sweeps, r.lower_bound, r.upper_bound, r.feasible ? "" : " infeasible",
              r.message.empty() ? "" : (" (" + r.message.substr(0, 60) + ")").c_str());
  std::printf("  THROUGHPUT %s %s gamma %g: %.1f M transition updates per CPU second (%s); sweep kernel %.1f M/s (%llu updates in %.3f ms)\n",
              model.c_str(), variant, g, rate / 1e6, g == 1.0 ? "expected cost, target 100" : "exponential utility, target 20",
              kernel / 1e6, static_cast<unsigned long long>(r.sweep_updates), 1e3 * r.sweep_seconds);
}

void sweeps_of(const Options& o, const std::string& model, const mdp::ExplicitMdp& m, ppddl::Planner& planner);

std::string short_name(const std::string& arg) {
  const auto files = model_files(arg);
  std::string out;
  for (const auto& f : files) {
    const std::filesystem::path p(f);
    if (p.filename() == "domain.pddl" || p.filename() == "SonarAUVDomain.pddl") continue;
    if (!out.empty()) out += ",";
    out += p.parent_path().filename().string() + "/" + p.filename().string();
  }
  return out.empty() ? arg : out;
}

void bench_model(const Options& o, const std::string& arg) {
  const auto files = model_files(arg);
  const std::string name = short_name(arg);
  if (!o.json) std::printf("== %s\n", name.c_str());
  const auto t0 = Clock::now();
  ppddl::Planner planner = ppddl::Planner::from_files(files, planner_options(o));
  const mdp::ExplicitMdp* mp = planner.explicit_mdp();
  if (!mp) {
    if (!o.json) std::printf("  over the state limit (%zu)\n", o.state_limit);
    return;
  }
  const mdp::ExplicitMdp& m = *mp;
  if (!o.json)
    std::printf("  %zu states, %zu choices, %zu transitions (parse + ground + build %.3f s wall)\n", m.num_states(),
                m.num_choices(), m.num_transitions(), since(t0));
  if (o.stats && !o.json) print_stats(m);
  for (const double g : o.gammas) {
    mdp::SolveResult r;
    if (!o.prepared_only) {
      Timed t;
      for (int rep = 0; rep < o.repeats; ++rep) {
        const auto w0 = Clock::now();
        const double c0 = thread_cpu();
        r = mdp::solve(m, solve_options(o, g));
        t.keep_best(thread_cpu() - c0, since(w0));
      }
      report_solve(o, name, m, "plain", g, t, r);
    }
    if (o.plain_only) continue;
    Timed prep;
    const auto w0 = Clock::now();
    const double c0 = thread_cpu();
    const mdp::PreparedMdp pm(m);
    prep.keep_best(thread_cpu() - c0, since(w0));
    // The first solve also builds the dead-end mode's renumbered model and block structure
    // (once per model and mode): timed apart, not among the repeats.
    const double c_first = thread_cpu();
    r = mdp::solve(pm, solve_options(o, g));
    const double first_cpu = thread_cpu() - c_first;
    Timed t;
    for (int rep = 0; rep < o.repeats; ++rep) {
      const auto w1 = Clock::now();
      const double c1 = thread_cpu();
      r = mdp::solve(pm, solve_options(o, g));
      t.keep_best(thread_cpu() - c1, since(w1));
    }
    report_solve(o, name, m, "prepared", g, t, r);
    if (!o.json)
      std::printf("  (PreparedMdp, once per model: constructor %.3f ms CPU, and the first solve %.3f ms, which builds "
                  "the dead-end mode's renumbered model and blocks: %.3f ms more than the best steady solve)\n",
                  1e3 * prep.cpu, 1e3 * first_cpu, 1e3 * (first_cpu - t.cpu));
  }
  sweeps_of(o, name, m, planner);
}

void sweeps_of(const Options& o, const std::string& model, const mdp::ExplicitMdp& m, ppddl::Planner& planner) {
  if (o.sweep == 0) return;
  auto gammas = ppddl::sample_gammas(o.sweep, o.sweep_lo, o.sweep_hi, 1);
  std::sort(gammas.begin(), gammas.end(), std::greater<double>());
  auto plain = [&](const mdp::SolveOptions& so, const mdp::SolveResult* w) { return mdp::solve(m, so, w); };
  if (!o.prepared_only) {
    if (o.cold_sweep) report_sweep(o, model, "cold", sweep_chunked(plain, o, gammas, 0), gammas.size());
    report_sweep(o, model, "warm, chunks of 8", sweep_chunked(plain, o, gammas, 8), gammas.size());
  }
  {
    // The prepared model is built inside the timed region (it is part of the sweep's cost).
    const auto w0 = Clock::now();
    const double c0 = thread_cpu();
    const mdp::PreparedMdp pm(m);
    const double c_prep = thread_cpu() - c0, w_prep = since(w0);
    auto prepared = [&](const mdp::SolveOptions& so, const mdp::SolveResult* w) { return mdp::solve(pm, so, w); };
    auto f = sweep_chunked(prepared, o, gammas, 8);
    f.time.cpu += c_prep;
    f.time.wall += w_prep;
    report_sweep(o, model, "prepared, chunks of 8", f, gammas.size());
  }
  if (o.planner) {
    const auto t1 = Clock::now();
    const double c1 = thread_cpu();
    const auto res = planner.solve_all(gammas);
    if (!o.json)
      std::printf("  Planner::solve_all (threads = 1) %zu gammas: %9.2f ms CPU (wall %9.2f)\n", res.size(),
                  1e3 * (thread_cpu() - c1), 1e3 * since(t1));
  }
}

/// parse + ground + Planner::sweep (the Planner's defaults, threads 2) over o.sweep gammas in
/// [sweep_lo, sweep_hi) from seed 0, as the Python bench's seed section does. Best of repeats.
void planner_sweep(const Options& o, const std::string& arg) {
  const auto files = model_files(arg);
  const std::string name = short_name(arg);
  const auto gammas = ppddl::sample_gammas(o.sweep, o.sweep_lo, o.sweep_hi, 0);
  Timed total, sweep_only;
  std::size_t candidates = 0, infeasible = 0;
  for (int rep = 0; rep < o.repeats; ++rep) {
    const auto w0 = Clock::now();
    const double c0 = process_cpu();
    ppddl::PlannerOptions po;
    po.threads = 2;
    po.solve.epsilon = o.epsilon;
    ppddl::Planner p = ppddl::Planner::from_files(files, po);
    const auto w1 = Clock::now();
    const double c1 = process_cpu();
    const auto s = p.sweep(gammas);
    total.keep_best(process_cpu() - c0, since(w0));
    sweep_only.keep_best(process_cpu() - c1, since(w1));
    candidates = s.candidates.size();
    infeasible = s.infeasible_gammas.size();
  }
  if (o.json) {
    json_entries.push_back("{\"kind\": \"planner_sweep\", \"model\": " + jstr(name) + ", \"gammas\": " +
                           std::to_string(gammas.size()) + ", \"threads\": 2, \"cpu_s\": " + jnum(total.cpu) +
                           ", \"wall_s\": " + jnum(total.wall) + ", \"sweep_cpu_s\": " + jnum(sweep_only.cpu) +
                           ", \"sweep_wall_s\": " + jnum(sweep_only.wall) + ", \"candidates\": " +
                           std::to_string(candidates) + ", \"infeasible\": " + std::to_string(infeasible) + "}");
    return;
  }
  std::printf("  PLANNER SWEEP %s: %zu gammas, threads 2: parse + ground + sweep %.1f ms CPU (all threads), %.1f ms wall; "
              "Planner::sweep alone %.1f ms CPU, %.1f ms wall; %zu candidates, %zu infeasible (target < 100 ms)\n",
              name.c_str(), gammas.size(), 1e3 * total.cpu, 1e3 * total.wall, 1e3 * sweep_only.cpu, 1e3 * sweep_only.wall,
              candidates, infeasible);
}

/// A synthetic sysadmin ring of @p n machines (2^n states, bit i = machine i up): each step costs
/// 1; an up machine fails w.p. 0.05 + 0.3 (share of its two neighbours that are down), a down one
/// stays down unless rebooted (action i, or noop): every action has all 2^n outcomes where the
/// down machines are the rebooted one's complement. Goal: every machine up. One SCC of 2^n - 1
/// states with dense transitions: the shape of IPPC 2011 sysadmin, whose small instances solve in
/// milliseconds in Storm.
mdp::ExplicitMdp sysadmin(unsigned n) {
  mdp::ExplicitMdp m;
  const std::uint32_t ns = 1u << n, all = ns - 1;
  for (std::uint32_t s = 0; s < ns; ++s) {
    m.add_state(s == all);
    if (s == all) continue;
    for (unsigned a = 0; a <= n; ++a) {  // a < n: reboot machine a; a = n: noop
      std::vector<double> up(n);
      for (unsigned i = 0; i < n; ++i) {
        const bool on = (s >> i & 1u) != 0 || i == a;
        const unsigned down = !((s >> ((i + 1) % n)) & 1u) + !((s >> ((i + n - 1) % n)) & 1u);
        up[i] = on ? 1.0 - (0.05 + 0.15 * down) : 0.0;
      }
      std::vector<mdp::Outcome> outs;
      for (std::uint32_t t = 0; t < ns; ++t) {
        double p = 1.0;
        for (unsigned i = 0; i < n && p > 0; ++i) p *= (t >> i & 1u) ? up[i] : 1.0 - up[i];
        if (p > 0) outs.push_back({t, p, 1.0});
      }
      m.add_choice(outs);
    }
  }
  m.initial = 0;
  m.validate();
  return m;
}

/// Median of @p v (sorted in place).
double median(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// --small: the median CPU time of o.repeats solves per model, gamma and form.
void small_model(const Options& o, const std::string& arg) {
  std::unique_ptr<ppddl::Planner> planner;
  mdp::ExplicitMdp own;
  const mdp::ExplicitMdp* mp = &own;
  std::string name = arg;
  if (arg == "sysadmin") {
    own = sysadmin(8);
    name = "sysadmin-ring-8";
  } else {
    planner = std::make_unique<ppddl::Planner>(ppddl::Planner::from_files(model_files(arg), planner_options(o)));
    mp = planner->explicit_mdp();
    name = short_name(arg);
    if (!mp) return;
  }
  const mdp::ExplicitMdp& m = *mp;
  for (const double g : o.gammas) {
    const mdp::PreparedMdp pm(m);
    for (const bool prepared : {false, true}) {
      std::vector<double> cpu;
      mdp::SolveResult r;
      for (int rep = 0; rep < o.repeats; ++rep) {
        const double c0 = thread_cpu();
        r = prepared ? mdp::solve(pm, solve_options(o, g)) : mdp::solve(m, solve_options(o, g));
        cpu.push_back(thread_cpu() - c0);
      }
      const double med = median(cpu);
      const char* form = prepared ? "prepared" : "plain";
      if (o.json) {
        json_entries.push_back("{\"kind\": \"small_solve\", \"model\": " + jstr(name) + ", \"variant\": " + jstr(form) +
                               ", \"gamma\": " + jnum(g) + ", \"states\": " + std::to_string(m.num_states()) +
                               ", \"transitions\": " + std::to_string(m.num_transitions()) + ", \"median_cpu_s\": " +
                               jnum(med) + ", \"repeats\": " + std::to_string(o.repeats) + ", \"lower_bound\": " +
                               jnum(r.lower_bound) + ", \"upper_bound\": " + jnum(r.upper_bound) + "}");
      } else {
        std::printf("  SMALL %-28s %8zu states %9zu transitions  %-8s gamma %-4g %10.4f ms CPU per solve (median of %d)  [%.12g, %.12g]\n",
                    name.c_str(), m.num_states(), m.num_transitions(), form, g, 1e3 * med, o.repeats, r.lower_bound,
                    r.upper_bound);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse(argc, argv);
  if (o.defaults && !o.planner_sweep) o.sweep = 0;
  int status = 0;
  for (std::size_t mi = 0; mi < o.models.size(); ++mi) {
    const auto& model = o.models[mi];
    try {
      Options om = o;
      if (mi < o.model_gammas.size()) om.gammas = o.model_gammas[mi];
      if (mi < o.model_unit_costs.size() && !o.model_unit_costs[mi]) {
        om.unit_costs = false;
        if (!o.epsilon_given) om.epsilon = 1e-9;
      }
      if (o.small) small_model(om, model);
      else if (o.planner_sweep) planner_sweep(om, model);
      else bench_model(om, model);
    } catch (const std::exception& e) {
      if (o.json) json_entries.push_back("{\"kind\": \"error\", \"model\": " + jstr(model) + ", \"error\": " + jstr(e.what()) + "}");
      else std::printf("  error: %s\n", e.what());
      status = 1;
    }
    std::fflush(stdout);
  }
  if (o.json) {
    std::printf("{\"benchmark\": \"solver_bench\", \"time\": \"thread CPU\", \"entries\": [\n");
    for (std::size_t i = 0; i < json_entries.size(); ++i)
      std::printf("  %s%s\n", json_entries[i].c_str(), i + 1 < json_entries.size() ? "," : "");
    std::printf("]}\n");
  }
  return status;
}
