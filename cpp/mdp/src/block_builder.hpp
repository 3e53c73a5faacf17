#pragma once
// Block construction of the explicit solver (internal): the structure of an SCC's block, with
// zero-cost end components collapsed into super states and the exits folded out.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "solve_common.hpp"

namespace riskplan::mdp::solver {

/// Builds blocks of one model: per block the super states (end components collapsed), their
/// local choices and internal transitions (in a breadth-first order back from the exits) and the
/// exits. Keeps a member-index map of the block being built or solved (place/release).
class BlockBuilder {
 public:
  /// @p allowed: per choice whether it may be used (MaxProb mode), or null; @p lnp: ln p per
  /// transition (prepared models), or null (then computed through a small cache).
  BlockBuilder(const ExplicitMdp& m, Mode mode, const std::vector<std::uint8_t>* allowed, const double* lnp);

  /// The structure of the block of @p members (sets the member map for them; release() clears
  /// it). @p b is overwritten (its storage is reused: the unprepared solve builds one block after
  /// another into the same scratch block).
  void build(const std::vector<StateId>& members, Block& b);
  /// Sets the member map for the members of a block built before (a cached block).
  void place(const Block& b);
  /// Clears the member map of @p b's members.
  void release(const Block& b);
  /// The member index of @p s in the placed block, kNone outside it.
  std::uint32_t local(StateId s) const { return loc[s]; }
  /// Whether choice @p k stays inside super state @p u (a choice of a collapsed end component).
  bool internal_to(const Block& b, std::uint64_t k, std::uint32_t u) const;
  /// ln p of transition @p t (inline: the singletons' Log-mode updates call it per transition).
  double log_p(std::uint64_t t) const;

 private:
  bool ok(std::uint64_t k) const { return !allowed || (*allowed)[k]; }
  bool has_zero_cost() const;
  bool collapsible(std::uint64_t k) const;
  /// The end components of zero-cost choices among the members (Prob mode: of all choices that
  /// stay inside): per member its component in gathered.comp, per component whether it is one
  /// in gathered.mec_comp, the candidate choices in gathered.cand; returns the component count.
  std::uint32_t end_components(const std::vector<StateId>& members);

  const ExplicitMdp& m;
  Mode mode;
  const std::vector<std::uint8_t>* allowed;
  const double* lnp;
  std::vector<std::uint32_t> loc;  // per state: its member index in the placed block, or kNone
  /// Whether any transition of the model costs 0 (only then can a Cost/Log block hold a zero-cost
  /// end component to collapse; without one, block construction skips that search).
  mutable std::int8_t zero_cost = -1;
  static constexpr std::size_t kLogCache = 64;
  mutable double log_key[kLogCache] = {}, log_val[kLogCache] = {};  // key 0: empty (p > 0)
  /// build()'s gathered copy of a block's choices and transitions, and its work arrays
  /// (reused from block to block).
  struct Gathered {
    std::vector<std::uint32_t> mb, tb, tl, order, rb, radj, fill, comp;
    std::vector<std::uint64_t> k, tx, cand;
    std::vector<std::uint8_t> seen, mec_comp;
  };
  Gathered gathered;
};

/// ln p of transition t: the prepared model's, else a small cache keyed by the value (models
/// repeat a few probabilities: ippc2006 tireworld p05 has 1.5 M logs of a handful of values).
inline double BlockBuilder::log_p(std::uint64_t t) const {
  if (lnp) return lnp[t];
  const double p = m.probability[t];
  std::uint64_t bits;
  std::memcpy(&bits, &p, sizeof bits);
  const std::size_t slot = static_cast<std::size_t>((bits ^ (bits >> 31)) & (kLogCache - 1));
  if (log_key[slot] != p) {
    log_key[slot] = p;
    log_val[slot] = std::log(p);
  }
  return log_val[slot];
}

}  // namespace riskplan::mdp::solver
