#pragma once
// The steps of solve() shared by its translation units (internal): one solve of a model under
// the options, the maximal goal probabilities, the P*-preserving choices, the policy figures of a
// result, and the warm start's provenance checks.

#include <cstdint>
#include <vector>

#include "riskplan/mdp/solve.hpp"
#include "solve_common.hpp"

namespace riskplan::mdp::solver {

struct Internal {
  std::vector<double> lo, hi;
  Policy policy;
  std::size_t sweeps = 0;
  std::uint64_t updates = 0, sweep_updates = 0;
  double sweep_seconds = 0;
  bool sweep_limit_hit = false, pi_infeasible = false, time_limit_hit = false, resolution_hit = false;
  std::vector<std::uint8_t> p0;  // prob0_max of the model (solve_internal only)
};

/// Interval iteration for the maximal goal probabilities (upper - lower <= @p epsilon).
Internal prob_max_internal(const ExplicitMdp& m, double epsilon);

/// The P*-preserving choices (MaxProb mode): sum_s' P(s'|s,a) P*(s') >= P*(s) - 1e-9.
std::vector<std::uint8_t> preserving_choices(const ExplicitMdp& m, const std::vector<double>& pstar);

/// One solve of @p m under @p opt (values in cost units): on the prepared model's renumbered
/// form when @p prep is given. @p allowed_out: the MaxProb choices used (original numbering);
/// @p warm_lower: warm-start lower bounds per state (cost units), or null.
Internal solve_internal(const ExplicitMdp& m, const SolveOptions& opt, bool feasibility_only,
                        std::vector<std::uint8_t>* allowed_out = nullptr,
                        const std::vector<double>* warm_lower = nullptr,
                        const PreparedMdp::Impl* prep = nullptr);

/// The policy figures of @p r (goal probability, expected cost, variance, certainty equivalent).
void fill_policy_figures(const ExplicitMdp& m, const SolveOptions& opt, SolveResult& r,
                         const std::vector<std::uint8_t>* p0 = nullptr);

/// Sizes and up to ~4096 evenly spaced transitions, states and choices (FNV-1a over their bits).
std::uint64_t fingerprint(const ExplicitMdp& m);

/// Throws std::invalid_argument unless @p w is a solve result on this model (fingerprint @p fp)
/// with the same dead-end options, at a gamma >= opt.gamma.
void check_warm(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult& w, std::uint64_t fp);

}  // namespace riskplan::mdp::solver
