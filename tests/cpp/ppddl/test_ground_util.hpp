#pragma once
// Helpers for the grounding and heuristic tests: parse, explore an implicit model completely,
// and solve it by plain value iteration (independent of riskplan::mdp's solvers).

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "riskplan/mdp/model.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl::testing {

inline std::string data_dir() { return RISKPLAN_DATA_DIR; }

inline std::unique_ptr<GroundModel> ground_files(const std::vector<std::string>& files,
                                                 GroundOptions options = {}) {
  std::vector<std::string> paths;
  for (const auto& f : files) paths.push_back(data_dir() + "/" + f);
  return ground(parse_files(paths), options);
}

inline std::unique_ptr<GroundModel> ground_text(const std::string& domain, const std::string& problem,
                                                GroundOptions options = {}) {
  return ground(parse_sources({Source{"domain.pddl", domain}, Source{"problem.pddl", problem}}), options);
}

inline std::unique_ptr<GroundModel> seed(const std::string& size, GroundOptions options = {}) {
  return ground_files({"seed-ppddl/" + size + "/SonarAUVDomain.pddl", "seed-ppddl/" + size + "/SonarAUVProblem.pddl"},
                      options);
}

/// The complete reachable model.
struct Explored {
  std::vector<char> goal;
  std::vector<std::vector<std::vector<mdp::Outcome>>> actions;  // per state, per action
  std::vector<std::vector<std::string>> labels;
  std::size_t size() const { return goal.size(); }
};

inline Explored explore(mdp::ImplicitModel& m, std::size_t limit = 5'000'000) {
  Explored ex;
  std::vector<mdp::Outcome> out;
  m.initial_state();
  for (mdp::StateId s = 0; s < m.num_states(); ++s) {
    if (m.num_states() > limit) throw std::runtime_error("explore: state limit");
    ex.goal.push_back(m.is_goal(s));
    ex.actions.emplace_back();
    ex.labels.emplace_back();
    const std::size_t n = m.num_actions(s);
    for (std::size_t a = 0; a < n; ++a) {
      m.outcomes(s, a, out);
      ex.actions.back().push_back(out);
      ex.labels.back().push_back(m.action_label(s, a));
    }
  }
  return ex;
}

inline std::size_t count_states(mdp::ImplicitModel& m) {
  std::vector<mdp::Outcome> out;
  m.initial_state();
  for (mdp::StateId s = 0; s < m.num_states(); ++s) {
    const std::size_t n = m.num_actions(s);
    for (std::size_t a = 0; a < n; ++a) m.outcomes(s, a, out);
  }
  return m.num_states();
}

/// Maximal probability of reaching the goal, per state (value iteration from below).
inline std::vector<double> max_goal_probability(const Explored& ex, double eps = 1e-13) {
  std::vector<double> v(ex.size(), 0.0);
  for (std::size_t s = 0; s < ex.size(); ++s)
    if (ex.goal[s]) v[s] = 1.0;
  for (int it = 0; it < 1'000'000; ++it) {
    double delta = 0;
    for (std::size_t s = 0; s < ex.size(); ++s) {
      if (ex.goal[s]) continue;
      double best = 0;
      for (const auto& outs : ex.actions[s]) {
        double q = 0;
        for (const auto& o : outs) q += o.probability * v[o.target];
        best = std::max(best, q);
      }
      delta = std::max(delta, best - v[s]);
      v[s] = best;
    }
    if (delta < eps) break;
  }
  return v;
}

/// Minimal expected cost to the goal over the policies that reach it with probability 1
/// (infinity where there is none). Requires non-negative costs.
inline std::vector<double> min_expected_cost(const Explored& ex, double eps = 1e-12) {
  const double inf = std::numeric_limits<double>::infinity();
  // states from which the goal is reached almost surely (greatest fixpoint)
  std::vector<char> safe(ex.size(), 1);
  for (bool changed = true; changed;) {
    changed = false;
    // reachability of the goal with actions that stay in safe
    std::vector<char> reach(ex.size(), 0);
    for (std::size_t s = 0; s < ex.size(); ++s) reach[s] = ex.goal[s] && safe[s];
    for (bool grow = true; grow;) {
      grow = false;
      for (std::size_t s = 0; s < ex.size(); ++s) {
        if (reach[s] || !safe[s]) continue;
        for (const auto& outs : ex.actions[s]) {
          bool stays = true, hits = false;
          for (const auto& o : outs) {
            stays &= safe[o.target] != 0;
            hits |= reach[o.target] != 0;
          }
          if (stays && hits) {
            reach[s] = 1;
            grow = true;
            break;
          }
        }
      }
    }
    for (std::size_t s = 0; s < ex.size(); ++s)
      if (safe[s] && !reach[s]) safe[s] = 0, changed = true;
  }
  std::vector<double> v(ex.size(), 0.0);
  for (std::size_t s = 0; s < ex.size(); ++s)
    if (!safe[s]) v[s] = inf;
  for (int it = 0; it < 10'000'000; ++it) {
    double delta = 0;
    for (std::size_t s = 0; s < ex.size(); ++s) {
      if (ex.goal[s] || !safe[s]) continue;
      double best = inf;
      for (const auto& outs : ex.actions[s]) {
        double q = 0;
        bool ok = true;
        for (const auto& o : outs) {
          if (!safe[o.target]) ok = false;
          q += o.probability * (o.cost + v[o.target]);
        }
        if (ok) best = std::min(best, q);
      }
      delta = std::max(delta, std::abs(best - v[s]));
      v[s] = best;
    }
    if (delta < eps) break;
  }
  return v;
}

}  // namespace riskplan::ppddl::testing
