// A planning-only consumer of the installed riskplan package: solves the shipped tank-field PPDDL
// problem (riskplan::ppddl) and a two-state explicit MDP (riskplan::mdp) and checks both against
// values derived by hand.
#include <cmath>
#include <iostream>
#include <string>

#include <riskplan/mdp/explicit_mdp.hpp>
#include <riskplan/mdp/solve.hpp>
#include <riskplan/ppddl/planner.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: consumer_planning DOMAIN PROBLEM EXPECTED_COST\n";
    return 2;
  }
  try {
    auto planner = riskplan::ppddl::Planner::from_files({argv[1], argv[2]});
    const auto neutral = planner.solve(1.0);
    const double expected = std::stod(argv[3]);
    if (!neutral.feasible || std::abs(neutral.expected_cost - expected) > 1e-6) {
      std::cerr << "consumer_planning: expected cost " << neutral.expected_cost << " differs from " << expected << '\n';
      return 1;
    }
    // State 0 chooses between a sure step to the goal costing 1 and a retry costing 0.4 that
    // reaches the goal with probability 1/2 (expected cost 0.4 x 2 = 0.8); state 1 is the goal.
    riskplan::mdp::ExplicitMdp m;
    m.add_state(false);
    m.add_choice({{1, 1.0, 1.0}}, "sure");
    m.add_choice({{1, 0.5, 0.4}, {0, 0.5, 0.4}}, "retry");
    m.add_state(true);
    riskplan::mdp::SolveOptions opt;
    opt.gamma = 1.0;
    const auto r = riskplan::mdp::solve(m, opt);
    if (!r.feasible || std::abs(r.expected_cost - 0.8) > 1e-6) {
      std::cerr << "consumer_planning: explicit MDP expected cost " << r.expected_cost << " differs from 0.8\n";
      return 1;
    }
    std::cout << "tank field E[C] = " << neutral.expected_cost << ", two-state MDP E[C] = " << r.expected_cost << '\n';
  } catch (const std::exception& e) {
    std::cerr << "consumer_planning: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
