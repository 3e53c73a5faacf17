// Model generation: the PPDDL written from a roadmap reads back into the same AST, has exact
// rational probabilities whose branches sum to 1, grounds and solves to the closed-form expected
// cost, and its gamma sweep separates a short risky route from a long safe one.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "helpers.hpp"
#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/planner.hpp"

using namespace riskplan::mapping;
namespace ppddl = riskplan::ppddl;
using riskplan::mapping::testing::TempDir;

namespace {

RoadmapWaypoint wp(const std::string& name, WaypointKind kind, double x, bool required = false, double insp_s = 0.0) {
  RoadmapWaypoint w;
  w.name = name;
  w.kind = kind;
  w.position = {x, 0, -15};
  w.clearance_m = 4.0;
  w.required = required;
  w.inspection_time_s = insp_s;
  return w;
}

RoadmapEdge edge(std::size_t a, std::size_t b, double time_s, double p) {
  RoadmapEdge e;
  e.a = a;
  e.b = b;
  e.length_m = time_s * 0.5;
  e.min_clearance_m = 2.0;
  e.travel_time_s = time_s;
  e.collision_probability = p;
  return e;
}

/// start - insp (required) - goal, plus a short risky route insp -> gap -> goal and a long safe
/// detour insp -> around -> goal.
Roadmap two_routes(double p_risky = 0.08) {
  Roadmap rm;
  rm.waypoints = {wp("start", WaypointKind::Start, 0), wp("goal", WaypointKind::Goal, 30),
                  wp("Insp", WaypointKind::Inspection, 10, true, 90.0), wp("gap", WaypointKind::Critical, 20),
                  wp("around", WaypointKind::Critical, 20), wp("opt", WaypointKind::Inspection, 5, false, 10.0)};
  rm.edges = {edge(0, 2, 60.0, 0.0), edge(2, 3, 30.0, p_risky), edge(3, 1, 30.0, p_risky),
              edge(2, 4, 54.0, 0.0001), edge(4, 1, 54.0, 0.0001), edge(0, 5, 20.0, 0.0)};
  return rm;
}

ppddl::ParsedTask read_back(const GeneratedModel& m) {
  return ppddl::parse_sources({{"domain.pddl", m.domain_text()}, {"problem.pddl", m.problem_text()}});
}

TEST(ModelGen, RoundTripThroughWriterAndReader) {
  for (CollisionOutcome outcome : {CollisionOutcome::Recovery, CollisionOutcome::DeadEnd}) {
    ModelOptions o;
    o.collision = outcome;
    o.domain_name = "tank_field";
    o.problem_name = "tank_field-mission";
    const GeneratedModel m = generate_model(two_routes(), o);
    const ppddl::ParsedTask t = read_back(m);
    EXPECT_TRUE(ppddl::same(t.domain, m.domain)) << m.domain_text();
    EXPECT_TRUE(ppddl::same(t.problem, m.problem)) << m.problem_text();
    EXPECT_TRUE(t.warnings.empty());
    // One move per direction of every edge, one inspection per target.
    EXPECT_EQ(m.moves.size(), 12u);
    EXPECT_EQ(m.inspections.size(), 2u);
    EXPECT_EQ(m.domain.actions.size(), 14u);
    EXPECT_EQ(t.problem.metric.kind, ppddl::Metric::Kind::MinimizeTotalCost);
    // Names are lower-cased (PPDDL is case-insensitive).
    EXPECT_NE(m.domain_text().find("inspect-insp"), std::string::npos);
    EXPECT_EQ(m.domain_text().find("Insp"), std::string::npos);
    EXPECT_EQ(outcome == CollisionOutcome::DeadEnd, m.domain_text().find("(collided)") != std::string::npos);
  }
}

/// Every probabilistic effect's branches are exact rationals on the 1/den grid summing to <= 1.
void check_probabilities(const ppddl::Effect& e, std::int64_t den, int& blocks) {
  if (e.kind == ppddl::Effect::Kind::Probabilistic) {
    ++blocks;
    std::int64_t num = 0, common = 1;
    for (const ppddl::Rational& p : e.probabilities) {
      EXPECT_GT(p.den, 0);
      EXPECT_EQ(std::gcd(p.num, p.den), 1);
      EXPECT_EQ(den % p.den, 0) << p.str();
      common = std::lcm(common, p.den);
    }
    for (const ppddl::Rational& p : e.probabilities) num += p.num * (common / p.den);
    EXPECT_LE(num, common);
  }
  for (const ppddl::Effect& c : e.children) check_probabilities(c, den, blocks);
}

TEST(ModelGen, ExactRationalProbabilitiesAndCosts) {
  Roadmap rm = two_routes(0.0123456789);
  const GeneratedModel m = generate_model(rm);
  int blocks = 0;
  for (const ppddl::Action& a : m.domain.actions) check_probabilities(a.effect, 1'000'000, blocks);
  EXPECT_EQ(blocks, 10);
  const MoveAction* risky = nullptr;
  for (const MoveAction& mv : m.moves)
    if (mv.action == "move-insp-gap") risky = &mv;
  ASSERT_NE(risky, nullptr);
  EXPECT_EQ(risky->collision_probability, (ppddl::Rational{6173, 500000}));  // 0.012346 reduced
  EXPECT_EQ(risky->cost, (ppddl::Rational{1, 2}));                         // 30 s = 1/2 minute
  // The text carries the same exact numbers.
  EXPECT_NE(m.domain_text().find("6173/500000"), std::string::npos);
  EXPECT_NE(m.domain_text().find("493827/500000"), std::string::npos);
  EXPECT_EQ(to_rational(0.95, 1'000'000), (ppddl::Rational{19, 20}));
  EXPECT_EQ(to_rational(1.0 / 3.0, 1000), (ppddl::Rational{333, 1000}));
  // A collision probability of 1 is capped so that the move can still succeed.
  rm.edges[1].collision_probability = 1.0;
  const GeneratedModel capped = generate_model(rm);
  for (const MoveAction& mv : capped.moves)
    if (mv.action == "move-insp-gap") EXPECT_EQ(mv.collision_probability, (ppddl::Rational{999999, 1000000}));
}

TEST(ModelGen, CountsProbabilisticBlocks) {
  int blocks = 0;
  const GeneratedModel m = generate_model(two_routes());
  for (const ppddl::Action& a : m.domain.actions) check_probabilities(a.effect, 1'000'000, blocks);
  // 4 risky + 4 detour moves have a collision branch; the other 4 moves are certain; the two
  // inspections succeed with 19/20.
  EXPECT_EQ(blocks, 10);
}

TEST(ModelGen, GroundsAndSolvesToTheClosedForm) {
  // start -> insp (certain), inspect (retry until success), insp -> goal along the safe detour
  // or the risky gap. At gamma = 1 the risky route's expected cost per move is the retry loop
  // (c + p R) / (1 - p).
  const double p = 0.08, R = 1.0;  // recovery 60 s = 1 minute
  ModelOptions o;
  const GeneratedModel m = generate_model(two_routes(p), o);
  ppddl::Planner planner(read_back(m));
  const ppddl::PlanResult r = planner.solve(1.0);
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-12);
  const double inspect = 1.5 / 0.95;           // 90 s, success 19/20
  const double risky = 2.0 * (0.5 + p * R) / (1.0 - p);
  const double safe = 2.0 * (0.9 + 0.0001 * R) / (1.0 - 0.0001);
  EXPECT_NEAR(r.expected_cost, 1.0 + inspect + std::min(risky, safe), 1e-6);
  ASSERT_GE(r.plan.size(), 4u);
  EXPECT_EQ(r.plan.front(), "(move-start-insp)");
  EXPECT_EQ(r.plan[1], "(inspect-insp)");
  // Risk-neutral: the gap (E = 1.217 < 1.800 minutes).
  EXPECT_EQ(r.plan[2], "(move-insp-gap)");
}

TEST(ModelGen, SweepSeparatesRiskyAndSafeRoutes) {
  const GeneratedModel m = generate_model(two_routes(0.08));
  ppddl::Planner planner(read_back(m));
  const ppddl::SweepResult s = planner.sweep(ppddl::sample_gammas(60, 0.05, 1.0, 1));
  ASSERT_GE(s.candidates.size(), 2u);
  bool risky = false, safe = false;
  for (const ppddl::CandidatePlan& c : s.candidates) {
    bool through_gap = false, around = false;
    for (const std::string& a : c.plan) {
      through_gap |= a == "(move-insp-gap)";
      around |= a == "(move-insp-around)";
    }
    risky |= through_gap;
    safe |= around;
  }
  EXPECT_TRUE(risky);
  EXPECT_TRUE(safe);
}

TEST(ModelGen, DeadEndCollisionsLoseTheMission) {
  ModelOptions o;
  o.collision = CollisionOutcome::DeadEnd;
  o.recovery_cost_s = 0.0;
  const GeneratedModel m = generate_model(two_routes(0.08), o);
  ppddl::Planner planner(read_back(m));
  riskplan::mdp::SolveOptions so;
  so.dead_end_penalty = 1000.0;
  planner.set_solve_options(so);
  // With a dead end at 1000 minutes the gap is never worth it: the plan goes around.
  const ppddl::PlanResult r = planner.solve(1.0);
  ASSERT_TRUE(r.feasible);
  bool around = false;
  for (const std::string& a : r.plan) around |= a == "(move-insp-around)";
  EXPECT_TRUE(around);
  EXPECT_LT(r.goal_probability, 1.0);
  EXPECT_GT(r.goal_probability, 0.999);
}

TEST(ModelGen, WritesFilesThatTheReaderLoads) {
  TempDir dir;
  const GeneratedModel m = generate_model(two_routes());
  m.write(dir.file("domain.pddl"), dir.file("problem.pddl"));
  const ppddl::ParsedTask t = ppddl::parse_files({dir.file("domain.pddl"), dir.file("problem.pddl")});
  EXPECT_TRUE(ppddl::same(t.domain, m.domain));
  EXPECT_TRUE(ppddl::same(t.problem, m.problem));
  EXPECT_THROW(m.write(dir.file("missing/domain.pddl"), dir.file("problem.pddl")), std::runtime_error);
}

TEST(ModelGen, BadInputIsRejected) {
  Roadmap rm = two_routes();
  ModelOptions o;
  o.domain_name = "bad name";
  EXPECT_THROW(generate_model(rm, o), std::invalid_argument);
  o = ModelOptions{};
  o.inspection_success_probability = 0.0;
  EXPECT_THROW(generate_model(rm, o), std::invalid_argument);
  rm.waypoints[3].name = "GOAL";
  EXPECT_THROW(generate_model(rm), std::invalid_argument);
  rm = two_routes();
  rm.waypoints.erase(rm.waypoints.begin() + 1);  // no goal
  EXPECT_THROW(generate_model(rm), std::invalid_argument);
}

}  // namespace
