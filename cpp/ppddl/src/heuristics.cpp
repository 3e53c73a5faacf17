// Delete-relaxation heuristics on the all-outcome determinization (h_max, LM-cut, h_add, FF) as
// the searches use them: per-state caches around an Evaluator (heuristics_internal.hpp), landmark
// inheritance and values shared along orbits of interchangeable objects.
//
// The Evaluator's h_max, h_add and FF (relaxed_eval.inc) and its LM-cut (lmcut.inc) are included
// here: one translation unit, in which the Evaluator has internal linkage. Compiled apart, its
// propagation lost its clones for constant arguments and LM-cut its inlined h_max updates (3.9%
// more instructions evaluating LM-cut, h_max and FF on ippc2006 elevators p06).

#include "riskplan/ppddl/heuristics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <cctype>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "evaluator.hpp"
#include "relaxed_eval.inc"
#include "lmcut.inc"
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

using detail::Evaluator;
using detail::LandmarkPool;
using detail::kInf;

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
