#include <cmath>
#include <stdexcept>

#include "block_builder.hpp"
#include "detail.hpp"
#include "prepared_impl.hpp"
#include "riskplan/mdp/graph.hpp"
#include "solve_steps.hpp"

namespace riskplan::mdp::solver {

std::vector<std::uint8_t> preserving_choices(const ExplicitMdp& m, const std::vector<double>& pstar) {
  std::vector<std::uint8_t> allowed(m.num_choices(), 0);
  for (std::size_t st = 0; st < m.num_states(); ++st)
    for (auto k = m.state_begin[st]; k < m.state_begin[st + 1]; ++k) {
      double q = 0;
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) q += m.probability[t] * pstar[m.target[t]];
      allowed[k] = q >= pstar[st] - 1e-9;
    }
  return allowed;
}

}  // namespace riskplan::mdp::solver

namespace riskplan::mdp {

void PreparedMdp::Impl::build(solver::PreparedMode& pm, DeadEndMode d) const {
  const ExplicitMdp& mm = *m;
  const std::size_t n = mm.num_states();
  if (d == DeadEndMode::MaxProb) pm.allowed = solver::preserving_choices(mm, solver::prob_max_internal(mm, 1e-12).lo);
  pm.fixed.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) pm.fixed[i] = mm.is_goal(static_cast<StateId>(i)) || p0[i];
  // Penalty mode: the whole model's SCCs (the prob0 states reach only prob0 states, so cutting
  // the fixed states' edges would change no other component; the plain solve does the same).
  // MaxProb: the SCCs of the P*-preserving choices.
  const SccDecomposition orig = d == DeadEndMode::Penalty
                                    ? std::move(whole)
                                    : strongly_connected_components(mm, &pm.allowed, &pm.fixed);
  if (orig.states.size() != n) throw std::logic_error("PreparedMdp: the SCC decomposition misses states");
  // The renumbered model: new id i is orig.states[i]; choices keep their order within a state.
  pm.old_of = orig.states;
  pm.new_of.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) pm.new_of[pm.old_of[i]] = static_cast<StateId>(i);
  ExplicitMdp& rm = pm.rm;
  rm.state_begin.assign(1, 0);
  rm.choice_begin.assign(1, 0);
  rm.goal.resize(n);
  rm.target.reserve(mm.num_transitions());
  rm.probability.reserve(mm.num_transitions());
  rm.cost.reserve(mm.num_transitions());
  pm.rlnp.reserve(mm.num_transitions());
  pm.rp0.resize(n);
  std::vector<std::uint8_t> rallowed;
  for (std::size_t i = 0; i < n; ++i) {
    const StateId o = pm.old_of[i];
    rm.goal[i] = mm.goal[o];
    pm.rp0[i] = p0[o];
    for (auto k = mm.state_begin[o]; k < mm.state_begin[o + 1]; ++k) {
      for (auto t = mm.choice_begin[k]; t < mm.choice_begin[k + 1]; ++t) {
        rm.target.push_back(pm.new_of[mm.target[t]]);
        rm.probability.push_back(mm.probability[t]);
        rm.cost.push_back(mm.cost[t]);
        pm.rlnp.push_back(lnp[t]);
      }
      rm.choice_begin.push_back(rm.target.size());
      if (!pm.allowed.empty()) rallowed.push_back(pm.allowed[k]);
    }
    rm.state_begin.push_back(rm.choice_begin.size() - 1);
  }
  rm.initial = pm.new_of[mm.initial];
  if (!pm.allowed.empty()) pm.allowed.swap(rallowed);
  pm.scc.begin = orig.begin;
  pm.scc.states.resize(n);
  pm.scc.component.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pm.scc.states[i] = static_cast<StateId>(i);
    pm.scc.component[i] = orig.component[pm.old_of[i]];
  }
  pm.block_of.assign(pm.scc.num_components(), detail::kNone);
  // The block structure is the same for Cost and Log.
  solver::BlockBuilder builder(rm, solver::Mode::Cost, pm.allowed.empty() ? nullptr : &pm.allowed, pm.rlnp.data());
  std::vector<StateId> members;
  for (std::size_t c = 0; c < pm.scc.num_components(); ++c) {
    // Singletons, and components of fixed states (a prob0 component is prob0 throughout), need no block.
    if (pm.scc.begin[c + 1] - pm.scc.begin[c] < 2 || pm.fixed[pm.old_of[pm.scc.begin[c]]]) continue;
    members.assign(pm.scc.states.begin() + pm.scc.begin[c], pm.scc.states.begin() + pm.scc.begin[c + 1]);
    pm.block_of[c] = static_cast<std::uint32_t>(pm.blocks.size());
    pm.blocks.emplace_back();
    builder.build(members, pm.blocks.back());
    builder.release(pm.blocks.back());
  }
}

static std::uint64_t fingerprint_of(const ExplicitMdp& m) { return solver::fingerprint(m); }

PreparedMdp::PreparedMdp(const ExplicitMdp& m) : impl_(std::make_unique<Impl>()) {
  m.validate();
  if (m.num_states() == 0) throw std::invalid_argument("PreparedMdp: the MDP has no states");
  impl_->m = &m;
  impl_->fp = ::riskplan::mdp::fingerprint_of(m);
  impl_->whole = detail::scc_and_prob0(m, impl_->p0);
  impl_->lnp.resize(m.num_transitions());
  double last_p = 0, last_lnp = 0;  // runs of equal probabilities are common
  for (std::size_t t = 0; t < m.num_transitions(); ++t) {
    if (m.probability[t] != last_p) {
      last_p = m.probability[t];
      last_lnp = std::log(last_p);
    }
    impl_->lnp[t] = last_lnp;
  }
}
PreparedMdp::~PreparedMdp() = default;
PreparedMdp::PreparedMdp(PreparedMdp&&) noexcept = default;
PreparedMdp& PreparedMdp::operator=(PreparedMdp&&) noexcept = default;
const ExplicitMdp& PreparedMdp::model() const { return *impl_->m; }
std::uint64_t PreparedMdp::fingerprint() const { return impl_->fp; }

}  // namespace riskplan::mdp
