#pragma once
// Small builders for hand-made MDPs used by the mdp tests.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/model.hpp"

namespace riskplan::mdp::testing {

/// A state description: goal flag and choices (each a list of outcomes).
struct S {
  bool goal = false;
  std::vector<std::vector<Outcome>> choices;
};

inline ExplicitMdp make(const std::vector<S>& states, StateId initial = 0) {
  ExplicitMdp m;
  for (const auto& s : states) {
    m.add_state(s.goal);
    for (const auto& c : s.choices) m.add_choice(c);
  }
  m.initial = initial;
  m.validate();
  return m;
}

/// A random MDP: n states, the last one the goal, a few dead ends, 1..3 choices of 1..3
/// outcomes, integer costs in [cmin, cmax]. Every non-goal state gets a choice moving "forward"
/// with some probability so the goal is usually reachable.
inline ExplicitMdp random_mdp(std::uint64_t seed, std::size_t n, int cmin = 0, int cmax = 5, double dead_frac = 0.1) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cost(cmin, cmax), nch(1, 3), nout(1, 3);
  std::uniform_int_distribution<std::size_t> any(0, n - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ExplicitMdp m;
  for (std::size_t s = 0; s < n; ++s) {
    const bool goal = s + 1 == n;
    m.add_state(goal);
    if (goal || (s > 0 && u(rng) < dead_frac)) continue;
    const int k = nch(rng);
    for (int c = 0; c < k; ++c) {
      const int o = nout(rng);
      std::vector<Outcome> outs;
      double rest = 1.0;
      for (int j = 0; j < o; ++j) {
        StateId t = static_cast<StateId>(j == 0 ? std::min(n - 1, s + 1 + any(rng) % 3) : any(rng));
        bool dup = false;
        for (auto& x : outs) dup = dup || x.target == t;
        if (dup) continue;
        const double p = j + 1 == o ? rest : rest * (0.3 + 0.4 * u(rng));
        outs.push_back({t, p, static_cast<double>(cost(rng))});
        rest -= p;
      }
      if (rest > 0) outs.back().probability += rest;
      m.add_choice(outs);
    }
  }
  m.initial = 0;
  m.validate();
  return m;
}

/// An ImplicitModel view of an ExplicitMdp that numbers states in discovery order (as a grounder
/// would), so model ids differ from the explicit ids; original() maps them back.
class DiscoveryView : public ImplicitModel {
 public:
  explicit DiscoveryView(const ExplicitMdp& m) : m_(m), id_(m.num_states(), kUnseen) {}
  StateId initial_state() override { return id(m_.initial); }
  bool is_goal(StateId s) override { return m_.is_goal(orig_[s]); }
  std::size_t num_actions(StateId s) override { return m_.num_choices(orig_[s]); }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    out.clear();
    const auto k = m_.state_begin[orig_[s]] + a;
    for (auto t = m_.choice_begin[k]; t < m_.choice_begin[k + 1]; ++t)
      out.push_back({id(m_.target[t]), m_.probability[t], m_.cost[t]});
  }
  std::string action_label(StateId s, std::size_t a) override { return "a" + std::to_string(a) + "@" + std::to_string(orig_[s]); }
  std::string state_label(StateId s) override { return "s" + std::to_string(orig_[s]); }
  std::size_t num_states() const override { return orig_.size(); }
  StateId original(StateId s) const { return orig_[s]; }
  StateId id(StateId o) {
    if (id_[o] == kUnseen) {
      id_[o] = static_cast<StateId>(orig_.size());
      orig_.push_back(o);
    }
    return id_[o];
  }

 private:
  static constexpr StateId kUnseen = 0xffffffffu;
  const ExplicitMdp& m_;
  std::vector<StateId> id_, orig_;
};

/// A DiscoveryView that declares @p floor as the lower bound of every transition's cost
/// (ImplicitModel::min_transition_cost).
class FlooredView : public DiscoveryView {
 public:
  FlooredView(const ExplicitMdp& m, double floor) : DiscoveryView(m), floor_(floor) {}
  double min_transition_cost() override { return floor_; }

 private:
  double floor_;
};

}  // namespace riskplan::mdp::testing
