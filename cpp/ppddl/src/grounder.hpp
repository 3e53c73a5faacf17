#pragma once
// The Grounder: the state of one ground() call and its steps, which live in
// ground_instantiate.inc (binding enumeration with static pruning), ground_analysis.inc (relaxed
// reachability, the cost model, constant folding and relevance) and ground_compile.inc (state
// bits and the compiled model); ground.cpp runs them in order.
// Included by ground.cpp and its parts only: everything here has internal linkage (see ground.cpp).

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ground_internal.hpp"
#include "ground_tree.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl::detail {
namespace {

/// Open-addressing map from a ground atom (predicate id, argument object ids) to a number:
/// grounding looks atoms up once per literal of every ground action, so without allocating.
class AtomTable {
 public:
  static constexpr std::uint32_t kMissing = ~std::uint32_t{0};
  std::uint32_t find(std::uint32_t pred, const std::uint32_t* args, std::size_t n) const {
    if (slots_.empty()) return kMissing;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t h = hash(pred, args, n) & mask;; h = (h + 1) & mask) {
      const std::uint32_t e = slots_[h];
      if (e == kMissing) return kMissing;
      if (equal(e, pred, args, n)) return values_[e];
    }
  }
  /// Inserts (key -> value) unless the key is present; returns the value stored for the key.
  std::uint32_t insert(std::uint32_t pred, const std::uint32_t* args, std::size_t n, std::uint32_t value) {
    if ((values_.size() + 1) * 2 > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    std::size_t h = hash(pred, args, n) & mask;
    for (;; h = (h + 1) & mask) {
      const std::uint32_t e = slots_[h];
      if (e == kMissing) break;
      if (equal(e, pred, args, n)) return values_[e];
    }
    slots_[h] = static_cast<std::uint32_t>(values_.size());
    offsets_.push_back(static_cast<std::uint32_t>(keys_.size()));
    keys_.push_back(pred);
    keys_.push_back(static_cast<std::uint32_t>(n));
    keys_.insert(keys_.end(), args, args + n);
    values_.push_back(value);
    return value;
  }
  std::size_t size() const { return values_.size(); }

 private:
  std::vector<std::uint32_t> slots_;    // entry index or kMissing; size a power of two
  std::vector<std::uint32_t> offsets_;  // entry -> its key in keys_: pred, n, args...
  std::vector<std::uint32_t> keys_;
  std::vector<std::uint32_t> values_;

  static std::size_t hash(std::uint32_t pred, const std::uint32_t* args, std::size_t n) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (pred + 1) ^ n;
    for (std::size_t i = 0; i < n; ++i) {
      h ^= args[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
  bool equal(std::uint32_t e, std::uint32_t pred, const std::uint32_t* args, std::size_t n) const {
    const std::uint32_t* k = keys_.data() + offsets_[e];
    if (k[0] != pred || k[1] != n) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (k[2 + i] != args[i]) return false;
    return true;
  }
  void grow() {
    slots_.assign(slots_.empty() ? 64 : slots_.size() * 2, kMissing);
    const std::size_t mask = slots_.size() - 1;
    for (std::uint32_t e = 0; e < values_.size(); ++e) {
      const std::uint32_t* k = keys_.data() + offsets_[e];
      std::size_t h = hash(k[0], k + 2, k[1]) & mask;
      while (slots_[h] != kMissing) h = (h + 1) & mask;
      slots_[h] = e;
    }
  }
};

/// A ground action while grounding. Its label is not stored: it is its schema and its argument
/// objects (GroundModel::Impl::action_label). Its precondition and effect are either a tree
/// (TreeAction) or, for the common shape of actions with many bindings (a precondition that is a
/// conjunction of literals, an effect that is one leaf of atom changes and costs), flat: the
/// tree of such an action takes hundreds of bytes and several heap blocks, the flat one 28 bytes
/// here plus its atoms in a shared arena. Both are analysed to the same result (the Grounder's
/// analysis members, which take either).
///
/// Flat: a precondition that is a conjunction of literals (pos atoms, then neg atoms) and an
/// effect that is one leaf (add atoms, then delete atoms); the four lists are consecutive in
/// Grounder::flat_atoms_ from `index`, and the analyses only ever remove entries, in place. The
/// leaf's total-cost and reward deltas and its cost are Grounder::costs_[costs] (shared: the
/// bindings of a schema mostly have the same).
struct SchemaAction {
  std::uint32_t schema = 0;  // index into the domain's actions
  std::uint32_t args = 0;    // argument object ids at Grounder::action_args_[args, args + arity)
  std::uint32_t index = 0;   // flat: its lists in Grounder::flat_atoms_; else into Grounder::trees_
  std::uint16_t npos = 0, nneg = 0, nadd = 0, ndel = 0;  // flat: the lengths of the lists
  std::uint32_t costs = 0;   // flat: into Grounder::costs_
  bool flat = false;
  bool kept = true;
  std::uint32_t pos() const { return index; }
  std::uint32_t neg() const { return index + npos; }
  std::uint32_t add() const { return index + npos + nneg; }
  std::uint32_t del() const { return index + npos + nneg + nadd; }
};

struct TreeAction {
  GF pre;
  GE eff;
};

static_assert(sizeof(SchemaAction) <= 28, "a ground action's record while grounding (13M of them on rectangle-tireworld p15)");

/// The cost fields of a flat action's leaf (as GE's).
struct LeafCosts {
  double tc = 0, rw = 0, cost = 0;
};

class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, const GroundOptions& o) : dom_(d), prob_(p), opt_(o) {}

  /// Grounds the task: the steps below, in order (ground.cpp).
  std::unique_ptr<GroundModel::Impl> run();

 private:
  // --- the steps of run() ---------------------------------------------------------------------
  /// Objects, types and the initial state; every schema's ground actions; the goal (goal_).
  void instantiate();
  /// Relaxed reachability from the initial state (reached_); keeps the ground actions it finds
  /// applicable, in order.
  void keep_reachable();
  /// The cost model (cost_mode_) from the file's metric and the actions' cost deltas, applied
  /// to every action.
  void choose_cost_model(GroundStats& stats);
  /// Constant folding and relevance analysis to a fixpoint (value_, relevant_, kept flags).
  void fold_and_prune();
  /// The state bits (bit_) of the non-constant relevant atoms, and the atom figures.
  void assign_state_bits(GroundModel::Impl& impl);
  /// The compiled goal and actions, the label arena and the initial state.
  void compile(GroundModel::Impl& impl);

  // Steps of fold_and_prune(): each returns whether it changed anything that calls for another
  // round.
  bool mark_constants();
  bool fold_actions(const std::vector<std::uint8_t>& value_before, bool first_round);
  bool drop_irrelevant();

  // Results of the steps, read by the later ones.
  GF goal_;                          // the goal condition (folded by fold_and_prune())
  std::vector<char> reached_;        // per atom: relaxed reachable from the initial state
  int cost_mode_ = 0;                // 0 unit costs, 1 total-cost, 2 reward
  // Per action schema: its effect changes total-cost / reward (by any amount, 0 included), so
  // that costs written as 0 are costs of 0, not the absence of costs (unit costs).
  std::vector<char> schema_writes_tc_, schema_writes_rw_;
  std::vector<std::uint8_t> value_;  // per atom: 0 constant false, 1 constant true, 2 variable
  std::vector<char> relevant_;       // per atom: some goal, precondition or condition reads it
  std::size_t nonconstant_first_ = 0;  // reached atoms not constant after the first round
  std::vector<std::int32_t> bit_;    // per atom: its state bit, -1 when it has none

  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::size_t ticks_ = 0;
  std::size_t instantiated_ = 0;  // ground actions instantiated (once instantiation is over)
  std::string stage_ = "instantiating the actions";  // for GroundingBudgetExceeded
  std::string problem_label() const {
    return "'" + prob_.name + "'" + (prob_.location.file.empty() ? "" : " (" + prob_.location.file + ")");
  }
  /// Throws GroundingBudgetExceeded past the time limit; @p every: check the clock only every
  /// so many calls (cheap steps).
  /// Also makes the progress reports (GroundOptions::progress).
  void check_time(std::size_t every = 1) {
    if (!(opt_.time_limit_s > 0 || opt_.progress) || ++ticks_ % every != 0) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    if (opt_.time_limit_s > 0 && elapsed + opt_.time_spent_s > opt_.time_limit_s)
      throw GroundingBudgetExceeded(opt_.time_limit_s, std::max(ground_.size(), instantiated_), problem_label(),
                                    stage_);
    if (opt_.progress && elapsed >= next_report_s_) {
      GroundProgress p;
      p.elapsed_s = elapsed;
      p.stage = stage_;
      p.ground_actions = std::max(ground_.size(), instantiated_);
      opt_.progress(p);
      next_report_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() +
                       opt_.progress_interval_s;
    }
  }
  double next_report_s_ = 0;  // elapsed seconds of the next progress report (set in run())

  const Domain& dom_;
  const Problem& prob_;
  const GroundOptions& opt_;

  // objects and types
  std::vector<std::string> obj_names_;
  std::vector<std::vector<std::string>> obj_types_;
  std::unordered_map<std::string, std::uint32_t> obj_index_;
  std::unordered_map<std::string, std::vector<std::string>> type_parents_;
  std::unordered_map<std::string, std::vector<std::uint32_t>> type_objects_cache_;

  // predicates and atoms
  std::unordered_map<std::string, std::uint32_t> pred_index_;
  std::vector<std::string> pred_names_;
  std::vector<char> pred_static_;
  AtomTable static_true_;  // static atoms true in init
  std::vector<std::string> static_true_names_;
  AtomTable atom_index_;
  std::unordered_map<const std::string*, std::uint32_t> pred_of_name_;  // pred_id by AST string
  std::vector<std::uint32_t> args_;  // scratch: the arguments of the atom being resolved
  std::unordered_map<const Effect*, std::vector<Q>> prob_cache_;  // checked branch probabilities
  std::vector<std::string> atom_names_;
  std::vector<char> atom_init_;
  std::unordered_map<std::string, double> fluent_values_;

  // binding stack
  std::vector<std::pair<std::string, std::uint32_t>> binding_;
  std::string context_;  // what is being grounded, for errors (see context())
  // While a ground action is instantiated: its arguments; context() then names the action,
  // "action (name arg ...)", built only when an error or the exact arithmetic needs it.
  const Action* ctx_action_ = nullptr;
  const std::vector<std::uint32_t>* ctx_args_ = nullptr;
  mutable std::string ctx_label_;
  const std::string& context() const {
    if (!ctx_args_) return context_;
    ctx_label_.assign("action (");
    ctx_label_ += ctx_action_->name;
    for (auto o : *ctx_args_) {
      ctx_label_ += ' ';
      ctx_label_ += obj_names_[o];
    }
    ctx_label_ += ')';
    return ctx_label_;
  }
  SourceLocation context_loc_;

  std::vector<SchemaAction> ground_;
  std::vector<TreeAction> trees_;
  std::vector<LeafCosts> costs_;  // of the flat actions, each distinct (bit for bit) once
  std::map<std::array<std::uint64_t, 3>, std::uint32_t> costs_index_;
  static std::array<std::uint64_t, 3> costs_key(const LeafCosts& c) {
    std::array<std::uint64_t, 3> key{};
    std::memcpy(key.data(), &c.tc, 8);
    std::memcpy(key.data() + 1, &c.rw, 8);
    std::memcpy(key.data() + 2, &c.cost, 8);
    return key;
  }
  /// The index of @p c in costs_ (added when new; the last one found is remembered, as the
  /// bindings of a schema mostly ask for the same).
  std::uint32_t intern_costs(const LeafCosts& c) {
    const std::array<std::uint64_t, 3> key = costs_key(c);
    if (last_costs_valid_ && key == last_costs_key_) return last_costs_;
    auto it = costs_index_.find(key);
    if (it == costs_index_.end()) {
      it = costs_index_.emplace(key, static_cast<std::uint32_t>(costs_.size())).first;
      costs_.push_back(c);
    }
    last_costs_valid_ = true;
    last_costs_key_ = key;
    last_costs_ = it->second;
    return it->second;
  }
  bool last_costs_valid_ = false;
  std::array<std::uint64_t, 3> last_costs_key_{};
  std::uint32_t last_costs_ = 0;
  std::vector<std::uint32_t> flat_atoms_;   // the lists of the flat actions
  std::vector<std::uint32_t> action_args_;  // argument object ids of the ground actions

  // Memory budget (GroundOptions::memory_limit_bytes): a running estimate of the bytes of the
  // grounding-phase actions (records, arenas, trees, atom names) and of the compiled structure
  // they will need (projected while instantiating, measured while compiling).
  std::size_t ground_bytes_ = 0;
  std::size_t projected_bytes_ = 0;
  void check_memory(std::size_t estimate) const {
    if (opt_.memory_limit_bytes != 0 && estimate > opt_.memory_limit_bytes)
      throw GroundingMemoryExceeded(opt_.memory_limit_bytes, estimate, std::max(ground_.size(), instantiated_),
                                    problem_label(), stage_);
  }
  /// Words per state if every atom found so far had a bit (the compiled masks' size).
  std::size_t words_so_far() const { return std::max<std::size_t>(1, (atom_names_.size() + 63) / 64); }
  /// Records a ground action that passed instantiation (flat when its shape allows).
  /// @p pre is moved from unless @p keep_pre.
  /// @p eff is moved from when the action is kept as a tree.
  void add_action(std::uint32_t schema, const std::vector<std::uint32_t>& args, GF& pre, bool keep_pre, GE& eff);
  GE leaf_;                // the effect being instantiated (see ground_schema())
  std::vector<GE> rest_;
  static bool literal_conjunction(const GF& f);
  // The analyses of run() on either representation (the tree ones are the free functions of
  // the same names; the flat ones give what those give on the tree of a flat action).
  bool relaxed_true(const SchemaAction& a, const std::vector<char>& reached) const;
  bool relaxed_adds(const SchemaAction& a, std::vector<char>& reached) const;
  void collect_changes(const SchemaAction& a, std::vector<char>& added, std::vector<char>& deleted) const;
  bool mentions_any(const SchemaAction& a, const std::vector<char>& mark) const;  // pre or effect, conditions too
  bool effect_mentions(const SchemaAction& a, const std::vector<char>& mark) const;  // atom changes only
  void read_atoms(const SchemaAction& a, std::vector<char>& read) const;
  /// Folds the precondition; false when it becomes false.
  bool fold_pre(SchemaAction& a, const std::vector<std::uint8_t>& value);
  /// Folds the effect; drops the changes of atoms that are not @p relevant.
  void fold_effect(SchemaAction& a, const std::vector<std::uint8_t>& value, const std::vector<char>& relevant);
  void drop_noop_changes(SchemaAction& a);
  bool has_atom_changes(const SchemaAction& a) const;
  double min_cost(const SchemaAction& a) const;
  void scan_costs(const SchemaAction& a, bool& any_tc, bool& any_rw) const;
  void set_costs(SchemaAction& a, int mode);  // tree actions (set_flat_costs() does the flat ones)
  void set_flat_costs(int mode);
  /// Removes, in place, the entries of the four lists of @p f for which keep(list, atom) is false
  /// (list: 0 pos, 1 neg, 2 add, 3 del).
  template <class Keep>
  void flat_filter(SchemaAction& f, const Keep& keep);
  bool flat_contains(std::uint32_t begin, std::uint32_t n, std::uint32_t atom) const {
    for (std::uint32_t i = begin; i < begin + n; ++i)
      if (flat_atoms_[i] == atom) return true;
    return false;
  }

  [[noreturn]] void fail(const SourceLocation& loc, const std::string& msg) const {
    SourceLocation l = loc.line > 0 ? loc : context_loc_;
    const std::string& c = context();
    throw ParseError(l, msg + (c.empty() ? std::string() : " (in " + c + ")"));
  }

  bool is_subtype(const std::string& t, const std::string& super, int depth = 0) const {
    if (super == "object" || t == super) return true;
    if (depth > 64) return false;  // cyclic hierarchy: stop
    auto it = type_parents_.find(t);
    if (it == type_parents_.end()) return false;
    for (const auto& p : it->second)
      if (is_subtype(p, super, depth + 1)) return true;
    return false;
  }

  const std::vector<std::uint32_t>& objects_of(const std::vector<std::string>& types) {
    std::string key;
    for (const auto& t : types) key += t + " ";
    auto it = type_objects_cache_.find(key);
    if (it != type_objects_cache_.end()) return it->second;
    std::vector<std::uint32_t> out;
    for (std::uint32_t o = 0; o < obj_names_.size(); ++o) {
      bool ok = types.empty();
      for (const auto& t : types) {
        if (t == "object") ok = true;
        for (const auto& ot : obj_types_[o])
          if (is_subtype(ot, t)) ok = true;
        if (obj_types_[o].empty() && t == "object") ok = true;
      }
      if (ok) out.push_back(o);
    }
    return type_objects_cache_.emplace(key, std::move(out)).first->second;
  }

  std::uint32_t pred_id(const std::string& name) {
    auto it = pred_index_.find(name);
    if (it != pred_index_.end()) return it->second;
    std::uint32_t id = static_cast<std::uint32_t>(pred_names_.size());
    pred_index_.emplace(name, id);
    pred_names_.push_back(name);
    pred_static_.push_back(1);
    return id;
  }

  std::uint32_t resolve(const Term& t, const SourceLocation& loc) const {
    if (t.is_variable()) {
      for (auto it = binding_.rbegin(); it != binding_.rend(); ++it)
        if (it->first == t.name) return it->second;
      fail(loc, "unbound variable " + t.name);
    }
    auto it = obj_index_.find(t.name);
    if (it == obj_index_.end()) fail(loc, "unknown object or constant '" + t.name + "'");
    return it->second;
  }

  static std::string key_of(std::uint32_t pred, const std::vector<std::uint32_t>& args) {
    std::string k(reinterpret_cast<const char*>(&pred), sizeof pred);
    for (auto a : args) k.append(reinterpret_cast<const char*>(&a), sizeof a);
    return k;
  }

  std::string atom_name(std::uint32_t pred, const std::vector<std::uint32_t>& args) const {
    std::string s = "(" + pred_names_[pred];
    for (auto a : args) s += " " + obj_names_[a];
    return s + ")";
  }

  std::uint32_t atom_id(std::uint32_t pred, const std::vector<std::uint32_t>& args) {
    const std::uint32_t id = static_cast<std::uint32_t>(atom_names_.size());
    const std::uint32_t got = atom_index_.insert(pred, args.data(), args.size(), id);
    if (got != id) return got;
    atom_names_.push_back(atom_name(pred, args));
    atom_init_.push_back(0);
    // the name, the table entry (slots, key, value) and the per-atom vectors of run()
    ground_bytes_ += sizeof(std::string) + atom_names_.back().capacity() + 4 * (args.size() + 6) + 16;
    return id;
  }

  /// pred_id of a predicate name held by the AST (cached by address: the AST outlives grounding).
  std::uint32_t pred_of(const std::string& name) {
    auto it = pred_of_name_.find(&name);
    if (it != pred_of_name_.end()) return it->second;
    const std::uint32_t p = pred_id(name);
    pred_of_name_.emplace(&name, p);
    return p;
  }

  /// Resolves the arguments of @p atom into args_.
  void resolve_args(const Atom& atom) {
    args_.clear();
    for (const auto& t : atom.args) args_.push_back(resolve(t, atom.location));
  }

  // Pre-resolved atoms. An atom of the AST is always instantiated under the same shape of binding
  // stack (parameters in order, then the enclosing quantifiers' variables, innermost last), so
  // each variable term resolves to a fixed position of binding_ and each constant to a fixed
  // object: looked up by name once per atom, not once per ground action.
  struct AtomPlan {
    std::uint32_t pred = 0;
    std::uint32_t begin = 0, count = 0;  // into plan_codes_
    bool ok = true;                      // false: some term does not resolve (resolve() throws)
  };
  // open addressing on the AST address: (key, plan index), size a power of two
  std::vector<std::pair<const Atom*, std::uint32_t>> atom_plan_of_;
  std::vector<AtomPlan> atom_plans_;
  std::vector<std::int64_t> plan_codes_;  // >= 0: position in binding_; < 0: -(object + 1)

  static std::size_t ptr_hash(const Atom* a) {
    return static_cast<std::size_t>((reinterpret_cast<std::uintptr_t>(a) >> 3) * 0x9E3779B97F4A7C15ull >> 20);
  }
  void plan_insert(const Atom* a, std::uint32_t index) {
    if ((atom_plans_.size() + 1) * 2 > atom_plan_of_.size()) {
      std::vector<std::pair<const Atom*, std::uint32_t>> old(std::max<std::size_t>(64, 2 * atom_plan_of_.size()),
                                                             {nullptr, 0});
      old.swap(atom_plan_of_);
      for (const auto& e : old)
        if (e.first) plan_insert(e.first, e.second);
    }
    const std::size_t mask = atom_plan_of_.size() - 1;
    std::size_t h = ptr_hash(a) & mask;
    while (atom_plan_of_[h].first) h = (h + 1) & mask;
    atom_plan_of_[h] = {a, index};
  }

  const AtomPlan& atom_plan(const Atom& atom) {
    if (!atom_plan_of_.empty()) {
      const std::size_t mask = atom_plan_of_.size() - 1;
      for (std::size_t h = ptr_hash(&atom) & mask; atom_plan_of_[h].first; h = (h + 1) & mask)
        if (atom_plan_of_[h].first == &atom) return atom_plans_[atom_plan_of_[h].second];
    }
    AtomPlan p;
    p.pred = pred_of(atom.predicate);
    p.begin = static_cast<std::uint32_t>(plan_codes_.size());
    p.count = static_cast<std::uint32_t>(atom.args.size());
    for (const auto& t : atom.args) {
      std::int64_t code = 0;
      if (t.is_variable()) {
        std::size_t i = binding_.size();
        while (i > 0 && binding_[i - 1].first != t.name) --i;
        if (i == 0) p.ok = false;
        else code = static_cast<std::int64_t>(i - 1);
      } else {
        auto o = obj_index_.find(t.name);
        if (o == obj_index_.end()) p.ok = false;
        else code = -static_cast<std::int64_t>(o->second) - 1;
      }
      plan_codes_.push_back(code);
    }
    plan_insert(&atom, static_cast<std::uint32_t>(atom_plans_.size()));
    atom_plans_.push_back(p);
    return atom_plans_.back();
  }

  /// Resolves @p atom into args_ and returns its predicate id (throws like resolve()).
  std::uint32_t resolve_atom(const Atom& atom) {
    const AtomPlan& p = atom_plan(atom);
    if (!p.ok) {
      resolve_args(atom);  // throws the error that names the term
      return p.pred;
    }
    args_.resize(p.count);
    for (std::uint32_t i = 0; i < p.count; ++i) {
      const std::int64_t c = plan_codes_[p.begin + i];
      args_[i] = c >= 0 ? binding_[static_cast<std::size_t>(c)].second : static_cast<std::uint32_t>(-(c + 1));
    }
    return p.pred;
  }

  void setup();
  void mark_fluent_predicates(const Effect& e);
  GF inst_cond(const Condition& c);
  template <class F>
  void for_each_binding(const std::vector<TypedName>& vars, std::size_t i, F&& f);
  GE inst_effect(const Effect& e);
  void inst_effect_into(const Effect& e, GE& leaf, std::vector<GE>& rest);
  void inst_when_into(const Effect& e, GF c, GE& leaf, std::vector<GE>& rest);
  double eval_amount(const NumericExpr& x);
  void ground_schema(std::uint32_t schema);
  // Steps of ground_schema().
  std::vector<std::vector<const Condition*>> static_checks(const Action& a) const;
  std::size_t reserve_for(const Action& a, const std::vector<const std::vector<std::uint32_t>*>& domains,
                          const std::vector<std::vector<const Condition*>>& checks);
  void check_binding_count(const Action& a, const std::vector<const std::vector<std::uint32_t>*>& domains,
                           const std::vector<std::vector<const Condition*>>& checks) const;
  static std::size_t precondition_depth(const Action& a);
};

}  // namespace
}  // namespace riskplan::ppddl::detail
