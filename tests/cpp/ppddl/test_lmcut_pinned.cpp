// Pins LM-cut values on IPPC problems: the sum of h over the first 300 states of each model (in
// the model's discovery order; relaxed dead ends counted as 1e9), as computed when every cut was
// found by a full search of the justification graph. The cut is now usually found by following
// best achievers (a full search only when such a chain meets the goal zone); the values must not
// change.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

struct Case {
  const char* files[2];
  double sum;
};

class LmCutPinned : public ::testing::TestWithParam<Case> {};

TEST_P(LmCutPinned, SumOverTheFirstStates) {
  const Case c = GetParam();
  std::vector<std::string> files;
  for (const char* f : c.files)
    if (f) files.push_back(f);
  auto m = testing::ground_files(files);
  auto h = m->heuristic(HeuristicKind::LmCut);
  double sum = 0;
  std::vector<mdp::Outcome> out;
  for (mdp::StateId s = m->initial_state(); s < m->num_states() && s < 300; ++s) {
    sum += std::min(h(s), 1e9);
    for (std::size_t a = 0; a < m->num_actions(s); ++a) m->outcomes(s, a, out);
  }
  EXPECT_NEAR(sum, c.sum, 1e-9 * std::max(1.0, c.sum)) << files.back();
}

INSTANTIATE_TEST_SUITE_P(
    Ippc, LmCutPinned,
    ::testing::Values(Case{{"ippc/ippc2006-blocksworld/domain.pddl", "ippc/ippc2006-blocksworld/p01.pddl"}, 2782.3333333333367},
                      Case{{"ippc/ippc2006-elevators/p01.pddl", nullptr}, 2588},
                      Case{{"ippc/ippc2006-zenotravel/domain.pddl", "ippc/ippc2006-zenotravel/p02.pddl"}, 18014.000000000004},
                      Case{{"ippc/ippc2006-drive/p01.pddl", nullptr}, 26000000028.134708},
                      Case{{"seed-ppddl/50states/SonarAUVDomain.pddl", "seed-ppddl/50states/SonarAUVProblem.pddl"},
                           88000018525.333603}));

}  // namespace
}  // namespace riskplan::ppddl
