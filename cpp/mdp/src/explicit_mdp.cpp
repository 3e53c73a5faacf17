#include "riskplan/mdp/explicit_mdp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace riskplan::mdp {

StateId ExplicitMdp::add_state(bool is_goal_state) {
  const auto id = static_cast<StateId>(goal.size());
  goal.push_back(is_goal_state ? 1 : 0);
  state_begin.push_back(state_begin.back());
  return id;
}

void ExplicitMdp::add_choice(const std::vector<Outcome>& outcomes, std::string label) {
  if (goal.empty()) throw std::logic_error("ExplicitMdp::add_choice: no state added yet");
  for (const auto& o : outcomes) {
    target.push_back(o.target);
    probability.push_back(o.probability);
    cost.push_back(o.cost);
  }
  choice_begin.push_back(target.size());
  state_begin.back() += 1;
  if (!label.empty() || !choice_labels.empty()) {
    choice_labels.resize(num_choices() - 1);
    choice_labels.push_back(std::move(label));
  }
}

void ExplicitMdp::validate() const {
  const std::size_t n = num_states();
  auto fail = [](const std::string& what) { throw std::invalid_argument("ExplicitMdp: " + what); };
  if (state_begin.size() != n + 1) fail("state_begin must have num_states()+1 entries");
  if (state_begin.front() != 0 || state_begin.back() != num_choices()) fail("state_begin must span all choices");
  if (choice_begin.front() != 0 || choice_begin.back() != target.size()) fail("choice_begin must span all transitions");
  if (probability.size() != target.size() || cost.size() != target.size())
    fail("target, probability and cost must have equal length");
  if (n > 0 && initial >= n) fail("initial state " + std::to_string(initial) + " out of range");
  if (!choice_labels.empty() && choice_labels.size() != num_choices()) fail("choice_labels must have one entry per choice");
  if (!state_labels.empty() && state_labels.size() != n) fail("state_labels must have one entry per state");
  for (std::size_t s = 0; s < n; ++s) {
    if (state_begin[s] > state_begin[s + 1]) fail("state_begin not monotone at state " + std::to_string(s));
    if (goal[s] && state_begin[s + 1] != state_begin[s]) fail("goal state " + std::to_string(s) + " has choices");
  }
  for (std::size_t k = 0; k < num_choices(); ++k) {
    if (choice_begin[k] >= choice_begin[k + 1]) fail("choice " + std::to_string(k) + " has no transitions");
    if (choice_begin[k + 1] > target.size())
      fail("choice_begin of choice " + std::to_string(k) + " lies beyond the " + std::to_string(target.size()) + " transitions");
    double sum = 0.0;
    for (auto t = choice_begin[k]; t < choice_begin[k + 1]; ++t) {
      if (target[t] >= n) fail("transition " + std::to_string(t) + " targets a state out of range");
      if (!(probability[t] > 0.0 && probability[t] <= 1.0)) fail("transition " + std::to_string(t) + " has probability outside (0, 1]");
      if (!std::isfinite(cost[t])) fail("transition " + std::to_string(t) + " has a non-finite cost");
      sum += probability[t];
    }
    if (std::abs(sum - 1.0) > 1e-9) fail("choice " + std::to_string(k) + " has probabilities summing to " + std::to_string(sum));
  }
}

}  // namespace riskplan::mdp
