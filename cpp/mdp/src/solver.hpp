#pragma once
// The explicit solver's driver (internal): the SCCs of the model in solve order, singletons
// solved exactly, the other components as blocks (built, or cached by a prepared model) by the
// block solver, and the per-state results.

#include <cstdint>
#include <vector>

#include "bellman.hpp"
#include "block_builder.hpp"
#include "block_solver.hpp"
#include "riskplan/mdp/solve.hpp"
#include "solve_common.hpp"

namespace riskplan::mdp::solver {

/// Solves one model under one objective: set up (fix_terminals, the block solver's settings),
/// run(), then read lo, hi, policy and the counters.
class Solver {
 public:
  /// @p lambda: -ln gamma (Log mode), else 0. @p allowed: per choice whether it may be used
  /// (MaxProb mode), or null. @p lnp: ln p per transition (prepared models), or null.
  Solver(const ExplicitMdp& model, Mode mode, double lambda = 0.0, const std::vector<std::uint8_t>* allowed = nullptr,
         const double* lnp = nullptr);

  /// Goal states fixed at 0, states with goal probability 0 (@p p0) at @p dead_value (cost
  /// units), and, with a warm start, its lower bounds (cost units) as starting lower bounds in
  /// internal units (W = lambda * CE): a state infinite at a larger gamma is infinite here too,
  /// fixed (no successors, value +inf) as after a certificate.
  void fix_terminals(const std::vector<std::uint8_t>& p0, double dead_value, const std::vector<double>* warm_lower);

  /// @p given: SCCs of the model to solve by instead of those of the graph without the fixed
  /// states' edges (valid when every fixed state is a goal or reaches only fixed states: prob0).
  void run(const PreparedMode* pm = nullptr, const SccDecomposition* given = nullptr);

  /// Sweeps, transition updates (the block solver's and the singletons').
  std::size_t sweeps() const { return blocks.sweeps; }
  std::uint64_t updates() const { return singleton_updates + blocks.updates; }

  const ExplicitMdp& m;
  const Mode mode;
  const std::vector<std::uint8_t>* allowed;  // per choice, or null
  std::vector<std::uint8_t> fixed;
  std::vector<double> lo, hi;
  Policy policy;
  /// Warm start (Cost/Log): a sound lower bound per state in internal units, or empty.
  std::vector<double> warm;
  Naming naming;  // names of states and choices in messages (set names/old_of for renumbered models)

 private:
  bool ok(std::uint64_t k) const { return !allowed || (*allowed)[k]; }
  bool maximize() const { return mode == Mode::Prob; }
  /// A singleton SCC, solved exactly: each choice's self-loop in closed form.
  void solve_singleton(StateId s);
  /// Writes block values and the global policy (attractors inside collapsed end components).
  void commit(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& vlo,
              const std::vector<double>& vhi);
  /// Solves one block of @p members (non-fixed, successors outside already solved), removing
  /// states proven infinite and re-solving the rest. @p tmpl: the cached structure of exactly
  /// these members, or null.
  void solve_members(std::vector<StateId>& members, const Block* tmpl);

  BlockBuilder builder;
  BellmanKernel kernel;
 public:
  BlockSolver blocks;  // settings (eps_int, limits) are set on it; its counters and flags read
 private:
  Block scratch;  // the structure of an uncached block (storage reused)
  std::uint64_t singleton_updates = 0;
};

}  // namespace riskplan::mdp::solver
