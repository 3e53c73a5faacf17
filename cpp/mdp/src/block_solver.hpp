#pragma once
// One block's solve in the explicit solver (internal): value iteration from a lower bound with
// policy checks that close the bracket by exact evaluation or certificates, policy iteration for
// blocks with negative costs, divergence certificates for infinite utilities.

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "bellman.hpp"
#include "certificates.hpp"
#include "policy_eval.hpp"
#include "solve_common.hpp"
#include "interrupt.hpp"

namespace riskplan::mdp::solver {

/// Solves blocks one at a time, their exits already solved (the per-state values it reads), and
/// counts its work.
class BlockSolver {
 public:
  BlockSolver(BellmanKernel& kernel, const Naming& naming, const std::vector<double>& lo, const std::vector<double>& warm)
      : kernel(kernel), evaluator(kernel), checker(kernel), naming(naming), lo(lo), warm(warm),
        mode(kernel.mode), lambda(kernel.lambda), num(kernel.num), W(kernel.W) {}

  /// A solved block's values per super state (lower, upper) and local policy (empty: none).
  struct Values {
    std::vector<std::uint32_t> pol;
    std::vector<double> vlo, vhi;
  };
  /// Fills the kernel's numbers of @p b and solves it into @p out. Returns the member states
  /// proven infinite (Log) to be removed before solving the rest again, or empty when solved.
  std::vector<StateId> solve(const Block& b, Values& out);

  /// SolveOptions.time_limit_s as a deadline from @p from (none for 0); checked every 8th sweep
  /// of a block.
  void set_time_limit(double seconds, std::chrono::steady_clock::time_point from);

  // Settings.
  double eps_int = 1e-9;   // target gap, internal units
  std::size_t max_sweeps = 10'000'000;
  bool has_deadline = false;
  std::chrono::steady_clock::time_point deadline;
  bool feasibility_only = false;
  detail::InterruptPoll interrupt;  // SolveOptions::interrupt, polled before every sweep
  // Work and outcome.
  std::size_t sweeps = 0;
  std::uint64_t updates = 0;
  std::uint64_t sweep_updates = 0;  // of updates: those of value-iteration sweeps
  double sweep_seconds = 0;         // time in those sweeps
  bool time_limit_hit = false, sweep_limit_hit = false, pi_infeasible = false;
  /// Some block ended with its bracket wider than its target because its lower iterates stopped
  /// moving (see solve): the floating-point resolution of its values, not a limit.
  bool resolution_hit = false;

 private:
  /// Policy iteration from a proper policy (SCCs with negative internal costs).
  std::vector<std::uint32_t> policy_iteration(const Block& b, std::vector<double>& v);
  /// Large blocks (no sparse LU): policy iteration from the greedy policy of @p vlo, each policy
  /// evaluated by BiCGSTAB; at every policy both certificates are tried (upper: u = v + tau_u d
  /// with T_pol u <= u; lower: l = v - exit_gap - tau_l d with T l >= l). On success @p vlo is
  /// raised to l, @p vhi is u and @p pol the policy (upper - lower <= target). False when the
  /// policies stop improving before both certificates hold (the caller keeps iterating values).
  /// @p tau_min > 0 (stalled iterates, see solve): the certificates' step at least this, so
  /// that they can hold where the room the target leaves is below the rounding of the checks.
  bool large_block_pi(const Block& b, std::vector<double>& vlo, double target, std::vector<double>& vhi,
                      std::vector<std::uint32_t>& pol, double tau_min = 0.0);
  /// Optimistic upper bound for large blocks (no sparse factorization): u = vlo + tau, then a few
  /// Jacobi steps u <- T u; once T u <= u everywhere, the greedy policy w.r.t. u is proper (zero-cost
  /// end components are collapsed and internal costs are >= 0) and its value is <= T u <= u, so
  /// T u is a sound upper bound. Returns false if the check fails.
  bool optimistic_upper(const Block& b, const std::vector<double>& vlo, double tau, std::vector<double>& out,
                        std::vector<std::uint32_t>& pol);
  /// Raises @p vlo to the bound of the all-outcome determinization: d(u) = the least, over u's
  /// choices and their outcomes, of the outcome's cost (internal units) plus d of the outcome
  /// (exits at their lower values), by Dijkstra backwards from the exits. Why it is a lower bound
  /// on the optimum: a choice's Q value is an expectation (Log: a log-mean-exp, which is at least
  /// the mean) of its outcomes' cost-plus-value, so at least their minimum; a self-loop of cost
  /// >= 0 only raises it. Why: value iteration from the flat start needs one sweep per step of
  /// the longest chain before its greedy policy is even proper (ippc2006 elevators: 3 failed
  /// policy checks per block); from this start the first check usually closes the bracket.
  /// Requires internal costs >= 0 (the caller's branch).
  void deterministic_lower(const Block& b, std::vector<double>& vlo);
  /// Whether a sweep that changed no value by more than @p delta left the lower iterates @p v
  /// where rounding alone moves them (a fixpoint of the sweep in floating point, or changes of a
  /// few ulps): more sweeps cannot narrow the bracket.
  static bool stalled(const Block& b, const std::vector<double>& v, double delta);

  BellmanKernel& kernel;
  PolicyEvaluator evaluator;
  CertificateChecker checker;
  const Naming& naming;
  const std::vector<double>& lo;    // per state: lower values (the exits' lower values)
  const std::vector<double>& warm;  // per state: warm-start lower bounds (internal units), or empty
  const Mode mode;
  const double lambda;
  const BellmanKernel::Numbers& num;
  const double* const& W;
  std::vector<std::uint32_t> dl_owner, dl_rb, dl_rw, dl_fill;
  std::vector<double> dl_d, dl_rc;
  std::vector<std::pair<double, std::uint32_t>> dl_heap;
};

}  // namespace riskplan::mdp::solver
