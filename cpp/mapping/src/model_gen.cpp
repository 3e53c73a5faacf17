// PPDDL model generation from a roadmap (the model is documented in model_gen.hpp).
#include "riskplan/mapping/model_gen.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "riskplan/mapping/files.hpp"
#include "riskplan/ppddl/writer.hpp"
#include "text.hpp"

namespace riskplan::mapping {
namespace {

using ppddl::Action;
using ppddl::Atom;
using ppddl::Condition;
using ppddl::Effect;
using ppddl::NumericExpr;
using ppddl::Rational;
using ppddl::Term;
using ppddl::TypedName;
using detail::lower;
using detail::ppddl_name;

Rational reduced(std::int64_t num, std::int64_t den) {
  const std::int64_t g = std::gcd(num < 0 ? -num : num, den);
  return g > 1 ? Rational{num / g, den / g} : Rational{num, den};
}

Atom atom(const std::string& predicate, std::vector<std::string> args = {}) {
  Atom a;
  a.predicate = predicate;
  for (std::string& s : args) a.args.push_back(Term{std::move(s)});
  return a;
}

Condition cond_atom(const std::string& predicate, std::vector<std::string> args = {}) {
  Condition c;
  c.kind = Condition::Kind::Atom;
  c.atom = atom(predicate, std::move(args));
  return c;
}

Condition cond_not(Condition inner) {
  Condition c;
  c.kind = Condition::Kind::Not;
  c.children.push_back(std::move(inner));
  return c;
}

Condition cond_and(std::vector<Condition> children) {
  Condition c;
  c.kind = Condition::Kind::And;
  c.children = std::move(children);
  return c;
}

Effect add(const std::string& predicate, std::vector<std::string> args = {}) {
  Effect e;
  e.kind = Effect::Kind::Add;
  e.atom = atom(predicate, std::move(args));
  return e;
}

Effect del(const std::string& predicate, std::vector<std::string> args = {}) {
  Effect e;
  e.kind = Effect::Kind::Delete;
  e.atom = atom(predicate, std::move(args));
  return e;
}

Effect all(std::vector<Effect> children) {
  Effect e;
  e.kind = Effect::Kind::And;
  e.children = std::move(children);
  return e;
}

Effect cost(const Rational& c) {
  Effect e;
  e.kind = Effect::Kind::Increase;
  e.atom = atom("total-cost");
  e.amount.kind = NumericExpr::Kind::Number;
  e.amount.value = c;
  return e;
}

Effect chance(std::vector<Rational> probabilities, std::vector<Effect> outcomes) {
  Effect e;
  e.kind = Effect::Kind::Probabilistic;
  e.probabilities = std::move(probabilities);
  e.children = std::move(outcomes);
  return e;
}

TypedName typed(std::string name, std::vector<std::string> types = {}) { return TypedName{std::move(name), std::move(types), {}}; }

/// A cost in units, rounded to 1/den and at least 1/den (no free actions: a zero-cost loop would
/// make expected-cost planning ill-posed).
Rational cost_units(double seconds, const ModelOptions& o) {
  const double units = seconds / o.cost_unit_s;
  const double k = std::max(1.0, std::round(units * static_cast<double>(o.cost_denominator)));
  if (k > 9e15) throw std::invalid_argument("generate_model: a cost of " + std::to_string(seconds) + " s does not fit the cost denominator");
  return reduced(static_cast<std::int64_t>(k), o.cost_denominator);
}

std::string unique_name(const std::string& base, std::set<std::string>& used) {
  std::string name = base;
  for (int k = 2; used.count(name); ++k) name = base + "-" + std::to_string(k);
  used.insert(name);
  return name;
}

}  // namespace

Rational to_rational(double x, std::int64_t den) {
  if (den < 1) throw std::invalid_argument("to_rational: the denominator must be >= 1");
  if (!std::isfinite(x)) throw std::invalid_argument("to_rational: the value must be finite");
  const double k = std::round(x * static_cast<double>(den));
  if (std::abs(k) > 9e15) throw std::invalid_argument("to_rational: the value does not fit 64 bits at this denominator");
  return reduced(static_cast<std::int64_t>(k), den);
}

void ModelOptions::validate() const {
  if (!ppddl_name(domain_name)) throw std::invalid_argument("ModelOptions.domain_name: '" + domain_name + "' is not a PPDDL name");
  if (!ppddl_name(problem_name)) throw std::invalid_argument("ModelOptions.problem_name: '" + problem_name + "' is not a PPDDL name");
  if (!(recovery_cost_s >= 0.0) || !std::isfinite(recovery_cost_s))
    throw std::invalid_argument("ModelOptions.recovery_cost_s: expected a finite number >= 0");
  if (!(inspection_success_probability > 0.0 && inspection_success_probability <= 1.0))
    throw std::invalid_argument("ModelOptions.inspection_success_probability: expected a number in (0, 1]");
  if (!(cost_unit_s > 0.0) || !std::isfinite(cost_unit_s)) throw std::invalid_argument("ModelOptions.cost_unit_s: expected a finite number > 0");
  if (cost_denominator < 1) throw std::invalid_argument("ModelOptions.cost_denominator: expected an integer >= 1");
  if (probability_denominator < 2) throw std::invalid_argument("ModelOptions.probability_denominator: expected an integer >= 2");
}

GeneratedModel generate_model(const Roadmap& roadmap, const ModelOptions& options) {
  options.validate();
  const ModelOptions& o = options;
  const auto& wps = roadmap.waypoints;
  const int start = roadmap.find("start"), goal = roadmap.find("goal");
  if (start < 0 || wps[static_cast<std::size_t>(start)].kind != WaypointKind::Start)
    throw std::invalid_argument("generate_model: the roadmap has no start waypoint");
  if (goal < 0 || wps[static_cast<std::size_t>(goal)].kind != WaypointKind::Goal)
    throw std::invalid_argument("generate_model: the roadmap has no goal waypoint");

  std::vector<std::string> names(wps.size());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < wps.size(); ++i) {
    names[i] = lower(wps[i].name);
    if (!ppddl_name(names[i])) throw std::invalid_argument("generate_model: waypoint name '" + wps[i].name + "' is not a PPDDL name");
    if (!seen.insert(names[i]).second)
      throw std::invalid_argument("generate_model: two waypoints are named '" + names[i] + "' (PPDDL names are case-insensitive)");
  }
  const bool dead_end = o.collision == CollisionOutcome::DeadEnd;

  GeneratedModel m;
  m.cost_unit_s = o.cost_unit_s;
  ppddl::Domain& d = m.domain;
  d.name = lower(o.domain_name);
  d.requirements = {"typing", "negative-preconditions", "probabilistic-effects", "fluents"};
  d.types = {typed("waypoint"), typed("inspection-point", {"waypoint"})};
  for (std::size_t i = 0; i < wps.size(); ++i)
    if (wps[i].kind != WaypointKind::Inspection) d.constants.push_back(typed(names[i], {"waypoint"}));
  for (std::size_t i = 0; i < wps.size(); ++i)
    if (wps[i].kind == WaypointKind::Inspection) d.constants.push_back(typed(names[i], {"inspection-point"}));
  d.predicates.push_back(ppddl::Predicate{"at", {typed("?w", {"waypoint"})}, {}});
  d.predicates.push_back(ppddl::Predicate{"inspected", {typed("?p", {"inspection-point"})}, {}});
  if (dead_end) d.predicates.push_back(ppddl::Predicate{"collided", {}, {}});
  d.functions.push_back(ppddl::Predicate{"total-cost", {}, {}});

  std::set<std::string> action_names;
  const Rational recovery = o.recovery_cost_s > 0.0 ? cost_units(o.recovery_cost_s, o) : Rational{0, 1};
  const std::int64_t pden = o.probability_denominator;
  for (std::size_t ei = 0; ei < roadmap.edges.size(); ++ei) {
    const RoadmapEdge& e = roadmap.edges[ei];
    if (e.a >= wps.size() || e.b >= wps.size() || e.a == e.b)
      throw std::invalid_argument("generate_model: edge " + std::to_string(ei) + " has bad endpoints");
    const Rational c = cost_units(e.travel_time_s, o);
    // Collision probability on the 1/pden grid, at most 1 - 1/pden so that the move can succeed.
    std::int64_t k = static_cast<std::int64_t>(std::llround(std::clamp(e.collision_probability, 0.0, 1.0) * static_cast<double>(pden)));
    k = std::min(k, pden - 1);
    const Rational p = reduced(k, pden), q = reduced(pden - k, pden);
    for (int dir = 0; dir < 2; ++dir) {
      const std::size_t from = dir == 0 ? e.a : e.b, to = dir == 0 ? e.b : e.a;
      Action a;
      a.name = unique_name("move-" + names[from] + "-" + names[to], action_names);
      a.precondition = cond_atom("at", {names[from]});
      Effect arrive = all({del("at", {names[from]}), add("at", {names[to]})});
      std::vector<Effect> effects = {cost(c)};
      if (k == 0) {
        effects.push_back(arrive);
      } else if (dead_end) {
        effects.push_back(chance({p, q}, {all({del("at", {names[from]}), add("collided")}), arrive}));
      } else if (recovery.num > 0) {
        effects.push_back(chance({p, q}, {cost(recovery), arrive}));
      } else {
        // A recovery that costs nothing extra: the collision branch only leaves the vehicle where it was.
        effects.push_back(chance({q}, {arrive}));
      }
      a.effect = all(std::move(effects));
      d.actions.push_back(std::move(a));
      m.moves.push_back(MoveAction{d.actions.back().name, ei, from, to, c, p});
    }
  }
  const Rational success = to_rational(o.inspection_success_probability, pden);
  if (success.num <= 0) throw std::invalid_argument("ModelOptions.inspection_success_probability: rounds to 0 at the probability denominator");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    if (wps[i].kind != WaypointKind::Inspection) continue;
    if (!wps[i].required && !o.optional_inspections) continue;
    Action a;
    a.name = unique_name("inspect-" + names[i], action_names);
    a.precondition = cond_and({cond_atom("at", {names[i]}), cond_not(cond_atom("inspected", {names[i]}))});
    const Rational c = cost_units(wps[i].inspection_time_s, o);
    if (success == Rational{1, 1}) a.effect = all({cost(c), add("inspected", {names[i]})});
    else a.effect = all({cost(c), chance({success}, {add("inspected", {names[i]})})});
    d.actions.push_back(std::move(a));
    m.inspections.push_back(InspectAction{d.actions.back().name, i, c, success, wps[i].required});
  }

  ppddl::Problem& pr = m.problem;
  pr.name = lower(o.problem_name);
  pr.domain_name = d.name;
  pr.init.push_back(atom("at", {names[static_cast<std::size_t>(start)]}));
  std::vector<Condition> goals;
  for (std::size_t i = 0; i < wps.size(); ++i)
    if (wps[i].kind == WaypointKind::Inspection && wps[i].required) goals.push_back(cond_atom("inspected", {names[i]}));
  goals.push_back(cond_atom("at", {names[static_cast<std::size_t>(goal)]}));
  pr.goal = cond_and(std::move(goals));
  pr.metric.kind = ppddl::Metric::Kind::MinimizeTotalCost;
  return m;
}

std::string GeneratedModel::header() const {
  char number[32];
  const auto r = std::to_chars(number, number + sizeof number, cost_unit_s);
  const std::string unit(number, r.ptr);
  std::string in_words;
  if (cost_unit_s == 1.0) in_words = " (costs are in seconds)";
  else if (cost_unit_s == 60.0) in_words = " (costs are in minutes)";
  else if (cost_unit_s == 3600.0) in_words = " (costs are in hours)";
  return "PPDDL model generated by riskplan from a roadmap (riskplan model; roadmap.json names every action).\n"
         "cost_unit_s = " + unit + ": one unit of total-cost is " + unit + " s" + in_words + ".";
}

std::string GeneratedModel::domain_text() const { return ppddl::write_comment(header()) + ppddl::write_domain(domain); }
std::string GeneratedModel::problem_text() const { return ppddl::write_comment(header()) + ppddl::write_problem(problem); }

void GeneratedModel::write(const std::string& domain_path, const std::string& problem_path) const {
  write_file_atomically(domain_path, domain_text());
  write_file_atomically(problem_path, problem_text());
}

std::vector<RoadmapAction> GeneratedModel::action_table() const {
  std::vector<RoadmapAction> out;
  out.reserve(moves.size() + inspections.size());
  for (const MoveAction& m : moves) {
    RoadmapAction a;
    a.name = m.action;
    a.kind = ActionKind::Move;
    a.edge = m.edge;
    a.from = m.from;
    a.to = m.to;
    out.push_back(std::move(a));
  }
  for (const InspectAction& i : inspections) {
    RoadmapAction a;
    a.name = i.action;
    a.kind = ActionKind::Inspect;
    a.waypoint = i.waypoint;
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace riskplan::mapping
