// Grounding, step 1: objects, types and the initial state; every schema's bindings, pruned by
// the static literals of its precondition as soon as their parameters are bound; each binding's
// precondition and effect instantiated into normal form and recorded (flat when its shape
// allows); the goal.
// Part of the ground.cpp translation unit (included there, not compiled on its own; see there).

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "grounder.hpp"

namespace riskplan::ppddl::detail {
namespace {

namespace {
/// Rough heap footprint of a grounding-phase tree (for the memory budget).
std::size_t tree_bytes(const GF& f) {
  std::size_t b = f.ch.capacity() * sizeof(GF);
  for (const auto& c : f.ch) b += tree_bytes(c);
  return b;
}
std::size_t tree_bytes(const GE& e) {
  std::size_t b = (e.add.capacity() + e.del.capacity()) * sizeof(std::uint32_t) + e.ch.capacity() * sizeof(GE) +
                  e.probs.capacity() * sizeof(Q) + tree_bytes(e.cond);
  for (const auto& c : e.ch) b += tree_bytes(c);
  return b;
}
/// Leaves and non-leaf nodes of an effect tree, and the conditions it holds (to estimate the
/// compiled size of an action before it is compiled).
void count_nodes(const GE& e, std::size_t& leaves, std::size_t& inner, std::size_t& conds) {
  if (e.kind == GE::Leaf) {
    ++leaves;
    return;
  }
  ++inner;
  if (e.kind == GE::When) ++conds;
  for (const auto& c : e.ch) count_nodes(c, leaves, inner, conds);
}

}  // namespace

namespace {
// Whether @p e changes the 0-ary fluent @p f somewhere (increase or decrease; by any amount, 0
// included).
bool writes_fluent(const Effect& e, const char* f) {
  if ((e.kind == Effect::Kind::Increase || e.kind == Effect::Kind::Decrease) && e.atom.predicate == f) return true;
  for (const auto& c : e.children)
    if (writes_fluent(c, f)) return true;
  return false;
}
}  // namespace

void Grounder::instantiate() {
  setup();
  for (const auto& a : dom_.actions) {
    schema_writes_tc_.push_back(writes_fluent(a.effect, "total-cost"));
    schema_writes_rw_.push_back(writes_fluent(a.effect, "reward"));
  }
  for (std::uint32_t a = 0; a < dom_.actions.size(); ++a) ground_schema(a);
  context_ = "the goal";
  context_loc_ = prob_.goal.location;
  goal_ = inst_cond(prob_.goal);
  context_.clear();
}

void Grounder::setup() {
  for (const auto& t : dom_.types) {
    auto& parents = type_parents_[t.name];
    for (const auto& p : t.types)
      if (p != t.name) parents.push_back(p);
  }
  auto add_obj = [&](const TypedName& o) {
    auto it = obj_index_.find(o.name);
    if (it != obj_index_.end()) {
      auto& types = obj_types_[it->second];
      for (const auto& t : o.types)
        if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
      return;
    }
    obj_index_.emplace(o.name, static_cast<std::uint32_t>(obj_names_.size()));
    obj_names_.push_back(o.name);
    obj_types_.push_back(o.types);
  };
  for (const auto& c : dom_.constants) add_obj(c);
  for (const auto& o : prob_.objects) add_obj(o);

  for (const auto& p : dom_.predicates) pred_id(p.name);
  for (const auto& a : dom_.actions) mark_fluent_predicates(a.effect);

  for (const auto& fv : prob_.init_fluents) {
    std::vector<std::uint32_t> args;
    context_ = "the initial state";
    for (const auto& t : fv.fluent.args) args.push_back(resolve(t, fv.fluent.location));
    fluent_values_[key_of(pred_id("$f:" + fv.fluent.predicate), args)] = fv.value.to_double();
  }
  context_ = "the initial state";
  for (const auto& a : prob_.init) {
    std::vector<std::uint32_t> args;
    for (const auto& t : a.args) args.push_back(resolve(t, a.location));
    std::uint32_t p = pred_id(a.predicate);
    if (pred_static_[p]) {
      if (static_true_.find(p, args.data(), args.size()) == AtomTable::kMissing) {
        static_true_.insert(p, args.data(), args.size(), 1);
        static_true_names_.push_back(atom_name(p, args));
      }
    } else {
      atom_init_[atom_id(p, args)] = 1;
    }
  }
  context_.clear();
}

void Grounder::mark_fluent_predicates(const Effect& e) {
  switch (e.kind) {
    case Effect::Kind::Add:
    case Effect::Kind::Delete: pred_static_[pred_id(e.atom.predicate)] = 0; break;
    default:
      for (const auto& c : e.children) mark_fluent_predicates(c);
  }
}

template <class F>
void Grounder::for_each_binding(const std::vector<TypedName>& vars, std::size_t i, F&& f) {
  if (i == vars.size()) {
    f();
    return;
  }
  for (std::uint32_t o : objects_of(vars[i].types)) {
    binding_.emplace_back(vars[i].name, o);
    for_each_binding(vars, i + 1, f);
    binding_.pop_back();
  }
}

GF Grounder::inst_cond(const Condition& c) {
  switch (c.kind) {
    case Condition::Kind::True: return gf_const(true);
    case Condition::Kind::False: return gf_const(false);
    case Condition::Kind::Atom: {
      const std::uint32_t p = resolve_atom(c.atom);
      if (pred_static_[p]) return gf_const(static_true_.find(p, args_.data(), args_.size()) != AtomTable::kMissing);
      GF f;
      f.kind = GF::Atom;
      f.atom = atom_id(p, args_);
      return f;
    }
    case Condition::Kind::Equal: {
      if (c.terms.size() != 2) fail(c.location, "equality needs exactly two terms");
      return gf_const(resolve(c.terms[0], c.location) == resolve(c.terms[1], c.location));
    }
    case Condition::Kind::Not:
      if (c.children.size() != 1) fail(c.location, "'not' needs exactly one argument");
      return gf_not(inst_cond(c.children[0]));
    case Condition::Kind::And:
    case Condition::Kind::Or: {
      // gf_junction built in place: constants dropped or absorbing, same-kind children flattened
      const bool is_and = c.kind == Condition::Kind::And;
      const GF::Kind kind = is_and ? GF::And : GF::Or;
      GF f;
      f.kind = kind;
      f.ch.reserve(c.children.size());
      for (const auto& ch : c.children) {
        GF g = inst_cond(ch);
        if (is_and && g.kind == GF::False) return g;
        if (!is_and && g.kind == GF::True) return g;
        if (g.kind == (is_and ? GF::True : GF::False)) continue;
        if (g.kind == kind) {
          for (auto& x : g.ch) f.ch.push_back(std::move(x));
        } else {
          f.ch.push_back(std::move(g));
        }
      }
      if (f.ch.empty()) return gf_const(is_and);
      if (f.ch.size() == 1) return std::move(f.ch[0]);
      return f;
    }
    case Condition::Kind::Imply: {
      if (c.children.size() != 2) fail(c.location, "'imply' needs exactly two arguments");
      std::vector<GF> parts;
      parts.push_back(gf_not(inst_cond(c.children[0])));
      if (parts[0].kind == GF::True) return gf_const(true);
      parts.push_back(inst_cond(c.children[1]));
      return gf_junction(GF::Or, std::move(parts));
    }
    case Condition::Kind::Exists:
    case Condition::Kind::Forall: {
      if (c.children.size() != 1) fail(c.location, "quantifier needs exactly one body");
      const bool is_forall = c.kind == Condition::Kind::Forall;
      std::vector<GF> parts;
      bool decided = false;
      for_each_binding(c.variables, 0, [&] {
        if (decided) return;
        GF g = inst_cond(c.children[0]);
        if (is_forall && g.kind == GF::False) decided = true;
        if (!is_forall && g.kind == GF::True) decided = true;
        parts.push_back(std::move(g));
      });
      if (decided) return gf_const(!is_forall);
      return gf_junction(is_forall ? GF::And : GF::Or, std::move(parts));
    }
  }
  return gf_const(true);
}

double Grounder::eval_amount(const NumericExpr& x) {
  switch (x.kind) {
    case NumericExpr::Kind::Number: return x.value.to_double();
    case NumericExpr::Kind::Fluent: {
      std::vector<std::uint32_t> args;
      for (const auto& t : x.fluent.args) args.push_back(resolve(t, x.fluent.location));
      if (x.fluent.predicate == "reward" || x.fluent.predicate == "total-cost")
        fail(x.location, "the metric fluent '" + x.fluent.predicate + "' cannot be read in an amount");
      auto it = fluent_values_.find(key_of(pred_id("$f:" + x.fluent.predicate), args));
      if (it == fluent_values_.end())
        fail(x.location, "numeric fluent " + atom_name(pred_id(x.fluent.predicate), args) +
                             " has no initial value");
      return it->second;
    }
    case NumericExpr::Kind::Neg:
      if (x.children.size() != 1) fail(x.location, "unary minus needs one operand");
      return -eval_amount(x.children[0]);
    case NumericExpr::Kind::Add:
    case NumericExpr::Kind::Sub:
    case NumericExpr::Kind::Mul:
    case NumericExpr::Kind::Div: {
      if (x.children.empty()) fail(x.location, "arithmetic without operands");
      double v = eval_amount(x.children[0]);
      if (x.children.size() == 1 && x.kind == NumericExpr::Kind::Sub) return -v;
      for (std::size_t i = 1; i < x.children.size(); ++i) {
        double w = eval_amount(x.children[i]);
        switch (x.kind) {
          case NumericExpr::Kind::Add: v += w; break;
          case NumericExpr::Kind::Sub: v -= w; break;
          case NumericExpr::Kind::Mul: v *= w; break;
          default:
            if (w == 0) fail(x.location, "division by zero");
            v /= w;
        }
      }
      return v;
    }
  }
  return 0;
}

GE Grounder::inst_effect(const Effect& e) {
  GE leaf;
  std::vector<GE> rest;
  inst_effect_into(e, leaf, rest);
  return ge_finish(std::move(leaf), std::move(rest));
}

// Instantiates @p e as part of a conjunction: atom changes and cost deltas go into @p leaf,
// non-empty conditional and probabilistic parts are appended to @p rest. Equivalent to
// ge_and() over the parts, without building them first: ge_finish(leaf, rest) is what
// ge_and(parts) returns, including the order in which cost deltas are summed (each nested
// conjunction sums its own deltas from zero, then adds the sum to its parent's).
void Grounder::inst_effect_into(const Effect& e, GE& leaf, std::vector<GE>& rest) {
  switch (e.kind) {
    case Effect::Kind::Add:
    case Effect::Kind::Delete: {
      const std::uint32_t a = atom_id(resolve_atom(e.atom), args_);
      (e.kind == Effect::Kind::Add ? leaf.add : leaf.del).push_back(a);
      return;
    }
    case Effect::Kind::And:
    case Effect::Kind::Forall: {
      if (e.kind == Effect::Kind::Forall && e.children.size() != 1) fail(e.location, "'forall' needs exactly one effect");
      const double tc0 = leaf.tc, rw0 = leaf.rw, cost0 = leaf.cost;
      leaf.tc = leaf.rw = leaf.cost = 0;
      if (e.kind == Effect::Kind::And) {
        for (const auto& c : e.children) inst_effect_into(c, leaf, rest);
      } else {
        for_each_binding(e.variables, 0, [&] { inst_effect_into(e.children[0], leaf, rest); });
      }
      leaf.tc = tc0 + leaf.tc;
      leaf.rw = rw0 + leaf.rw;
      leaf.cost = cost0 + leaf.cost;
      return;
    }
    case Effect::Kind::When: {
      if (e.children.size() != 1) fail(e.location, "'when' needs exactly one effect");
      inst_when_into(e, inst_cond(e.condition), leaf, rest);
      return;
    }
    case Effect::Kind::Probabilistic: {
      // The exact probabilities are the schema's: checked and reduced once per effect node.
      auto it = prob_cache_.find(&e);
      if (it == prob_cache_.end()) {
        if (e.children.size() != e.probabilities.size())
          fail(e.location, "probabilistic effect with mismatched probabilities and outcomes");
        std::vector<Q> ps;
        Q sum;
        const std::string ctx = context();
        for (std::size_t i = 0; i < e.children.size(); ++i) {
          Q p = detail::q_make(e.probabilities[i].num, e.probabilities[i].den, ctx);
          if (p.n < 0) fail(e.location, "negative probability " + detail::q_str(p));
          sum = detail::q_add(sum, p, ctx);
          ps.push_back(p);
        }
        if (detail::q_cmp(sum, Q{1, 1}, ctx) > 0)
          fail(e.location, "probabilities sum to " + detail::q_str(sum) + " > 1");
        it = prob_cache_.emplace(&e, std::move(ps)).first;
      }
      const std::vector<Q>& ps = it->second;
      GE g;
      g.kind = GE::Prob;
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        if (ps[i].n == 0) continue;
        const Effect& ch = e.children[i];
        GE bl;
        std::vector<GE> br;
        if (ch.kind == Effect::Kind::When) {  // (the common case of a false condition builds nothing)
          if (ch.children.size() != 1) fail(ch.location, "'when' needs exactly one effect");
          GF c = inst_cond(ch.condition);
          if (c.kind == GF::False) continue;
          inst_when_into(ch, std::move(c), bl, br);
        } else {
          inst_effect_into(ch, bl, br);
        }
        if (br.empty() && ge_is_empty(bl)) continue;  // an empty branch is part of the "no change" mass
        g.probs.push_back(ps[i]);
        g.ch.push_back(ge_finish(std::move(bl), std::move(br)));
      }
      if (g.ch.empty()) return;
      if (g.ch.size() == 1 && g.probs[0].n == g.probs[0].d) {
        // a single branch of probability 1 is deterministic: merge it like a conjunct
        GE& b = g.ch[0];
        if (b.kind == GE::Leaf) {
          ge_merge_leaf(leaf, b);
        } else if (b.kind == GE::And) {
          for (auto& c : b.ch) {
            if (c.kind == GE::Leaf) ge_merge_leaf(leaf, c);
            else rest.push_back(std::move(c));
          }
        } else {
          rest.push_back(std::move(b));
        }
        return;
      }
      rest.push_back(std::move(g));
      return;
    }
    case Effect::Kind::Increase:
    case Effect::Kind::Decrease:
    case Effect::Kind::Assign: {
      const std::string& f = e.atom.predicate;
      if (f != "reward" && f != "total-cost")
        fail(e.location, "numeric effect on '" + f +
                             "' is not supported (only reward and total-cost may change)");
      if (!e.atom.args.empty()) fail(e.location, "'" + f + "' takes no arguments");
      if (e.kind == Effect::Kind::Assign) fail(e.location, "'assign' to '" + f + "' is not supported");
      double v = eval_amount(e.amount);
      if (!std::isfinite(v)) fail(e.location, "non-finite amount");
      if (e.kind == Effect::Kind::Decrease) v = -v;
      (f == "reward" ? leaf.rw : leaf.tc) += v;
      return;
    }
  }
}

// The part of inst_effect_into() for a `when` whose condition instantiated to @p c.
void Grounder::inst_when_into(const Effect& e, GF c, GE& leaf, std::vector<GE>& rest) {
  if (c.kind == GF::False) return;
  if (c.kind == GF::True) {
    // the body stands for the when: as a part of the conjunction, nested like a child
    const double tc0 = leaf.tc, rw0 = leaf.rw, cost0 = leaf.cost;
    leaf.tc = leaf.rw = leaf.cost = 0;
    inst_effect_into(e.children[0], leaf, rest);
    leaf.tc = tc0 + leaf.tc;
    leaf.rw = rw0 + leaf.rw;
    leaf.cost = cost0 + leaf.cost;
    return;
  }
  GE body = inst_effect(e.children[0]);
  if (ge_is_empty(body)) return;
  GE g;
  g.kind = GE::When;
  g.cond = std::move(c);
  g.ch.push_back(std::move(body));
  rest.push_back(std::move(g));
}

namespace {
// Collects top-level conjuncts of a condition.
void top_conjuncts(const Condition& c, std::vector<const Condition*>& out) {
  if (c.kind == Condition::Kind::And) {
    for (const auto& ch : c.children) top_conjuncts(ch, out);
  } else {
    out.push_back(&c);
  }
}

// Marks the parameters whose names occur in @p c (as a term anywhere, also where a quantifier
// rebinds the name: an over-approximation).
void mark_parameters(const Condition& c, const std::vector<TypedName>& params, std::vector<char>& mentioned) {
  auto term = [&](const Term& t) {
    if (!t.is_variable()) return;
    for (std::size_t i = 0; i < params.size(); ++i)
      if (params[i].name == t.name) mentioned[i] = 1;
  };
  for (const auto& t : c.atom.args) term(t);
  for (const auto& t : c.terms) term(t);
  for (const auto& ch : c.children) mark_parameters(ch, params, mentioned);
}
}  // namespace

// Early static checks: literals over static predicates and equalities in the top-level
// conjunction of @p a's precondition, listed under the number of parameters bound when they can
// be checked (one more than the position of their last parameter).
std::vector<std::vector<const Condition*>> Grounder::static_checks(const Action& a) const {
  const std::size_t k = a.parameters.size();
  auto param_index = [&](const std::string& v) -> int {
    for (std::size_t i = 0; i < k; ++i)
      if (a.parameters[i].name == v) return static_cast<int>(i);
    return -1;
  };
  std::vector<std::vector<const Condition*>> checks(k + 1);
  std::vector<const Condition*> conj;
  top_conjuncts(a.precondition, conj);
  for (const Condition* c : conj) {
    const Condition* lit = c;
    if (c->kind == Condition::Kind::Not && c->children.size() == 1) lit = &c->children[0];
    const std::vector<Term>* terms = nullptr;
    if (lit->kind == Condition::Kind::Atom) {
      auto it = pred_index_.find(lit->atom.predicate);
      if (it == pred_index_.end() || !pred_static_[it->second]) continue;
      terms = &lit->atom.args;
    } else if (lit->kind == Condition::Kind::Equal) {
      terms = &lit->terms;
    } else {
      continue;
    }
    int last = -1;
    bool ok = true;
    for (const auto& t : *terms) {
      if (!t.is_variable()) continue;
      int pi = param_index(t.name);
      if (pi < 0) {
        ok = false;
        break;
      }
      last = std::max(last, pi);
    }
    if (ok) checks[static_cast<std::size_t>(last + 1)].push_back(c);
  }
  return checks;
}

// Without static checks every binding whose precondition is not false becomes a ground action:
// room for all of them (up to 2^24) saves copying the growing arrays (and faulting their pages
// in twice); reserved memory that is never used costs no physical memory. Returns the number of
// bindings reserved for (0: none).
std::size_t Grounder::reserve_for(const Action& a, const std::vector<const std::vector<std::uint32_t>*>& domains,
                                  const std::vector<std::vector<const Condition*>>& checks) {
  bool unchecked = true;
  for (const auto& c : checks) unchecked = unchecked && c.empty();
  std::size_t n = 1;
  for (const auto* d : domains) n = std::min<std::size_t>(n * d->size(), std::size_t{1} << 24);
  if (!(unchecked && n > 1024)) return 0;
  ground_.reserve(ground_.size() + n);
  action_args_.reserve(action_args_.size() + n * a.parameters.size());
  return n;
}

// GroundOptions::max_ground_actions before the enumeration: where no static check can prune the
// bindings of @p a, the product of its parameter domains is (up to preconditions that fold to
// false) the number of ground actions it adds, so a schema that would exceed the limit is refused
// before anything is allocated for it.
void Grounder::check_binding_count(const Action& a, const std::vector<const std::vector<std::uint32_t>*>& domains,
                                   const std::vector<std::vector<const Condition*>>& checks) const {
  const std::size_t limit = opt_.max_ground_actions;
  if (limit == 0) return;
  for (std::size_t level = 1; level < checks.size(); ++level)  // checks[0] bind nothing: passed already
    if (!checks[level].empty()) return;
  std::size_t n = 1;
  for (const auto* d : domains) {
    if (d->empty()) return;
    if (__builtin_mul_overflow(n, d->size(), &n)) n = std::numeric_limits<std::size_t>::max();
  }
  std::size_t total = 0;
  if (__builtin_add_overflow(n, ground_.size(), &total)) total = std::numeric_limits<std::size_t>::max();
  if (total > limit) throw GroundingSizeExceeded(limit, n, true, a.name, ground_.size(), problem_label());
}

// The number of leading parameters the precondition of @p a depends on: bindings that differ
// in the others only (effect-only parameters) have the same precondition.
std::size_t Grounder::precondition_depth(const Action& a) {
  const std::size_t k = a.parameters.size();
  std::vector<char> mentioned(k, 0);
  mark_parameters(a.precondition, a.parameters, mentioned);
  std::size_t depth = 0;
  for (std::size_t i = 0; i < k; ++i)
    if (mentioned[i]) depth = i + 1;
  return depth;
}

void Grounder::ground_schema(std::uint32_t schema) {
  const Action& a = dom_.actions[schema];
  const std::size_t k = a.parameters.size();
  std::vector<const std::vector<std::uint32_t>*> domains(k);
  for (std::size_t i = 0; i < k; ++i) domains[i] = &objects_of(a.parameters[i].types);
  const std::vector<std::vector<const Condition*>> checks = static_checks(a);
  context_ = "action '" + a.name + "'";
  context_loc_ = a.location;
  auto passes = [&](std::size_t level) {
    for (const Condition* c : checks[level])
      if (inst_cond(*c).kind == GF::False) return false;
    return true;
  };
  std::vector<std::uint32_t> args(k);
  std::size_t depth = 0;
  // iterative enumeration
  std::vector<std::size_t> pos(k, 0);
  if (!passes(0)) return;
  check_binding_count(a, domains, checks);
  const std::size_t expected = reserve_for(a, domains, checks);
  bool reserved_flat = false;  // flat_atoms_ reserved after the first flat action
  // The bindings that differ from the last ground action's in effect-only parameters reuse its
  // precondition, which is the same.
  const std::size_t pre_depth = precondition_depth(a);
  GF pre;
  bool pre_valid = false;    // pre is that of the last ground action
  std::size_t changed = 0;   // the lowest parameter bound again since the last ground action
  auto emit = [&] {
    check_time(256);
    ctx_action_ = &a;
    ctx_args_ = &args;
    if (!pre_valid || changed < pre_depth) {
      pre = inst_cond(a.precondition);
      pre_valid = true;
    }
    changed = k;
    if (pre.kind != GF::False) {
      const bool keep = pre_depth < k;  // the next bindings may reuse it
      if (!keep) pre_valid = false;
      // inst_effect() into buffers that keep their capacity from one action to the next
      leaf_.add.clear();
      leaf_.del.clear();
      leaf_.tc = leaf_.rw = leaf_.cost = 0;
      rest_.clear();
      inst_effect_into(a.effect, leaf_, rest_);
      if (rest_.empty()) {
        ge_normalize_leaf(leaf_);  // as ge_finish()
        add_action(schema, args, pre, keep, leaf_);
      } else {
        GE eff = ge_finish(std::move(leaf_), std::move(rest_));
        add_action(schema, args, pre, keep, eff);
      }
      if (expected > 0 && !reserved_flat && ground_.back().flat) {
        reserved_flat = true;
        const SchemaAction& f = ground_.back();
        const std::size_t atoms = std::size_t{f.npos} + f.nneg + f.nadd + f.ndel;
        flat_atoms_.reserve(flat_atoms_.size() + expected * atoms);
      }
    }
    ctx_args_ = nullptr;
  };
  if (k == 0) {
    emit();
    return;
  }
  binding_.clear();
  std::size_t steps = 0;  // of the enumeration: bindings that static checks prune take time too
  while (true) {
    if (++steps % 4096 == 0) check_time();
    if (pos[depth] < domains[depth]->size()) {
      std::uint32_t o = (*domains[depth])[pos[depth]++];
      args[depth] = o;
      changed = std::min(changed, depth);
      binding_.resize(depth);
      binding_.emplace_back(a.parameters[depth].name, o);
      if (!passes(depth + 1)) continue;
      if (depth + 1 == k) {
        emit();
      } else {
        ++depth;
        pos[depth] = 0;
      }
    } else {
      if (depth == 0) break;
      --depth;
    }
  }
  binding_.clear();
  context_.clear();
}

bool Grounder::literal_conjunction(const GF& f) {
  auto literal = [](const GF& g) {
    return g.kind == GF::Atom || (g.kind == GF::Not && g.ch[0].kind == GF::Atom);
  };
  if (f.kind == GF::True || literal(f)) return true;
  if (f.kind != GF::And) return false;
  for (const auto& c : f.ch)
    if (!literal(c)) return false;
  return true;
}

void Grounder::add_action(std::uint32_t schema, const std::vector<std::uint32_t>& args, GF& pre, bool keep_pre,
                          GE& eff) {
  constexpr std::size_t kIndexMax = std::numeric_limits<std::uint32_t>::max();
  if (ground_.size() >= kIndexMax || action_args_.size() + args.size() > kIndexMax ||
      flat_atoms_.size() + 4 * std::size_t{std::numeric_limits<std::uint16_t>::max()} > kIndexMax)
    throw std::length_error("grounding problem " + problem_label() +
                            ": more ground actions than 32-bit indices can hold (set GroundOptions.memory_limit_bytes "
                            "to stop such groundings early)");
  if (opt_.max_ground_actions != 0 && ground_.size() >= opt_.max_ground_actions)
    throw GroundingSizeExceeded(opt_.max_ground_actions, ground_.size() + 1, false, dom_.actions[schema].name,
                                ground_.size(), problem_label());
  SchemaAction g;
  g.schema = schema;
  g.args = static_cast<std::uint32_t>(action_args_.size());
  action_args_.insert(action_args_.end(), args.begin(), args.end());
  const std::size_t W = words_so_far();
  std::size_t bytes = sizeof(SchemaAction) + args.size() * sizeof(std::uint32_t);
  std::size_t compiled = sizeof(detail::CAction);
  constexpr std::size_t kMax = std::numeric_limits<std::uint16_t>::max();
  std::size_t npos = 0, nneg = 0;
  auto count_literal = [&](const GF& l) { (l.kind == GF::Atom ? npos : nneg) += 1; };
  const bool flat = eff.kind == GE::Leaf && literal_conjunction(pre);
  if (flat) {
    if (pre.kind == GF::And) {
      for (const auto& c : pre.ch) count_literal(c);
    } else if (pre.kind != GF::True) {
      count_literal(pre);
    }
  }
  if (flat && npos <= kMax && nneg <= kMax && eff.add.size() <= kMax && eff.del.size() <= kMax) {
    SchemaAction& f = g;
    f.index = static_cast<std::uint32_t>(flat_atoms_.size());
    f.npos = static_cast<std::uint16_t>(npos);
    f.nneg = static_cast<std::uint16_t>(nneg);
    f.nadd = static_cast<std::uint16_t>(eff.add.size());
    f.ndel = static_cast<std::uint16_t>(eff.del.size());
    f.costs = intern_costs(LeafCosts{eff.tc, eff.rw, eff.cost});
    auto put = [&](bool positive) {
      auto one = [&](const GF& l) {
        if ((l.kind == GF::Atom) == positive) flat_atoms_.push_back(positive ? l.atom : l.ch[0].atom);
      };
      if (pre.kind == GF::And) {
        for (const auto& c : pre.ch) one(c);
      } else if (pre.kind != GF::True) {
        one(pre);
      }
    };
    put(true);
    put(false);
    flat_atoms_.insert(flat_atoms_.end(), eff.add.begin(), eff.add.end());
    flat_atoms_.insert(flat_atoms_.end(), eff.del.begin(), eff.del.end());
    // consecutive bindings that differ only in effect parameters have the same precondition,
    // which the compiled model then holds once (Compiler::cond)
    bool same_pre = false;
    if (!ground_.empty() && ground_.back().flat && ground_.back().schema == schema) {
      const SchemaAction& b = ground_.back();
      same_pre = b.npos == f.npos && b.nneg == f.nneg &&
                 std::equal(flat_atoms_.begin() + b.index, flat_atoms_.begin() + b.index + b.npos + b.nneg,
                            flat_atoms_.begin() + f.index);
    }
    g.flat = true;
    bytes += (npos + nneg + eff.add.size() + eff.del.size()) * sizeof(std::uint32_t);
    compiled += sizeof(detail::ENode) + 16 * W;
    if (!same_pre) compiled += sizeof(detail::Cond) + 16 * W;
  } else {
    std::size_t leaves = 0, inner = 0, conds = 1;
    count_nodes(eff, leaves, inner, conds);
    bytes += sizeof(TreeAction) + tree_bytes(pre) + tree_bytes(eff);
    compiled += (leaves + inner) * sizeof(detail::ENode) + (leaves + conds) * 16 * W +
                conds * sizeof(detail::Cond) + (leaves + inner) * (sizeof(std::uint32_t) + sizeof(Q));
    g.index = static_cast<std::uint32_t>(trees_.size());
    trees_.push_back(TreeAction{keep_pre ? pre : std::move(pre), std::move(eff)});
  }
  ground_.push_back(g);
  ground_bytes_ += bytes;
  projected_bytes_ += compiled;
  check_memory(ground_bytes_ + projected_bytes_);
}

}  // namespace
}  // namespace riskplan::ppddl::detail
