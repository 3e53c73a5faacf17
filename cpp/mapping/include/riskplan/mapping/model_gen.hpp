#pragma once
/// @file
/// Model generation: a roadmap becomes a PPDDL domain and problem (built as riskplan::ppddl AST
/// and printed by its writer), which the planning core reads back, grounds and solves.
///
/// The model (all numbers exact rationals):
/// - types `waypoint` and `inspection-point - waypoint`; every roadmap waypoint is a domain
///   constant (names lower-cased; inspection waypoints are inspection-points);
/// - predicates `(at ?w - waypoint)`, `(inspected ?p - inspection-point)` and, with dead-end
///   collisions, `(collided)`; the function `(total-cost)`;
/// - one action per direction of each roadmap edge, `move-<from>-<to>`:
///   precondition `(at from)`; cost `(increase (total-cost) t)` with t the edge's travel time;
///   with probability p (the edge's collision probability) a collision, else the vehicle is at
///   `to`. A collision is either a recovery (the vehicle backs off to `from` and pays the
///   recovery time on top: a retry loop) or a dead end (`(collided)`, the vehicle is nowhere and
///   no action applies: the mission is lost);
/// - one action per target, `inspect-<target>`: precondition `(at target)` and not yet
///   inspected; cost the inspection's duration; success with the inspection probability (a
///   failed inspection changes nothing and may be retried);
/// - the problem: `(at start)`; goal: every required target inspected and `(at goal)`;
///   `(:metric minimize (total-cost))`.
/// Costs are in units of `cost_unit_s` seconds (default 60: minutes), rounded to multiples of
/// 1/cost_denominator (and at least one such step); probabilities are rounded to multiples of
/// 1/probability_denominator, a collision probability at most 1 - 1/probability_denominator, and
/// the branches of every probabilistic effect sum to exactly 1 (a failed inspection is the
/// implicit remainder).
///
/// The cost unit is stated in both files: each begins with a comment header (GeneratedModel::
/// header()) whose line `; cost_unit_s = <seconds>: ...` says how many seconds one unit of
/// total-cost is (docs/formats.md, "PPDDL model files"); `riskplan sweep` reads it from there.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/ppddl/ast.hpp"

namespace riskplan::mapping {

/// What a collision on an edge does in the model (scenario `model.collision`).
enum class CollisionOutcome : std::uint8_t {
  Recovery = 0,  ///< back off to the edge's origin, pay recovery_cost_s, try again
  DeadEnd = 1,   ///< the mission is lost
};

struct ModelOptions {
  std::string domain_name = "auv-mission";            ///< a PPDDL name
  std::string problem_name = "auv-mission-problem";   ///< a PPDDL name
  CollisionOutcome collision = CollisionOutcome::Recovery;
  double recovery_cost_s = 60.0;                ///< extra time of a recovery (s), >= 0
  double inspection_success_probability = 0.95; ///< per inspection attempt, (0, 1]
  double cost_unit_s = 60.0;                    ///< seconds per unit of total-cost (60: minutes), > 0
  std::int64_t cost_denominator = 1000;         ///< costs are multiples of 1/this unit, >= 1
  std::int64_t probability_denominator = 1'000'000;  ///< probabilities are multiples of 1/this, >= 2
  /// Also give optional targets an inspect action (the goal does not need them; a user can add
  /// them to the goal by editing the problem).
  bool optional_inspections = true;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One generated move action.
struct MoveAction {
  std::string action;              ///< PPDDL action name
  std::size_t edge = 0;            ///< index into Roadmap::edges
  std::size_t from = 0, to = 0;    ///< indices into Roadmap::waypoints
  ppddl::Rational cost;            ///< travel cost (cost units)
  ppddl::Rational collision_probability;
};

/// One generated inspection action.
struct InspectAction {
  std::string action;
  std::size_t waypoint = 0;        ///< index into Roadmap::waypoints
  ppddl::Rational cost;
  ppddl::Rational success_probability;
  bool required = true;
};

struct GeneratedModel {
  ppddl::Domain domain;
  ppddl::Problem problem;
  std::vector<MoveAction> moves;
  std::vector<InspectAction> inspections;
  double cost_unit_s = 60.0;  ///< ModelOptions::cost_unit_s of the model: seconds per unit of total-cost
  /// The comment both files begin with (without the "; " of its lines): what made them, and the
  /// line `cost_unit_s = <seconds>: ...` (the number in its shortest round-trip form).
  std::string header() const;
  /// The domain and problem as PPDDL text: the header as comment lines (ppddl::write_comment),
  /// then ppddl::write_domain / write_problem.
  std::string domain_text() const;
  std::string problem_text() const;
  /// Writes both files atomically (write_file_atomically). Throws FileError naming the file on
  /// I/O errors.
  void write(const std::string& domain_path, const std::string& problem_path) const;
  /// Every ground action by name, in the domain's order (the moves, then the inspections): what
  /// Roadmap::actions holds in the roadmap.json saved with this model.
  std::vector<RoadmapAction> action_table() const;
};

/// The PPDDL model of a roadmap (see the file comment). Throws std::invalid_argument for bad
/// options, a roadmap without start or goal, or waypoint names that collide once lower-cased.
GeneratedModel generate_model(const Roadmap& roadmap, const ModelOptions& options = {});

/// `x` rounded to the nearest multiple of 1/den, as a reduced rational (den >= 1).
ppddl::Rational to_rational(double x, std::int64_t den);

}  // namespace riskplan::mapping
