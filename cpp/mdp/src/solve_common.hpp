#pragma once
// Internal to the explicit solver (solve.cpp and the files it is split into; not installed): the
// block of states solved together, the solver's constants, and a prepared model's per-mode
// analyses. The parts: BlockBuilder (block structure), BellmanKernel (the Bellman operators of
// each objective), PolicyEvaluator (exact values of a block's policy), CertificateChecker (sound
// bounds from approximate values), BlockSolver (one block's value iteration), Solver (the
// driver over the SCCs in solve order).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "detail.hpp"
#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/graph.hpp"

namespace riskplan::mdp::solver {

using detail::kInf;
using detail::kNone;

/// The objective a solver instance optimizes: expected cost (gamma = 1), exponential utility in
/// log space (W = lambda * CE, gamma < 1), or the maximal goal probability.
enum class Mode { Cost, Log, Prob };

/// "state S (label), choice C (label)" for messages.
std::string choice_name(const ExplicitMdp& m, StateId s, std::uint64_t k);

/// A block of states solved together (an SCC), with zero-cost end components collapsed into
/// super states. Exits (transitions leaving the block) are folded into per-choice constants.
struct Block {
  std::vector<StateId> members;
  std::vector<std::uint32_t> super_of;   // per member
  std::vector<std::uint32_t> super_begin, super_members;  // members of each super state
  std::vector<std::uint8_t> is_mec;      // per super state
  std::uint32_t ns = 0;
  std::vector<std::uint32_t> sbeg{0}, cbeg{0};
  std::vector<std::uint64_t> gch;        // per local choice: global choice
  std::vector<std::uint32_t> owner;      // per local choice: member index owning it
  std::vector<std::uint8_t> has_exit;    // per local choice
  std::vector<std::uint32_t> tg;         // internal transitions: super target
  std::vector<double> tp, tc, tlnp;      //   their probability, cost, ln probability
  std::vector<double> kint;              // per local choice: sum of p c over its internal transitions
  std::vector<std::uint32_t> ebeg{0};    // per local choice: its exits (transitions leaving the block)
  std::vector<StateId> ex;               //   exit target
  std::vector<double> ep, ec, elnp;      //   exit probability, cost, ln probability
  bool nonneg = true;                    // no internal transition with negative cost
  bool self_loops = true;                // some internal transition leads back to its super state

  /// Sizes the per-choice arrays for @p nk local choices, the internal-transition arrays for @p ni
  /// and the exit arrays for @p ne (the ln p arrays too when @p ln).
  void resize_local(std::size_t nk, std::size_t ni, std::size_t ne, bool ln) {
    gch.resize(nk);
    owner.resize(nk);
    has_exit.resize(nk);
    kint.resize(nk);
    cbeg.resize(nk + 1);
    ebeg.resize(nk + 1);
    for (auto* v : {&tp, &tc}) v->resize(ni);
    tg.resize(ni);
    ex.resize(ne);
    for (auto* v : {&ep, &ec}) v->resize(ne);
    if (ln) {
      tlnp.resize(ni);
      elnp.resize(ne);
    }
  }
  std::uint64_t global_transitions = 0;
};

/// Blocks larger than this get optimistic (iterative, sound) upper bounds instead of a sparse LU.
constexpr std::uint32_t kExactEvaluationLimit = 2000;
/// Blocks from this size start their value iteration from the determinization bound.
constexpr std::uint32_t kDeterministicStartMin = 64;
/// Blocks up to this size are evaluated by a dense LU.
constexpr std::uint32_t kDenseLimit = 96;
/// Components of a policy's chain up to this size whose matrix has at least 1/kDenseShare of its
/// entries nonzero are evaluated by a dense LU too: on such a matrix a sparse LU does the same
/// arithmetic with far more bookkeeping (a sysadmin ring of 8 machines, 255 states each with up
/// to 256 successors: the sparse LU was half of its solve).
constexpr std::uint32_t kDenseComponentLimit = 1024;
constexpr std::uint64_t kDenseShare = 8;
/// Relative rounding allowance of the divergence certificate's check (log space, nats): a
/// spectral radius within rounding of 1 counts as divergent, as a retry loop of mass
/// >= 1 - 1e-15 does in the sweeps.
constexpr double kSpectralTolerance = 1e-14;

/// Gamma-independent analyses of one dead-end mode of a prepared model.
/// Solves run on a copy of the model renumbered in solve order (the SCCs' reverse topological
/// order): the states of a component are contiguous and successors were solved just before, so
/// the values the Bellman updates read are mostly in cache. Results are mapped back.
struct PreparedMode {
  std::once_flag once;
  std::vector<std::uint8_t> allowed;      // MaxProb: the P*-preserving choices (renumbered model)
  std::vector<std::uint8_t> fixed;        // goal and prob0 states (original numbering)
  SccDecomposition scc;                   // of the renumbered model (component c = ids begin[c]..)
  std::vector<std::uint32_t> block_of;    // per component: its cached block (non-singletons)
  std::vector<Block> blocks;              // structure only (Cost/Log), renumbered ids
  ExplicitMdp rm;                         // the renumbered model (no labels)
  std::vector<StateId> old_of, new_of;    // renumbered id -> original id and back
  std::vector<double> rlnp;               // ln p per transition of rm
  std::vector<std::uint8_t> rp0;          // prob0 per renumbered state
};

/// The largest finite |v| over the block's super states.
inline double magnitude(const Block& b, const std::vector<double>& v) {
  double a = 0;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (std::isfinite(v[u])) a = std::max(a, std::abs(v[u]));
  return a;
}

/// Names states and choices of the model being solved in messages: a renumbered model's ids are
/// mapped back to the original model's.
struct Naming {
  const ExplicitMdp& m;                // the model being solved
  Mode mode;
  const ExplicitMdp* names = nullptr;  // renumbered solves: the original model
  const StateId* old_of = nullptr;     //   and the original id of each state
  /// Throws std::invalid_argument: the optimum is unbounded below through state s, choice k.
  [[noreturn]] void throw_unbounded(StateId s, std::uint64_t k) const;
};

}  // namespace riskplan::mdp::solver
