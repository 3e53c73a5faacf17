// Heuristic search on implicit models (search.hpp): the public entry points. The search itself
// is in search_core.cpp (expansions, backups, ILAO* and LRTDP), search_verify.cpp (the envelope
// verification and the sound bounds), search_anytime.cpp (the incumbent of an anytime stop),
// search_rollouts.cpp and search_replan.cpp (its Monte Carlo estimate and the replanner).
#include "riskplan/mdp/search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "search_core.hpp"

namespace riskplan::mdp {

namespace {

using namespace search_impl;

std::string budget_message(StopReason by, double limit_s, std::size_t expansion_limit, std::size_t expanded,
                           double lower_bound) {
  if (by != StopReason::TimeLimit && by != StopReason::ExpansionLimit)
    throw std::invalid_argument("SearchBudgetExceeded: stopped_by must be TimeLimit or ExpansionLimit, got " +
                                std::string(to_string(by)));
  const bool expansions = by == StopReason::ExpansionLimit;
  std::ostringstream os;
  os << "search stopped at its ";
  if (expansions) os << "expansion limit of " << expansion_limit << " states";
  else os << "time limit of " << limit_s << " s after expanding " << expanded << " states";
  os << " without a certified policy; the optimum at the initial state is at least " << lower_bound
     << "; raise the " << (expansions ? "expansion" : "time") << " limit or use a more informed heuristic";
  return os.str();
}

/// Grows the envelope along the greedy policy (ILAO* passes or LRTDP trials, a doubling number
/// of them between verifications) and verifies it, until the verification certifies it (or
/// finds the relaxed envelope infeasible); @p env and @p sol hold the last verification.
/// @throws Stopped at a budget.
Verdict grow_and_verify(Search& S, StateId s0, Search::Envelope& env, SolveResult& sol) {
  const SearchOptions& so = S.so;
  const double eps = so.epsilon * S.scale();
  std::mt19937_64 rng(so.seed);
  std::size_t budget = 64;
  std::size_t verify_sweeps = 20'000;
  for (;;) {
    // Search phase: grow the envelope along the greedy policy.
    if (so.algorithm == SearchAlgorithm::ILao) {
      for (std::size_t it = 0; it < budget; ++it) {
        double res;
        const auto e = S.ilao_pass(s0, res);
        // No tip left on the greedy graph: the verification below solves the envelope exactly
        // (also when its values diverge, i.e. at an infeasible gamma).
        if (e == 0) break;
      }
    } else {
      for (std::size_t it = 0; it < budget && !S.nodes[s0].solved; ++it) S.lrtdp_trial(s0, rng, eps);
    }
    budget = std::min<std::size_t>(budget * 2, 1u << 20);
    const Verdict v = verify_envelope(S, verify_sweeps, env, sol);
    if (v != Verdict::Continue) return v;
  }
}

/// The result of a completed search from its last verification (@p env, @p sol).
SearchResult completed_result(Search& S, StateId s0, const Search::Envelope& env, const SolveResult& sol) {
  const SolveOptions& opt = S.opt;
  SearchResult out;
  out.states_expanded = S.expanded;
  out.states_generated = S.generated;
  out.transition_updates = S.updates;
  out.lower_bound = sol.lower_bound;
  out.upper_bound = sol.upper_bound;
  out.value_at_initial = sol.upper_bound;
  out.goal_probability = sol.goal_probability;
  out.expected_cost = sol.expected_cost;
  out.cost_variance = sol.cost_variance;
  out.certainty_equivalent = sol.certainty_equivalent;
  out.message = sol.message;
  if (sol.stopped_by != StopReason::None) {
    // The verification stopped at SolveOptions::max_sweeps or time_limit_s before its bracket
    // closed: the bracket is sound, the policy (which reaches no tip) evaluated on it.
    out.stopped_by = sol.stopped_by;
    if (out.upper_bound - out.lower_bound > opt.epsilon) out.status = SearchStatus::Bounded;
  }
  if (S.inconclusive) {
    // The envelope's lower bound may overstate the optimum: the bound of values capped at D.
    const double capped = std::min(out.lower_bound, S.capped_lower_bound(s0));
    out.message += std::string(out.message.empty() ? "" : "; ") +
                   "a dead-end check ran out of its state limit: states valued above the dead-end penalty were "
                   "not all proven to reach the goal, so the lower bound is that of values capped at the penalty, " +
                   fmt(capped) + " (" + fmt(out.lower_bound) + " if they all reach the goal)";
    out.lower_bound = capped;
    if (out.upper_bound - out.lower_bound > opt.epsilon) out.status = SearchStatus::Bounded;
  } else {
    for (std::size_t i = 0; i + 1 < env.model_of.size(); ++i)
      if (std::isfinite(sol.lower_value[i])) out.lower_values.emplace_back(env.model_of[i], sol.lower_value[i]);
  }
  // The policy's Markov chain in model terms.
  auto pol = [&](StateId ms) -> int {
    if (ms >= env.env_of.size() || env.env_of[ms] == detail::kNone) return -1;
    return sol.policy[env.env_of[ms]];
  };
  fill_chain(S.model, pol, S.so.state_limit, out);
  return out;
}

}  // namespace

SearchBudgetExceeded::SearchBudgetExceeded(StopReason by, double limit, std::size_t expansion_lim, std::size_t expanded,
                                           double lb)
    : std::runtime_error(budget_message(by, limit, expansion_lim, expanded, lb)),
      stopped_by(by),
      limit_s(limit),
      expansion_limit(expansion_lim),
      states_expanded(expanded),
      lower_bound(lb) {}

std::string to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::Solved: return "solved";
    case SearchStatus::Bounded: return "bounded";
    case SearchStatus::Estimated: return "estimated";
    case SearchStatus::Unevaluated: return "unevaluated";
  }
  return "unknown";
}

void SearchOptions::validate() const {
  if (!(epsilon > 0)) throw std::invalid_argument("SearchOptions.epsilon must be > 0");
  if (state_limit == 0) throw std::invalid_argument("SearchOptions.state_limit must be > 0");
  if (!(time_limit_s >= 0)) throw std::invalid_argument("SearchOptions.time_limit_s must be >= 0");
  if (!(time_spent_s >= 0)) throw std::invalid_argument("SearchOptions.time_spent_s must be >= 0");
  if (rollouts > 0 && rollout_horizon == 0)
    throw std::invalid_argument("SearchOptions.rollout_horizon must be > 0 when SearchOptions.rollouts > 0");
  if (!(incumbent_time_limit_s >= 0)) throw std::invalid_argument("SearchOptions.incumbent_time_limit_s must be >= 0");
  if (replan && replan_expansion_limit == 0)
    throw std::invalid_argument("SearchOptions.replan_expansion_limit must be > 0 when SearchOptions.replan is set");
  if (!(replan_likely_ratio >= 0 && replan_likely_ratio <= 1))
    throw std::invalid_argument("SearchOptions.replan_likely_ratio must lie in [0, 1], got " +
                                std::to_string(replan_likely_ratio));
  if (progress && !(progress_interval_s > 0))
    throw std::invalid_argument("SearchOptions.progress_interval_s must be > 0 when SearchOptions.progress is set");
}

SearchResult search(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt_in, const SearchOptions& so) {
  opt_in.validate();
  if (opt_in.dead_ends == DeadEndMode::MaxProb)
    throw std::invalid_argument(
        "search: SolveOptions.dead_ends = MaxProb needs the maximal goal probability of every state, which "
        "requires an explicit model; use build_explicit() and solve(), or Penalty mode");
  so.validate();
  if (!h) throw std::invalid_argument("search: heuristic is empty");
  SolveOptions opt = opt_in;
  opt.find_min_gamma = false;
  Search S(model, h, opt, so);
  // The caller's setup counts against time_limit_s (SearchOptions::time_spent_s).
  S.started -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(so.time_spent_s));
  const StateId s0 = model.initial_state();
  S.root = s0;
  S.next_progress = S.started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(so.progress_interval_s));
  S.time_checks = false;
  S.generate(s0);
  S.time_checks = true;
  SolveResult sol;
  Search::Envelope env;
  Verdict verdict;
  try {
    verdict = grow_and_verify(S, s0, env, sol);
  } catch (const Stopped& stop) {
    if (so.anytime) return anytime_result(S, s0, stop.by);
    const double lb = S.values_may_overstate() ? std::min(S.val[s0] / S.scale(), S.capped_lower_bound(s0)) : S.val[s0] / S.scale();
    if (stop.by == StopReason::ExpansionLimit)
      throw SearchBudgetExceeded(StopReason::ExpansionLimit, 0.0, so.expansion_limit, S.expanded, lb);
    throw SearchBudgetExceeded(StopReason::TimeLimit, so.time_limit_s, 0, S.expanded, lb);
  }
  if (verdict == Verdict::Infeasible) {
    SearchResult out;
    out.states_expanded = S.expanded;
    out.states_generated = S.generated;
    out.transition_updates = S.updates;
    out.feasible = false;
    out.lower_bound = out.upper_bound = out.value_at_initial = kInf;
    if (sol.stopped_by != StopReason::None) {
      // The verification stopped (SolveOptions::max_sweeps or time_limit_s) before it found a
      // finite-utility policy: undecided, as an explicit solve would be.
      out.status = SearchStatus::Unevaluated;
      out.stopped_by = sol.stopped_by;
      out.lower_bound = sol.lower_bound;
      out.message = "the envelope verification stopped (" + sol.message + ")";
      return out;
    }
    out.message = "infeasible: even the relaxed envelope (unexpanded states valued by the heuristic) has no "
                  "finite-utility policy at gamma = " + std::to_string(opt.gamma);
    return out;
  }
  return completed_result(S, s0, env, sol);
}

}  // namespace riskplan::mdp
