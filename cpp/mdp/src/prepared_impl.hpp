#pragma once
// PreparedMdp's state (internal): the gamma-independent analyses of a model, per dead-end mode.

#include <cstdint>
#include <mutex>
#include <vector>

#include "riskplan/mdp/graph.hpp"
#include "riskplan/mdp/solve.hpp"
#include "solve_common.hpp"

namespace riskplan::mdp {

struct PreparedMdp::Impl {
  const ExplicitMdp* m = nullptr;
  std::uint64_t fp = 0;
  std::vector<std::uint8_t> p0;
  std::vector<double> lnp;
  /// certify_policy's checks, per state: its one-outcome choices (their transition) and its
  /// other choices, both without the self-loop-only choices no proper policy uses. Built on
  /// first use: a tight loop over these instead of every choice's CSR range (about 5x fewer
  /// instructions per checked choice; the 20states sweep checks about 50k choices per gamma).
  struct CheckLists {
    std::once_flag once;
    std::vector<std::uint64_t> single_begin, single_t, multi_begin, multi_k;
  };
  mutable CheckLists checks;
  const CheckLists& check_lists() const {
    std::call_once(checks.once, [&] {
      const std::size_t n = m->num_states();
      auto& c = checks;
      c.single_begin.assign(n + 1, 0);
      c.multi_begin.assign(n + 1, 0);
      for (std::size_t st = 0; st < n; ++st) {
        for (auto k = m->state_begin[st]; k < m->state_begin[st + 1]; ++k) {
          const auto t0 = m->choice_begin[k], t1 = m->choice_begin[k + 1];
          bool self_only = true;
          for (auto t = t0; t < t1 && self_only; ++t) self_only = m->target[t] == st;
          if (self_only) continue;  // never used by a proper policy
          if (t1 == t0 + 1) c.single_t.push_back(t0);
          else c.multi_k.push_back(k);
        }
        c.single_begin[st + 1] = c.single_t.size();
        c.multi_begin[st + 1] = c.multi_k.size();
      }
    });
    return checks;
  }
  mutable solver::PreparedMode penalty, maxprob;  // built on first use
  /// The SCCs of the whole model, from the constructor's prob0 pass (detail::scc_and_prob0);
  /// the penalty mode's solve order (moved there when it is built).
  mutable SccDecomposition whole;

  const solver::PreparedMode& mode(DeadEndMode d) const {
    solver::PreparedMode& pm = d == DeadEndMode::MaxProb ? maxprob : penalty;
    std::call_once(pm.once, [&] { build(pm, d); });
    return pm;
  }
  void build(solver::PreparedMode& pm, DeadEndMode d) const;
};

}  // namespace riskplan::mdp
