#include "riskplan/mdp/solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "detail.hpp"
#include "prepared_impl.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/graph.hpp"
#include "solve_steps.hpp"
#include "solver.hpp"

namespace riskplan::mdp {

void SolveOptions::validate() const {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw std::invalid_argument("SolveOptions.gamma must be in (0, 1], got " + std::to_string(gamma));
  if (!(dead_end_penalty >= 0.0) || !std::isfinite(dead_end_penalty))
    throw std::invalid_argument("SolveOptions.dead_end_penalty must be finite and >= 0, got " +
                                std::to_string(dead_end_penalty));
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    throw std::invalid_argument("SolveOptions.epsilon must be finite and > 0, got " + std::to_string(epsilon));
  if (max_sweeps == 0) throw std::invalid_argument("SolveOptions.max_sweeps must be > 0");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s))
    throw std::invalid_argument("SolveOptions.time_limit_s must be finite and >= 0 (0: no limit), got " +
                                std::to_string(time_limit_s));
}

}  // namespace riskplan::mdp

namespace riskplan::mdp::solver {

namespace {

/// A solver's results and counters into @p out.
void take_counters(const Solver& s, Internal& out) {
  out.sweeps = s.sweeps();
  out.updates = s.updates();
  out.sweep_updates = s.blocks.sweep_updates;
  out.sweep_seconds = s.blocks.sweep_seconds;
  out.sweep_limit_hit = s.blocks.sweep_limit_hit;
  out.time_limit_hit = s.blocks.time_limit_hit;
  out.pi_infeasible = s.blocks.pi_infeasible;
  out.resolution_hit = s.blocks.resolution_hit;
}

/// The options' target gap (internal units), limits and mode on the solver's block solver; the
/// time limit counts from @p started.
void set_options(Solver& s, const SolveOptions& opt, double lambda, bool feasibility_only,
                 std::chrono::steady_clock::time_point started) {
  s.blocks.eps_int = opt.gamma < 1.0 ? lambda * opt.epsilon : opt.epsilon;
  s.blocks.max_sweeps = opt.max_sweeps;
  s.blocks.set_time_limit(opt.time_limit_s, started);
  s.blocks.interrupt = detail::InterruptPoll(&opt.interrupt);
  s.blocks.feasibility_only = feasibility_only;
}

/// solve_internal on the renumbered model of @p pm (ids of pm.rm; @p warm_lower renumbered).
/// Error messages name the original states and choices of @p m.
/// solve_internal on the renumbered model of @p pm (ids of pm.rm; @p warm_lower renumbered).
/// Error messages name the original states and choices of @p m.
Internal solve_renumbered(const ExplicitMdp& m, const PreparedMode& pm, const SolveOptions& opt, bool feasibility_only,
                          const std::vector<double>* warm_lower) {
  const ExplicitMdp& rm = pm.rm;
  const bool log_mode = opt.gamma < 1.0;
  const double lambda = log_mode ? -std::log(opt.gamma) : 0.0;
  const bool maxprob = opt.dead_ends == DeadEndMode::MaxProb;
  Solver s(rm, log_mode ? Mode::Log : Mode::Cost, lambda, maxprob ? &pm.allowed : nullptr, pm.rlnp.data());
  s.naming.names = &m;
  s.naming.old_of = pm.old_of.data();
  set_options(s, opt, lambda, feasibility_only,
              opt.time_limit_s > 0 ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{});
  const double dead_value = maxprob ? 0.0 : opt.dead_end_penalty;
  const std::size_t n = rm.num_states();
  s.fix_terminals(pm.rp0, dead_value, warm_lower);
  s.run(&pm);
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < n; ++i)
    if (rm.is_goal(static_cast<StateId>(i)) || pm.rp0[i]) out.policy[i] = -1;
  if (log_mode)
    for (std::size_t i = 0; i < n; ++i) {
      out.lo[i] /= lambda;
      out.hi[i] /= lambda;
    }
  take_counters(s, out);
  return out;
}

}  // namespace

Internal prob_max_internal(const ExplicitMdp& m, double epsilon) {
  Solver s(m, Mode::Prob);
  s.blocks.eps_int = epsilon;
  const auto p0 = prob0_max(m);
  for (std::size_t i = 0; i < m.num_states(); ++i) {
    if (m.is_goal(static_cast<StateId>(i))) {
      s.fixed[i] = 1;
      s.lo[i] = s.hi[i] = 1.0;
    } else if (p0[i]) {
      s.fixed[i] = 1;
      s.lo[i] = s.hi[i] = 0.0;
    }
  }
  s.run();
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < m.num_states(); ++i)
    if (s.fixed[i]) out.policy[i] = -1;
  take_counters(s, out);
  return out;
}

Internal solve_internal(const ExplicitMdp& m, const SolveOptions& opt, bool feasibility_only,
                        std::vector<std::uint8_t>* allowed_out, const std::vector<double>* warm_lower,
                        const PreparedMdp::Impl* prep) {
  const bool log_mode = opt.gamma < 1.0;
  const PreparedMode* pmode = prep ? &prep->mode(opt.dead_ends) : nullptr;
  if (pmode) {
    // Solve on the renumbered model, then map the results back to the original ids.
    std::vector<double> rwarm;
    if (warm_lower) {
      rwarm.resize(m.num_states());
      for (std::size_t i = 0; i < m.num_states(); ++i) rwarm[i] = (*warm_lower)[pmode->old_of[i]];
    }
    Internal r = solve_renumbered(m, *pmode, opt, feasibility_only, warm_lower ? &rwarm : nullptr);
    Internal out;
    const std::size_t n = m.num_states();
    out.lo.resize(n);
    out.hi.resize(n);
    out.policy.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const StateId o = pmode->old_of[i];
      out.lo[o] = r.lo[i];
      out.hi[o] = r.hi[i];
      out.policy[o] = r.policy[i];
    }
    out.sweeps = r.sweeps;
    out.updates = r.updates;
    out.sweep_updates = r.sweep_updates;
    out.sweep_seconds = r.sweep_seconds;
    out.sweep_limit_hit = r.sweep_limit_hit;
    out.time_limit_hit = r.time_limit_hit;
    out.pi_infeasible = r.pi_infeasible;
    out.resolution_hit = r.resolution_hit;
    if (allowed_out) {  // original numbering
      allowed_out->assign(m.num_choices(), 1);
      if (!pmode->allowed.empty())
        for (std::size_t i = 0; i < n; ++i) {
          const StateId o = pmode->old_of[i];
          for (std::uint64_t j = 0; j < m.num_choices(o); ++j)
            (*allowed_out)[m.state_begin[o] + j] = pmode->allowed[pmode->rm.state_begin[i] + j];
        }
    }
    return out;
  }
  // The time limit counts from here, as before the SCC and prob0 analyses (no clock read without one).
  const auto started = opt.time_limit_s > 0 ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  const double lambda = log_mode ? -std::log(opt.gamma) : 0.0;
  std::vector<std::uint8_t> allowed, p0_own;
  // Penalty mode, no warm start: one SCC decomposition of the whole model serves prob0 and the
  // solve order (the prob0 states reach only prob0 states, so cutting their edges, as run()
  // otherwise does, changes no other component).
  SccDecomposition whole;
  const bool share_scc = opt.dead_ends != DeadEndMode::MaxProb && !warm_lower;
  if (share_scc) {
    whole = detail::scc_and_prob0(m, p0_own);
  } else {
    p0_own = prob0_max(m);
  }
  const std::vector<std::uint8_t>& p0 = p0_own;
  double dead_value = opt.dead_end_penalty;
  Internal pre;
  if (opt.dead_ends == DeadEndMode::MaxProb) {
    dead_value = 0.0;
    pre = prob_max_internal(m, 1e-12);
    allowed = preserving_choices(m, pre.lo);
  }
  Solver s(m, log_mode ? Mode::Log : Mode::Cost, lambda, opt.dead_ends == DeadEndMode::MaxProb ? &allowed : nullptr);
  set_options(s, opt, lambda, feasibility_only, started);
  s.fix_terminals(p0, dead_value, warm_lower);
  s.run(nullptr, share_scc ? &whole : nullptr);
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < m.num_states(); ++i)
    if (m.is_goal(static_cast<StateId>(i)) || p0[i]) out.policy[i] = -1;
  if (log_mode)
    for (std::size_t i = 0; i < m.num_states(); ++i) {
      out.lo[i] /= lambda;
      out.hi[i] /= lambda;
    }
  take_counters(s, out);
  out.sweeps += pre.sweeps;
  out.updates += pre.updates;
  out.sweep_updates += pre.sweep_updates;
  out.sweep_seconds += pre.sweep_seconds;
  out.p0 = std::move(p0_own);
  if (allowed_out) *allowed_out = std::move(allowed);
  return out;
}

void fill_policy_figures(const ExplicitMdp& m, const SolveOptions& opt, SolveResult& r,
                         const std::vector<std::uint8_t>* p0) {
  const auto ev = detail::evaluate_policy_p0(m, r.policy, opt.gamma, opt, p0);
  r.goal_probability = ev.goal_probability;
  r.expected_cost = ev.expected_cost;
  r.cost_variance = ev.cost_variance;
  r.certainty_equivalent = ev.certainty_equivalent;
}

/// Sizes and up to ~4096 evenly spaced transitions, states and choices (FNV-1a over their bits).
std::uint64_t fingerprint(const ExplicitMdp& m) {
  // One multiply-xorshift step per 64-bit word (a byte-wise FNV-1a took 24 multiplies per
  // transition: 7.6% of a 100-gamma search sweep of the paper's 50states problem, whose every
  // envelope solve fingerprints its model), in four independent lanes folded at the end, so that
  // the steps overlap instead of waiting on one another (one chain was 12% of a solve of the
  // 120-state 10states problem).
  std::uint64_t h[4] = {1469598103934665603ull, 0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full, 0x165667b19e3779f9ull};
  auto mix = [](std::uint64_t& lane, std::uint64_t x) {
    lane = (lane ^ x) * 0xbf58476d1ce4e5b9ull;
    lane ^= lane >> 31;
  };
  auto bits = [](double d) {
    std::uint64_t x;
    std::memcpy(&x, &d, sizeof x);
    return x;
  };
  mix(h[0], m.num_states());
  mix(h[1], m.num_choices());
  mix(h[2], m.num_transitions());
  const std::size_t nt = m.num_transitions(), ns = m.num_states(), nc = m.num_choices();
  for (std::size_t t = 0, step = std::max<std::size_t>(1, nt / 4096); t < nt; t += step) {
    mix(h[0], m.target[t]);
    mix(h[1], bits(m.probability[t]));
    mix(h[2], bits(m.cost[t]));
  }
  for (std::size_t i = 0, step = std::max<std::size_t>(1, ns / 4096); i < ns; i += step) {
    mix(h[3], m.state_begin[i]);
    mix(h[0], m.goal[i]);
  }
  for (std::size_t k = 0, step = std::max<std::size_t>(1, nc / 4096); k < nc; k += step) mix(h[3], m.choice_begin[k]);
  for (int lane = 1; lane < 4; ++lane) mix(h[0], h[lane]);
  return h[0];
}

void check_warm(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult& w, std::uint64_t fp) {
  if (!(w.solved_gamma > 0.0))
    throw std::invalid_argument("solve: the warm start is not a result of solve() (solved_gamma is unset)");
  if (w.lower_value.size() != m.num_states() || w.policy.size() != m.num_states() || w.model_fingerprint != fp)
    throw std::invalid_argument("solve: the warm start comes from a different model (" +
                                std::to_string(w.lower_value.size()) + " states, this model has " +
                                std::to_string(m.num_states()) + ")");
  if (w.solved_dead_ends != opt.dead_ends ||
      (opt.dead_ends == DeadEndMode::Penalty && w.solved_dead_end_penalty != opt.dead_end_penalty))
    throw std::invalid_argument("solve: the warm start was solved with different dead-end options");
  if (w.solved_gamma < opt.gamma)
    throw std::invalid_argument("solve: the warm start was solved at gamma = " + std::to_string(w.solved_gamma) +
                                " < " + std::to_string(opt.gamma) +
                                "; warm starts are only sound for a decreasing gamma (sweep downwards)");
}

}  // namespace riskplan::mdp::solver

namespace riskplan::mdp {

using solver::Internal;
using solver::prob_max_internal;

namespace {

using solver::check_warm;
using solver::fill_policy_figures;
using solver::fingerprint;
using solver::solve_internal;

/// Infeasible at opt.gamma: the smallest feasible gamma in (opt.gamma, 1], bisected to 5e-7 by
/// feasibility solves; their counters are added to @p r. @p cut_short: the solve's time limit
/// ended the search or stopped a probe (counted infeasible), so a smaller gamma may be feasible.
double min_feasible_gamma(const ExplicitMdp& m, const SolveOptions& opt, const PreparedMdp::Impl* prep,
                          const std::vector<std::uint8_t>* p0, std::chrono::steady_clock::time_point started,
                          SolveResult& r, bool& cut_short) {
  // Bisection on gamma between the infeasible opt.gamma and the feasible 1, with a shortcut:
  // once a probe finds a finite-utility policy, that policy's own threshold (bisected on its
  // chain by exact evaluation, no solve) is where the next probe goes, just below it. A probe
  // there is either infeasible (done) or finds a policy with a lower threshold. ippc2006
  // elevators p10 at gamma 0.9: 3 probes instead of 18 (each a feasibility solve of about
  // 1,100-2,500 sweeps).
  constexpr double kPrecision = 5e-7;
  double bad = opt.gamma, good = 1.0;
  Policy found;  // finite at `good` (empty: none yet)
  while (good - bad > kPrecision) {
    if (!found.empty()) {
      double lo = bad, hi = good;
      while (hi - lo > kPrecision) {
        const double g = 0.5 * (lo + hi);
        const bool finite = std::isfinite(detail::evaluate_policy_p0(m, found, g, opt, p0).certainty_equivalent);
        (finite ? hi : lo) = g;
      }
      good = hi;
      found.clear();
      if (good - bad <= kPrecision) break;
    }
    const double mid = std::max(0.5 * (good + bad), good - kPrecision);
    SolveOptions o = opt;
    o.gamma = mid;
    o.find_min_gamma = false;
    o.max_sweeps = std::min<std::size_t>(opt.max_sweeps, 20'000);  // undecided probes count as infeasible
    if (opt.time_limit_s > 0) {  // the probes share what is left of the solve's time limit
      o.time_limit_s = opt.time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (o.time_limit_s <= 0) {
        cut_short = true;
        break;
      }
    }
    const Internal probe = solve_internal(m, o, true, nullptr, nullptr, prep);
    r.sweeps += probe.sweeps;
    r.transition_updates += probe.updates;
    r.sweep_updates += probe.sweep_updates;
    r.sweep_seconds += probe.sweep_seconds;
    const bool feasible = std::isfinite(probe.hi[m.initial]) && !probe.sweep_limit_hit && !probe.time_limit_hit;
    cut_short = cut_short || probe.time_limit_hit;
    (feasible ? good : bad) = mid;
    if (feasible) found = probe.policy;
  }
  return good;
}

SolveResult solve_impl(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult* warm,
                       const PreparedMdp::Impl* prep) {
  opt.validate();
  const auto started = std::chrono::steady_clock::now();
  if (!prep) {
    m.validate();
    if (m.num_states() == 0) throw std::invalid_argument("solve: the MDP has no states");
  }
  const std::uint64_t fp = prep ? prep->fp : fingerprint(m);
  if (warm) check_warm(m, opt, *warm, fp);
  Internal in = solve_internal(m, opt, false, nullptr, warm ? &warm->lower_value : nullptr, prep);
  const std::vector<std::uint8_t>* p0 = prep ? &prep->p0 : &in.p0;
  SolveResult r;
  r.solved_gamma = opt.gamma;
  r.solved_dead_ends = opt.dead_ends;
  r.solved_dead_end_penalty = opt.dead_end_penalty;
  r.model_fingerprint = fp;
  r.policy = std::move(in.policy);
  r.value_at_initial = in.hi[m.initial];
  r.lower_bound = in.lo[m.initial];
  r.upper_bound = in.hi[m.initial];
  r.value = std::move(in.hi);
  r.lower_value = std::move(in.lo);
  r.sweeps = in.sweeps;
  r.transition_updates = in.updates;
  r.sweep_updates = in.sweep_updates;
  r.sweep_seconds = in.sweep_seconds;
  // No finite-utility policy (found): the returned policy's goal probability, expected cost and
  // variance (gamma = 1 figures), and an infinite certainty equivalent.
  auto infinite_utility_figures = [&]() {
    const auto ev = detail::evaluate_policy_p0(m, r.policy, 1.0, opt, p0);
    r.goal_probability = ev.goal_probability;
    r.expected_cost = ev.expected_cost;
    r.cost_variance = ev.cost_variance;
    r.certainty_equivalent = detail::kInf;
  };
  if (!std::isfinite(r.upper_bound) && (in.sweep_limit_hit || in.time_limit_hit)) {
    // Stopped before any finite-utility policy was found: undecided, not proven infeasible.
    r.feasible = false;
    r.stopped_by = in.time_limit_hit ? StopReason::TimeLimit : StopReason::SweepLimit;
    r.message = std::string(in.time_limit_hit ? "time_limit_s" : "max_sweeps") +
                " reached before a finite-utility policy was found from the initial state at gamma = " +
                std::to_string(opt.gamma) + ": undecided (the lower bound is still sound)";
    infinite_utility_figures();
    return r;
  }
  if (!std::isfinite(r.upper_bound)) {
    r.feasible = false;
    r.message = "infeasible: no policy has finite exponential utility from the initial state at gamma = " +
                std::to_string(opt.gamma) +
                " (every policy either reaches a loop whose transformed spectral radius P*e^(lambda*c) is >= 1"
                " or cannot terminate)";
    if (opt.find_min_gamma && opt.gamma < 1.0) {
      bool cut_short = false;
      const double good = min_feasible_gamma(m, opt, prep, p0, started, r, cut_short);
      r.min_feasible_gamma = good;
      r.message += "; smallest feasible gamma found: " + std::to_string(good);
      if (cut_short) r.message += " (the search for it was cut short by time_limit_s)";
    }
    infinite_utility_figures();
    return r;
  }
  // Closed: the bracket at the initial state is within epsilon (absolute, see solve.hpp), whether
  // or not a limit stopped value iteration in some block on the way.
  const bool closed = r.upper_bound - r.lower_bound <= opt.epsilon;
  if (!closed && in.sweep_limit_hit) {
    r.stopped_by = StopReason::SweepLimit;
    r.message = "max_sweeps reached before the bracket closed to epsilon; the bracket [lower_bound, upper_bound] is still sound";
  } else if (!closed && in.time_limit_hit) {
    r.stopped_by = StopReason::TimeLimit;
    r.message = "time_limit_s reached before the bracket closed to epsilon; the bracket [lower_bound, upper_bound] is still sound";
  } else if (!closed && in.resolution_hit) {
    r.message = "the bracket [lower_bound, upper_bound] is sound but wider than epsilon: value iteration reached the "
                "floating-point resolution of the values (gap " + std::to_string(r.upper_bound - r.lower_bound) + ")";
  }
  if (in.pi_infeasible) r.message += (r.message.empty() ? "" : "; ") + std::string("policy iteration found no finite-utility policy in an SCC with negative costs");
  fill_policy_figures(m, opt, r, p0);
  return r;
}

}  // namespace

SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt) { return solve_impl(m, opt, nullptr, nullptr); }

SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult* warm) {
  return solve_impl(m, opt, warm, nullptr);
}

SolveResult solve(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult* warm) {
  return solve_impl(pm.model(), opt, warm, &pm.impl());
}

SolveResult max_goal_probability(const ExplicitMdp& m, double epsilon) {
  if (!(epsilon > 0.0)) throw std::invalid_argument("max_goal_probability: epsilon must be > 0");
  m.validate();
  if (m.num_states() == 0) throw std::invalid_argument("max_goal_probability: the MDP has no states");
  Internal in = prob_max_internal(m, epsilon);
  SolveResult r;
  r.policy = std::move(in.policy);
  r.value = in.lo;
  r.lower_value = in.lo;
  r.value_at_initial = in.lo[m.initial];
  r.lower_bound = in.lo[m.initial];
  r.upper_bound = in.hi[m.initial];
  r.sweeps = in.sweeps;
  r.transition_updates = in.updates;
  r.sweep_updates = in.sweep_updates;
  r.sweep_seconds = in.sweep_seconds;
  SolveOptions o;
  o.dead_ends = DeadEndMode::MaxProb;
  fill_policy_figures(m, o, r);
  return r;
}

}  // namespace riskplan::mdp
