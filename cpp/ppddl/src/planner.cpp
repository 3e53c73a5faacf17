#include "riskplan/ppddl/planner.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <thread>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/evaluate.hpp"

namespace riskplan::ppddl {
namespace {
/// The value figures an explicit (mdp::SolveResult) or search (mdp::SearchResult) result reports.
template <class Result>
void copy_value_figures(const Result& r, PlanResult& out) {
  out.goal_probability = r.goal_probability;
  out.expected_cost = r.expected_cost;
  out.cost_variance = r.cost_variance;
  out.certainty_equivalent = r.certainty_equivalent;
  out.lower_bound = r.lower_bound;
  out.upper_bound = r.upper_bound;
}


using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Action labels of an explicit MDP built without them: (explicit state, action index) -> label.
using ChoiceLabeler = std::function<std::string(mdp::StateId, std::size_t)>;

/// The Markov chain a policy induces on an explicit MDP, restricted to the states it reaches.
/// Choice labels: the model's, else @p labeler's, else "a<choice index>".
void extract_chain(const mdp::ExplicitMdp& m, const mdp::Policy& policy, mdp::ExplicitMdp& chain,
                   std::vector<mdp::StateId>& chain_states, const ChoiceLabeler* labeler) {
  chain = mdp::ExplicitMdp{};
  chain_states.clear();
  std::unordered_map<mdp::StateId, mdp::StateId> index;
  std::vector<mdp::StateId> order{m.initial};
  index.emplace(m.initial, 0);
  // Discover in BFS order so chain ids are stable for a given policy.
  for (std::size_t i = 0; i < order.size(); ++i) {
    const mdp::StateId s = order[i];
    const int c = s < policy.size() ? policy[s] : -1;
    if (c < 0 || m.is_goal(s)) continue;
    const auto k = m.state_begin[s] + static_cast<std::uint64_t>(c);
    for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
      if (index.emplace(m.target[t], static_cast<mdp::StateId>(order.size())).second) order.push_back(m.target[t]);
    }
  }
  std::vector<mdp::Outcome> outs;
  for (const mdp::StateId s : order) {
    chain.add_state(m.is_goal(s));
    chain_states.push_back(s);
    const int c = s < policy.size() ? policy[s] : -1;
    if (c < 0 || m.is_goal(s)) continue;
    const auto k = m.state_begin[s] + static_cast<std::uint64_t>(c);
    outs.clear();
    for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
      outs.push_back({index.at(m.target[t]), m.probability[t], m.cost[t]});
    chain.add_choice(outs, !m.choice_labels.empty() ? m.choice_labels[k]
                           : labeler                ? (*labeler)(s, static_cast<std::size_t>(c))
                                                    : std::string("a") + std::to_string(k));
  }
  chain.initial = 0;
}

/// The nominal action sequence of a chain: from the start, follow the most likely outcome that
/// leads to a state not yet visited, until the goal, a dead end or a loop.
std::vector<std::string> nominal_plan(const mdp::ExplicitMdp& chain, std::size_t max_length) {
  std::vector<std::string> plan;
  if (chain.num_states() == 0) return plan;
  std::vector<char> visited(chain.num_states(), 0);
  mdp::StateId s = chain.initial;
  while (plan.size() < max_length) {
    visited[s] = 1;
    if (chain.is_goal(s) || chain.num_choices(s) == 0) break;
    const auto k = chain.state_begin[s];
    plan.push_back(chain.choice_labels.empty() ? std::string() : chain.choice_labels[k]);
    double best_p = -1.0;
    std::int64_t best = -1;
    for (auto t = chain.choice_begin[k]; t < chain.choice_begin[k + 1]; ++t) {
      if (!visited[chain.target[t]] && chain.probability[t] > best_p) {
        best_p = chain.probability[t];
        best = chain.target[t];
      }
    }
    if (best < 0) break;
    s = static_cast<mdp::StateId>(best);
  }
  return plan;
}

}  // namespace

void PlannerOptions::validate() const {
  if (!(parse.time_limit_s >= 0)) throw std::invalid_argument("PlannerOptions.parse.time_limit_s must be >= 0");
  ground.validate();
  solve.validate();
  if (max_plan_length == 0) throw std::invalid_argument("PlannerOptions.max_plan_length must be positive");
  if (build_progress && !(build_progress_interval_s > 0))
    throw std::invalid_argument("PlannerOptions.build_progress_interval_s must be > 0 when build_progress is set");
}

std::vector<double> sample_gammas(std::size_t n, double lo, double hi, std::uint64_t seed) {
  if (!(lo > 0.0) || !(hi <= 1.0) || !(lo < hi))
    throw std::invalid_argument("gamma range must satisfy 0 < lo < hi <= 1, got [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + ")");
  std::vector<double> out;
  out.reserve(n);
  std::uint64_t state = seed;
  for (std::size_t i = 0; i < n; ++i) {
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const double u = static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
    out.push_back(lo + (hi - lo) * u);
  }
  return out;
}

struct Planner::Impl {
  ParsedTask task;
  PlannerOptions options;
  std::unique_ptr<GroundModel> model;
  /// Built without labels (they were a third of the build's work on the paper's 20states
  /// problem: a heap string per choice); explicit_mdp() adds them when a caller asks for the
  /// model, plans read them from the ground model (labeler).
  std::optional<mdp::ExplicitMdp> mdp;
  std::vector<mdp::StateId> mdp_ids;  // ground-model state of each explicit state
  bool mdp_labelled = false;
  ChoiceLabeler labeler = [this](mdp::StateId s, std::size_t a) -> std::string {
    return model->known_action_label(mdp_ids[s], a);
  };
  /// Adds the state and choice labels to mdp (once; not thread-safe).
  void label_mdp() {
    if (!mdp || mdp_labelled) return;
    mdp::ExplicitMdp& m = *mdp;
    std::vector<std::string> states(m.num_states()), choices(m.num_choices());
    bool any = false;
    for (mdp::StateId s = 0; s < m.num_states(); ++s) {
      states[s] = model->state_label(mdp_ids[s]);
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
        choices[k] = model->known_action_label(mdp_ids[s], static_cast<std::size_t>(k - m.state_begin[s]));
        any = any || !choices[k].empty();
      }
    }
    m.state_labels = std::move(states);
    if (any) m.choice_labels = std::move(choices);
    mdp_labelled = true;
  }
  std::unique_ptr<mdp::PreparedMdp> prepared;  // gamma-independent analyses of mdp, for sweeps
  std::size_t explicit_failed_at = 0;  // the largest limit the reachable space exceeded
  std::string explicit_failure;        // why the last explicit build failed
  mdp::StopReason explicit_failure_by = mdp::StopReason::StateLimit;  // the budget it ran out of
  Timings setup;
  std::map<double, mdp::Heuristic> heuristics;  // per gamma (their caches persist across solves)
  mdp::Heuristic replan_heuristic;  // GroundModel::replan_heuristic(), for the replanning base policy (on first use)
  mdp::Heuristic replan_likely_heuristic;  // GroundModel::replan_heuristic(ratio), its likely-outcome phase
  double replan_likely_ratio = -1;         //   and that ratio
  /// Sets the replanner's guides in @p so (unless it has its own) from the model.
  void set_replan_guides(mdp::SearchOptions& so) {
    if (!so.replan_heuristic) {
      if (!replan_heuristic) replan_heuristic = model->replan_heuristic();
      so.replan_heuristic = &replan_heuristic;
    }
    if (so.replan_likely_ratio > 0 && !so.replan_likely_heuristic) {
      if (!replan_likely_heuristic || replan_likely_ratio != so.replan_likely_ratio) {
        replan_likely_heuristic = model->replan_heuristic(so.replan_likely_ratio);
        replan_likely_ratio = so.replan_likely_ratio;
      }
      so.replan_likely_heuristic = &replan_likely_heuristic;
    }
  }
  std::vector<std::pair<mdp::StateId, double>> last_search_lower;  // of the last completed search
};

Planner::Planner(ParsedTask task, PlannerOptions options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->task = std::move(task);
  impl_->options = std::move(options);
  const auto t0 = Clock::now();
  GroundOptions go = impl_->options.ground;  // a search budget also bounds grounding
  if (go.time_limit_s == 0 && impl_->options.method != SolveMethod::Explicit)
    go.time_limit_s = impl_->options.search.time_limit_s;
  impl_->model = ground(impl_->task, go);
  impl_->setup.ground_s = seconds_since(t0);
}

Planner Planner::from_files(const std::vector<std::string>& paths, PlannerOptions options) {
  options.validate();
  // One limit covers reading and grounding: the grounding budget (or the search budget that
  // grounding gets, as in the constructor) bounds reading too, and grounding counts its time.
  double limit = options.ground.time_limit_s;
  if (limit == 0 && options.method != SolveMethod::Explicit) limit = options.search.time_limit_s;
  ParseOptions po = options.parse;
  if (po.time_limit_s == 0) po.time_limit_s = limit;
  const auto t0 = Clock::now();
  ParsedTask task = parse_files(paths, po);
  const double parse_s = seconds_since(t0);
  if (options.parse.time_limit_s == 0 && limit > 0) {
    options.ground.time_limit_s = limit;
    options.ground.time_spent_s += parse_s;
  }
  Planner p(std::move(task), std::move(options));
  p.impl_->setup.parse_s = parse_s;
  return p;
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

void Planner::set_solve_options(const mdp::SolveOptions& options) {
  options.validate();
  impl_->options.solve = options;
}

void Planner::set_interrupt(std::function<void()> check) { impl_->options.solve.interrupt = std::move(check); }

void Planner::set_method(SolveMethod method) { impl_->options.method = method; }

void Planner::set_search_options(const mdp::SearchOptions& options) {
  options.validate();
  impl_->options.search = options;
}

void Planner::set_build_progress(std::function<void(const mdp::BuildProgress&)> progress, double interval_s) {
  if (!(interval_s > 0)) throw std::invalid_argument("build progress interval must be > 0 seconds");
  impl_->options.build_progress = std::move(progress);
  impl_->options.build_progress_interval_s = interval_s;
}

const ParsedTask& Planner::task() const { return impl_->task; }
const PlannerOptions& Planner::options() const { return impl_->options; }
GroundModel& Planner::model() { return *impl_->model; }
const Timings& Planner::setup_timings() const { return impl_->setup; }

const mdp::ExplicitMdp* Planner::explicit_mdp() {
  const mdp::ExplicitMdp* m = explicit_within(impl_->options.ground.state_limit);
  impl_->label_mdp();
  return m;
}

const mdp::ExplicitMdp* Planner::explicit_within(std::size_t limit) {
  limit = std::min(limit, impl_->options.ground.state_limit);
  if (!impl_->mdp && limit > impl_->explicit_failed_at) {
    const auto t0 = Clock::now();
    mdp::BuildLimits bl;
    bl.memory_bytes = impl_->options.explicit_memory_bytes;
    bl.time_limit_s = impl_->options.search.time_limit_s;
    bl.progress = impl_->options.build_progress;
    bl.progress_interval_s = impl_->options.build_progress_interval_s;
    try {
      impl_->mdp = mdp::build_explicit(*impl_->model, limit, false, &impl_->mdp_ids, bl);
      impl_->mdp_labelled = false;
    } catch (const mdp::ModelTooLarge& e) {
      impl_->mdp.reset();
      impl_->explicit_failed_at = std::min(limit, e.limit());  // any larger limit fails the same way
      impl_->explicit_failure = e.what();
      impl_->explicit_failure_by = e.stopped_by();
    } catch (const mdp::StateLimitExceeded& e) {
      impl_->mdp.reset();
      impl_->explicit_failed_at = limit;  // more than `limit` reachable states
      impl_->explicit_failure = e.what();
      impl_->explicit_failure_by = e.stopped_by();
    }
    impl_->setup.ground_s += seconds_since(t0);
  }
  return impl_->mdp ? &*impl_->mdp : nullptr;
}

namespace {

/// Solves one gamma on an explicit MDP. Thread-safe: reads only the (const) model.
/// @p warm: a solve of the same model at a gamma >= so.gamma (or null); @p raw receives the
/// solver's result for warm-starting the next, smaller gamma. With a warm start, the warm policy
/// is first checked for optimality at so.gamma on the states it reaches (mdp::certify_policy, a
/// sound bracket within epsilon there); only if that fails is the gamma solved.
PlanResult solve_on_explicit(const mdp::PreparedMdp& pm, const mdp::SolveOptions& so, std::size_t max_plan_length,
                             const ChoiceLabeler* labeler, const mdp::SolveResult* warm = nullptr,
                             mdp::SolveResult* raw = nullptr) {
  const mdp::ExplicitMdp& m = pm.model();
  PlanResult out;
  out.gamma = so.gamma;
  const auto t0 = Clock::now();
  mdp::SolveResult local;
  mdp::SolveResult& r = raw ? *raw : local;
  if (!warm || !mdp::certify_policy(pm, so, *warm, r)) r = mdp::solve(pm, so, warm);
  out.explicit_model = true;
  out.states = m.num_states();
  out.actions = m.num_choices();
  out.transitions = m.num_transitions();
  out.feasible = r.feasible;
  out.message = r.message;
  out.min_feasible_gamma = r.min_feasible_gamma;
  copy_value_figures(r, out);
  // Stopped by its sweep or time limit with a finite bracket: the policy's figures are exact,
  // the optimum is only bracketed (an undecided stop is infeasible, see solve()).
  out.stopped_by = r.stopped_by;
  const bool stopped = r.stopped_by != mdp::StopReason::None;
  if (stopped) out.status = r.feasible ? mdp::SearchStatus::Bounded : mdp::SearchStatus::Unevaluated;  // else undecided
  if (r.feasible) {
    extract_chain(m, r.policy, out.chain, out.chain_states, labeler);
    out.plan = nominal_plan(out.chain, max_plan_length);
  }
  out.timings.solve_s = seconds_since(t0);
  return out;
}

}  // namespace

const mdp::ExplicitMdp* Planner::model_for_solving(bool several_gammas) {
  const auto& opt = impl_->options;
  if (opt.method == SolveMethod::Search) return nullptr;
  if (opt.method == SolveMethod::Explicit) {
    const mdp::ExplicitMdp* m = explicit_within(opt.ground.state_limit);
    if (!m) throw mdp::ModelTooLarge(impl_->explicit_failure, impl_->explicit_failed_at, impl_->explicit_failure_by);
    return m;
  }
  // Auto. Search needs penalty-mode dead ends and an admissible heuristic.
  if (impl_->mdp) return &*impl_->mdp;
  if (!search_applicable()) {
    // Neither search (it needs penalty dead ends and non-negative costs) nor the explicit MDP.
    if (const mdp::ExplicitMdp* m = explicit_within(opt.ground.state_limit)) return m;
    throw mdp::ModelTooLarge(impl_->explicit_failure + " (heuristic search does not apply: " +
                                 (opt.solve.dead_ends != mdp::DeadEndMode::Penalty ? "max-probability dead ends"
                                                                                  : "negative costs") + ")",
                             impl_->explicit_failed_at, impl_->explicit_failure_by);
  }
  return several_gammas ? explicit_within(opt.auto_explicit_limit) : nullptr;
}

bool Planner::search_applicable() const {
  const auto& opt = impl_->options;
  if (opt.solve.dead_ends != mdp::DeadEndMode::Penalty) return false;
  const bool admissible_needed = opt.heuristic == HeuristicKind::HMax || opt.heuristic == HeuristicKind::LmCut;
  return !(admissible_needed && impl_->model->stats().negative_costs);
}

namespace {
/// The prepared form of the planner's explicit MDP @p m, made on first use (not thread-safe:
/// callers make it before spreading solves over threads).
const mdp::PreparedMdp& prepared_of(Planner::Impl& impl, const mdp::ExplicitMdp& m) {
  if (!impl.prepared || &impl.prepared->model() != &m) impl.prepared = std::make_unique<mdp::PreparedMdp>(m);
  return *impl.prepared;
}
}  // namespace

PlanResult Planner::solve(double gamma) {
  auto& opt = impl_->options;
  mdp::SolveOptions so = opt.solve;
  so.gamma = gamma;
  so.validate();
  auto on_explicit = [&](const mdp::ExplicitMdp& m) {
    PlanResult out;
    try {
      out = solve_on_explicit(prepared_of(*impl_, m), so, opt.max_plan_length, &impl_->labeler);
    } catch (const std::invalid_argument&) {
      // The solver's errors name states and choices by their labels: add them, solve again.
      if (impl_->mdp_labelled) throw;
      impl_->label_mdp();
      out = solve_on_explicit(prepared_of(*impl_, m), so, opt.max_plan_length, &impl_->labeler);
    }
    const double solve_s = out.timings.solve_s;
    out.timings = impl_->setup;
    out.timings.solve_s = solve_s;
    return out;
  };
  const bool automatic = opt.method == SolveMethod::Auto;
  const mdp::ExplicitMdp* explicit_model = nullptr;
  try {
    explicit_model = model_for_solving(false);
  } catch (const mdp::StateLimitExceeded& e) {
    // Auto, negative costs (no admissible heuristic, so no search) and no explicit model: with
    // anytime rollouts, an estimated replanning policy rather than nothing.
    const auto& so_ = opt.search;
    if (!(automatic && opt.solve.dead_ends == mdp::DeadEndMode::Penalty && impl_->model->stats().negative_costs &&
          so_.anytime && so_.rollouts > 0 && so_.replan))
      throw;
    return solve_by_replanning(so, e.what(), e.stopped_by());
  }
  if (explicit_model) return on_explicit(*explicit_model);
  PlanResult out;
  try {
    out = solve_by_search(so);
  } catch (const mdp::StateLimitExceeded&) {
    if (!automatic) throw;
    const mdp::ExplicitMdp* m = explicit_within(opt.ground.state_limit);  // search exhausted: the full limit
    if (!m) throw;
    return on_explicit(*m);
  }
  // Search cannot tell the smallest feasible gamma; the explicit solver can, where it fits.
  if (automatic && !out.feasible)
    if (const mdp::ExplicitMdp* m = explicit_within(opt.auto_explicit_limit)) return on_explicit(*m);
  return out;
}

namespace {
/// The figures a search result and a plan result share (a search's plan: no explicit model).
void copy_search_figures(const mdp::SearchResult& r, PlanResult& out) {
  out.explicit_model = false;
  out.status = r.status;
  out.estimate = r.estimate;
  out.undetermined_chain_states = r.undetermined_chain_states;
  out.states = r.states_generated;
  copy_value_figures(r, out);
  out.chain = r.chain;
  out.chain_states = r.chain_states;
}
}  // namespace

PlanResult Planner::solve_by_search(const mdp::SolveOptions& so) {
  auto& opt = impl_->options;
  PlanResult out;
  out.gamma = so.gamma;
  out.timings = impl_->setup;
  const auto t0 = Clock::now();
  auto hit = impl_->heuristics.find(so.gamma);
  if (hit == impl_->heuristics.end())
    hit = impl_->heuristics.emplace(so.gamma, impl_->model->heuristic(opt.heuristic, so.gamma)).first;
  mdp::SearchOptions search_options = opt.search;
  if (search_options.anytime && search_options.replan) {
    // The replanning base policy of anytime stops is guided by FF counting actions (the relaxed
    // plan's length; not admissible, which a greedy best-first search does not need), its
    // likely-outcome phase by FF on that determinization's relaxation.
    impl_->set_replan_guides(search_options);
  }
  // The time limit covers the heuristic's construction too (relaxing ippc2008
  // rectangle-tireworld p15's 13M ground actions takes 3 s).
  search_options.time_spent_s += seconds_since(t0);
  const mdp::SearchResult r = mdp::search(*impl_->model, hit->second, so, search_options);
  impl_->last_search_lower = r.lower_values;
  copy_search_figures(r, out);
  out.stopped_by = r.stopped_by;
  out.actions = r.states_expanded;
  out.transitions = static_cast<std::size_t>(r.transition_updates);
  out.feasible = r.feasible;
  out.message = r.message;
  if (out.feasible) out.plan = nominal_plan(out.chain, opt.max_plan_length);
  out.timings.solve_s = seconds_since(t0);
  return out;
}

PlanResult Planner::solve_by_replanning(const mdp::SolveOptions& so, const std::string& why, mdp::StopReason why_by) {
  auto& opt = impl_->options;
  PlanResult out;
  out.gamma = so.gamma;
  out.timings = impl_->setup;
  const auto t0 = Clock::now();
  mdp::SearchOptions search_options = opt.search;
  impl_->set_replan_guides(search_options);
  const mdp::SearchResult r = mdp::estimate_by_replanning(*impl_->model, *search_options.replan_heuristic, so, search_options);
  copy_search_figures(r, out);
  out.stopped_by = why_by;
  out.actions = 0;
  out.feasible = true;
  out.message = "not solved: " + why + "; " + r.message;
  out.plan = nominal_plan(out.chain, opt.max_plan_length);
  out.timings.solve_s = seconds_since(t0);
  return out;
}

std::vector<PlanResult> Planner::solve_all(const std::vector<double>& gammas) {
  auto& opt = impl_->options;
  for (const double g : gammas) {
    mdp::SolveOptions so = opt.solve;
    so.gamma = g;
    so.validate();
  }
  std::vector<PlanResult> results(gammas.size());
  const mdp::ExplicitMdp* m = model_for_solving(true);
  if (!m) {
    // Search mutates the implicit model: one gamma after another, largest first, each search
    // starting from the lower bounds of those before it (SearchOptions::lower_floor: a lower
    // bound at gamma' >= gamma is one at gamma), so that a sweep does not evaluate the
    // heuristic again on the states earlier searches have already bounded.
    std::vector<std::size_t> order(gammas.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gammas[a] > gammas[b]; });
    std::vector<double> floor;
    struct Restore {
      mdp::SearchOptions& so;
      ~Restore() { so.lower_floor = nullptr; }
    } restore{impl_->options.search};
    for (const std::size_t i : order) {
      if (opt.solve.interrupt) opt.solve.interrupt();
      impl_->last_search_lower.clear();
      impl_->options.search.lower_floor = floor.empty() ? nullptr : &floor;
      results[i] = solve(gammas[i]);
      impl_->options.search.lower_floor = nullptr;
      if (results[i].explicit_model) continue;
      for (const auto& [s, v] : impl_->last_search_lower) {
        if (s >= floor.size()) floor.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
        if (!(floor[s] >= v)) floor[s] = v;
      }
    }
    return results;
  }
  // Explicit solves only read the model: spread them over the cores. The gammas are cut into
  // fixed chunks of consecutive values (in descending order); within a chunk each solve is
  // warm-started from the previous, larger gamma. The chunking depends only on the gammas, so
  // the results do not depend on the number of threads or on scheduling.
  // Chunks of at least 8 and at most 4 chunks: warm chains are long (most gammas are then only
  // certified, see solve_on_explicit, instead of solved) and up to 4 threads still share the work.
  const std::size_t n_all = gammas.size();
  const std::size_t kChunk = std::max<std::size_t>(8, (n_all + 3) / 4);
  const std::size_t n = gammas.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gammas[a] > gammas[b]; });
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(opt.threads == 0 ? std::thread::hardware_concurrency() : opt.threads, chunks));
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(threads);
  // Once one thread has failed (or its interrupt threw), the others end their solves too.
  struct Cancelled {};
  std::atomic<bool> cancelled{false};
  const mdp::PreparedMdp& pm = prepared_of(*impl_, *m);  // before the threads start
  auto work = [&](std::size_t t) {
    try {
      // The caller's interrupt runs on the calling thread (t = 0) only: it may need that thread
      // (Python's signal handlers run only on the main thread).
      mdp::SolveOptions base = opt.solve;
      base.interrupt = [&, t] {
        if (cancelled.load(std::memory_order_relaxed)) throw Cancelled{};
        if (t == 0 && opt.solve.interrupt) opt.solve.interrupt();
      };
      mdp::SolveResult prev, cur;
      for (std::size_t c = next++; c < chunks; c = next++) {
        bool have_prev = false;
        for (std::size_t j = c * kChunk; j < std::min(n, (c + 1) * kChunk); ++j) {
          const std::size_t i = order[j];
          base.interrupt();  // also between gammas: a warm-started gamma is often only certified
          mdp::SolveOptions so = base;
          so.gamma = gammas[i];
          results[i] = solve_on_explicit(pm, so, opt.max_plan_length, &impl_->labeler, have_prev ? &prev : nullptr, &cur);
          std::swap(prev, cur);
          have_prev = true;
        }
      }
    } catch (...) {
      errors[t] = std::current_exception();
      next = chunks;
      cancelled = true;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors) {
    if (!e) continue;
    try {
      std::rethrow_exception(e);
    } catch (const Cancelled&) {
      continue;  // ended because another thread failed: that thread's error is the one to report
    } catch (const std::invalid_argument&) {
      // The solver's errors name states and choices by their labels: add them, solve again.
      if (impl_->mdp_labelled) throw;
      impl_->label_mdp();
      return solve_all(gammas);
    }
  }
  return results;
}

SweepResult Planner::sweep(const std::vector<double>& gammas) {
  SweepResult out;
  out.timings = impl_->setup;
  std::map<std::vector<std::pair<mdp::StateId, std::string>>, std::size_t> by_signature;
  const mdp::SolveOptions base = impl_->options.solve;
  auto opt_tolerance = [&](double v) { return base.epsilon * std::max(1.0, std::abs(v)); };
  auto chain_certainty_equivalent = [&](const mdp::ExplicitMdp& chain, double g) {
    mdp::Policy pol(chain.num_states(), -1);
    for (mdp::StateId i = 0; i < chain.num_states(); ++i)
      if (chain.num_choices(i) > 0) pol[i] = 0;
    mdp::SolveOptions so = base;
    so.gamma = g;
    return mdp::evaluate_policy(chain, pol, g, so).certainty_equivalent;
  };
  std::vector<double> sorted = gammas;
  std::sort(sorted.begin(), sorted.end());
  const auto t0 = Clock::now();
  // Anytime incumbents are not candidates (see the header): solve with anytime off.
  struct AnytimeOff {
    mdp::SearchOptions& so;
    bool was;
    ~AnytimeOff() { so.anytime = was; }
  } anytime_off{impl_->options.search, impl_->options.search.anytime};
  impl_->options.search.anytime = false;
  std::vector<PlanResult> results = solve_all(sorted);
  out.timings.solve_s = seconds_since(t0);
  for (std::size_t gi = 0; gi < sorted.size(); ++gi) {
    PlanResult& r = results[gi];
    const double g = sorted[gi];
    if (!r.feasible) {
      out.infeasible_gammas.push_back(g);
      continue;
    }
    std::vector<std::pair<mdp::StateId, std::string>> sig;
    for (std::size_t i = 0; i < r.chain.num_states(); ++i) {
      if (r.chain.num_choices(static_cast<mdp::StateId>(i)) == 0) continue;
      const auto k = r.chain.state_begin[i];
      sig.emplace_back(r.chain_states[i], r.chain.choice_labels.empty() ? std::string() : r.chain.choice_labels[k]);
    }
    std::sort(sig.begin(), sig.end());
    auto it = by_signature.find(sig);
    if (it == by_signature.end()) {
      // Not seen before. If an existing candidate is optimal at g as well (its certainty
      // equivalent, evaluated exactly, lies within the solver's tolerance of the optimum), g
      // belongs to it: the new policy only broke a tie differently (e.g. visiting equivalent
      // waypoints in another order), which is not a distinct plan.
      const double tol = opt_tolerance(r.upper_bound);
      std::size_t match = out.candidates.size();
      for (std::size_t ci = 0; ci < out.candidates.size() && match == out.candidates.size(); ++ci) {
        const double ce = chain_certainty_equivalent(out.candidates[ci].chain, g);
        if (ce <= r.upper_bound + tol) {
          match = ci;
          r.certainty_equivalent = ce;
        }
      }
      if (match < out.candidates.size()) {
        out.candidates[match].gammas.push_back(g);
        out.candidates[match].certainty_equivalents.push_back(r.certainty_equivalent);
        continue;
      }
      CandidatePlan c;
      c.plan = std::move(r.plan);
      c.goal_probability = r.goal_probability;
      c.expected_cost = r.expected_cost;
      c.cost_variance = r.cost_variance;
      c.policy_states = r.chain.num_states();
      c.signature = sig;
      c.chain = std::move(r.chain);
      c.explicit_model = r.explicit_model;
      by_signature.emplace(std::move(sig), out.candidates.size());
      out.candidates.push_back(std::move(c));
      it = by_signature.find(out.candidates.back().signature);
    }
    auto& c = out.candidates[it->second];
    c.gammas.push_back(g);
    c.certainty_equivalents.push_back(r.certainty_equivalent);
  }
  std::stable_sort(out.candidates.begin(), out.candidates.end(), [](const CandidatePlan& a, const CandidatePlan& b) {
    if (a.expected_cost != b.expected_cost) return a.expected_cost < b.expected_cost;
    if (a.goal_probability != b.goal_probability) return a.goal_probability > b.goal_probability;
    return a.plan.size() < b.plan.size();
  });
  for (std::size_t i = 0; i < out.candidates.size(); ++i) out.candidates[i].id = "P" + std::to_string(i + 1);
  return out;
}

}  // namespace riskplan::ppddl
