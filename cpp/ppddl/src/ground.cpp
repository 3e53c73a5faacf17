// Grounding of PPDDL tasks: ground() runs the Grounder's steps (grounder.hpp) in order: type
// hierarchy and binding enumeration with static pruning, relaxed reachability, the cost model,
// constant folding and relevance analysis, state bits and compilation into bit masks.
//
// The steps live in ground_instantiate.inc, ground_analysis.inc and ground_compile.inc, which
// this file includes: one translation unit, in which the Grounder and the grounding-phase trees
// (GF, GE) have internal linkage. Compiled apart, their vector and tree helpers (destructors,
// emplace_back, gf_junction) were not inlined or cloned as before, and grounding ippc2008
// zenotravel p11 took 10.8% more instructions.

#include <chrono>
#include <memory>

#include "grounder.hpp"
#include "ground_instantiate.inc"
#include "ground_analysis.inc"
#include "ground_compile.inc"
#include "symmetry.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl {

namespace detail {
namespace {

std::unique_ptr<GroundModel::Impl> Grounder::run() {
  next_report_s_ = opt_.progress_interval_s;
  instantiate();
  keep_reachable();
  auto impl = std::make_unique<GroundModel::Impl>();
  impl->options = opt_;
  impl->stats.ground_actions = ground_.size();
  if (prob_.goal_reward) impl->stats.goal_reward = prob_.goal_reward->to_double();
  choose_cost_model(impl->stats);
  fold_and_prune();
  impl->stats.atoms = nonconstant_first_;
  assign_state_bits(*impl);
  compile(*impl);
  return impl;
}

}  // namespace
}  // namespace detail

std::unique_ptr<GroundModel> ground(const Domain& domain, const Problem& problem, const GroundOptions& options) {
  options.validate();
  auto t0 = std::chrono::steady_clock::now();
  detail::Grounder g(domain, problem, options);
  auto impl = g.run();
  impl->symmetry_classes = detail::interchangeable_objects(domain, problem);
  impl->stats.grounding_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::make_unique<GroundModel>(std::move(impl));
}

std::unique_ptr<GroundModel> ground(const ParsedTask& task, const GroundOptions& options) {
  return ground(task.domain, task.problem, options);
}

}  // namespace riskplan::ppddl
