// Delete-relaxation heuristics on the all-outcome determinization: h_max, LM-cut, h_add, FF.

#include "riskplan/ppddl/heuristics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <cctype>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ground_internal.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl {

std::string to_string(HeuristicKind kind) {
  switch (kind) {
    case HeuristicKind::Zero: return "zero";
    case HeuristicKind::HMax: return "hmax";
    case HeuristicKind::LmCut: return "lmcut";
    case HeuristicKind::HAdd: return "hadd";
    case HeuristicKind::FF: return "ff";
  }
  return "unknown";
}

HeuristicKind heuristic_kind_from_string(const std::string& name) {
  std::string s;
  for (char c : name)
    if (c != '_' && c != '-') s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (s == "zero" || s == "none" || s == "0") return HeuristicKind::Zero;
  if (s == "hmax" || s == "max") return HeuristicKind::HMax;
  if (s == "lmcut") return HeuristicKind::LmCut;
  if (s == "hadd" || s == "add") return HeuristicKind::HAdd;
  if (s == "ff" || s == "hff") return HeuristicKind::FF;
  throw std::invalid_argument("unknown heuristic '" + name + "' (expected zero, hmax, lmcut, hadd or ff)");
}

bool is_admissible(HeuristicKind kind) {
  return kind == HeuristicKind::Zero || kind == HeuristicKind::HMax || kind == HeuristicKind::LmCut;
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxDisjuncts = 64;
/// Marks a DNF literal as negative ("atom is false"); only used for atoms no action deletes.
constexpr std::uint32_t kNegBit = 0x80000000u;
using Dnf = std::vector<std::vector<std::uint32_t>>;  // disjunction of conjunctions of facts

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

/// The relaxed task: facts are the state atoms plus an always-true fact and a goal fact.
class RelaxedTask {
 public:
  struct Unit {
    std::uint32_t pre_begin, pre_count, add_begin, add_count, owner;
  };
  /// Static probability of the outcomes of each action that change no atom in any state
  /// (statically empty effects), and the self-loop-aware relaxed cost min_cost / (1 - q).
  std::vector<double> noop_probability;
  std::vector<double> min_cost;  // per action: the cheapest outcome's cost
  std::size_t num_facts = 0;
  std::uint32_t true_fact = 0, goal_fact = 0;
  std::vector<Unit> units;
  std::vector<std::uint32_t> pre, add;
  std::vector<double> owner_cost;  // min outcome cost per action, then the goal units (0), then the shared-precondition units (0)
  std::vector<std::uint32_t> pre_of_begin, pre_of;  // fact -> units having it as precondition
  std::vector<std::uint32_t> units_of_begin, units_of;  // owner -> its units
  std::vector<std::uint32_t> add_of_begin, add_of;  // fact -> units adding it
  /// fact -> units that need it FALSE; only for atoms that no action ever deletes, so a unit
  /// listed here is inapplicable in every state reachable from a state where the fact is true.
  std::vector<std::uint32_t> neg_of_begin, neg_of;
  std::vector<char> never_deleted;  // per atom
  bool negative = false;
  std::size_t num_atoms = 0;  // facts [0, num_atoms) are the state's atoms
  /// Owner of the units that make shared-precondition facts (see share_preconditions): costs 0
  /// under every criterion, and is no action. kNoOwner when there are none.
  static constexpr std::uint32_t kNoOwner = ~std::uint32_t{0};
  std::uint32_t shared_owner = kNoOwner;
  std::uint32_t goal_owner = 0;  ///< owner of the goal units (cost 0, no action)

  /// Relaxed action costs for the exponential-utility criterion with risk parameter @p gamma
  /// (owner_cost itself for gamma = 1), in cost units: W(s) / lambda >= relaxed cost to go.
  /// For an action of cheapest outcome cost c whose outcomes of mass q change nothing, every
  /// log-utility value satisfies e^W(s) >= q e^{lambda c} e^W(s) + (1 - q) e^{lambda c + W(t)}
  /// for the best other outcome t, so W(s) >= W(t) + lambda c + log((1 - q) / (1 - q
  /// e^{lambda c})): the macro action costs c + log((1 - q) / (1 - q e^{lambda c})) / lambda
  /// (>= c / (1 - q), its expected-cost counterpart), and is unusable when q e^{lambda c} >= 1.
  /// Costs are capped at kCostCap so that the cost partitionings stay finite.
  std::vector<double> costs_for(double gamma) const {
    std::vector<double> c = owner_cost;
    if (!(gamma < 1.0)) return c;
    const double lambda = -std::log(gamma);
    for (std::size_t a = 0; a < noop_probability.size(); ++a) {
      const double q = noop_probability[a], mc = min_cost[a];
      if (!(mc > 0) || !(q > 0) || c[a] == kInf) continue;
      const double stay = q * std::exp(lambda * mc);
      c[a] = stay >= 1.0 ? kCostCap : std::min(kCostCap, mc + std::log((1.0 - q) / (1.0 - stay)) / lambda);
      c[a] = std::max(c[a], owner_cost[a]);  // rounding must not weaken the gamma = 1 bound
    }
    return c;
  }
  static constexpr double kCostCap = 1e12;

  /// With @p likely_ratio > 0, the relaxation of the likely-outcome determinization: each
  /// probabilistic effect keeps only its branches whose probability is at least likely_ratio
  /// times its most likely branch's (the implicit no-change branch included where the node is
  /// not the action's whole effect; GroundModel::replan_heuristic(ratio)).
  explicit RelaxedTask(const GroundModel::Impl& m, double likely_ratio = 0.0) : m_(m), likely_ratio_(likely_ratio) {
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
      if (c > 0 && q > 0) c = q >= 1.0 - 1e-12 ? kInf : c / (1.0 - q);
      owner_cost.push_back(c);
      if (act.min_cost < 0) negative = true;
      if (c == kInf) continue;  // never changes the state: useless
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

 private:
  const GroundModel::Impl& m_;
  double likely_ratio_ = 0.0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> neg_lits_;  // (fact, unit) while building
  std::vector<std::uint32_t> adds_scratch_;

  bool leaf_empty(const detail::ENode& e) const {
    for (std::size_t w = 0; w < 2 * m_.W; ++w)
      if (m_.masks[e.mask_off + w] != 0) return false;
    return true;
  }

  void mark_deletes(std::uint32_t node) {
    const detail::ENode& e = m_.enodes[node];
    if (e.kind == detail::ENode::Leaf) {
      for (std::size_t w = 0; w < m_.W; ++w)
        for (std::uint64_t x = m_.masks[e.mask_off + m_.W + w]; x != 0; x &= x - 1)
          never_deleted[64 * w + static_cast<std::size_t>(__builtin_ctzll(x))] = 0;
      return;
    }
    for (std::uint32_t i = 0; i < e.count; ++i) mark_deletes(m_.echildren[e.begin + i]);
  }

  /// Probability that the effect changes no atom whatever the state (a lower bound on the
  /// probability of a no-op outcome; independent conjuncts multiply).
  double noop(std::uint32_t node) const {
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

  void add_unit(const std::vector<std::uint32_t>& p, const std::vector<std::uint32_t>& adds, std::uint32_t owner) {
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

  /// Atoms that are preconditions of exactly the same units (two or more atoms, in two or more
  /// units; typically a universally quantified precondition such as zenotravel's "no person is
  /// boarding", twenty atoms in each of 10,752 flight units) become one fact, made by a unit of
  /// cost 0 that needs them all: each unit then counts one precondition instead of the group.
  /// h_max and h_add values are unchanged (the shared fact's cost is the max, resp. the sum, of
  /// the group's), a relaxed plan through the new unit uses the same actions, and an LM-cut cut
  /// never holds the zero-cost unit (its precondition of maximal cost lies in the goal zone
  /// whenever its fact does), so LM-cut stays a cost partitioning of the same actions. The
  /// evaluation's work on the group drops from (atoms x units) to (atoms + units).
  void share_preconditions() {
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

  void index(std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& list, bool of_pre) {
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

  Dnf formula_dnf(std::uint32_t node) const {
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

  Dnf cond_dnf(const detail::Cond& c) const {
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

  /// The units of effect @p node under the condition @p ctx. @p root: the node is the action's
  /// whole effect (its root, or the body of a root `when`).
  void effects(std::uint32_t node, const Dnf& ctx, std::uint32_t owner, bool root = false) {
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
};

namespace {

/// Disjunctive action landmarks found by LM-cut, each with the cost LM-cut's cost partitioning
/// gave it; shared by the states whose landmark sets contain them (immutable once added).
struct LandmarkPool {
  std::vector<double> cost;
  std::vector<std::uint32_t> begin{0};  // owners of landmark i: owners[begin[i], begin[i + 1])
  std::vector<std::uint32_t> owners;    // sorted within each landmark
  std::uint32_t add(double m, const std::vector<std::uint32_t>& sorted_owners) {
    cost.push_back(m);
    owners.insert(owners.end(), sorted_owners.begin(), sorted_owners.end());
    begin.push_back(static_cast<std::uint32_t>(owners.size()));
    return static_cast<std::uint32_t>(cost.size() - 1);
  }
  bool contains(std::uint32_t id, std::uint32_t owner) const {
    return std::binary_search(owners.begin() + begin[id], owners.begin() + begin[id + 1], owner);
  }
  std::size_t entries() const { return owners.size() + 2 * cost.size(); }
};

/// One heuristic evaluator with its scratch buffers.
class Evaluator {
 public:
  /// With @p unit_costs (HAdd and FF only) every action costs 1: the relaxed plan's length.
  Evaluator(std::shared_ptr<const RelaxedTask> task, GroundModel::Impl& model, HeuristicKind kind, double gamma,
            bool unit_costs = false)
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

  /// Of the last LM-cut evaluation: total cost of its landmarks that contain action @p owner.
  double landmark_cost_of(std::uint32_t owner) const { return lm_sum_[owner]; }
  HeuristicKind kind() const { return kind_; }

  double operator()(mdp::StateId s) {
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

  /// FF on @p s (kind FF), and in @p preferred the indices (ascending) of the applicable actions
  /// of s that its relaxed plan uses (helpful actions); empty for goals and relaxed dead ends.
  double ff_with_preferred(mdp::StateId s, std::vector<std::uint32_t>& preferred) {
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

  /// LM-cut on @p s starting from the landmarks @p seed[0, n) of @p pool, which must be
  /// landmarks of s whose costs form a cost partitioning (e.g. those of a predecessor that do
  /// not contain the action leading to s): the residual costs go to a fresh LM-cut, whose
  /// landmarks are added to the pool. The ids of all landmarks used (seeds first) are appended
  /// to @p ids when given. A sum of a cost partitioning, so admissible; a goal state gets 0.
  double lmcut_from(mdp::StateId s, const std::uint32_t* seed, std::size_t n, LandmarkPool& pool,
                    std::vector<std::uint32_t>* ids) {
    if (s >= m_.goal_flag.size()) throw std::out_of_range("heuristic: unknown state");
    reset_charges();
    if (m_.goal_flag[s]) return 0.0;
    load(s);
    return lmcut(seed, n, &pool, ids);
  }

 private:
  std::shared_ptr<const RelaxedTask> t_;
  GroundModel::Impl& m_;
  HeuristicKind kind_;
  std::vector<double> base_cost_, cost_, unit_val_, rc_;
  std::vector<std::uint32_t> remaining_, pcf_, best_, init_, stack_, cut_;
  std::vector<char> zone_, before_, owner_mark_;
  std::vector<double> lm_sum_;  // LM-cut: total cost of the landmarks containing each action
  std::vector<std::uint32_t> lm_touched_;
  std::vector<std::uint32_t> zc_stamp_, zc_remaining_;  // zero_cost_reaches_goal()
  std::vector<std::uint32_t> zone_list_, chain_;         // LM-cut: zone facts, a best-achiever chain
  std::vector<char> reach_;                              // LM-cut: shown reachable avoiding the zone
  std::uint32_t zc_epoch_ = 0;
  static constexpr std::uint32_t kDisabled = 0x40000000u;  // never counts down to 0
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;

  // h_max (additive == false) or h_add over the given action costs; fills cost_, pcf_ (the
  // precondition that made each unit applicable last, i.e. one of maximal cost, for h_max) and
  // best_ (cheapest achiever of each fact). Returns the cost of the goal fact.
  double propagate(const std::vector<double>& owner_cost, bool additive) {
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

  double ff() {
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

  void load(mdp::StateId s) {
    const std::uint64_t* w = m_.state(s);
    init_.clear();
    init_.push_back(t_->true_fact);
    for (std::uint32_t b = 0; b < t_->num_atoms; ++b)
      if ((w[b / 64] >> (b % 64)) & 1u) init_.push_back(b);
  }

  // Between LM-cut calls rc_ equals base_cost_ except at the owners charged (lm_touched_: every
  // owner whose rc_ a call lowers is charged, so it is listed there): restoring those is the
  // same as copying base_cost_ (thousands of owners) and much cheaper.
  void reset_charges() {
    for (auto o : lm_touched_) {
      lm_sum_[o] = 0;
      rc_[o] = base_cost_[o];
    }
    lm_touched_.clear();
  }

  void charge(std::uint32_t o, double m) {
    if (lm_sum_[o] == 0) lm_touched_.push_back(o);
    lm_sum_[o] += m;
  }

  double lmcut(const std::uint32_t* seed, std::size_t n_seed, LandmarkPool* pool, std::vector<std::uint32_t>* ids) {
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

  // Fills cut_ with the owners of the LM-cut cut (units adding a zone fact whose pcf is reachable
  // from the state avoiding the zone), deciding reachability by best-achiever chains; returns
  // false (cut_ unspecified) when some chain meets the zone, so that the caller must search.
  bool cut_by_chains() {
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

  // Whether the goal fact is reachable from the loaded state through units whose owner's residual
  // cost rc_ is exactly 0, i.e. whether h_max under rc_ is 0 (then propagate(rc_) returns 0).
  bool zero_cost_reaches_goal() {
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

  // After the costs of the owners in cut_ went down: lowers the h_max values that depend on
  // them (a Dijkstra pass over decreases only). Reachability does not change; a unit's value
  // is the max over its preconditions, so only units whose pcf fact went down are recomputed.
  void decrease_hmax() {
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

  // Continues the h_max propagation of the last propagate(rc_, false) call past the goal.
  void finish_hmax() {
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
};

}  // namespace

namespace {

/// Per-state cache around an Evaluator (states are interned, so ids are stable: solving the same
/// model again, e.g. at another gamma, never recomputes a value). For LM-cut it also keeps the
/// landmarks of each evaluated state (as ids into a shared pool, up to a memory cap) for landmark
/// inheritance (see mdp::SuccessorBoundHeuristic): every plan from a successor t of s through a,
/// prefixed with a, is a plan from s (of the macro model whose actions repeat until something
/// changes), so each landmark of s without a is hit by every plan from t. With the costs of
/// LM-cut's cost partitioning at s,
/// - h(s) - (cost of the landmarks of s containing a) is a lower bound at t (successor_bounds);
/// - those landmarks, plus an LM-cut of t on the costs they leave over, are a cost partitioning
///   at t, whose sum is the value of t (value_from): usually only a few cuts are left to find.
/// Where the model has interchangeable objects (GroundModel::canonical_key), a state symmetric
/// to one evaluated before takes that state's value (from_orbit): ippc2006 schedule's lookahead
/// values some ninety successors per state, most of them one packet's arrival or another's.
class CachedHeuristic final : public mdp::SuccessorBoundHeuristic {
 public:
  CachedHeuristic(std::shared_ptr<Evaluator> eval, GroundModel::Impl& model) : eval_(std::move(eval)), m_(model) {}

  double value(mdp::StateId s) override {
    if (s < cache_.size() && cache_[s].known) return cache_[s].h;
    if (from_orbit(s)) return cache_[s].h;
    return computed_for_orbit(compute(s, nullptr, 0));
  }

  /// Not from the orbit cache: the search evaluates a state so just before it expands it, and
  /// the expansion needs the state's own landmarks (successor_bounds), so a symmetric state's
  /// value would save no LM-cut, while the inherited landmarks make this one the tighter.
  double value_from(mdp::StateId s, mdp::StateId parent, std::size_t action) override {
    if (s < cache_.size() && cache_[s].known) return cache_[s].h;
    key_of(s);  // for computed_for_orbit
    if (eval_->kind() != HeuristicKind::LmCut || !(parent < cache_.size() && cache_[parent].has_landmarks) ||
        parent == s)
      return computed_for_orbit(compute(s, nullptr, 0));
    m_.compute_applicable(parent);
    if (action >= m_.app_count[parent]) throw std::out_of_range("heuristic: action index out of range");
    const std::uint32_t owner = m_.app[m_.app_off[parent] + action];
    const Entry& pe = cache_[parent];
    seed_.clear();
    for (std::size_t i = pe.lm_off; i < pe.lm_off + pe.lm_count; ++i)
      if (!pool_.contains(state_lms_[i], owner)) seed_.push_back(state_lms_[i]);
    return computed_for_orbit(compute(s, seed_.data(), seed_.size()));
  }

  std::size_t computed_values() const override { return computed_; }

  void successor_bounds(mdp::StateId s, std::vector<double>& bound) override {
    m_.compute_applicable(s);
    const std::size_t na = m_.app_count[s];
    bound.assign(na, 0.0);
    if (eval_->kind() != HeuristicKind::LmCut || m_.goal_flag[s]) return;
    if (!(s < cache_.size() && cache_[s].known) || (!cache_[s].has_landmarks && last_ != s)) compute(s, nullptr, 0);
    const Entry& e = cache_[s];
    const std::uint32_t* app = m_.app.data() + m_.app_off[s];
    if (last_ == s) {  // the evaluator still holds the landmark costs of s
      for (std::size_t a = 0; a < na; ++a) bound[a] = std::max(0.0, e.h - eval_->landmark_cost_of(app[a]));
      return;
    }
    sum_.resize(m_.actions.size() + 1, 0.0);
    for (std::size_t i = e.lm_off; i < e.lm_off + e.lm_count; ++i) {
      const std::uint32_t id = state_lms_[i];
      for (auto k = pool_.begin[id]; k < pool_.begin[id + 1]; ++k) sum_[pool_.owners[k]] += pool_.cost[id];
    }
    for (std::size_t a = 0; a < na; ++a) bound[a] = std::max(0.0, e.h - sum_[app[a]]);
    for (std::size_t i = e.lm_off; i < e.lm_off + e.lm_count; ++i) {
      const std::uint32_t id = state_lms_[i];
      for (auto k = pool_.begin[id]; k < pool_.begin[id + 1]; ++k) sum_[pool_.owners[k]] = 0;
    }
  }

 private:
  struct Entry {
    double h = 0;
    bool known = false, has_landmarks = false;
    std::size_t lm_off = 0, lm_count = 0;  // into state_lms_
  };
  /// Landmark storage cap (pool entries plus per-state ids); beyond it, new states keep no
  /// landmarks and their successors get a full LM-cut.
  static constexpr std::size_t kMaxLandmarkEntries = std::size_t{1} << 24;
  std::shared_ptr<Evaluator> eval_;
  GroundModel::Impl& m_;
  std::vector<Entry> cache_;
  LandmarkPool pool_;
  std::vector<std::uint32_t> state_lms_, seed_;
  std::vector<double> sum_;
  mdp::StateId last_ = ~mdp::StateId{0};  // the state whose landmark costs the evaluator holds
  // Orbit cache: the value computed for one state of each orbit of the model's symmetry
  // (GroundModel::canonical_key), keys stored one after another in orbit_words_.
  static constexpr std::size_t kMaxOrbitBytes = std::size_t{256} << 20;
  std::vector<std::uint64_t> key_, orbit_words_;
  std::vector<std::size_t> orbit_begin_{0};
  std::vector<double> orbit_h_;
  std::vector<std::uint32_t> orbit_next_;  // chain of entries with the same hash
  std::unordered_map<std::uint64_t, std::uint32_t> orbit_head_;
  bool orbits_off_ = false;
  std::size_t computed_ = 0;
  static constexpr std::uint32_t kNoOrbit = ~std::uint32_t{0};

  static std::uint64_t hash_key(const std::vector<std::uint64_t>& k) {
    std::uint64_t x = 0x9e3779b97f4a7c15ull ^ k.size();
    for (const std::uint64_t w : k) {
      x ^= w + 0x9e3779b97f4a7c15ull + (x << 6) + (x >> 2);
      x *= 0xff51afd7ed558ccdull;
    }
    return x;
  }

  /// The orbit cache's entry of the key in key_, or kNoOrbit.
  std::uint32_t find_orbit() const {
    auto it = orbit_head_.find(hash_key(key_));
    if (it == orbit_head_.end()) return kNoOrbit;
    for (std::uint32_t e = it->second; e != kNoOrbit; e = orbit_next_[e]) {
      const std::size_t b = orbit_begin_[e];
      if (orbit_begin_[e + 1] - b == key_.size() &&
          std::equal(key_.begin(), key_.end(), orbit_words_.begin() + static_cast<std::ptrdiff_t>(b)))
        return e;
    }
    return kNoOrbit;
  }

  /// Puts the key of @p s in key_ (false where the model knows no symmetry: then never again).
  bool key_of(mdp::StateId s) {
    if (orbits_off_) return false;
    if (!m_.canonical_key(s, key_)) orbits_off_ = true;
    return !orbits_off_;
  }

  /// Gives @p s the value of a symmetric state computed before, where there is one: V* is the
  /// same on an orbit (an automorphism of the model maps every policy onto one of equal
  /// outcomes), so a lower bound at one state of it is a lower bound at every other. Keeps no
  /// landmarks for @p s (successor_bounds computes its own LM-cut where it needs them). Leaves
  /// the key of @p s in key_ for computed_for_orbit.
  bool from_orbit(mdp::StateId s) {
    if (!key_of(s)) return false;
    const std::uint32_t e = find_orbit();
    if (e == kNoOrbit) return false;
    if (s >= cache_.size()) cache_.resize(static_cast<std::size_t>(s) + 1);
    Entry& en = cache_[s];
    en = Entry{};
    en.h = orbit_h_[e];
    en.known = true;
    return true;
  }

  /// Records @p h, just computed for the state whose key is in key_, as a value of its orbit
  /// (the larger of the values found for it: each is a lower bound on all of it), within
  /// kMaxOrbitBytes; returns @p h.
  double computed_for_orbit(double h) {
    if (orbits_off_) return h;
    const std::uint32_t e = find_orbit();
    if (e != kNoOrbit) {
      orbit_h_[e] = std::max(orbit_h_[e], h);
      return h;
    }
    // Per entry: its key, its begin, value and chain link, and a hash-map node (about 48 bytes).
    if (8 * (orbit_words_.size() + key_.size()) + 72 * (orbit_h_.size() + 1) > kMaxOrbitBytes) return h;
    const auto n = static_cast<std::uint32_t>(orbit_h_.size());
    orbit_words_.insert(orbit_words_.end(), key_.begin(), key_.end());
    orbit_begin_.push_back(orbit_words_.size());
    orbit_h_.push_back(h);
    auto ins = orbit_head_.emplace(hash_key(key_), n);
    orbit_next_.push_back(ins.second ? kNoOrbit : ins.first->second);
    if (!ins.second) ins.first->second = n;
    return h;
  }

  double compute(mdp::StateId s, const std::uint32_t* seed, std::size_t n) {
    ++computed_;
    if (s >= cache_.size()) cache_.resize(static_cast<std::size_t>(s) + 1);
    double h;
    bool stored = false;
    const std::size_t off = state_lms_.size();
    if (eval_->kind() == HeuristicKind::LmCut) {
      const bool store = pool_.entries() + state_lms_.size() < kMaxLandmarkEntries;
      h = eval_->lmcut_from(s, seed, n, pool_, store ? &state_lms_ : nullptr);
      stored = store && std::isfinite(h);
      if (store && !stored) state_lms_.resize(off);
    } else {
      h = (*eval_)(s);
    }
    last_ = s;
    Entry& e = cache_[s];
    e.h = h;
    e.known = true;
    e.has_landmarks = stored;
    e.lm_off = off;
    e.lm_count = stored ? state_lms_.size() - off : 0;
    return h;
  }
};

/// Per-state cache around an FF Evaluator that keeps each state's helpful actions too (the
/// replanner's preferred actions, mdp::PreferredActionsHeuristic).
class CachedPreferredHeuristic final : public mdp::PreferredActionsHeuristic {
 public:
  /// @p make builds the evaluator, on the first evaluation (a model of 13M ground actions takes
  /// seconds to relax, which a replanner that is never used should not pay).
  explicit CachedPreferredHeuristic(std::function<std::shared_ptr<Evaluator>()> make) : make_(std::move(make)) {}

  double value(mdp::StateId s) override { return entry(s).h; }

  double value(mdp::StateId s, std::vector<std::uint32_t>& preferred) override {
    const Entry& e = entry(s);
    preferred.assign(preferred_.begin() + static_cast<std::ptrdiff_t>(e.off),
                     preferred_.begin() + static_cast<std::ptrdiff_t>(e.off + e.count));
    return e.h;
  }

 private:
  struct Entry {
    double h = 0;
    bool known = false;
    std::size_t off = 0, count = 0;  // into preferred_
  };
  std::function<std::shared_ptr<Evaluator>()> make_;
  std::shared_ptr<Evaluator> eval_;
  std::vector<Entry> cache_;
  std::vector<std::uint32_t> preferred_, scratch_;

  const Entry& entry(mdp::StateId s) {
    if (s < cache_.size() && cache_[s].known) return cache_[s];
    if (!eval_) eval_ = make_();
    const double h = eval_->ff_with_preferred(s, scratch_);  // throws for unknown states
    if (s >= cache_.size()) cache_.resize(static_cast<std::size_t>(s) + 1);
    Entry& e = cache_[s];
    e.h = h;
    e.known = true;
    e.off = preferred_.size();
    e.count = scratch_.size();
    preferred_.insert(preferred_.end(), scratch_.begin(), scratch_.end());
    return e;
  }
};

}  // namespace

mdp::Heuristic GroundModel::heuristic(HeuristicKind kind) { return heuristic(kind, 1.0); }

mdp::Heuristic GroundModel::heuristic(HeuristicKind kind, double gamma) {
  if (!(gamma > 0 && gamma <= 1))
    throw std::invalid_argument("heuristic: gamma must lie in (0, 1], got " + std::to_string(gamma));
  Impl& m = *impl_;
  m.ensure_initialized();
  if (kind == HeuristicKind::Zero) return [](mdp::StateId) { return 0.0; };
  if ((kind == HeuristicKind::HMax || kind == HeuristicKind::LmCut) && m.stats.negative_costs)
    throw std::invalid_argument("heuristic " + to_string(kind) +
                                " is admissible only for non-negative costs, and this model has negative "
                                "costs (rewards); use zero, hadd or ff");
  if (!m.relaxed) m.relaxed = std::make_shared<RelaxedTask>(m);
  auto eval = std::make_shared<Evaluator>(m.relaxed, m, kind, gamma);
  auto cached = std::make_shared<CachedHeuristic>(std::move(eval), m);
  if (kind == HeuristicKind::LmCut) return mdp::BoundedHeuristic{cached};
  return [cached](mdp::StateId s) { return cached->value(s); };
}

mdp::Heuristic GroundModel::replan_heuristic(double likely_ratio) {
  if (!(likely_ratio >= 0 && likely_ratio <= 1))
    throw std::invalid_argument("replan_heuristic: likely_ratio must lie in [0, 1], got " + std::to_string(likely_ratio));
  Impl& m = *impl_;
  m.ensure_initialized();
  // The relaxation is built on the first evaluation (the planner sets the replanner's guides
  // before every anytime search, and most searches never replan).
  auto make = [&m, likely_ratio]() {
    std::shared_ptr<RelaxedTask> task;
    if (likely_ratio > 0) {
      if (!m.relaxed_likely || m.relaxed_likely_ratio != likely_ratio) {
        m.relaxed_likely = std::make_shared<RelaxedTask>(m, likely_ratio);
        m.relaxed_likely_ratio = likely_ratio;
      }
      task = m.relaxed_likely;
    } else {
      if (!m.relaxed) m.relaxed = std::make_shared<RelaxedTask>(m);
      task = m.relaxed;
    }
    return std::make_shared<Evaluator>(task, m, HeuristicKind::FF, 1.0, true);
  };
  return mdp::PreferredHeuristic{std::make_shared<CachedPreferredHeuristic>(std::move(make))};
}

}  // namespace riskplan::ppddl
