#pragma once
// Internal to the mdp sources (not installed): the Monte Carlo runs of a policy after an anytime
// stop (and of estimate_by_replanning()) and their estimate (RolloutEstimate).

#include <chrono>
#include <cstdint>
#include <ostream>
#include <vector>

#include "riskplan/mdp/build.hpp"
#include "search_core.hpp"

namespace riskplan::mdp::search_impl {

/// SplitMix64 (Steele, Lea, Flood 2014): small, portable, the same numbers on every platform.
struct SplitMix64 {
  std::uint64_t x;
  std::uint64_t next() {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

/// The stream of rollout @p run: derived from (seed, run) only, apart from LRTDP's mt19937_64(seed).
inline SplitMix64 run_stream(std::uint64_t seed, std::uint64_t run) {
  SplitMix64 base{seed ^ 0x616e7974696d6521ULL};  // "anytime!"
  SplitMix64 mixed{base.next() ^ (run * 0xD1B54A32D192ED03ULL)};
  return SplitMix64{mixed.next()};
}

/// What a batch of runs found.
struct RunTally {
  std::vector<double> costs;  ///< per completed run (D added for runs that did not reach the goal)
  std::size_t goal = 0, dead = 0, truncated = 0, left = 0;
  bool time_limited = false, state_limited = false;
  std::size_t runs() const { return costs.size(); }
};

/// The greedy incumbent as a walker for simulate(): greedy on the values at the stop, one-step
/// lookahead outside the envelope (Search::policy_at).
struct GreedyWalker {
  Search& S;
  void begin() {}
  /// 1: the goal, 2: a dead end (cost D), 0: go on.
  int end_at(StateId s) {
    if (S.nodes[s].goal) return 1;
    return S.ends_dead(s) ? 2 : 0;
  }
  /// One step from @p s with the draw @p u: false when there is no action (a dead end).
  bool step(StateId s, double u, double& cost, StateId& next) {
    const std::int32_t a = S.policy_at(s);
    if (a < 0) return false;
    const auto t = S.sample(S.nodes[s].cbeg + static_cast<std::uint32_t>(a), u);
    cost = S.tc[t];
    next = S.tt[t];
    return true;
  }
};

/// Runs of @p walker from @p s0: run i draws from stream(i) (SearchOptions::rollout_horizon steps
/// at most), until @p runs are done, the incumbent budget is spent (IncumbentTimeUp, or the
/// deadline @p until when @p timed) or the state limit stops the lookahead; the runs done are a
/// prefix of the fixed-seed runs.
template <class Walker, class Stream>
RunTally simulate(Search& S, Walker& walker, StateId s0, std::size_t runs, Stream stream, bool timed,
                  std::chrono::steady_clock::time_point until) {
  const SearchOptions& so = S.so;
  const double D = S.opt.dead_end_penalty;
  RunTally tally;
  tally.costs.reserve(runs);
  for (std::size_t run = 0; run < runs; ++run) {
    S.runs_done = run;
    SplitMix64 rng = stream(run);
    walker.begin();
    StateId s = s0;
    double cost = 0;
    bool left = false, aborted = false;
    int end = 0;  // 1 goal, 2 dead end, 3 truncated
    try {
      for (std::size_t step = 0;; ++step) {
        if ((end = walker.end_at(s)) != 0) break;
        if (step == so.rollout_horizon) { end = 3; break; }
        if (timed && std::chrono::steady_clock::now() > until) {
          aborted = true;
          tally.time_limited = true;
          break;
        }
        if (so.progress) S.report_progress();
        if (!S.was_frozen(s)) left = true;
        double c = 0;
        StateId next = s;
        if (!walker.step(s, rng.uniform(), c, next)) { end = 2; break; }  // no action: a dead end
        cost += c;
        s = next;
      }
    } catch (const StateLimitExceeded&) {
      aborted = true;
      tally.state_limited = true;
    } catch (const IncumbentTimeUp&) {
      aborted = true;
      tally.time_limited = true;
    } catch (const StageTimeUp&) {
      aborted = true;
      tally.time_limited = true;
    }
    if (aborted) break;  // the runs so far stay a prefix of the fixed-seed runs
    if (end != 1) cost += D;
    tally.goal += end == 1;
    tally.dead += end == 2;
    tally.truncated += end == 3;
    tally.left += left;
    tally.costs.push_back(cost);
  }
  return tally;
}

/// Fills @p est from the runs of @p tally (intervals: see RolloutEstimate).
void summarize(const Search& S, const RunTally& tally, RolloutEstimate& est);

/// "; estimated by N rollouts (horizon, seed, intervals): P(goal) ..., E[cost] ... [, CE ...]; T runs
/// truncated at the horizon (counted as dead ends)" for a result's message (est.runs > 0).
void describe_estimate(std::ostream& m, const RolloutEstimate& est, bool log_mode);

}  // namespace riskplan::mdp::search_impl
