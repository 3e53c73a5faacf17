#include "riskplan/mdp/build.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

namespace riskplan::mdp {

StateLimitExceeded::StateLimitExceeded(std::size_t limit, const std::string& what_to_raise)
    : std::runtime_error("more than " + std::to_string(limit) + " states are reachable (state_limit = " +
                         std::to_string(limit) + "); " + what_to_raise),
      limit_(limit) {}

namespace {

constexpr StateId kUnseen = 0xffffffffu;

/// Bytes of a string's heap storage and its object (short strings live in the object).
std::size_t string_bytes(const std::string& s) { return sizeof(std::string) + (s.size() > 15 ? s.capacity() + 1 : 0); }

template <class Choose>
ExplicitMdp explore(ImplicitModel& model, std::size_t state_limit, bool with_labels, std::vector<StateId>* model_ids,
                    Choose choose, const char* raise_hint, const BuildLimits& limits = {}) {
  ExplicitMdp out;
  const auto start = std::chrono::steady_clock::now();
  if (limits.progress && !(limits.progress_interval_s > 0))
    throw std::invalid_argument("BuildLimits.progress_interval_s must be > 0, got " +
                                std::to_string(limits.progress_interval_s));
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(limits.progress ? limits.progress_interval_s : 0.0));
  auto next_report = start + interval;
  std::vector<StateId> order;  // explicit id -> model id
  std::size_t bytes = 0;
  // Checked once per state: the model's size so far against the budgets.
  auto check_limits = [&](std::size_t states) {
    if (limits.memory_bytes > 0 && bytes > limits.memory_bytes)
      throw ModelTooLarge("the explicit model outgrows its memory budget (" + std::to_string(limits.memory_bytes >> 20) +
                              " MiB) after " + std::to_string(states) + " states and " +
                              std::to_string(out.num_transitions()) + " transitions; " + raise_hint,
                          states, StopReason::MemoryLimit);
    if ((states & 63) != 0 || !(limits.time_limit_s > 0 || limits.progress)) return;
    const auto now = std::chrono::steady_clock::now();
    if (limits.time_limit_s > 0 && std::chrono::duration<double>(now - start).count() > limits.time_limit_s)
      throw ModelTooLarge("building the explicit model exceeded its time budget (" + std::to_string(limits.time_limit_s) +
                              " s) after " + std::to_string(states) + " states; " + raise_hint,
                          states, StopReason::TimeLimit);
    if (limits.progress && now >= next_report) {
      BuildProgress p;
      p.elapsed_s = std::chrono::duration<double>(now - start).count();
      p.states_built = states;
      p.states_discovered = order.size();
      p.transitions = out.num_transitions();
      limits.progress(p);
      next_report = std::chrono::steady_clock::now() + interval;
    }
  };
  std::vector<StateId> to_explicit;  // model id -> explicit id
  auto id_of = [&](StateId s) {
    if (s >= to_explicit.size()) to_explicit.resize(static_cast<std::size_t>(s) + 1, kUnseen);
    if (to_explicit[s] == kUnseen) {
      if (order.size() >= state_limit) throw StateLimitExceeded(state_limit, raise_hint);
      to_explicit[s] = static_cast<StateId>(order.size());
      order.push_back(s);
    }
    return to_explicit[s];
  };
  id_of(model.initial_state());
  std::vector<Outcome> outs, mapped;
  bool any_choice_label = false;
  std::vector<std::string> choice_labels;
  for (std::size_t head = 0; head < order.size(); ++head) {
    check_limits(head);
    const StateId s = order[head];
    const bool goal = model.is_goal(s);
    out.add_state(goal);
    bytes += 2 * sizeof(StateId) + sizeof(std::uint64_t) + 1;  // the id maps, state_begin, goal
    if (with_labels) {
      out.state_labels.push_back(model.state_label(s));
      bytes += string_bytes(out.state_labels.back());
    }
    if (goal) continue;
    const std::size_t na = model.num_actions(s);
    choose(s, na, [&](std::size_t a) {
      model.outcomes(s, a, outs);
      mapped.clear();
      for (const auto& o : outs)
        if (o.probability > 0) mapped.push_back({id_of(o.target), o.probability, o.cost});
      out.add_choice(mapped);
      bytes += sizeof(std::uint64_t) + mapped.size() * (sizeof(StateId) + 2 * sizeof(double));
      if (with_labels) {
        choice_labels.push_back(model.action_label(s, a));
        any_choice_label = any_choice_label || !choice_labels.back().empty();
        bytes += string_bytes(choice_labels.back());
      }
    });
  }
  if (with_labels && any_choice_label) out.choice_labels = std::move(choice_labels);
  out.initial = 0;
  if (model_ids) *model_ids = std::move(order);
  return out;
}

}  // namespace

ExplicitMdp build_explicit(ImplicitModel& model, std::size_t state_limit, bool with_labels,
                           std::vector<StateId>* model_ids, const BuildLimits& limits) {
  return explore(
      model, state_limit, with_labels, model_ids,
      [](StateId, std::size_t na, const auto& add) {
        for (std::size_t a = 0; a < na; ++a) add(a);
      },
      "raise state_limit, or use heuristic search (search()) which expands only the states a good policy reaches",
      limits);
}

ExplicitMdp policy_chain(ImplicitModel& model, const std::function<int(StateId)>& policy, std::size_t state_limit,
                         std::vector<StateId>* model_ids) {
  return explore(
      model, state_limit, true, model_ids,
      [&](StateId s, std::size_t na, const auto& add) {
        const int a = policy(s);
        if (a < 0) return;
        if (static_cast<std::size_t>(a) >= na)
          throw std::invalid_argument("policy_chain: policy chose action " + std::to_string(a) + " in state " +
                                      std::to_string(s) + " which has " + std::to_string(na) + " actions");
        add(static_cast<std::size_t>(a));
      },
      "raise state_limit for the policy's Markov chain");
}

}  // namespace riskplan::mdp
