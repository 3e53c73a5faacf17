#include "riskplan/mdp/build.hpp"

#include <string>

namespace riskplan::mdp {

StateLimitExceeded::StateLimitExceeded(std::size_t limit, const std::string& what_to_raise)
    : std::runtime_error("more than " + std::to_string(limit) + " states are reachable (state_limit = " +
                         std::to_string(limit) + "); " + what_to_raise),
      limit_(limit) {}

namespace {

constexpr StateId kUnseen = 0xffffffffu;

template <class Choose>
ExplicitMdp explore(ImplicitModel& model, std::size_t state_limit, bool with_labels, std::vector<StateId>* model_ids,
                    Choose choose, const char* raise_hint) {
  ExplicitMdp out;
  std::vector<StateId> to_explicit;  // model id -> explicit id
  std::vector<StateId> order;        // explicit id -> model id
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
    const StateId s = order[head];
    const bool goal = model.is_goal(s);
    out.add_state(goal);
    if (with_labels) out.state_labels.push_back(model.state_label(s));
    if (goal) continue;
    const std::size_t na = model.num_actions(s);
    choose(s, na, [&](std::size_t a) {
      model.outcomes(s, a, outs);
      mapped.clear();
      for (const auto& o : outs)
        if (o.probability > 0) mapped.push_back({id_of(o.target), o.probability, o.cost});
      out.add_choice(mapped);
      if (with_labels) {
        choice_labels.push_back(model.action_label(s, a));
        any_choice_label = any_choice_label || !choice_labels.back().empty();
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
                           std::vector<StateId>* model_ids) {
  return explore(
      model, state_limit, with_labels, model_ids,
      [](StateId, std::size_t na, const auto& add) {
        for (std::size_t a = 0; a < na; ++a) add(a);
      },
      "raise state_limit, or use heuristic search (search()) which expands only the states a good policy reaches");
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
