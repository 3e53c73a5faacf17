// LM-cut (Helmert & Domshlak 2009) on the delete relaxation, with landmark inheritance from a
// predecessor's landmarks and incremental h_max updates after each cut.
// Part of the heuristics.cpp translation unit (included there, not compiled on its own).

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "evaluator.hpp"

namespace riskplan::ppddl::detail {
namespace {

double Evaluator::lmcut_from(mdp::StateId s, const std::uint32_t* seed, std::size_t n, LandmarkPool& pool,
                  std::vector<std::uint32_t>* ids) {
  if (s >= m_.goal_flag.size()) throw std::out_of_range("heuristic: unknown state");
  reset_charges();
  if (m_.goal_flag[s]) return 0.0;
  load(s);
  return lmcut(seed, n, &pool, ids);
}

void Evaluator::reset_charges() {
  for (auto o : lm_touched_) {
    lm_sum_[o] = 0;
    rc_[o] = base_cost_[o];
  }
  lm_touched_.clear();
}

void Evaluator::charge(std::uint32_t o, double m) {
  if (lm_sum_[o] == 0) lm_touched_.push_back(o);
  lm_sum_[o] += m;
}

double Evaluator::lmcut(const std::uint32_t* seed, std::size_t n_seed, LandmarkPool* pool, std::vector<std::uint32_t>* ids) {
  const RelaxedTask& t = *t_;
  reset_charges();
  double h = 0;
  constexpr double eps = 1e-9;
  for (std::size_t i = 0; i < n_seed; ++i) {
    const std::uint32_t id = seed[i];
    const double m = pool->cost[id];
    h += m;
    for (auto k = pool->begin[id]; k < pool->begin[id + 1]; ++k) {
      const std::uint32_t o = pool->owners[k];
      charge(o, m);
      rc_[o] -= m;
      if (rc_[o] < eps) rc_[o] = 0;
    }
    if (ids) ids->push_back(id);
  }
  // Full h_max once (propagate stops at the goal; finish so every reachable unit has its
  // pcf); after each cut only the decreases it causes are propagated (costs only go down).
  // The seeds may already cover the goal (residual h_max 0, common for landmark inheritance):
  // then no cut is needed, nor an h_max pass; a search over zero-cost units tells.
  if (n_seed > 0 && zero_cost_reaches_goal()) return h;
  const double hmax0 = propagate(rc_, false);
  if (hmax0 == kInf) return kInf;
  if (hmax0 <= eps) return h;
  finish_hmax();
  // Adds the cut in cut_ to h at its least residual cost m and charges m to its units; false
  // (h is final) when the cut is empty or costs nothing.
  auto apply_cut = [&]() {
    if (cut_.empty()) return false;
    double m = kInf;
    for (auto o : cut_) m = std::min(m, rc_[o]);
    if (!(m > 0)) return false;
    h += m;
    std::sort(cut_.begin(), cut_.end());
    cut_.erase(std::unique(cut_.begin(), cut_.end()), cut_.end());
    for (auto o : cut_) {
      charge(o, m);
      rc_[o] -= m;
      if (rc_[o] < eps) rc_[o] = 0;
    }
    if (pool && ids) ids->push_back(pool->add(m, cut_));
    return true;
  };
  for (std::size_t iter = 0; iter <= rc_.size() + 1; ++iter) {
    if (iter > 0) decrease_hmax();
    const double hmax = cost_[t.goal_fact];
    if (hmax <= eps) return h;
    // goal zone: facts from which the goal is reached through zero-cost justification edges
    std::fill(zone_.begin(), zone_.end(), 0);
    zone_[t.goal_fact] = 1;
    stack_.assign(1, t.goal_fact);
    zone_list_.assign(1, t.goal_fact);
    while (!stack_.empty()) {
      const std::uint32_t q = stack_.back();
      stack_.pop_back();
      for (std::uint32_t k = t.add_of_begin[q]; k < t.add_of_begin[q + 1]; ++k) {
        const std::uint32_t u = t.add_of[k];
        if (remaining_[u] != 0 || rc_[t.units[u].owner] > eps) continue;
        const std::uint32_t p = pcf_[u];
        if (!zone_[p]) {
          zone_[p] = 1;
          stack_.push_back(p);
          zone_list_.push_back(p);
        }
      }
    }
    // The cut: the units that add a zone fact and whose pcf is reachable from the state in
    // the justification graph (edges pcf(u) -> adds of u, over units that fired) without
    // entering the zone. Usually each candidate's pcf is shown reachable by following best
    // achievers back to a fact of the state; only when such a chain meets the zone is the
    // whole reachable set computed.
    if (cut_by_chains()) {
      if (!apply_cut()) return h;
      continue;
    }
    // facts reachable from the state without entering the zone; the cut is the set of units
    // whose pcf is reached and that add a zone fact
    std::fill(before_.begin(), before_.end(), 0);
    stack_.clear();
    for (auto f : init_)
      if (!before_[f] && !zone_[f]) before_[f] = 1, stack_.push_back(f);
    cut_.clear();
    while (!stack_.empty()) {
      const std::uint32_t p = stack_.back();
      stack_.pop_back();
      for (std::uint32_t k = t.pre_of_begin[p]; k < t.pre_of_begin[p + 1]; ++k) {
        const std::uint32_t u = t.pre_of[k];
        if (remaining_[u] != 0 || pcf_[u] != p) continue;
        const auto& unit = t.units[u];
        bool in_cut = false;
        for (std::uint32_t i = 0; i < unit.add_count; ++i) {
          const std::uint32_t q = t.add[unit.add_begin + i];
          if (zone_[q]) {
            in_cut = true;
          } else if (!before_[q]) {
            before_[q] = 1;
            stack_.push_back(q);
          }
        }
        if (in_cut) cut_.push_back(unit.owner);
      }
    }
    if (!apply_cut()) return h;  // (an empty cut cannot happen with a finite h_max > 0)
  }
  return h;
}

bool Evaluator::cut_by_chains() {
  const RelaxedTask& t = *t_;
  std::fill(reach_.begin(), reach_.end(), 0);
  for (auto f : init_)
    if (!zone_[f]) reach_[f] = 1;
  cut_.clear();
  for (const std::uint32_t q : zone_list_)
    for (std::uint32_t k = t.add_of_begin[q]; k < t.add_of_begin[q + 1]; ++k) {
      const std::uint32_t u = t.add_of[k];
      if (remaining_[u] != 0) continue;
      const std::uint32_t p = pcf_[u];
      if (zone_[p]) continue;  // not reachable avoiding the zone
      // p <- pcf(best(p)) <- ... until a fact known reachable
      chain_.clear();
      std::uint32_t x = p;
      while (!reach_[x]) {
        if (zone_[x]) return false;
        chain_.push_back(x);
        const std::uint32_t b = best_[x];
        if (b == ~std::uint32_t{0}) return false;  // (a fact of the state is marked already)
        x = pcf_[b];
        if (chain_.size() > t.num_facts) return false;  // (cannot happen: costs decrease)
      }
      for (auto y : chain_) reach_[y] = 1;
      cut_.push_back(t.units[u].owner);
    }
  return true;
}

bool Evaluator::zero_cost_reaches_goal() {
  const RelaxedTask& t = *t_;
  // remaining preconditions per unit, (re)initialised on first touch in this call (epoch)
  if (zc_stamp_.size() != t.units.size() || ++zc_epoch_ == 0) {
    zc_stamp_.assign(t.units.size(), 0);
    zc_remaining_.assign(t.units.size(), 0);
    zc_epoch_ = 1;
  }
  auto remaining = [&](std::uint32_t u) -> std::uint32_t& {
    if (zc_stamp_[u] != zc_epoch_) {
      zc_stamp_[u] = zc_epoch_;
      zc_remaining_[u] = t.units[u].pre_count;
    }
    return zc_remaining_[u];
  };
  for (auto f : init_)
    for (std::uint32_t k = t.neg_of_begin[f]; k < t.neg_of_begin[f + 1]; ++k) remaining(t.neg_of[k]) = kDisabled;
  std::fill(before_.begin(), before_.end(), 0);
  stack_.clear();
  for (auto f : init_)
    if (!before_[f]) before_[f] = 1, stack_.push_back(f);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    if (f == t.goal_fact) return true;
    for (std::uint32_t k = t.pre_of_begin[f]; k < t.pre_of_begin[f + 1]; ++k) {
      const std::uint32_t u = t.pre_of[k];
      const auto& unit = t.units[u];
      if (rc_[unit.owner] != 0) continue;
      std::uint32_t& r = remaining(u);
      if (r == 0 || --r != 0) continue;
      for (std::uint32_t i = 0; i < unit.add_count; ++i) {
        const std::uint32_t q = t.add[unit.add_begin + i];
        if (!before_[q]) before_[q] = 1, stack_.push_back(q);
      }
    }
  }
  return false;
}

void Evaluator::decrease_hmax() {
  const RelaxedTask& t = *t_;
  while (!queue_.empty()) queue_.pop();
  auto relax = [&](std::uint32_t u) {
    const auto& unit = t.units[u];
    const double nc = unit_val_[u] + rc_[unit.owner];
    for (std::uint32_t i = 0; i < unit.add_count; ++i) {
      const std::uint32_t q = t.add[unit.add_begin + i];
      if (nc < cost_[q]) {
        cost_[q] = nc;
        best_[q] = u;
        queue_.push({nc, q});
      }
    }
  };
  for (auto o : cut_)
    for (std::uint32_t k = t.units_of_begin[o]; k < t.units_of_begin[o + 1]; ++k) {
      const std::uint32_t u = t.units_of[k];
      if (remaining_[u] == 0) relax(u);
    }
  while (!queue_.empty()) {
    auto [c, f] = queue_.top();
    queue_.pop();
    if (c > cost_[f]) continue;
    for (std::uint32_t k = t.pre_of_begin[f]; k < t.pre_of_begin[f + 1]; ++k) {
      const std::uint32_t u = t.pre_of[k];
      if (remaining_[u] != 0 || pcf_[u] != f) continue;
      const auto& unit = t.units[u];
      double v = -kInf;
      std::uint32_t arg = 0;
      for (std::uint32_t i = 0; i < unit.pre_count; ++i) {
        const std::uint32_t p = t.pre[unit.pre_begin + i];
        // ties go to the larger fact index, as in the full pass (whose queue pops equal
        // costs in increasing fact order, the last one becoming the pcf)
        if (cost_[p] > v || (cost_[p] == v && p > arg)) {
          v = cost_[p];
          arg = p;
        }
      }
      if (unit.pre_count == 0) v = 0;
      if (v < unit_val_[u]) {
        unit_val_[u] = v;
        pcf_[u] = arg;
        relax(u);
      } else {
        pcf_[u] = arg;
      }
    }
  }
}

void Evaluator::finish_hmax() {
  const RelaxedTask& t = *t_;
  while (!queue_.empty()) {
    auto [c, f] = queue_.top();
    queue_.pop();
    if (c > cost_[f]) continue;
    for (std::uint32_t k = t.pre_of_begin[f]; k < t.pre_of_begin[f + 1]; ++k) {
      const std::uint32_t u = t.pre_of[k];
      if (remaining_[u] == 0) continue;
      unit_val_[u] = std::max(unit_val_[u], c);
      if (--remaining_[u] != 0) continue;
      pcf_[u] = f;
      const auto& unit = t.units[u];
      const double nc = unit_val_[u] + rc_[unit.owner];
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
}

}  // namespace
}  // namespace riskplan::ppddl::detail
