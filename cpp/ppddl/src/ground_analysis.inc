// Grounding, step 2: relaxed reachability, the cost model, constant folding and relevance
// analysis, on ground actions in either representation (trees, or the flat lists of the common
// shape; both are analysed to the same result).
// Part of the ground.cpp translation unit (included there, not compiled on its own; see there).

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "grounder.hpp"

namespace riskplan::ppddl::detail {
namespace {

namespace {

// Normalizes an And: merges leaf children into one leaf, drops empty children.
GE ge_and(std::vector<GE> parts) {
  GE leaf;
  std::vector<GE> rest;
  rest.reserve(parts.size());
  for (auto& p : parts) {
    if (p.kind == GE::And) {
      for (auto& c : p.ch) {
        if (c.kind == GE::Leaf) {
          leaf.add.insert(leaf.add.end(), c.add.begin(), c.add.end());
          leaf.del.insert(leaf.del.end(), c.del.begin(), c.del.end());
          leaf.tc += c.tc;
          leaf.rw += c.rw;
          leaf.cost += c.cost;
        } else if (!ge_is_empty(c)) {
          rest.push_back(std::move(c));
        }
      }
    } else if (p.kind == GE::Leaf) {
      leaf.add.insert(leaf.add.end(), p.add.begin(), p.add.end());
      leaf.del.insert(leaf.del.end(), p.del.begin(), p.del.end());
      leaf.tc += p.tc;
      leaf.rw += p.rw;
      leaf.cost += p.cost;
    } else if (!ge_is_empty(p)) {
      rest.push_back(std::move(p));
    }
  }
  auto dedupe = [](std::vector<std::uint32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  dedupe(leaf.add);
  dedupe(leaf.del);
  if (!leaf.add.empty() && !leaf.del.empty()) {  // deletes are applied before adds
    std::vector<std::uint32_t> del;
    std::set_difference(leaf.del.begin(), leaf.del.end(), leaf.add.begin(), leaf.add.end(), std::back_inserter(del));
    leaf.del = std::move(del);
  }
  if (rest.empty()) return leaf;
  GE out;
  out.kind = GE::And;
  out.ch.reserve(rest.size() + 1);
  if (!ge_is_empty(leaf)) out.ch.push_back(std::move(leaf));
  for (auto& r : rest) out.ch.push_back(std::move(r));
  if (out.ch.size() == 1) return std::move(out.ch[0]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Analyses on ground actions
// ---------------------------------------------------------------------------------------------
bool relaxed_true(const GF& f, const std::vector<char>& reached) {
  switch (f.kind) {
    case GF::True: return true;
    case GF::False: return false;
    case GF::Atom: return reached[f.atom] != 0;
    case GF::Not: return true;
    case GF::And:
      for (const auto& c : f.ch)
        if (!relaxed_true(c, reached)) return false;
      return true;
    case GF::Or:
      for (const auto& c : f.ch)
        if (relaxed_true(c, reached)) return true;
      return false;
  }
  return true;
}

bool relaxed_adds(const GE& e, const std::vector<char>& reached, std::vector<char>& out) {
  bool changed = false;
  switch (e.kind) {
    case GE::Leaf:
      for (auto a : e.add)
        if (!out[a]) out[a] = 1, changed = true;
      break;
    case GE::When:
      if (relaxed_true(e.cond, reached)) changed |= relaxed_adds(e.ch[0], reached, out);
      break;
    default:
      for (const auto& c : e.ch) changed |= relaxed_adds(c, reached, out);
  }
  return changed;
}

void collect_changes(const GE& e, std::vector<char>& added, std::vector<char>& deleted) {
  if (e.kind == GE::Leaf) {
    for (auto a : e.add) added[a] = 1;
    for (auto a : e.del) deleted[a] = 1;
    return;
  }
  for (const auto& c : e.ch) collect_changes(c, added, deleted);
}

// value: 0 false, 1 true, 2 variable
GF fold(const GF& f, const std::vector<std::uint8_t>& value) {
  switch (f.kind) {
    case GF::True:
    case GF::False: return f;
    case GF::Atom:
      if (value[f.atom] == 2) return f;
      return gf_const(value[f.atom] == 1);
    case GF::Not: return gf_not(fold(f.ch[0], value));
    default: {
      std::vector<GF> parts;
      parts.reserve(f.ch.size());
      for (const auto& c : f.ch) parts.push_back(fold(c, value));
      return gf_junction(f.kind, std::move(parts));
    }
  }
}

// Folds constant atoms in conditions and drops no-op changes; relevant[a] == 0 drops a change of
// atom a.
GE fold_effect(const GE& e, const std::vector<std::uint8_t>& value, const std::vector<char>& relevant) {
  switch (e.kind) {
    case GE::Leaf: {
      GE g;
      g.tc = e.tc;
      g.rw = e.rw;
      g.cost = e.cost;
      for (auto a : e.add)
        if (value[a] == 2 && relevant[a] != 0) g.add.push_back(a);
      for (auto a : e.del)
        if (value[a] == 2 && relevant[a] != 0) g.del.push_back(a);
      return g;
    }
    case GE::And: {
      std::vector<GE> parts;
      parts.reserve(e.ch.size());
      for (const auto& c : e.ch) parts.push_back(fold_effect(c, value, relevant));
      return ge_and(std::move(parts));
    }
    case GE::When: {
      GF c = fold(e.cond, value);
      if (c.kind == GF::False) return ge_empty();
      GE body = fold_effect(e.ch[0], value, relevant);
      if (c.kind == GF::True || ge_is_empty(body)) return body;
      GE g;
      g.kind = GE::When;
      g.cond = std::move(c);
      g.ch.push_back(std::move(body));
      return g;
    }
    case GE::Prob: {
      GE g;
      g.kind = GE::Prob;
      for (std::size_t i = 0; i < e.ch.size(); ++i) {
        g.ch.push_back(fold_effect(e.ch[i], value, relevant));
        g.probs.push_back(e.probs[i]);
      }
      if (ge_is_empty(g)) return ge_empty();
      return g;
    }
  }
  return ge_empty();
}

void read_atoms(const GF& f, std::vector<char>& read) {
  if (f.kind == GF::Atom) read[f.atom] = 1;
  for (const auto& c : f.ch) read_atoms(c, read);
}
void read_atoms(const GE& e, std::vector<char>& read) {
  if (e.kind == GE::When) read_atoms(e.cond, read);
  for (const auto& c : e.ch) read_atoms(c, read);
}

bool mentions_any(const GF& f, const std::vector<char>& mark) {
  if (f.kind == GF::Atom) return mark[f.atom] != 0;
  for (const auto& c : f.ch)
    if (mentions_any(c, mark)) return true;
  return false;
}
/// Whether @p e changes a marked atom, or (with @p conditions) reads one in a `when` condition.
bool mentions_any(const GE& e, const std::vector<char>& mark, bool conditions) {
  if (e.kind == GE::Leaf) {
    for (auto a : e.add)
      if (mark[a]) return true;
    for (auto a : e.del)
      if (mark[a]) return true;
    return false;
  }
  if (conditions && e.kind == GE::When && mentions_any(e.cond, mark)) return true;
  for (const auto& c : e.ch)
    if (mentions_any(c, mark, conditions)) return true;
  return false;
}

void erase_atom_changes(GE& e, std::uint32_t atom) {
  if (e.kind == GE::Leaf) {
    e.add.erase(std::remove(e.add.begin(), e.add.end(), atom), e.add.end());
    e.del.erase(std::remove(e.del.begin(), e.del.end(), atom), e.del.end());
  }
  for (auto& c : e.ch) erase_atom_changes(c, atom);
}

bool mentions_add(const GE& e, std::uint32_t atom) {
  if (e.kind == GE::Leaf) return std::find(e.add.begin(), e.add.end(), atom) != e.add.end();
  for (const auto& c : e.ch)
    if (mentions_add(c, atom)) return true;
  return false;
}

// Removes changes the precondition makes no-ops: an unconditional add of an atom the
// precondition requires (true before, and true after in every outcome since adds win), and an
// unconditional delete of an atom the precondition forbids when nothing adds it.
void drop_noop_changes(const GF& pre, GE& eff) {
  const GE* leaf = nullptr;
  if (eff.kind == GE::Leaf) leaf = &eff;
  else if (eff.kind == GE::And && !eff.ch.empty() && eff.ch[0].kind == GE::Leaf) leaf = &eff.ch[0];
  if (!leaf) return;
  std::vector<const GF*> lits;
  if (pre.kind == GF::And) {
    for (const auto& c : pre.ch) lits.push_back(&c);
  } else {
    lits.push_back(&pre);
  }
  std::vector<std::uint32_t> drop;
  for (const GF* l : lits) {
    if (l->kind == GF::Atom && std::find(leaf->add.begin(), leaf->add.end(), l->atom) != leaf->add.end())
      drop.push_back(l->atom);
    if (l->kind == GF::Not && l->ch[0].kind == GF::Atom) {
      std::uint32_t p = l->ch[0].atom;
      if (std::find(leaf->del.begin(), leaf->del.end(), p) != leaf->del.end() && !mentions_add(eff, p))
        drop.push_back(p);
    }
  }
  if (drop.empty()) return;
  for (auto p : drop) erase_atom_changes(eff, p);
  std::vector<GE> parts;
  parts.push_back(std::move(eff));
  eff = ge_and(std::move(parts));
}

bool has_atom_changes(const GE& e) {
  if (e.kind == GE::Leaf) return !e.add.empty() || !e.del.empty();
  for (const auto& c : e.ch)
    if (has_atom_changes(c)) return true;
  return false;
}

void scan_costs(const GE& e, bool& any_tc, bool& any_rw) {
  if (e.kind == GE::Leaf) {
    any_tc |= e.tc != 0;
    any_rw |= e.rw != 0;
  }
  for (const auto& c : e.ch) scan_costs(c, any_tc, any_rw);
}

void set_costs(GE& e, int mode) {  // 0 none, 1 total-cost, 2 reward
  if (e.kind == GE::Leaf) e.cost = mode == 1 ? e.tc : (mode == 2 ? -e.rw : 0.0);
  for (auto& c : e.ch) set_costs(c, mode);
}

double min_cost(const GE& e) {
  switch (e.kind) {
    case GE::Leaf: return e.cost;
    case GE::And: {
      double s = 0;
      for (const auto& c : e.ch) s += min_cost(c);
      return s;
    }
    case GE::When: return std::min(0.0, min_cost(e.ch[0]));
    case GE::Prob: {
      Q sum;
      double m = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < e.ch.size(); ++i) {
        m = std::min(m, min_cost(e.ch[i]));
        sum = detail::q_add(sum, e.probs[i], "min_cost");
      }
      if (sum.n != sum.d) m = std::min(m, 0.0);
      return m;
    }
  }
  return 0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The same analyses on ground actions in either representation
// ---------------------------------------------------------------------------------------------
template <class Keep>
void Grounder::flat_filter(SchemaAction& f, const Keep& keep) {
  std::uint32_t r = f.index, w = f.index;
  std::uint16_t* counts[4] = {&f.npos, &f.nneg, &f.nadd, &f.ndel};
  for (int list = 0; list < 4; ++list) {
    const std::uint32_t n = *counts[list];
    std::uint16_t kept = 0;
    for (std::uint32_t i = 0; i < n; ++i, ++r) {
      const std::uint32_t atom = flat_atoms_[r];
      if (!keep(list, atom)) continue;
      flat_atoms_[w++] = atom;
      ++kept;
    }
    *counts[list] = kept;
  }
}

bool Grounder::relaxed_true(const SchemaAction& a, const std::vector<char>& reached) const {
  if (!a.flat) return detail::relaxed_true(trees_[a.index].pre, reached);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.pos(); i < f.pos() + f.npos; ++i)
    if (!reached[flat_atoms_[i]]) return false;
  return true;  // negative literals hold in the relaxation
}

bool Grounder::relaxed_adds(const SchemaAction& a, std::vector<char>& reached) const {
  if (!a.flat) return detail::relaxed_adds(trees_[a.index].eff, reached, reached);
  const SchemaAction& f = a;
  bool changed = false;
  for (std::uint32_t i = f.add(); i < f.add() + f.nadd; ++i)
    if (!reached[flat_atoms_[i]]) reached[flat_atoms_[i]] = 1, changed = true;
  return changed;
}

void Grounder::collect_changes(const SchemaAction& a, std::vector<char>& added, std::vector<char>& deleted) const {
  if (!a.flat) return detail::collect_changes(trees_[a.index].eff, added, deleted);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.add(); i < f.add() + f.nadd; ++i) added[flat_atoms_[i]] = 1;
  for (std::uint32_t i = f.del(); i < f.del() + f.ndel; ++i) deleted[flat_atoms_[i]] = 1;
}

bool Grounder::mentions_any(const SchemaAction& a, const std::vector<char>& mark) const {
  if (!a.flat) {
    const TreeAction& t = trees_[a.index];
    return detail::mentions_any(t.pre, mark) || detail::mentions_any(t.eff, mark, true);
  }
  const SchemaAction& f = a;
  for (std::uint32_t i = f.pos(); i < f.del() + f.ndel; ++i)
    if (mark[flat_atoms_[i]]) return true;
  return false;
}

bool Grounder::effect_mentions(const SchemaAction& a, const std::vector<char>& mark) const {
  if (!a.flat) return detail::mentions_any(trees_[a.index].eff, mark, false);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.add(); i < f.del() + f.ndel; ++i)
    if (mark[flat_atoms_[i]]) return true;
  return false;
}

void Grounder::read_atoms(const SchemaAction& a, std::vector<char>& read) const {
  if (!a.flat) {
    detail::read_atoms(trees_[a.index].pre, read);
    detail::read_atoms(trees_[a.index].eff, read);
    return;
  }
  const SchemaAction& f = a;  // a leaf reads no atom
  for (std::uint32_t i = f.pos(); i < f.add(); ++i) read[flat_atoms_[i]] = 1;
}

bool Grounder::fold_pre(SchemaAction& a, const std::vector<std::uint8_t>& value) {
  if (!a.flat) {
    GF& pre = trees_[a.index].pre;
    pre = fold(pre, value);
    return pre.kind != GF::False;
  }
  SchemaAction& f = a;
  // the conjunction is false when a literal is; constant true literals are dropped
  for (std::uint32_t i = f.pos(); i < f.pos() + f.npos; ++i)
    if (value[flat_atoms_[i]] == 0) return false;
  for (std::uint32_t i = f.neg(); i < f.neg() + f.nneg; ++i)
    if (value[flat_atoms_[i]] == 1) return false;
  flat_filter(f, [&](int list, std::uint32_t atom) { return list >= 2 || value[atom] == 2; });
  return true;
}

void Grounder::fold_effect(SchemaAction& a, const std::vector<std::uint8_t>& value, const std::vector<char>& relevant) {
  if (!a.flat) {
    GE& eff = trees_[a.index].eff;
    eff = detail::fold_effect(eff, value, relevant);
    return;
  }
  flat_filter(a, [&](int list, std::uint32_t atom) { return list < 2 || (value[atom] == 2 && relevant[atom] != 0); });
}

void Grounder::drop_noop_changes(SchemaAction& a) {
  if (!a.flat) {
    TreeAction& t = trees_[a.index];
    detail::drop_noop_changes(t.pre, t.eff);
    return;
  }
  // as the tree version: required atoms that are added, forbidden atoms deleted and not added
  SchemaAction& f = a;
  bool any = false;
  for (std::uint32_t i = f.pos(); i < f.pos() + f.npos && !any; ++i)
    any = flat_contains(f.add(), f.nadd, flat_atoms_[i]);
  for (std::uint32_t i = f.neg(); i < f.neg() + f.nneg && !any; ++i)
    any = flat_contains(f.del(), f.ndel, flat_atoms_[i]) && !flat_contains(f.add(), f.nadd, flat_atoms_[i]);
  if (!any) return;
  std::vector<std::uint32_t> drop;
  for (std::uint32_t i = f.pos(); i < f.pos() + f.npos; ++i)
    if (flat_contains(f.add(), f.nadd, flat_atoms_[i])) drop.push_back(flat_atoms_[i]);
  for (std::uint32_t i = f.neg(); i < f.neg() + f.nneg; ++i)
    if (flat_contains(f.del(), f.ndel, flat_atoms_[i]) && !flat_contains(f.add(), f.nadd, flat_atoms_[i]))
      drop.push_back(flat_atoms_[i]);
  flat_filter(f, [&](int list, std::uint32_t atom) {
    return list < 2 || std::find(drop.begin(), drop.end(), atom) == drop.end();
  });
  // the lists stay sorted and disjoint; the tree version sums the leaf's deltas into a new leaf
  const LeafCosts& c = costs_[f.costs];
  const LeafCosts summed{0.0 + c.tc, 0.0 + c.rw, 0.0 + c.cost};  // differs from c where it holds -0.0
  if (std::signbit(c.tc) || std::signbit(c.rw) || std::signbit(c.cost)) f.costs = intern_costs(summed);
}

bool Grounder::has_atom_changes(const SchemaAction& a) const {
  if (!a.flat) return detail::has_atom_changes(trees_[a.index].eff);
  const SchemaAction& f = a;
  return f.nadd + f.ndel > 0;
}

double Grounder::min_cost(const SchemaAction& a) const {
  return a.flat ? costs_[a.costs].cost : detail::min_cost(trees_[a.index].eff);
}

void Grounder::scan_costs(const SchemaAction& a, bool& any_tc, bool& any_rw) const {
  if (!a.flat) return detail::scan_costs(trees_[a.index].eff, any_tc, any_rw);
  any_tc |= costs_[a.costs].tc != 0;
  any_rw |= costs_[a.costs].rw != 0;
}

void Grounder::set_costs(SchemaAction& a, int mode) {
  if (!a.flat) detail::set_costs(trees_[a.index].eff, mode);
}

void Grounder::set_flat_costs(int mode) {
  // the shared entries change in place (entries with equal contents afterwards would be
  // interchangeable), and the index follows
  costs_index_.clear();
  last_costs_valid_ = false;
  for (std::uint32_t i = 0; i < costs_.size(); ++i) {
    LeafCosts& c = costs_[i];
    c.cost = mode == 1 ? c.tc : (mode == 2 ? -c.rw : 0.0);
    costs_index_.emplace(costs_key(c), i);
  }
}

// ---------------------------------------------------------------------------------------------
// The analysis steps of run()
// ---------------------------------------------------------------------------------------------
void Grounder::keep_reachable() {
  stage_ = "computing relaxed reachability";
  reached_.assign(atom_init_.begin(), atom_init_.end());
  std::vector<char> applicable(ground_.size(), 0);
  for (bool changed = true; changed;) {
    check_time();
    changed = false;
    for (std::size_t i = 0; i < ground_.size(); ++i) {
      if (!applicable[i]) {
        if (!relaxed_true(ground_[i], reached_)) continue;
        applicable[i] = 1;
        changed = true;
      }
      changed |= relaxed_adds(ground_[i], reached_);
    }
  }
  instantiated_ = ground_.size();
  // the applicable actions, in order (in place; the trees of the others are freed)
  std::size_t n = 0;
  for (std::size_t i = 0; i < ground_.size(); ++i) {
    if (applicable[i]) ground_[n++] = ground_[i];
    else if (!ground_[i].flat) trees_[ground_[i].index] = TreeAction{};
  }
  ground_.resize(n);
}

void Grounder::choose_cost_model(GroundStats& st) {
  int mode = 0;
  if (opt_.costs == CostModel::FromFile) {
    bool any_tc = false, any_rw = false;        // some reachable ground action has a non-zero amount
    bool writes_tc = false, writes_rw = false;  // some reachable ground action's schema writes one
    for (const auto& a : ground_) {
      scan_costs(a, any_tc, any_rw);
      writes_tc = writes_tc || schema_writes_tc_[a.schema];
      writes_rw = writes_rw || schema_writes_rw_[a.schema];
    }
    // Non-zero amounts decide as before; a file whose cost or reward changes are all 0 has costs
    // of 0 (unit costs only when no reachable action changes either).
    if (prob_.metric.kind == Metric::Kind::MinimizeTotalCost && (any_tc || writes_tc)) mode = 1;
    else if (any_rw) mode = 2;
    else if (any_tc) mode = 1;
    else if (writes_rw) mode = 2;
    else if (writes_tc) mode = 1;
  }
  st.unit_costs = mode == 0;
  st.total_cost_costs = mode == 1;
  st.reward_costs = mode == 2;
  for (auto& a : ground_) set_costs(a, mode);
  set_flat_costs(mode);
  cost_mode_ = mode;
}

void Grounder::fold_and_prune() {
  stage_ = "folding constants and analysing relevance";
  const std::size_t n_atoms = atom_names_.size();
  value_.assign(n_atoms, 2);
  relevant_.assign(n_atoms, 1);
  std::vector<std::uint8_t> value_before;
  for (int round = 0;; ++round) {
    check_time();
    value_before = value_;
    const bool constants = mark_constants();
    if (round == 0) {
      for (std::size_t i = 0; i < n_atoms; ++i)
        if (value_[i] == 2 && reached_[i]) ++nonconstant_first_;
    }
    bool changed = constants;
    // conditions and effects are folded in the first round and after new constants
    if (round == 0 || constants) changed |= fold_actions(value_before, round == 0);
    if (opt_.relevance_analysis) changed |= drop_irrelevant();
    if (!changed || round > 1000) break;
  }
}

// Atoms that no kept action changes keep their initial value: they become constants. True when
// some did.
bool Grounder::mark_constants() {
  const std::size_t n_atoms = atom_names_.size();
  std::vector<char> added(n_atoms, 0), deleted(n_atoms, 0);
  for (const auto& a : ground_)
    if (a.kept) collect_changes(a, added, deleted);
  bool changed = false;
  for (std::size_t i = 0; i < n_atoms; ++i) {
    if (value_[i] != 2) continue;
    if (atom_init_[i] && !deleted[i]) value_[i] = 1, changed = true;
    else if (!atom_init_[i] && !added[i]) value_[i] = 0, changed = true;
  }
  return changed;
}

// Only the actions that mention an atom made constant in this round are folded (again): folding
// is the identity on the others, which are already normalised (instantiation builds the same
// normal form as folding) and, from the second round on, folded. The no-op changes are dropped
// from every action in the first round. True when an action's precondition became false.
bool Grounder::fold_actions(const std::vector<std::uint8_t>& value_before, bool first_round) {
  const std::size_t n_atoms = atom_names_.size();
  std::vector<char> fresh(n_atoms, 0);
  for (std::size_t i = 0; i < n_atoms; ++i) fresh[i] = value_[i] != 2 && value_before[i] == 2;
  goal_ = fold(goal_, value_);
  bool changed = false;
  for (auto& a : ground_) {
    if (!a.kept) continue;
    if (!mentions_any(a, fresh)) {
      if (first_round) drop_noop_changes(a);
      continue;
    }
    if (!fold_pre(a, value_)) {
      a.kept = false;
      changed = true;
      continue;
    }
    fold_effect(a, value_, relevant_);
    drop_noop_changes(a);
  }
  return changed;
}

// Atoms that no goal, precondition or condition reads are dropped from the state (their changes
// from the effects), and actions that then change nothing and never cost less than 0. True when
// an atom or an action was dropped.
bool Grounder::drop_irrelevant() {
  const std::size_t n_atoms = atom_names_.size();
  std::vector<char> read(n_atoms, 0);
  detail::read_atoms(goal_, read);
  for (const auto& a : ground_) {
    if (!a.kept) continue;
    read_atoms(a, read);
  }
  bool dropped_atoms = false;
  std::vector<char> dropped(n_atoms, 0);
  for (std::size_t i = 0; i < n_atoms; ++i)
    if (relevant_[i] && !read[i]) relevant_[i] = 0, dropped[i] = 1, dropped_atoms = true;
  bool changed = false;
  for (auto& a : ground_) {
    if (!a.kept) continue;
    if (dropped_atoms && effect_mentions(a, dropped)) fold_effect(a, value_, relevant_);
    // an action that cannot change the relevant state and never has a negative cost is a
    // self-loop no optimal policy needs
    if (!has_atom_changes(a) && min_cost(a) >= 0) {
      a.kept = false;
      changed = true;
    }
  }
  return changed || dropped_atoms;
}

}  // namespace
}  // namespace riskplan::ppddl::detail
