// Grounding of PPDDL tasks: type hierarchy, binding enumeration with static pruning, relaxed
// reachability, constant folding, relevance analysis, compilation into bit masks.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <iterator>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ground_internal.hpp"
#include "symmetry.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl {

using detail::Q;

namespace {
std::string grounding_budget_message(double limit, std::size_t actions, const std::string& problem,
                                     const std::string& stage) {
  std::ostringstream os;
  os << "grounding" << (problem.empty() ? "" : " problem " + problem) << " stopped at its time limit of " << limit
     << " s" << (stage.empty() ? "" : " while " + stage) << " after instantiating " << actions
     << " ground actions; raise the time limit (GroundOptions.time_limit_s, or the search time limit that the planner "
        "passes on) or simplify the problem";
  return os.str();
}
}  // namespace

GroundingBudgetExceeded::GroundingBudgetExceeded(double limit, std::size_t actions)
    : GroundingBudgetExceeded(limit, actions, "", "") {}

GroundingBudgetExceeded::GroundingBudgetExceeded(double limit, std::size_t actions, const std::string& prob,
                                                 const std::string& stage)
    : GroundingBudgetExceeded(grounding_budget_message(limit, actions, prob, stage), limit, actions, prob) {}

GroundingBudgetExceeded::GroundingBudgetExceeded(const std::string& message, double limit, std::size_t actions,
                                                 const std::string& prob)
    : std::runtime_error(message), limit_s(limit), ground_actions(actions), problem(prob) {}

namespace {
std::string grounding_memory_message(std::size_t limit, std::size_t estimated, std::size_t actions,
                                     const std::string& problem, const std::string& stage) {
  std::ostringstream os;
  os << "grounding" << (problem.empty() ? "" : " problem " + problem) << " stopped at its memory limit of " << limit
     << " bytes" << (stage.empty() ? "" : " while " + stage) << ": the ground actions and compiled model were estimated at "
     << estimated << " bytes after instantiating " << actions
     << " ground actions; raise the memory limit (GroundOptions.memory_limit_bytes, 0 for none) or simplify the problem";
  return os.str();
}
}  // namespace

GroundingMemoryExceeded::GroundingMemoryExceeded(std::size_t limit, std::size_t estimated, std::size_t actions,
                                                 const std::string& prob, const std::string& stage_name)
    : GroundingBudgetExceeded(grounding_memory_message(limit, estimated, actions, prob, stage_name), 0.0, actions, prob),
      limit_bytes(limit),
      estimated_bytes(estimated),
      stage(stage_name) {}

void GroundOptions::validate() const {
  if (state_limit == 0) throw std::invalid_argument("GroundOptions.state_limit must be positive");
  if (!(time_limit_s >= 0)) throw std::invalid_argument("GroundOptions.time_limit_s must be >= 0");
  if (progress && !(progress_interval_s > 0))
    throw std::invalid_argument("GroundOptions.progress_interval_s must be > 0 when progress is set");
  if (memory_limit_bytes != 0 && memory_limit_bytes < (std::size_t{1} << 20))
    throw std::invalid_argument("GroundOptions.memory_limit_bytes must be 0 (none) or at least 1 MiB (1048576 bytes)");
  if (costs != CostModel::FromFile && costs != CostModel::Unit)
    throw std::invalid_argument("GroundOptions.costs is not a valid CostModel");
}

// ---------------------------------------------------------------------------------------------
// Exact rationals
// ---------------------------------------------------------------------------------------------
namespace detail {
namespace {
__int128 gcd128(__int128 a, __int128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    __int128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}
[[noreturn]] void overflow(const std::string& context) {
  throw std::overflow_error("exact probability arithmetic overflows 128 bits in " + context);
}
__int128 mul_checked(__int128 a, __int128 b, const std::string& context) {
  __int128 r;
  if (__builtin_mul_overflow(a, b, &r)) overflow(context);
  return r;
}
__int128 add_checked(__int128 a, __int128 b, const std::string& context) {
  __int128 r;
  if (__builtin_add_overflow(a, b, &r)) overflow(context);
  return r;
}
Q normalize(__int128 n, __int128 d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  __int128 g = gcd128(n, d);
  if (g > 1) {
    n /= g;
    d /= g;
  }
  if (n == 0) d = 1;
  return Q{n, d};
}
}  // namespace

Q q_make(std::int64_t num, std::int64_t den, const std::string& context) {
  if (den == 0) throw std::invalid_argument("zero denominator in " + context);
  return normalize(num, den);
}
Q q_add(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0) return b;
  if (b.n == 0) return a;
  __int128 g = gcd128(a.d, b.d);
  __int128 d = mul_checked(a.d / g, b.d, context);
  __int128 n = add_checked(mul_checked(a.n, b.d / g, context), mul_checked(b.n, a.d / g, context), context);
  return normalize(n, d);
}
Q q_sub(const Q& a, const Q& b, const std::string& context) { return q_add(a, Q{-b.n, b.d}, context); }
Q q_mul(const Q& a, const Q& b, const std::string& context) {
  if (a.n == 0 || b.n == 0) return Q{0, 1};
  __int128 g1 = gcd128(a.n, b.d), g2 = gcd128(b.n, a.d);
  __int128 n = mul_checked(a.n / g1, b.n / g2, context);
  __int128 d = mul_checked(a.d / g2, b.d / g1, context);
  return normalize(n, d);
}
int q_cmp(const Q& a, const Q& b, const std::string& context) {
  Q diff = q_sub(a, b, context);
  return diff.n < 0 ? -1 : (diff.n > 0 ? 1 : 0);
}
double q_to_double(const Q& a) {
  return static_cast<double>(static_cast<long double>(a.n) / static_cast<long double>(a.d));
}
std::string q_str(const Q& a) {
  auto s128 = [](__int128 v) {
    if (v == 0) return std::string("0");
    bool neg = v < 0;
    unsigned __int128 u = neg ? static_cast<unsigned __int128>(-(v + 1)) + 1 : static_cast<unsigned __int128>(v);
    std::string out;
    while (u > 0) {
      out.push_back(static_cast<char>('0' + static_cast<int>(u % 10)));
      u /= 10;
    }
    if (neg) out.push_back('-');
    std::reverse(out.begin(), out.end());
    return out;
  };
  return a.d == 1 ? s128(a.n) : s128(a.n) + "/" + s128(a.d);
}
}  // namespace detail

namespace {

// ---------------------------------------------------------------------------------------------
// Grounding-phase representation (global atom ids)
// ---------------------------------------------------------------------------------------------
struct GF {
  enum Kind : std::uint8_t { True, False, Atom, Not, And, Or };
  Kind kind = True;
  std::uint32_t atom = 0;
  std::vector<GF> ch;
};

GF gf_const(bool v) {
  GF f;
  f.kind = v ? GF::True : GF::False;
  return f;
}

GF gf_not(GF x) {
  if (x.kind == GF::True) return gf_const(false);
  if (x.kind == GF::False) return gf_const(true);
  if (x.kind == GF::Not) return std::move(x.ch[0]);
  GF f;
  f.kind = GF::Not;
  f.ch.push_back(std::move(x));
  return f;
}

// Builds an And/Or from simplified children (absorbing/neutral constants removed, nested
// same-kind nodes flattened).
GF gf_junction(GF::Kind kind, std::vector<GF> parts) {
  const GF::Kind absorbing = kind == GF::And ? GF::False : GF::True;
  const GF::Kind neutral = kind == GF::And ? GF::True : GF::False;
  GF f;
  f.kind = kind;
  f.ch.reserve(parts.size());
  for (auto& p : parts) {
    if (p.kind == absorbing) return gf_const(kind != GF::And);
    if (p.kind == neutral) continue;
    if (p.kind == kind) {
      for (auto& c : p.ch) f.ch.push_back(std::move(c));
    } else {
      f.ch.push_back(std::move(p));
    }
  }
  if (f.ch.empty()) return gf_const(kind == GF::And);
  if (f.ch.size() == 1) return std::move(f.ch[0]);
  return f;
}

struct GE {
  enum Kind : std::uint8_t { Leaf, And, When, Prob };
  Kind kind = Leaf;
  std::vector<std::uint32_t> add, del;
  double tc = 0, rw = 0;  // total-cost and reward deltas (before the cost model is chosen)
  double cost = 0;        // after the cost model is chosen
  GF cond;
  std::vector<GE> ch;
  std::vector<Q> probs;
};

bool ge_is_empty(const GE& e) {
  switch (e.kind) {
    case GE::Leaf: return e.add.empty() && e.del.empty() && e.tc == 0 && e.rw == 0 && e.cost == 0;
    case GE::And:
    case GE::Prob:
      for (const auto& c : e.ch)
        if (!ge_is_empty(c)) return false;
      return true;
    case GE::When: return ge_is_empty(e.ch[0]);
  }
  return true;
}

GE ge_empty() { return GE{}; }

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

void ge_merge_leaf(GE& leaf, const GE& c) {
  leaf.add.insert(leaf.add.end(), c.add.begin(), c.add.end());
  leaf.del.insert(leaf.del.end(), c.del.begin(), c.del.end());
  leaf.tc += c.tc;
  leaf.rw += c.rw;
  leaf.cost += c.cost;
}

// What ge_and() returns for a conjunction whose leaf parts are merged into @p leaf and whose
// other (non-empty, non-leaf, non-conjunction) parts are @p rest, in order.
// The normalisation of ge_finish()'s leaf part: sorted lists without duplicates, no delete of
// an added atom.
void ge_normalize_leaf(GE& leaf) {
  auto dedupe = [](std::vector<std::uint32_t>& v) {
    if (v.size() < 2) return;
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  dedupe(leaf.add);
  dedupe(leaf.del);
  if (!leaf.add.empty() && !leaf.del.empty()) {  // deletes are applied before adds
    // leaf.del minus leaf.add, both sorted, in place
    auto out = leaf.del.begin();
    auto a = leaf.add.begin();
    for (auto d = leaf.del.begin(); d != leaf.del.end(); ++d) {
      while (a != leaf.add.end() && *a < *d) ++a;
      if (a != leaf.add.end() && *a == *d) continue;
      *out++ = *d;
    }
    leaf.del.erase(out, leaf.del.end());
  }
}

GE ge_finish(GE leaf, std::vector<GE> rest) {
  ge_normalize_leaf(leaf);
  if (rest.empty()) return leaf;
  GE out;
  out.kind = GE::And;
  if (ge_is_empty(leaf)) {
    out.ch = std::move(rest);
  } else {
    out.ch.reserve(rest.size() + 1);
    out.ch.push_back(std::move(leaf));
    for (auto& r : rest) out.ch.push_back(std::move(r));
  }
  if (out.ch.size() == 1) return std::move(out.ch[0]);
  return out;
}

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

class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, const GroundOptions& o) : dom_(d), prob_(p), opt_(o) {}

  std::unique_ptr<GroundModel::Impl> run();

 private:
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
    if (opt_.time_limit_s > 0 && elapsed > opt_.time_limit_s)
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
  template <class Keep>
  void fold_effect(SchemaAction& a, const std::vector<std::uint8_t>& value, const Keep& keep);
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
    args_.clear();
    for (std::uint32_t i = 0; i < p.count; ++i) {
      const std::int64_t c = plan_codes_[p.begin + i];
      args_.push_back(c >= 0 ? binding_[static_cast<std::size_t>(c)].second : static_cast<std::uint32_t>(-(c + 1)));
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
};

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

void Grounder::ground_schema(std::uint32_t schema) {
  const Action& a = dom_.actions[schema];
  const std::size_t k = a.parameters.size();
  std::vector<const std::vector<std::uint32_t>*> domains(k);
  for (std::size_t i = 0; i < k; ++i) domains[i] = &objects_of(a.parameters[i].types);
  auto param_index = [&](const std::string& v) -> int {
    for (std::size_t i = 0; i < k; ++i)
      if (a.parameters[i].name == v) return static_cast<int>(i);
    return -1;
  };
  // Early static checks: literals over static predicates and equalities in the top-level
  // conjunction, checked as soon as their last parameter is bound.
  std::vector<std::vector<const Condition*>> checks(k + 1);
  {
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
  }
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
  // Without static checks every binding whose precondition is not false becomes a ground action:
  // room for all of them (up to 2^24) saves copying the growing arrays (and faulting their pages
  // in twice); reserved memory that is never used costs no physical memory.
  std::size_t expected = 0;
  {
    bool unchecked = true;
    for (const auto& c : checks) unchecked = unchecked && c.empty();
    std::size_t n = 1;
    for (const auto* d : domains) n = std::min<std::size_t>(n * d->size(), std::size_t{1} << 24);
    if (unchecked && n > 1024) {
      expected = n;
      ground_.reserve(ground_.size() + n);
      action_args_.reserve(action_args_.size() + n * k);
    }
  }
  bool reserved_flat = false;  // flat_atoms_ reserved after the first flat action
  // The precondition depends on the first pre_depth parameters only: bindings that differ in
  // the others only (effect-only parameters) reuse the one instantiated for the last ground
  // action, which is the same.
  std::size_t pre_depth = 0;
  {
    std::vector<char> mentioned(k, 0);
    mark_parameters(a.precondition, a.parameters, mentioned);
    for (std::size_t i = 0; i < k; ++i)
      if (mentioned[i]) pre_depth = i + 1;
  }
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
  while (true) {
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

// Folds constant atoms in conditions and drops no-op changes; keep(a) false drops a change of
// atom a (relevance).
template <class Keep>
GE fold_effect(const GE& e, const std::vector<std::uint8_t>& value, const Keep& keep) {
  switch (e.kind) {
    case GE::Leaf: {
      GE g;
      g.tc = e.tc;
      g.rw = e.rw;
      g.cost = e.cost;
      for (auto a : e.add)
        if (value[a] == 2 && keep(a)) g.add.push_back(a);
      for (auto a : e.del)
        if (value[a] == 2 && keep(a)) g.del.push_back(a);
      return g;
    }
    case GE::And: {
      std::vector<GE> parts;
      parts.reserve(e.ch.size());
      for (const auto& c : e.ch) parts.push_back(fold_effect(c, value, keep));
      return ge_and(std::move(parts));
    }
    case GE::When: {
      GF c = fold(e.cond, value);
      if (c.kind == GF::False) return ge_empty();
      GE body = fold_effect(e.ch[0], value, keep);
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
        g.ch.push_back(fold_effect(e.ch[i], value, keep));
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

// ---------------------------------------------------------------------------------------------
// Ground actions in either representation
// ---------------------------------------------------------------------------------------------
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
  if (!a.flat) return ::riskplan::ppddl::relaxed_true(trees_[a.index].pre, reached);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.pos(); i < f.pos() + f.npos; ++i)
    if (!reached[flat_atoms_[i]]) return false;
  return true;  // negative literals hold in the relaxation
}

bool Grounder::relaxed_adds(const SchemaAction& a, std::vector<char>& reached) const {
  if (!a.flat) return ::riskplan::ppddl::relaxed_adds(trees_[a.index].eff, reached, reached);
  const SchemaAction& f = a;
  bool changed = false;
  for (std::uint32_t i = f.add(); i < f.add() + f.nadd; ++i)
    if (!reached[flat_atoms_[i]]) reached[flat_atoms_[i]] = 1, changed = true;
  return changed;
}

void Grounder::collect_changes(const SchemaAction& a, std::vector<char>& added, std::vector<char>& deleted) const {
  if (!a.flat) return ::riskplan::ppddl::collect_changes(trees_[a.index].eff, added, deleted);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.add(); i < f.add() + f.nadd; ++i) added[flat_atoms_[i]] = 1;
  for (std::uint32_t i = f.del(); i < f.del() + f.ndel; ++i) deleted[flat_atoms_[i]] = 1;
}

bool Grounder::mentions_any(const SchemaAction& a, const std::vector<char>& mark) const {
  if (!a.flat) {
    const TreeAction& t = trees_[a.index];
    return ::riskplan::ppddl::mentions_any(t.pre, mark) || ::riskplan::ppddl::mentions_any(t.eff, mark, true);
  }
  const SchemaAction& f = a;
  for (std::uint32_t i = f.pos(); i < f.del() + f.ndel; ++i)
    if (mark[flat_atoms_[i]]) return true;
  return false;
}

bool Grounder::effect_mentions(const SchemaAction& a, const std::vector<char>& mark) const {
  if (!a.flat) return ::riskplan::ppddl::mentions_any(trees_[a.index].eff, mark, false);
  const SchemaAction& f = a;
  for (std::uint32_t i = f.add(); i < f.del() + f.ndel; ++i)
    if (mark[flat_atoms_[i]]) return true;
  return false;
}

void Grounder::read_atoms(const SchemaAction& a, std::vector<char>& read) const {
  if (!a.flat) {
    ::riskplan::ppddl::read_atoms(trees_[a.index].pre, read);
    ::riskplan::ppddl::read_atoms(trees_[a.index].eff, read);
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

template <class Keep>
void Grounder::fold_effect(SchemaAction& a, const std::vector<std::uint8_t>& value, const Keep& keep) {
  if (!a.flat) {
    GE& eff = trees_[a.index].eff;
    eff = ::riskplan::ppddl::fold_effect(eff, value, keep);
    return;
  }
  flat_filter(a, [&](int list, std::uint32_t atom) { return list < 2 || (value[atom] == 2 && keep(atom)); });
}

void Grounder::drop_noop_changes(SchemaAction& a) {
  if (!a.flat) {
    TreeAction& t = trees_[a.index];
    ::riskplan::ppddl::drop_noop_changes(t.pre, t.eff);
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
  if (!a.flat) return ::riskplan::ppddl::has_atom_changes(trees_[a.index].eff);
  const SchemaAction& f = a;
  return f.nadd + f.ndel > 0;
}

double Grounder::min_cost(const SchemaAction& a) const {
  return a.flat ? costs_[a.costs].cost : ::riskplan::ppddl::min_cost(trees_[a.index].eff);
}

void Grounder::scan_costs(const SchemaAction& a, bool& any_tc, bool& any_rw) const {
  if (!a.flat) return ::riskplan::ppddl::scan_costs(trees_[a.index].eff, any_tc, any_rw);
  any_tc |= costs_[a.costs].tc != 0;
  any_rw |= costs_[a.costs].rw != 0;
}

void Grounder::set_costs(SchemaAction& a, int mode) {
  if (!a.flat) ::riskplan::ppddl::set_costs(trees_[a.index].eff, mode);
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
// Compilation
// ---------------------------------------------------------------------------------------------
class Compiler {
 public:
  Compiler(GroundModel::Impl& m, const std::vector<std::int32_t>& bit) : m_(m), bit_(bit) {}

  std::uint32_t cond(const GF& f) {
    detail::Cond c;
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
        c.formula = static_cast<std::int32_t>(node(detail::FNode::And, 0, kids));
      }
    }
    return finish_cond(c);
  }

  /// The condition "all of @p pos and none of @p neg" (atom ids), as cond() compiles it.
  std::uint32_t literal_cond(const std::uint32_t* pos, std::size_t npos, const std::uint32_t* neg, std::size_t nneg) {
    detail::Cond c;
    scratch_.assign(2 * m_.W, 0);
    for (std::size_t i = 0; i < npos; ++i) set_bit(scratch_.data(), bit_[pos[i]]);
    for (std::size_t i = 0; i < nneg; ++i) set_bit(scratch_.data() + m_.W, bit_[neg[i]]);
    return finish_cond(c);
  }

  /// A leaf adding @p add and deleting @p del (atom ids), of cost @p cost, as effect() compiles it.
  std::uint32_t leaf(const std::uint32_t* add, std::size_t nadd, const std::uint32_t* del, std::size_t ndel,
                     double cost) {
    detail::ENode n;
    n.kind = detail::ENode::Leaf;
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
    return m_.masks.size() * sizeof(std::uint64_t) + m_.conds.size() * sizeof(detail::Cond) +
           m_.fnodes.size() * sizeof(detail::FNode) + m_.fchildren.size() * sizeof(std::uint32_t) +
           m_.enodes.size() * sizeof(detail::ENode) + m_.echildren.size() * sizeof(std::uint32_t) +
           (m_.eprobs.size() + m_.remainders.size()) * sizeof(Q) + m_.actions.size() * sizeof(detail::CAction) +
           slots_.size() * sizeof(std::uint32_t);
  }

  std::uint32_t effect(const GE& e) {
    detail::ENode n;
    switch (e.kind) {
      case GE::Leaf: {
        n.kind = detail::ENode::Leaf;
        n.mask_off = static_cast<std::uint32_t>(m_.masks.size());
        m_.masks.resize(m_.masks.size() + 2 * m_.W, 0);
        for (auto a : e.add) set_bit(n.mask_off, bit_[a]);
        for (auto a : e.del) set_bit(n.mask_off + static_cast<std::uint32_t>(m_.W), bit_[a]);
        n.cost = e.cost;
        break;
      }
      case GE::When: {
        n.kind = detail::ENode::When;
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
        n.kind = e.kind == GE::And ? detail::ENode::And : detail::ENode::Prob;
        std::vector<std::uint32_t> kids;
        for (const auto& c : e.ch) kids.push_back(effect(c));
        n.begin = static_cast<std::uint32_t>(m_.echildren.size());
        n.count = static_cast<std::uint32_t>(kids.size());
        Q sum;
        for (std::size_t i = 0; i < kids.size(); ++i) {
          m_.echildren.push_back(kids[i]);
          Q p = e.kind == GE::Prob ? e.probs[i] : Q{1, 1};
          m_.eprobs.push_back(p);
          if (e.kind == GE::Prob) sum = detail::q_add(sum, p, "compile");
        }
        if (e.kind == GE::Prob) {
          n.cond = static_cast<std::uint32_t>(m_.remainders.size());
          m_.remainders.push_back(detail::q_sub(Q{1, 1}, sum, "compile"));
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
  bool same_masks(const detail::Cond& c, const std::uint64_t* w) const {
    return std::equal(w, w + 2 * m_.W, m_.masks.begin() + c.mask_off);
  }

  /// Adds @p c with the masks in scratch_ (a literal both required and forbidden makes it always
  /// false), or returns the equal condition compiled before.
  std::uint32_t finish_cond(detail::Cond c) {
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
          const detail::Cond& o = m_.conds[i];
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

  std::uint32_t node(detail::FNode::Kind k, std::uint32_t atom, const std::vector<std::uint32_t>& kids) {
    detail::FNode n;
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
      case GF::True: return node(detail::FNode::True, 0, {});
      case GF::False: return node(detail::FNode::False, 0, {});
      case GF::Atom: {
        std::int32_t b = bit_[f.atom];
        if (b < 0) throw std::logic_error("grounding: atom without a state bit in a compiled formula");
        return node(detail::FNode::Atom, static_cast<std::uint32_t>(b), {});
      }
      default: {
        std::vector<std::uint32_t> kids;
        for (const auto& c : f.ch) kids.push_back(formula(c));
        detail::FNode::Kind k = f.kind == GF::Not ? detail::FNode::Not
                                : f.kind == GF::And ? detail::FNode::And
                                                    : detail::FNode::Or;
        return node(k, 0, kids);
      }
    }
  }
};

std::unique_ptr<GroundModel::Impl> Grounder::run() {
  next_report_s_ = opt_.progress_interval_s;
  setup();
  for (std::uint32_t a = 0; a < dom_.actions.size(); ++a) ground_schema(a);
  context_ = "the goal";
  context_loc_ = prob_.goal.location;
  GF goal = inst_cond(prob_.goal);
  context_.clear();
  stage_ = "computing relaxed reachability";

  const std::size_t n_atoms = atom_names_.size();
  // relaxed reachability
  std::vector<char> reached(atom_init_.begin(), atom_init_.end());
  std::vector<char> applicable(ground_.size(), 0);
  for (bool changed = true; changed;) {
    check_time();
    changed = false;
    for (std::size_t i = 0; i < ground_.size(); ++i) {
      if (!applicable[i]) {
        if (!relaxed_true(ground_[i], reached)) continue;
        applicable[i] = 1;
        changed = true;
      }
      changed |= relaxed_adds(ground_[i], reached);
    }
  }
  instantiated_ = ground_.size();
  // the applicable actions, in order (in place; the trees of the others are freed)
  std::vector<SchemaAction>& acts = ground_;
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < acts.size(); ++i) {
      if (applicable[i]) acts[n++] = acts[i];
      else if (!acts[i].flat) trees_[acts[i].index] = TreeAction{};
    }
    acts.resize(n);
  }
  std::vector<char>().swap(applicable);

  auto impl = std::make_unique<GroundModel::Impl>();
  impl->options = opt_;
  GroundStats& st = impl->stats;
  st.ground_actions = acts.size();
  if (prob_.goal_reward) st.goal_reward = prob_.goal_reward->to_double();

  // cost model
  int mode = 0;
  if (opt_.costs == CostModel::FromFile) {
    bool any_tc = false, any_rw = false;
    for (const auto& a : acts) scan_costs(a, any_tc, any_rw);
    if (prob_.metric.kind == Metric::Kind::MinimizeTotalCost && any_tc) mode = 1;
    else if (any_rw) mode = 2;
    else if (any_tc) mode = 1;
  }
  st.unit_costs = mode == 0;
  st.total_cost_costs = mode == 1;
  st.reward_costs = mode == 2;
  for (auto& a : acts) set_costs(a, mode);
  set_flat_costs(mode);

  // constants, folding and relevance to a fixpoint
  stage_ = "folding constants and analysing relevance";
  std::vector<std::uint8_t> value(n_atoms, 2);
  std::vector<char> relevant(n_atoms, 1);
  bool first = true;
  std::size_t nonconstant_first = 0;
  bool refold = true;  // conditions/effects must be folded again (new constants or irrelevant atoms)
  std::vector<std::uint8_t> value_before;
  for (int round = 0;; ++round) {
    check_time();
    value_before = value;
    std::vector<char> added(n_atoms, 0), deleted(n_atoms, 0);
    for (const auto& a : acts)
      if (a.kept) collect_changes(a, added, deleted);
    bool changed = false;
    for (std::size_t i = 0; i < n_atoms; ++i) {
      if (value[i] != 2) continue;
      if (atom_init_[i] && !deleted[i]) value[i] = 1, changed = true;
      else if (!atom_init_[i] && !added[i]) value[i] = 0, changed = true;
    }
    if (first) {
      for (std::size_t i = 0; i < n_atoms; ++i)
        if (value[i] == 2 && reached[i]) ++nonconstant_first;
      first = false;
    }
    refold |= changed;
    auto keep = [&](std::uint32_t a) { return relevant[a] != 0; };
    if (refold) {
      // Only the actions that mention an atom made constant in this round are folded (again):
      // folding is the identity on the others, which are already normalised (instantiation
      // builds the same normal form as folding) and, from the second round on, folded. The
      // no-op changes are dropped from every action in the first round.
      std::vector<char> fresh(n_atoms, 0);
      for (std::size_t i = 0; i < n_atoms; ++i) fresh[i] = value[i] != 2 && value_before[i] == 2;
      goal = fold(goal, value);
      for (auto& a : acts) {
        if (!a.kept) continue;
        if (!mentions_any(a, fresh)) {
          if (round == 0) drop_noop_changes(a);
          continue;
        }
        if (!fold_pre(a, value)) {
          a.kept = false;
          changed = true;
          continue;
        }
        fold_effect(a, value, keep);
        drop_noop_changes(a);
      }
    }
    refold = false;
    if (opt_.relevance_analysis) {
      std::vector<char> read(n_atoms, 0);
      ::riskplan::ppddl::read_atoms(goal, read);
      for (const auto& a : acts) {
        if (!a.kept) continue;
        read_atoms(a, read);
      }
      bool dropped_atoms = false;
      std::vector<char> dropped(n_atoms, 0);
      for (std::size_t i = 0; i < n_atoms; ++i)
        if (relevant[i] && !read[i]) relevant[i] = 0, dropped[i] = 1, dropped_atoms = true;
      for (auto& a : acts) {
        if (!a.kept) continue;
        if (dropped_atoms && effect_mentions(a, dropped)) fold_effect(a, value, keep);
        // an action that cannot change the relevant state and never has a negative cost is a
        // self-loop no optimal policy needs
        if (!has_atom_changes(a) && min_cost(a) >= 0) {
          a.kept = false;
          changed = true;
        }
      }
      changed |= dropped_atoms;
    }
    if (!changed || round > 1000) break;
  }
  st.atoms = nonconstant_first;

  // state bits
  std::vector<std::int32_t> bit(n_atoms, -1);
  impl->constant_true = static_true_names_;
  for (std::size_t i = 0; i < n_atoms; ++i) {
    if (value[i] == 1 && reached[i]) impl->constant_true.push_back(atom_names_[i]);
    if (value[i] != 2 || !relevant[i]) continue;
    bit[i] = static_cast<std::int32_t>(impl->atom_names.size());
    impl->atom_names.push_back(atom_names_[i]);
  }
  {
    std::size_t n_static = 0;
    for (std::size_t i = 0; i < n_atoms; ++i)
      if (value[i] != 2) ++n_static;
    st.static_atoms = n_static + static_true_.size();
  }
  st.relevant_atoms = impl->atom_names.size();
  impl->W = std::max<std::size_t>(1, (impl->atom_names.size() + 63) / 64);

  stage_ = "compiling the model";
  impl->base_cost = mode == 0 ? 1.0 : 0.0;
  Compiler comp(*impl, bit);
  impl->goal = comp.cond(goal);
  {
    // (reserving the effect nodes and masks as well made the peak resident size larger: 3.04
    // instead of 2.68 GB on ippc2008 rectangle-tireworld p15)
    std::size_t n = 0;
    for (const auto& a : acts) n += a.kept ? 1 : 0;
    impl->actions.reserve(n);
  }
  std::size_t args_end = 0;  // the kept actions' arguments, moved to the front of action_args_
  std::size_t compiled = 0;
  for (auto& a : acts) {
    if (!a.kept) continue;
    if (++compiled % 4096 == 0) {
      check_time();
      check_memory(ground_bytes_ + comp.bytes());
    }
    detail::CAction c;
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
      c.simple = impl->enodes[c.effect].kind == detail::ENode::Leaf;
      c.deterministic = !impl->has_prob(c.effect);
      if (!c.deterministic) {
        const detail::ENode& root = impl->enodes[c.effect];
        if (!impl->has_when(c.effect)) c.independent = static_cast<std::int32_t>(c.effect);
        else if (root.kind == detail::ENode::When && !impl->has_when(impl->echildren[root.begin]))
          c.independent = static_cast<std::int32_t>(impl->echildren[root.begin]);
      }
    }
    c.min_cost = impl->base_cost + min_cost(a);
    if (!a.flat) trees_[a.index] = TreeAction{};  // compiled: no longer needed
    if (c.min_cost < 0) st.negative_costs = true;
    if (impl->conds[c.pre].always_false) continue;
    const std::size_t arity = dom_.actions[a.schema].parameters.size();
    std::copy(action_args_.begin() + a.args, action_args_.begin() + a.args + arity, action_args_.begin() + args_end);
    c.args = static_cast<std::uint32_t>(args_end);
    args_end += arity;
    impl->actions.push_back(c);
  }
  st.estimated_bytes = ground_bytes_ + comp.bytes();
  check_memory(st.estimated_bytes);
  st.relevant_actions = impl->actions.size();
  action_args_.resize(args_end);
  if (args_end < action_args_.capacity() / 2) action_args_.shrink_to_fit();
  impl->action_args = std::move(action_args_);
  impl->object_names = obj_names_;
  for (const auto& a : dom_.actions) {
    impl->schema_names.push_back(a.name);
    impl->schema_arity.push_back(static_cast<std::uint32_t>(a.parameters.size()));
  }
  impl->initial_words.assign(impl->W, 0);
  for (std::size_t i = 0; i < n_atoms; ++i)
    if (atom_init_[i] && bit[i] >= 0)
      impl->initial_words[static_cast<std::size_t>(bit[i]) / 64] |= std::uint64_t{1} << (bit[i] % 64);
  return impl;
}

}  // namespace

std::unique_ptr<GroundModel> ground(const Domain& domain, const Problem& problem, const GroundOptions& options) {
  options.validate();
  auto t0 = std::chrono::steady_clock::now();
  Grounder g(domain, problem, options);
  auto impl = g.run();
  impl->symmetry_classes = detail::interchangeable_objects(domain, problem);
  impl->stats.grounding_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::make_unique<GroundModel>(std::move(impl));
}

}  // namespace riskplan::ppddl
