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
//     --unit-costs     count actions (CostModel::Unit)
//     --state-limit N  explicit state limit (default 3000000)
//     --maxprob        dead ends in MaxProb mode (default Penalty)
//     --planner        also time Planner::solve_all on the sweep gammas with threads = 1
//     --no-cold-sweep  skip the sweep of cold solves
//     --stats          print the SCC structure of the model
//
// Every figure is wall time on one core (the sweeps run on the calling thread).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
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
  bool unit_costs = false, maxprob = false, planner = false, cold_sweep = true, stats = false;
  std::size_t state_limit = 3'000'000;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "solver_bench: %s\nsee the comment at the top of benchmarks/cpp/solver_bench.cpp\n", why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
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
    } else if (a == "--sweep") {
      o.sweep = std::stoul(next());
    } else if (a == "--sweep-range") {
      const auto r = split(next(), ',');
      if (r.size() != 2) usage("--sweep-range needs LO,HI");
      o.sweep_lo = std::stod(r[0]);
      o.sweep_hi = std::stod(r[1]);
    } else if (a == "--epsilon") {
      o.epsilon = std::stod(next());
    } else if (a == "--unit-costs") {
      o.unit_costs = true;
    } else if (a == "--maxprob") {
      o.maxprob = true;
    } else if (a == "--planner") {
      o.planner = true;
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
  if (o.models.empty()) usage("no model given");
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
  if (o.maxprob) so.dead_ends = mdp::DeadEndMode::MaxProb;
  return so;
}

/// Time of a sweep over @p gammas (sorted descending), warm-starting each solve from the previous
/// one within fixed chunks of @p chunk gammas (0: every solve cold); the Planner uses chunks of 8.
struct SweepFigures {
  double seconds = 0;
  std::uint64_t updates = 0;
  std::size_t infeasible = 0;
  double max_gap = 0;
};

template <class SolveFn>
SweepFigures sweep_chunked(SolveFn solve_fn, const Options& o, const std::vector<double>& gammas, std::size_t chunk) {
  SweepFigures f;
  mdp::SolveResult prev, cur;
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    const bool warm = chunk > 0 && i % chunk != 0;
    cur = solve_fn(solve_options(o, gammas[i]), warm ? &prev : nullptr);
    f.updates += cur.transition_updates;
    if (!cur.feasible) ++f.infeasible;
    else f.max_gap = std::max(f.max_gap, cur.upper_bound - cur.lower_bound);
    std::swap(prev, cur);
  }
  f.seconds = since(t0);
  return f;
}

void print_sweep(const char* what, const SweepFigures& f, std::size_t n) {
  std::printf("  sweep %-28s %zu gammas: %9.2f ms (%7.3f ms/gamma), %12llu updates, %zu infeasible, max gap %.3g\n",
              what, n, 1e3 * f.seconds, 1e3 * f.seconds / std::max<std::size_t>(1, n),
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

void print_solve(const char* what, double g, double best, const mdp::SolveResult& r) {
  std::printf("  %ssolve gamma %-6g %10.3f ms  %12llu updates  %8.2f M updates/s  %6zu sweeps  [%.12g, %.12g]%s%s\n", what,
              g, 1e3 * best, static_cast<unsigned long long>(r.transition_updates), r.transition_updates / best / 1e6,
              r.sweeps, r.lower_bound, r.upper_bound, r.feasible ? "" : " infeasible",
              r.message.empty() ? "" : (" (" + r.message.substr(0, 60) + ")").c_str());
}

void sweeps_of(const Options& o, const mdp::ExplicitMdp& m, ppddl::Planner& planner);

void bench_model(const Options& o, const std::string& arg) {
  const auto files = model_files(arg);
  std::printf("== %s\n", arg.c_str());
  const auto t0 = Clock::now();
  ppddl::Planner planner = ppddl::Planner::from_files(files, planner_options(o));
  const mdp::ExplicitMdp* mp = planner.explicit_mdp();
  if (!mp) {
    std::printf("  over the state limit (%zu)\n", o.state_limit);
    return;
  }
  const mdp::ExplicitMdp& m = *mp;
  std::printf("  %zu states, %zu choices, %zu transitions (parse + ground + build %.3f s)\n", m.num_states(),
              m.num_choices(), m.num_transitions(), since(t0));
  if (o.stats) print_stats(m);
  for (const double g : o.gammas) {
    double best = 1e300;
    mdp::SolveResult r;
    for (int rep = 0; rep < o.repeats; ++rep) {
      const auto t1 = Clock::now();
      r = mdp::solve(m, solve_options(o, g));
      best = std::min(best, since(t1));
    }
    print_solve("", g, best, r);
#ifndef RISKPLAN_BENCH_NO_PREPARED
    const mdp::PreparedMdp pm(m);
    best = 1e300;
    for (int rep = 0; rep < o.repeats; ++rep) {
      const auto t1 = Clock::now();
      r = mdp::solve(pm, solve_options(o, g));
      best = std::min(best, since(t1));
    }
    print_solve("prepared ", g, best, r);
#endif
  }
  sweeps_of(o, m, planner);
}

void sweeps_of(const Options& o, const mdp::ExplicitMdp& m, ppddl::Planner& planner) {
  if (o.sweep == 0) return;
  auto gammas = ppddl::sample_gammas(o.sweep, o.sweep_lo, o.sweep_hi, 1);
  std::sort(gammas.begin(), gammas.end(), std::greater<double>());
  auto plain = [&](const mdp::SolveOptions& so, const mdp::SolveResult* w) { return mdp::solve(m, so, w); };
  if (o.cold_sweep) print_sweep("cold", sweep_chunked(plain, o, gammas, 0), gammas.size());
  print_sweep("warm, chunks of 8", sweep_chunked(plain, o, gammas, 8), gammas.size());
  print_sweep("warm, one chain", sweep_chunked(plain, o, gammas, gammas.size()), gammas.size());
#ifndef RISKPLAN_BENCH_NO_PREPARED
  {
    // The prepared model is built inside the timed region (it is part of the sweep's cost).
    const auto t1 = Clock::now();
    const mdp::PreparedMdp pm(m);
    auto prepared = [&](const mdp::SolveOptions& so, const mdp::SolveResult* w) { return mdp::solve(pm, so, w); };
    auto f = sweep_chunked(prepared, o, gammas, 8);
    f.seconds = since(t1);
    print_sweep("prepared, chunks of 8", f, gammas.size());
    const auto t2 = Clock::now();
    const mdp::PreparedMdp pm2(m);
    auto prepared2 = [&](const mdp::SolveOptions& so, const mdp::SolveResult* w) { return mdp::solve(pm2, so, w); };
    f = sweep_chunked(prepared2, o, gammas, gammas.size());
    f.seconds = since(t2);
    print_sweep("prepared, one chain", f, gammas.size());
  }
#endif
  if (o.planner) {
    const auto t1 = Clock::now();
    const auto res = planner.solve_all(gammas);
    std::printf("  Planner::solve_all (threads = 1) %zu gammas: %9.2f ms\n", res.size(), 1e3 * since(t1));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  int status = 0;
  for (const auto& model : o.models) {
    try {
      bench_model(o, model);
    } catch (const std::exception& e) {
      std::printf("  error: %s\n", e.what());
      status = 1;
    }
    std::fflush(stdout);
  }
  return status;
}
