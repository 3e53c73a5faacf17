#pragma once
// PPDDL-ground models as fixtures of the search tests: the paper's seed problems
// (data/seed-ppddl), grounded by riskplan::ppddl and searched with its LM-cut heuristic as the
// Planner searches them (the same heuristic and replanning guides; the test executable links
// riskplan::ppddl for this). The tests then call mdp::search itself.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "riskplan/mdp/search.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::mdp::testing {

/// The domain and problem files of seed problem @p name (e.g. "40states").
inline std::vector<std::string> seed_files(const std::string& name) {
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/" + name;
  return {d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"};
}

/// A seed problem grounded with the default options.
inline std::unique_ptr<ppddl::GroundModel> ground_seed(const std::string& name) {
  return ppddl::ground(ppddl::parse_files(seed_files(name)));
}

/// mdp::search on @p model with its LM-cut heuristic at opt.gamma; with SearchOptions::anytime
/// and replan, the replanner guided as the Planner guides it (FF counting actions, and FF on the
/// likely-outcome determinization for its first phase).
inline SearchResult search_lmcut(ppddl::GroundModel& model, const SolveOptions& opt, SearchOptions so) {
  const Heuristic h = model.heuristic(ppddl::HeuristicKind::LmCut, opt.gamma);
  Heuristic replan, likely;
  if (so.anytime && so.replan) {
    replan = model.replan_heuristic();
    so.replan_heuristic = &replan;
    if (so.replan_likely_ratio > 0) {
      likely = model.replan_heuristic(so.replan_likely_ratio);
      so.replan_likely_heuristic = &likely;
    }
  }
  return search(model, h, opt, so);
}

/// The nominal action sequence of a search result (as the Planner reads it from the chain):
/// from the initial state, the most likely outcome that leads to a state not yet visited, until
/// the goal, a dead end or a loop.
inline std::vector<std::string> nominal_plan(const SearchResult& r) {
  const ExplicitMdp& chain = r.chain;
  std::vector<std::string> plan;
  if (chain.num_states() == 0) return plan;
  std::vector<char> visited(chain.num_states(), 0);
  StateId s = chain.initial;
  for (;;) {
    visited[s] = 1;
    if (chain.is_goal(s) || chain.num_choices(s) == 0) break;
    const auto k = chain.state_begin[s];
    plan.push_back(chain.choice_labels.empty() ? std::string() : chain.choice_labels[k]);
    double best_p = -1.0;
    std::int64_t best = -1;
    for (auto t = chain.choice_begin[k]; t < chain.choice_begin[k + 1]; ++t)
      if (!visited[chain.target[t]] && chain.probability[t] > best_p) {
        best_p = chain.probability[t];
        best = chain.target[t];
      }
    if (best < 0) break;
    s = static_cast<StateId>(best);
  }
  return plan;
}

}  // namespace riskplan::mdp::testing
