// Grounding, step 3: the state bits of the atoms left variable and relevant, and the compiled
// model: conditions and effects as bit masks over them (GroundModel::Impl).
// Part of the ground.cpp translation unit (included there, not compiled on its own; see there).

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "grounder.hpp"

namespace riskplan::ppddl::detail {
namespace {

namespace {

/// Compiles grounding-phase conditions and effects into the model's masks and trees, sharing
/// the conditions without a formula that have equal masks.
class Compiler {
 public:
  Compiler(GroundModel::Impl& m, const std::vector<std::int32_t>& bit) : m_(m), bit_(bit) {}

  std::uint32_t cond(const GF& f) {
    Cond c;
    scratch_.assign(2 * m_.W, 0);
    if (f.kind == GF::False) {
      c.always_false = true;
    } else if (f.kind != GF::True) {
      std::vector<const GF*> rest;
      auto literal = [&](const GF& g) {
        if (g.kind == GF::Atom) {
          set_bit(scratch_.data(), bit_[g.atom]);
          return true;
        }
        if (g.kind == GF::Not && g.ch[0].kind == GF::Atom) {
          set_bit(scratch_.data() + m_.W, bit_[g.ch[0].atom]);
          return true;
        }
        return false;
      };
      if (f.kind == GF::And) {
        for (const auto& ch : f.ch)
          if (!literal(ch)) rest.push_back(&ch);
      } else if (!literal(f)) {
        rest.push_back(&f);
      }
      if (rest.size() == 1) {
        c.formula = static_cast<std::int32_t>(formula(*rest[0]));
      } else if (rest.size() > 1) {
        std::vector<std::uint32_t> kids;
        for (const GF* r : rest) kids.push_back(formula(*r));
        c.formula = static_cast<std::int32_t>(node(FNode::And, 0, kids));
      }
    }
    return finish_cond(c);
  }

  /// The condition "all of @p pos and none of @p neg" (atom ids), as cond() compiles it.
  std::uint32_t literal_cond(const std::uint32_t* pos, std::size_t npos, const std::uint32_t* neg, std::size_t nneg) {
    Cond c;
    scratch_.assign(2 * m_.W, 0);
    for (std::size_t i = 0; i < npos; ++i) set_bit(scratch_.data(), bit_[pos[i]]);
    for (std::size_t i = 0; i < nneg; ++i) set_bit(scratch_.data() + m_.W, bit_[neg[i]]);
    return finish_cond(c);
  }

  /// A leaf adding @p add and deleting @p del (atom ids), of cost @p cost, as effect() compiles it.
  std::uint32_t leaf(const std::uint32_t* add, std::size_t nadd, const std::uint32_t* del, std::size_t ndel,
                     double cost) {
    ENode n;
    n.kind = ENode::Leaf;
    n.mask_off = static_cast<std::uint32_t>(m_.masks.size());
    m_.masks.resize(m_.masks.size() + 2 * m_.W, 0);
    std::uint64_t* m = m_.masks.data() + n.mask_off;
    for (std::size_t i = 0; i < nadd; ++i) set_bit(m, bit_[add[i]]);
    for (std::size_t i = 0; i < ndel; ++i) set_bit(m + m_.W, bit_[del[i]]);
    n.cost = cost;
    m_.enodes.push_back(n);
    return static_cast<std::uint32_t>(m_.enodes.size() - 1);
  }

  /// Bytes of the compiled structure so far (for the memory budget).
  std::size_t bytes() const {
    return m_.masks.size() * sizeof(std::uint64_t) + m_.conds.size() * sizeof(Cond) +
           m_.fnodes.size() * sizeof(FNode) + m_.fchildren.size() * sizeof(std::uint32_t) +
           m_.enodes.size() * sizeof(ENode) + m_.echildren.size() * sizeof(std::uint32_t) +
           (m_.eprobs.size() + m_.remainders.size()) * sizeof(Q) + m_.actions.size() * sizeof(CAction) +
           slots_.size() * sizeof(std::uint32_t);
  }

  std::uint32_t effect(const GE& e) {
    ENode n;
    switch (e.kind) {
      case GE::Leaf: {
        n.kind = ENode::Leaf;
        n.mask_off = static_cast<std::uint32_t>(m_.masks.size());
        m_.masks.resize(m_.masks.size() + 2 * m_.W, 0);
        for (auto a : e.add) set_bit(n.mask_off, bit_[a]);
        for (auto a : e.del) set_bit(n.mask_off + static_cast<std::uint32_t>(m_.W), bit_[a]);
        n.cost = e.cost;
        break;
      }
      case GE::When: {
        n.kind = ENode::When;
        n.cond = cond(e.cond);
        std::uint32_t child = effect(e.ch[0]);
        n.begin = static_cast<std::uint32_t>(m_.echildren.size());
        n.count = 1;
        m_.echildren.push_back(child);
        m_.eprobs.push_back(Q{1, 1});
        break;
      }
      case GE::And:
      case GE::Prob: {
        n.kind = e.kind == GE::And ? ENode::And : ENode::Prob;
        std::vector<std::uint32_t> kids;
        for (const auto& c : e.ch) kids.push_back(effect(c));
        n.begin = static_cast<std::uint32_t>(m_.echildren.size());
        n.count = static_cast<std::uint32_t>(kids.size());
        Q sum;
        for (std::size_t i = 0; i < kids.size(); ++i) {
          m_.echildren.push_back(kids[i]);
          Q p = e.kind == GE::Prob ? e.probs[i] : Q{1, 1};
          m_.eprobs.push_back(p);
          if (e.kind == GE::Prob) sum = q_add(sum, p, "compile");
        }
        if (e.kind == GE::Prob) {
          n.cond = static_cast<std::uint32_t>(m_.remainders.size());
          m_.remainders.push_back(q_sub(Q{1, 1}, sum, "compile"));
        }
        break;
      }
    }
    m_.enodes.push_back(n);
    return static_cast<std::uint32_t>(m_.enodes.size() - 1);
  }

 private:
  GroundModel::Impl& m_;
  const std::vector<std::int32_t>& bit_;

  std::vector<std::uint64_t> scratch_;  // the masks of the condition being compiled
  // Conditions without a formula are shared: open addressing on their masks, cond indices
  // (kFree: empty); a precondition shared by the many bindings of effect-only parameters is
  // held once.
  static constexpr std::uint32_t kFree = ~std::uint32_t{0};
  std::vector<std::uint32_t> slots_;
  std::size_t shared_ = 0;  // conditions in slots_

  static void set_bit(std::uint64_t* m, std::int32_t b) {
    if (b < 0) throw std::logic_error("grounding: atom without a state bit in a compiled condition");
    m[static_cast<std::uint32_t>(b) / 64] |= std::uint64_t{1} << (static_cast<std::uint32_t>(b) % 64);
  }
  void set_bit(std::uint32_t off, std::int32_t b) { set_bit(m_.masks.data() + off, b); }

  std::size_t hash_masks(const std::uint64_t* w) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = 0; i < 2 * m_.W; ++i) {
      h = (h ^ w[i]) * 0xBF58476D1CE4E5B9ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
  bool same_masks(const Cond& c, const std::uint64_t* w) const {
    return std::equal(w, w + 2 * m_.W, m_.masks.begin() + c.mask_off);
  }

  /// Adds @p c with the masks in scratch_ (a literal both required and forbidden makes it always
  /// false), or returns the equal condition compiled before.
  std::uint32_t finish_cond(Cond c) {
    const std::uint64_t* w = scratch_.data();
    for (std::size_t i = 0; i < m_.W; ++i)
      if (w[i] & w[m_.W + i]) c.always_false = true;
    const bool share = c.formula < 0 && !c.always_false;
    std::size_t slot = 0;
    if (share) {
      if ((shared_ + 1) * 2 > slots_.size()) {
        slots_.assign(std::max<std::size_t>(64, 2 * slots_.size()), kFree);
        const std::size_t mask = slots_.size() - 1;
        for (std::uint32_t i = 0; i < m_.conds.size(); ++i) {
          const Cond& o = m_.conds[i];
          if (o.formula >= 0 || o.always_false) continue;
          std::size_t h = hash_masks(m_.masks.data() + o.mask_off) & mask;
          while (slots_[h] != kFree) h = (h + 1) & mask;
          slots_[h] = i;
        }
      }
      const std::size_t mask = slots_.size() - 1;
      for (slot = hash_masks(w) & mask; slots_[slot] != kFree; slot = (slot + 1) & mask)
        if (same_masks(m_.conds[slots_[slot]], w)) return slots_[slot];
    }
    c.mask_off = static_cast<std::uint32_t>(m_.masks.size());
    m_.masks.insert(m_.masks.end(), scratch_.begin(), scratch_.end());
    m_.conds.push_back(c);
    const auto id = static_cast<std::uint32_t>(m_.conds.size() - 1);
    if (share) {
      slots_[slot] = id;
      ++shared_;
    }
    return id;
  }

  std::uint32_t node(FNode::Kind k, std::uint32_t atom, const std::vector<std::uint32_t>& kids) {
    FNode n;
    n.kind = k;
    n.atom = atom;
    n.begin = static_cast<std::uint32_t>(m_.fchildren.size());
    n.count = static_cast<std::uint32_t>(kids.size());
    m_.fchildren.insert(m_.fchildren.end(), kids.begin(), kids.end());
    m_.fnodes.push_back(n);
    return static_cast<std::uint32_t>(m_.fnodes.size() - 1);
  }

  std::uint32_t formula(const GF& f) {
    switch (f.kind) {
      case GF::True: return node(FNode::True, 0, {});
      case GF::False: return node(FNode::False, 0, {});
      case GF::Atom: {
        std::int32_t b = bit_[f.atom];
        if (b < 0) throw std::logic_error("grounding: atom without a state bit in a compiled formula");
        return node(FNode::Atom, static_cast<std::uint32_t>(b), {});
      }
      default: {
        std::vector<std::uint32_t> kids;
        for (const auto& c : f.ch) kids.push_back(formula(c));
        FNode::Kind k = f.kind == GF::Not ? FNode::Not
                                : f.kind == GF::And ? FNode::And
                                                    : FNode::Or;
        return node(k, 0, kids);
      }
    }
  }
};

}  // namespace

void Grounder::assign_state_bits(GroundModel::Impl& impl) {
  const std::size_t n_atoms = atom_names_.size();
  bit_.assign(n_atoms, -1);
  GroundStats& st = impl.stats;
  impl.constant_true = static_true_names_;
  for (std::size_t i = 0; i < n_atoms; ++i) {
    if (value_[i] == 1 && reached_[i]) impl.constant_true.push_back(atom_names_[i]);
    if (value_[i] != 2 || !relevant_[i]) continue;
    bit_[i] = static_cast<std::int32_t>(impl.atom_names.size());
    impl.atom_names.push_back(atom_names_[i]);
  }
  {
    std::size_t n_static = 0;
    for (std::size_t i = 0; i < n_atoms; ++i)
      if (value_[i] != 2) ++n_static;
    st.static_atoms = n_static + static_true_.size();
  }
  st.relevant_atoms = impl.atom_names.size();
  impl.W = std::max<std::size_t>(1, (impl.atom_names.size() + 63) / 64);
}

void Grounder::compile(GroundModel::Impl& impl) {
  stage_ = "compiling the model";
  const std::size_t n_atoms = atom_names_.size();
  GroundStats& st = impl.stats;
  impl.base_cost = cost_mode_ == 0 ? 1.0 : 0.0;
  Compiler comp(impl, bit_);
  impl.goal = comp.cond(goal_);
  {
    // (reserving the effect nodes and masks as well made the peak resident size larger: 3.04
    // instead of 2.68 GB on ippc2008 rectangle-tireworld p15)
    std::size_t n = 0;
    for (const auto& a : ground_) n += a.kept ? 1 : 0;
    impl.actions.reserve(n);
  }
  std::size_t args_end = 0;  // the kept actions' arguments, moved to the front of action_args_
  std::size_t compiled = 0;
  for (auto& a : ground_) {
    if (!a.kept) continue;
    if (++compiled % 4096 == 0) {
      check_time();
      check_memory(ground_bytes_ + comp.bytes());
    }
    CAction c;
    c.schema = a.schema;
    if (a.flat) {
      const SchemaAction& f = a;
      const std::uint32_t* at = flat_atoms_.data();
      c.pre = comp.literal_cond(at + f.pos(), f.npos, at + f.neg(), f.nneg);
      c.effect = comp.leaf(at + f.add(), f.nadd, at + f.del(), f.ndel, costs_[f.costs].cost);
      c.simple = true;
      c.deterministic = true;
    } else {
      TreeAction& t = trees_[a.index];
      c.pre = comp.cond(t.pre);
      c.effect = comp.effect(t.eff);
      c.simple = impl.enodes[c.effect].kind == ENode::Leaf;
      c.deterministic = !impl.has_prob(c.effect);
      if (!c.deterministic) {
        const ENode& root = impl.enodes[c.effect];
        if (!impl.has_when(c.effect)) c.independent = static_cast<std::int32_t>(c.effect);
        else if (root.kind == ENode::When && !impl.has_when(impl.echildren[root.begin]))
          c.independent = static_cast<std::int32_t>(impl.echildren[root.begin]);
      }
    }
    c.min_cost = impl.base_cost + min_cost(a);
    if (!a.flat) trees_[a.index] = TreeAction{};  // compiled: no longer needed
    if (c.min_cost < 0) st.negative_costs = true;
    if (impl.conds[c.pre].always_false) continue;
    const std::size_t arity = dom_.actions[a.schema].parameters.size();
    std::copy(action_args_.begin() + a.args, action_args_.begin() + a.args + arity, action_args_.begin() + args_end);
    c.args = static_cast<std::uint32_t>(args_end);
    args_end += arity;
    impl.actions.push_back(c);
  }
  st.estimated_bytes = ground_bytes_ + comp.bytes();
  check_memory(st.estimated_bytes);
  st.relevant_actions = impl.actions.size();
  action_args_.resize(args_end);
  if (args_end < action_args_.capacity() / 2) action_args_.shrink_to_fit();
  impl.action_args = std::move(action_args_);
  impl.object_names = obj_names_;
  for (const auto& a : dom_.actions) {
    impl.schema_names.push_back(a.name);
    impl.schema_arity.push_back(static_cast<std::uint32_t>(a.parameters.size()));
  }
  impl.initial_words.assign(impl.W, 0);
  for (std::size_t i = 0; i < n_atoms; ++i)
    if (atom_init_[i] && bit_[i] >= 0)
      impl.initial_words[static_cast<std::size_t>(bit_[i]) / 64] |= std::uint64_t{1} << (bit_[i] % 64);
}

}  // namespace
}  // namespace riskplan::ppddl::detail
