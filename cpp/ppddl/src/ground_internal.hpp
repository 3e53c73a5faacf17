#pragma once
// Internal representation of a ground model, shared by the grounding steps (ground*.cpp), the
// model (ground_model.cpp), its symmetry (symmetry.cpp) and its heuristics (heuristics.cpp, relaxed_task.cpp).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "riskplan/mdp/model.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl::detail {

/// An exact rational with 128-bit numerator and denominator (den > 0). Not always in lowest
/// terms: q_add and q_mul leave small results unreduced; q_to_double and q_str give the same
/// for every representation of a value, and the operations reduce where values grow large.
struct Q {
  __int128 n = 0;
  __int128 d = 1;
};
Q q_make(std::int64_t num, std::int64_t den, const std::string& context);
/// a + b; throws std::overflow_error mentioning @p context when the result does not fit.
Q q_add(const Q& a, const Q& b, const std::string& context);
Q q_sub(const Q& a, const Q& b, const std::string& context);
Q q_mul(const Q& a, const Q& b, const std::string& context);
int q_cmp(const Q& a, const Q& b, const std::string& context);
double q_to_double(const Q& a);
inline bool q_is_zero(const Q& a) { return a.n == 0; }
std::string q_str(const Q& a);

/// A node of a compiled condition over state bits.
struct FNode {
  enum Kind : std::uint8_t { True, False, Atom, Not, And, Or };
  Kind kind = True;
  std::uint32_t atom = 0;   // Atom: bit index
  std::uint32_t begin = 0;  // children in Compiled::fchildren
  std::uint32_t count = 0;
};

/// A compiled condition: a conjunction of literals as masks, plus an optional formula for the
/// rest.
struct Cond {
  std::uint32_t mask_off = 0;  // pos mask at mask_off, neg mask at mask_off + W
  std::int32_t formula = -1;   // FNode root, -1 when none
  bool always_false = false;
};

/// A node of a compiled effect (32 bytes: a model may hold tens of millions).
struct ENode {
  enum Kind : std::uint8_t { Leaf, And, When, Prob };
  Kind kind = Leaf;
  std::uint32_t mask_off = 0;  // Leaf: add mask at mask_off, delete mask at mask_off + W
  double cost = 0;             // Leaf: cost contribution
  std::uint32_t cond = 0;      // When: index into conds; Prob: its "no change" mass in remainders
  std::uint32_t begin = 0;     // children in echildren (Prob: probabilities in eprobs too)
  std::uint32_t count = 0;
};

/// A ground action. Its label "(name arg1 arg2 ...)" is not stored: it is built on demand from
/// the schema and the argument objects (GroundModel::Impl::action_label). 32 bytes: a model may
/// hold tens of millions.
struct CAction {
  std::uint32_t schema = 0;  // index into GroundModel::Impl::schema_names / schema_arity
  std::uint32_t args = 0;    // its arguments (object ids) at action_args[args, args + arity)
  std::uint32_t pre = 0;  // index into conds (conditions with equal masks are shared)
  std::uint32_t effect = 0;  // ENode root
  bool simple = false;       // effect is a single leaf
  bool deterministic = false;  // effect has no probabilistic node (one outcome in every state)
  /// An effect node whose outcome distribution does not depend on the state (no `when` below
  /// it): the whole effect, or the body of a root `when`; -1 when none. Its entries are
  /// computed once per action (GroundModel::Impl::ecache_*).
  std::int32_t independent = -1;
  double min_cost = 0;       // minimum outcome cost
};

}  // namespace riskplan::ppddl::detail

namespace riskplan::ppddl {

class RelaxedTask;  // relaxed_task.hpp

struct GroundModel::Impl {
  GroundOptions options;
  GroundStats stats;
  std::size_t W = 1;  // words per state
  std::vector<std::string> atom_names;
  std::vector<std::string> constant_true;

  // compiled structure
  std::vector<std::uint64_t> masks;
  std::vector<detail::FNode> fnodes;
  std::vector<std::uint32_t> fchildren;
  std::vector<detail::Cond> conds;
  std::vector<detail::ENode> enodes;
  std::vector<std::uint32_t> echildren;
  std::vector<detail::Q> eprobs;  // parallel to echildren for Prob nodes
  std::vector<detail::Q> remainders;  // of Prob nodes (ENode::cond)
  std::vector<detail::CAction> actions;
  double base_cost = 0;  // added to every outcome of every action (1 with unit costs)
  double min_action_cost = std::numeric_limits<double>::quiet_NaN();  // GroundModel::min_transition_cost, once computed
  // what action labels are made of
  std::vector<std::string> schema_names;       // action schemas, as the domain spells them
  std::vector<std::uint32_t> schema_arity;     // their parameter counts
  std::vector<std::string> object_names;       // objects and constants
  std::vector<std::uint32_t> action_args;      // arena of argument object ids (CAction::args)
  /// "(name arg1 arg2 ...)" of action @p a.
  std::string action_label(std::size_t a) const;
  // Symmetry (symmetry.cpp): the classes of interchangeable objects (detail::
  // interchangeable_objects) and, built on first use, per object its class (~0: none) and the
  // state atoms naming it with their patterns (the atom with the object written "*").
  std::vector<std::vector<std::string>> symmetry_classes;
  bool symmetry_built = false, symmetry_active = false;
  std::vector<std::uint32_t> object_class;
  struct SymAtom {
    std::uint32_t bit, pattern;
  };
  std::vector<std::uint32_t> sym_atoms_begin;
  std::vector<SymAtom> sym_atoms;
  std::vector<std::uint32_t> class_objects_begin, class_objects;  // active classes' objects
  void build_symmetry();
  bool canonical_key(mdp::StateId s, std::vector<std::uint64_t>& key);
  std::uint32_t goal = 0;  // index into conds
  std::vector<std::uint64_t> initial_words;

  // discovered states
  std::vector<std::uint64_t> states;  // W words per state
  std::vector<std::uint8_t> goal_flag;
  /// Open addressing on the states: slot = (32 hash bits << 32) | state id, ~0 empty. The hash
  /// bits place the slot and reject most mismatches without reading the state's words, and a
  /// growing table is rebuilt without hashing the states again.
  std::vector<std::uint64_t> table;
  std::vector<std::uint64_t> app_off;  // per state; ~0 when not computed
  std::vector<std::uint32_t> app_count;
  std::vector<std::uint32_t> app;  // arena of applicable action ids
  bool initialized = false;
  // Applicability index (built on first use): each action is listed under one atom its
  // precondition requires (the one fewest preconditions require), or among the always-checked
  // actions when it requires none; a state only checks the actions listed under its true atoms.
  bool app_index_built = false;
  std::vector<std::uint32_t> key_begin, key_actions;  // atom -> actions keyed on it
  std::vector<std::uint32_t> unkeyed_actions;
  std::vector<std::uint8_t> unkeyed_trivial;  // per unkeyed action: its precondition is empty
  std::vector<std::uint32_t> app_scratch;

  // scratch for effect evaluation
  std::vector<detail::Q> dp;
  std::vector<double> dc;
  std::vector<std::uint64_t> dm;
  std::vector<std::uint64_t> tmp_state;
  std::vector<std::uint64_t> succ;
  std::vector<std::uint64_t> det_masks;  // add, delete masks of eval_deterministic (2 W words)
  std::vector<std::uint32_t> idx;
  struct Key2 {  // merge_entries() with one word per mask: the masks' sort keys, cost, entry
    std::uint64_t add, del;
    double cost;
    std::uint32_t entry;
  };
  std::vector<Key2> keys2;
  struct Succ {
    mdp::StateId target;
    double cost;
    detail::Q p;
    double pd = 0;  // p as a double (cached entries)
  };
  std::vector<Succ> succs;
  std::vector<detail::Q> mp;
  std::vector<double> mc;
  std::vector<std::uint64_t> mm;

  std::shared_ptr<RelaxedTask> relaxed;
  /// The relaxation of the likely-outcome determinization (GroundModel::replan_heuristic(ratio))
  /// and its ratio, built on first use.
  std::shared_ptr<RelaxedTask> relaxed_likely;
  double relaxed_likely_ratio = -1;

  const std::uint64_t* state(mdp::StateId s) const { return states.data() + std::size_t(s) * W; }
  bool eval(const detail::Cond& c, const std::uint64_t* s) const;
  bool eval_formula(std::uint32_t node, const std::uint64_t* s) const;
  mdp::StateId intern(const std::uint64_t* words);
  void ensure_initialized();
  void compute_applicable(mdp::StateId s);
  void build_app_index();
  void eval_effect(std::uint32_t node, const std::uint64_t* s, const std::string& action);
  /// A deterministic effect (no Prob node): ORs its add and delete masks into @p add / @p del
  /// and returns its cost, summed in the order eval_effect() sums it.
  double eval_deterministic(std::uint32_t node, const std::uint64_t* s, std::uint64_t* add, std::uint64_t* del) const;
  bool has_prob(std::uint32_t node) const;
  bool has_when(std::uint32_t node) const;
  // Per action: the entries (exact probability, its double, cost, add and delete masks) of its
  // `independent` node, filled on first use; ecache_off[a] is kNoCache until then.
  static constexpr std::uint32_t kNoCache = ~std::uint32_t{0};
  std::vector<std::uint32_t> ecache_off, ecache_count;
  std::vector<detail::Q> ecache_p;
  std::vector<double> ecache_pd, ecache_c;
  std::vector<std::uint64_t> ecache_m;
  void merge_entries(std::size_t base, const std::string& action);
  void push_entry(const detail::Q& p, double cost, const std::uint64_t* add, const std::uint64_t* del);
};

}  // namespace riskplan::ppddl
