// h_max, h_add and FF on the delete relaxation (Evaluator; LM-cut is in lmcut.cpp).
// Part of the heuristics.cpp translation unit (included there, not compiled on its own).

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "evaluator.hpp"

namespace riskplan::ppddl::detail {
namespace {

Evaluator::Evaluator(std::shared_ptr<const RelaxedTask> task, GroundModel::Impl& model, HeuristicKind kind, double gamma,
          bool unit_costs)
    : t_(std::move(task)), m_(model), kind_(kind) {
  cost_.resize(t_->num_facts);
  unit_val_.resize(t_->units.size());
  remaining_.resize(t_->units.size());
  pcf_.resize(t_->units.size());
  best_.resize(t_->num_facts);
  zone_.resize(t_->num_facts);
  before_.resize(t_->num_facts);
  reach_.resize(t_->num_facts);
  owner_mark_.resize(t_->owner_cost.size());
  lm_sum_.assign(t_->owner_cost.size(), 0.0);
  base_cost_ = t_->costs_for(gamma);
  if (kind == HeuristicKind::HAdd || kind == HeuristicKind::FF)
    for (auto& c : base_cost_) c = unit_costs ? 1.0 : std::max(c, 0.0);
  // The goal units and the shared-precondition units are no actions: they cost nothing.
  base_cost_[t_->goal_owner] = 0.0;
  if (t_->shared_owner != RelaxedTask::kNoOwner) base_cost_[t_->shared_owner] = 0.0;
  rc_ = base_cost_;  // LM-cut's residual costs (see reset_charges)
}

double Evaluator::operator()(mdp::StateId s) {
  if (s >= m_.goal_flag.size()) throw std::out_of_range("heuristic: unknown state");
  if (m_.goal_flag[s]) return 0.0;
  load(s);
  switch (kind_) {
    case HeuristicKind::Zero: return 0.0;
    case HeuristicKind::HMax: return propagate(base_cost_, false);
    case HeuristicKind::HAdd: return propagate(base_cost_, true);
    case HeuristicKind::FF: return ff();
    case HeuristicKind::LmCut: return lmcut(nullptr, 0, nullptr, nullptr);
  }
  return 0.0;
}

double Evaluator::ff_with_preferred(mdp::StateId s, std::vector<std::uint32_t>& preferred) {
  preferred.clear();
  if (s >= m_.goal_flag.size()) throw std::out_of_range("heuristic: unknown state");
  if (m_.goal_flag[s]) return 0.0;
  load(s);
  const double h = ff();
  if (h == kInf) return h;
  m_.compute_applicable(s);
  const std::uint32_t* app = m_.app.data() + m_.app_off[s];
  for (std::uint32_t a = 0; a < m_.app_count[s]; ++a)
    if (owner_mark_[app[a]]) preferred.push_back(a);
  return h;
}

double Evaluator::propagate(const std::vector<double>& owner_cost, bool additive) {
  const RelaxedTask& t = *t_;
  std::fill(cost_.begin(), cost_.end(), kInf);
  std::fill(best_.begin(), best_.end(), ~std::uint32_t{0});
  for (std::size_t u = 0; u < t.units.size(); ++u) {
    remaining_[u] = t.units[u].pre_count;
    unit_val_[u] = 0;
  }
  // units needing a never-deleted atom false, where it is true: never applicable again
  for (auto f : init_)
    for (std::uint32_t k = t.neg_of_begin[f]; k < t.neg_of_begin[f + 1]; ++k) remaining_[t.neg_of[k]] = kDisabled;
  while (!queue_.empty()) queue_.pop();
  for (auto f : init_) {
    cost_[f] = 0;
    queue_.push({0.0, f});
  }
  while (!queue_.empty()) {
    auto [c, f] = queue_.top();
    queue_.pop();
    if (c > cost_[f]) continue;
    if (f == t.goal_fact && !additive) break;
    for (std::uint32_t k = t.pre_of_begin[f]; k < t.pre_of_begin[f + 1]; ++k) {
      const std::uint32_t u = t.pre_of[k];
      if (remaining_[u] == 0) continue;  // (duplicate pop protection)
      unit_val_[u] = additive ? unit_val_[u] + c : std::max(unit_val_[u], c);
      if (--remaining_[u] != 0) continue;
      pcf_[u] = f;
      const auto& unit = t.units[u];
      const double nc = unit_val_[u] + owner_cost[unit.owner];
      for (std::uint32_t i = 0; i < unit.add_count; ++i) {
        const std::uint32_t q = t.add[unit.add_begin + i];
        if (nc < cost_[q]) {
          cost_[q] = nc;
          best_[q] = u;
          queue_.push({nc, q});
        }
      }
    }
  }
  return cost_[t.goal_fact];
}

double Evaluator::ff() {
  const RelaxedTask& t = *t_;
  if (propagate(base_cost_, true) == kInf) return kInf;
  std::fill(owner_mark_.begin(), owner_mark_.end(), 0);
  std::fill(zone_.begin(), zone_.end(), 0);  // facts already handled
  for (auto f : init_) zone_[f] = 1;
  double h = 0;
  stack_.assign(1, t.goal_fact);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    if (zone_[f]) continue;
    zone_[f] = 1;
    const std::uint32_t u = best_[f];
    const auto& unit = t.units[u];
    if (!owner_mark_[unit.owner]) {
      owner_mark_[unit.owner] = 1;
      h += base_cost_[unit.owner];
    }
    for (std::uint32_t i = 0; i < unit.pre_count; ++i) stack_.push_back(t.pre[unit.pre_begin + i]);
  }
  return h;
}

}  // namespace
}  // namespace riskplan::ppddl::detail
