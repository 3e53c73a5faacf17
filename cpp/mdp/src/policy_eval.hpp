#pragma once
// Exact values of a block's local policy (internal): by the SCCs of the policy's graph, dense or
// sparse LU per component, BiCGSTAB for large blocks whose values certificates then check.

#include <cstdint>
#include <vector>

#include "bellman.hpp"
#include "solve_common.hpp"

namespace riskplan::mdp::solver {

/// Evaluates local policies (one local choice per super state) of the block whose numbers the
/// kernel holds (its upper exit constants and weights), and the policies' reachability.
class PolicyEvaluator {
 public:
  explicit PolicyEvaluator(const BellmanKernel& k) : mode(k.mode), num(k.num), W(k.W) {}

  /// Exact values of the local policy pol with the hi exit constants. For Log, @p scale is a
  /// finite estimate used to scale the system (values are exact regardless). False when the policy
  /// is improper or (Log) its utility is infinite.
  /// @p steps (optional): a positive d with d - M d > 0 for the policy's matrix M, the direction
  /// of the certificates. @p iterative: BiCGSTAB instead of a sparse LU (large blocks); the values
  /// are then approximate and only used through certificates that check them (large_block_pi).
  bool evaluate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& scale,
                std::vector<double>& out, std::vector<double>* steps = nullptr, bool iterative = false) const;

  /// Super states that reach an exit with positive probability under pol (1) or not (0).
  std::vector<std::uint8_t> reaches_exit(const Block& b, const std::vector<std::uint32_t>& pol) const;

  /// Attractor policy towards the exits (every super state that can reach an exit).
  std::vector<std::uint32_t> attractor(const Block& b) const;

  /// The SCCs of a local policy's graph, successors first (as detail::tarjan), in buffers reused
  /// across calls: the policy checks run several times per block, and allocating the generic
  /// Tarjan's work arrays each time cost more than the traversal on small blocks.
  struct PolicyComponents {
    std::vector<std::uint32_t> comp, begin, nodes;
    std::vector<std::uint32_t> index, low, stack, call_v, call_t;
    std::size_t size() const { return begin.size() - 1; }
  };
  const PolicyComponents& policy_components(const Block& b, const std::vector<std::uint32_t>& pol) const;

 private:
  const Mode mode;
  const BellmanKernel::Numbers& num;  // the kernel's numbers of the current block
  const double* const& W;             //   and its weights
  mutable PolicyComponents pc;
  mutable std::vector<double> dense;  // evaluate(): the dense system of a small block
};

}  // namespace riskplan::mdp::solver
