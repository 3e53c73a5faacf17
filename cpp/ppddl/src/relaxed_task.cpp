// The delete relaxation of the all-outcome (or likely-outcome) determinization of a ground
// model: relaxed units with their preconditions and adds, the indexes the evaluations walk, the
// self-loop-aware action costs.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "relaxed_task.hpp"

namespace riskplan::ppddl {

namespace {
using detail::Dnf;

constexpr std::size_t kMaxDisjuncts = 64;
/// Marks a DNF literal as negative ("atom is false"); only used for atoms no action deletes.
constexpr std::uint32_t kNegBit = 0x80000000u;

Dnf dnf_true() { return Dnf{{}}; }

Dnf dnf_and(const Dnf& a, const Dnf& b) {
  if (a.size() * b.size() > kMaxDisjuncts) return dnf_true();  // too big: relax (drop)
  Dnf out;
  for (const auto& x : a)
    for (const auto& y : b) {
      std::vector<std::uint32_t> z(x);
      z.insert(z.end(), y.begin(), y.end());
      std::sort(z.begin(), z.end());
      z.erase(std::unique(z.begin(), z.end()), z.end());
      out.push_back(std::move(z));
    }
  return out;
}

}  // namespace

std::vector<double> RelaxedTask::costs_for(double gamma) const {
  std::vector<double> c = owner_cost;
  if (!(gamma < 1.0)) return c;
  const double lambda = -std::log(gamma);
  for (std::size_t a = 0; a < noop_probability.size(); ++a) {
    const double q = noop_probability[a], mc = min_cost[a];
    if (!(mc > 0) || !(q > 0) || c[a] == detail::kInf) continue;
    const double stay = q * std::exp(lambda * mc);
    c[a] = stay >= 1.0 ? kCostCap : std::min(kCostCap, mc + std::log((1.0 - q) / (1.0 - stay)) / lambda);
    c[a] = std::max(c[a], owner_cost[a]);  // rounding must not weaken the gamma = 1 bound
  }
  return c;
}

RelaxedTask::RelaxedTask(const GroundModel::Impl& m, double likely_ratio) : m_(m), likely_ratio_(likely_ratio) {
  const std::size_t n = m.atom_names.size();
  num_atoms = n;
  true_fact = static_cast<std::uint32_t>(n);
  goal_fact = static_cast<std::uint32_t>(n + 1);
  num_facts = n + 2;
  never_deleted.assign(n, 1);
  for (const auto& act : m.actions) mark_deletes(act.effect);
  for (std::uint32_t a = 0; a < m.actions.size(); ++a) {
    const auto& act = m.actions[a];
    // Self-loop-aware cost: outcomes of total probability q change nothing in any state, so
    // "repeat a until something changes" has expected cost E[c]/(1 - q) >= min_cost/(1 - q)
    // and reaches the other outcomes with their probabilities renormalised. Replacing a by
    // that macro action leaves every optimal expected cost unchanged, so the relaxation of the
    // macro model (cost min_cost/(1 - q)) is still a lower bound. Only for non-negative costs.
    const double q = std::min(1.0, std::max(0.0, noop(act.effect)));
    noop_probability.push_back(q);
    min_cost.push_back(act.min_cost);
    double c = act.min_cost;
    if (c > 0 && q > 0) c = q >= 1.0 - 1e-12 ? detail::kInf : c / (1.0 - q);
    owner_cost.push_back(c);
    if (act.min_cost < 0) negative = true;
    if (c == detail::kInf) continue;  // never changes the state: useless
    Dnf p = cond_dnf(m.conds[act.pre]);
    if (p.empty()) continue;
    effects(act.effect, p, a, true);
  }
  goal_owner = static_cast<std::uint32_t>(owner_cost.size());
  owner_cost.push_back(0.0);
  for (const auto& d : cond_dnf(m.conds[m.goal])) add_unit(d, {goal_fact}, goal_owner);
  share_preconditions();
  index(pre_of_begin, pre_of, true);
  units_of_begin.assign(owner_cost.size() + 1, 0);
  for (const auto& u : units) ++units_of_begin[u.owner + 1];
  for (std::size_t o = 0; o < owner_cost.size(); ++o) units_of_begin[o + 1] += units_of_begin[o];
  units_of.assign(units.size(), 0);
  {
    std::vector<std::uint32_t> fill(units_of_begin.begin(), units_of_begin.end() - 1);
    for (std::uint32_t u = 0; u < units.size(); ++u) units_of[fill[units[u].owner]++] = u;
  }
  index(add_of_begin, add_of, false);
  neg_of_begin.assign(num_facts + 1, 0);
  for (const auto& [f, u] : neg_lits_) ++neg_of_begin[f + 1];
  for (std::size_t f = 0; f < num_facts; ++f) neg_of_begin[f + 1] += neg_of_begin[f];
  neg_of.assign(neg_lits_.size(), 0);
  std::vector<std::uint32_t> fill(neg_of_begin.begin(), neg_of_begin.end() - 1);
  for (const auto& [f, u] : neg_lits_) neg_of[fill[f]++] = u;
  neg_lits_.clear();
}

bool RelaxedTask::leaf_empty(const detail::ENode& e) const {
  for (std::size_t w = 0; w < 2 * m_.W; ++w)
    if (m_.masks[e.mask_off + w] != 0) return false;
  return true;
}

void RelaxedTask::mark_deletes(std::uint32_t node) {
  const detail::ENode& e = m_.enodes[node];
  if (e.kind == detail::ENode::Leaf) {
    for (std::size_t w = 0; w < m_.W; ++w)
      for (std::uint64_t x = m_.masks[e.mask_off + m_.W + w]; x != 0; x &= x - 1)
        never_deleted[64 * w + static_cast<std::size_t>(__builtin_ctzll(x))] = 0;
    return;
  }
  for (std::uint32_t i = 0; i < e.count; ++i) mark_deletes(m_.echildren[e.begin + i]);
}

double RelaxedTask::noop(std::uint32_t node) const {
  const detail::ENode& e = m_.enodes[node];
  switch (e.kind) {
    case detail::ENode::Leaf: return leaf_empty(e) ? 1.0 : 0.0;
    case detail::ENode::When:
      return m_.conds[e.cond].always_false ? 1.0 : noop(m_.echildren[e.begin]);
    case detail::ENode::And: {
      double p = 1.0;
      for (std::uint32_t i = 0; i < e.count; ++i) p *= noop(m_.echildren[e.begin + i]);
      return p;
    }
    case detail::ENode::Prob: {
      double p = detail::q_to_double(m_.remainders[e.cond]);
      for (std::uint32_t i = 0; i < e.count; ++i)
        p += detail::q_to_double(m_.eprobs[e.begin + i]) * noop(m_.echildren[e.begin + i]);
      return p;
    }
  }
  return 0.0;
}

void RelaxedTask::add_unit(const std::vector<std::uint32_t>& p, const std::vector<std::uint32_t>& adds, std::uint32_t owner) {
  const auto ui = static_cast<std::uint32_t>(units.size());
  Unit u;
  u.pre_begin = static_cast<std::uint32_t>(pre.size());
  for (std::uint32_t f : p) {
    if (f & kNegBit) neg_lits_.emplace_back(f & ~kNegBit, ui);
    else pre.push_back(f);
  }
  if (pre.size() == u.pre_begin) pre.push_back(true_fact);
  u.pre_count = static_cast<std::uint32_t>(pre.size() - u.pre_begin);
  u.add_begin = static_cast<std::uint32_t>(add.size());
  u.add_count = static_cast<std::uint32_t>(adds.size());
  add.insert(add.end(), adds.begin(), adds.end());
  u.owner = owner;
  units.push_back(u);
}

void RelaxedTask::share_preconditions() {
  const std::size_t n = num_atoms;
  std::vector<std::uint32_t> count(n + 1, 0);
  for (const auto& u : units)
    for (std::uint32_t i = 0; i < u.pre_count; ++i)
      if (pre[u.pre_begin + i] < n) ++count[pre[u.pre_begin + i] + 1];
  for (std::size_t f = 0; f < n; ++f) count[f + 1] += count[f];
  std::vector<std::uint32_t> list(count[n]);
  {
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (std::uint32_t ui = 0; ui < units.size(); ++ui) {  // each atom's units, ascending
      const auto& u = units[ui];
      for (std::uint32_t i = 0; i < u.pre_count; ++i)
        if (pre[u.pre_begin + i] < n) list[fill[pre[u.pre_begin + i]]++] = ui;
    }
  }
  auto units_of_atom = [&](std::uint32_t f) {
    return std::make_pair(list.begin() + count[f], list.begin() + count[f + 1]);
  };
  // Group the atoms by their unit lists (hash, then exact comparison), in atom order.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  for (std::uint32_t f = 0; f < n; ++f) {
    if (count[f + 1] - count[f] < 2) continue;
    std::uint64_t h = 1469598103934665603ull;
    const auto [b, e] = units_of_atom(f);
    for (auto it = b; it != e; ++it) h = (h ^ *it) * 1099511628211ull;
    keyed.emplace_back(h, f);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::int64_t> group_of(n, -1);
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    std::vector<char> taken(j - i, 0);
    for (std::size_t a = i; a < j; ++a) {
      if (taken[a - i]) continue;
      std::vector<std::uint32_t> g{keyed[a].second};
      const auto [ab, ae] = units_of_atom(keyed[a].second);
      for (std::size_t b = a + 1; b < j; ++b) {
        const auto [bb, be] = units_of_atom(keyed[b].second);
        if (!taken[b - i] && std::equal(ab, ae, bb, be)) {
          taken[b - i] = 1;
          g.push_back(keyed[b].second);
        }
      }
      if (g.size() < 2) continue;
      std::sort(g.begin(), g.end());
      for (auto f : g) group_of[f] = static_cast<std::int64_t>(groups.size());
      groups.push_back(std::move(g));
    }
    i = j;
  }
  if (groups.empty()) return;
  // The group's fact in place of its atoms, in every unit that needs them.
  const auto first_shared = static_cast<std::uint32_t>(num_facts);
  num_facts += groups.size();
  std::vector<std::uint32_t> new_pre, stamp(groups.size(), ~std::uint32_t{0});
  new_pre.reserve(pre.size());
  for (std::uint32_t ui = 0; ui < units.size(); ++ui) {
    auto& u = units[ui];
    const auto begin = static_cast<std::uint32_t>(new_pre.size());
    for (std::uint32_t i = 0; i < u.pre_count; ++i) {
      const std::uint32_t f = pre[u.pre_begin + i];
      if (f >= n || group_of[f] < 0) {
        new_pre.push_back(f);
      } else if (stamp[static_cast<std::size_t>(group_of[f])] != ui) {
        stamp[static_cast<std::size_t>(group_of[f])] = ui;
        new_pre.push_back(first_shared + static_cast<std::uint32_t>(group_of[f]));
      }
    }
    u.pre_begin = begin;
    u.pre_count = static_cast<std::uint32_t>(new_pre.size() - begin);
  }
  pre = std::move(new_pre);
  shared_owner = static_cast<std::uint32_t>(owner_cost.size());
  owner_cost.push_back(0.0);
  for (std::size_t g = 0; g < groups.size(); ++g)
    add_unit(groups[g], {first_shared + static_cast<std::uint32_t>(g)}, shared_owner);
}

void RelaxedTask::index(std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& list, bool of_pre) {
  begin.assign(num_facts + 1, 0);
  for (const auto& u : units) {
    const std::uint32_t b = of_pre ? u.pre_begin : u.add_begin, c = of_pre ? u.pre_count : u.add_count;
    for (std::uint32_t i = 0; i < c; ++i) ++begin[(of_pre ? pre : add)[b + i] + 1];
  }
  for (std::size_t f = 0; f < num_facts; ++f) begin[f + 1] += begin[f];
  list.assign(begin[num_facts], 0);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::uint32_t ui = 0; ui < units.size(); ++ui) {
    const auto& u = units[ui];
    const std::uint32_t b = of_pre ? u.pre_begin : u.add_begin, c = of_pre ? u.pre_count : u.add_count;
    for (std::uint32_t i = 0; i < c; ++i) list[fill[(of_pre ? pre : add)[b + i]]++] = ui;
  }
}

Dnf RelaxedTask::formula_dnf(std::uint32_t node) const {
  const detail::FNode& n = m_.fnodes[node];
  switch (n.kind) {
    case detail::FNode::True: return dnf_true();
    case detail::FNode::False: return Dnf{};
    case detail::FNode::Atom: return Dnf{{n.atom}};
    case detail::FNode::Not: {
      // negative conditions are relaxed away, except on atoms no action deletes: those stay
      // true forever once true, so the condition is checked against the evaluated state
      const detail::FNode& c = m_.fnodes[m_.fchildren[n.begin]];
      if (c.kind == detail::FNode::Atom && never_deleted[c.atom]) return Dnf{{c.atom | kNegBit}};
      return dnf_true();
    }
    case detail::FNode::And: {
      Dnf d = dnf_true();
      for (std::uint32_t i = 0; i < n.count; ++i) {
        d = dnf_and(d, formula_dnf(m_.fchildren[n.begin + i]));
        if (d.empty()) return d;
      }
      return d;
    }
    case detail::FNode::Or: {
      Dnf d;
      for (std::uint32_t i = 0; i < n.count; ++i) {
        Dnf c = formula_dnf(m_.fchildren[n.begin + i]);
        for (auto& x : c) {
          if (x.empty()) return dnf_true();
          d.push_back(std::move(x));
        }
        if (d.size() > kMaxDisjuncts) return dnf_true();
      }
      return d;
    }
  }
  return dnf_true();
}

Dnf RelaxedTask::cond_dnf(const detail::Cond& c) const {
  if (c.always_false) return Dnf{};
  std::vector<std::uint32_t> lits;
  for (std::size_t w = 0; w < m_.W; ++w) {  // set bits only, in increasing order
    for (std::uint64_t x = m_.masks[c.mask_off + w]; x != 0; x &= x - 1)
      lits.push_back(static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(__builtin_ctzll(x))));
    for (std::uint64_t x = m_.masks[c.mask_off + m_.W + w]; x != 0; x &= x - 1) {
      const auto b = static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(__builtin_ctzll(x)));
      if (never_deleted[b]) lits.push_back(b | kNegBit);
    }
  }
  std::sort(lits.begin(), lits.end(), [](std::uint32_t a, std::uint32_t b) {
    return (a & ~kNegBit) != (b & ~kNegBit) ? (a & ~kNegBit) < (b & ~kNegBit) : a < b;
  });
  Dnf d;
  d.push_back(std::move(lits));
  if (c.formula >= 0) d = dnf_and(d, formula_dnf(static_cast<std::uint32_t>(c.formula)));
  return d;
}

void RelaxedTask::effects(std::uint32_t node, const Dnf& ctx, std::uint32_t owner, bool root) {
  const detail::ENode& e = m_.enodes[node];
  switch (e.kind) {
    case detail::ENode::Leaf: {
      std::vector<std::uint32_t>& adds = adds_scratch_;
      adds.clear();
      for (std::size_t w = 0; w < m_.W; ++w)
        for (std::uint64_t x = m_.masks[e.mask_off + w]; x != 0; x &= x - 1)
          adds.push_back(static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(__builtin_ctzll(x))));
      if (adds.empty()) return;
      for (const auto& d : ctx) add_unit(d, adds, owner);
      return;
    }
    case detail::ENode::When: {
      Dnf c = dnf_and(ctx, cond_dnf(m_.conds[e.cond]));
      if (c.empty()) return;
      effects(m_.echildren[e.begin], c, owner, root);
      return;
    }
    case detail::ENode::And:
      for (std::uint32_t i = 0; i < e.count; ++i) effects(m_.echildren[e.begin + i], ctx, owner, root && e.count == 1);
      return;
    case detail::ENode::Prob: {
      // The most likely branch. The implicit "no change" one (the remainder) counts too, except
      // where this node is the whole effect: then it is a retry of the action (blocksworld's
      // pick-tower succeeds 1 time in 10, zenotravel's flights 1 in 25), and the search, which
      // looks at outcomes that change the state, keeps the rare success; elsewhere it is one
      // part of the outcome (ippc2006 pitchcatch's pitch: eight independent 12-59% balls beside
      // what always happens), and the search's joint outcomes with a rare part are rare.
      double pmax = 0;
      if (likely_ratio_ > 0) {
        if (!root) pmax = detail::q_to_double(m_.remainders[e.cond]);
        for (std::uint32_t i = 0; i < e.count; ++i) pmax = std::max(pmax, detail::q_to_double(m_.eprobs[e.begin + i]));
      }
      for (std::uint32_t i = 0; i < e.count; ++i)
        if (!(detail::q_to_double(m_.eprobs[e.begin + i]) < likely_ratio_ * pmax))
          effects(m_.echildren[e.begin + i], ctx, owner, false);
      return;
    }
  }
}

}  // namespace riskplan::ppddl
