#pragma once
// The grounding-phase representation of conditions (GF) and effects (GE) over global atom ids,
// and the constructors that keep them in normal form; shared by the steps of grounding.
// Included by ground.cpp and its parts only: everything here has internal linkage (see ground.cpp).

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "ground_internal.hpp"

namespace riskplan::ppddl::detail {
namespace {

struct GF {
  enum Kind : std::uint8_t { True, False, Atom, Not, And, Or };
  Kind kind = True;
  std::uint32_t atom = 0;
  std::vector<GF> ch;
};

inline GF gf_const(bool v) {
  GF f;
  f.kind = v ? GF::True : GF::False;
  return f;
}

inline GF gf_not(GF x) {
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
inline GF gf_junction(GF::Kind kind, std::vector<GF> parts) {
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

inline bool ge_is_empty(const GE& e) {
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

inline GE ge_empty() { return GE{}; }

/// Adds the atom changes and cost deltas of leaf @p c to @p leaf.
inline void ge_merge_leaf(GE& leaf, const GE& c) {
  leaf.add.insert(leaf.add.end(), c.add.begin(), c.add.end());
  leaf.del.insert(leaf.del.end(), c.del.begin(), c.del.end());
  leaf.tc += c.tc;
  leaf.rw += c.rw;
  leaf.cost += c.cost;
}

// The normalisation of ge_finish()'s leaf part: sorted lists without duplicates, no delete of
// an added atom.
inline void ge_normalize_leaf(GE& leaf) {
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

// What ge_and() returns for a conjunction whose leaf parts are merged into @p leaf and whose
// other (non-empty, non-leaf, non-conjunction) parts are @p rest, in order.
inline GE ge_finish(GE leaf, std::vector<GE> rest) {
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

}  // namespace
}  // namespace riskplan::ppddl::detail
