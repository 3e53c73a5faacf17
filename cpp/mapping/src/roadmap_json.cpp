// roadmap.json (docs/formats.md, format "riskplan.roadmap"): the writer and the checked reader.
#include <map>
#include <stdexcept>
#include <string>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/files.hpp"
#include "riskplan/mapping/json.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "text.hpp"

namespace riskplan::mapping {
namespace {

using json::Json;
using json::Node;

constexpr const char* kFormat = "riskplan.roadmap";
constexpr int kVersion = 1;

WaypointKind parse_kind(const Node& n) {
  const std::string& s = n.string();
  if (s == "start") return WaypointKind::Start;
  if (s == "goal") return WaypointKind::Goal;
  if (s == "inspection") return WaypointKind::Inspection;
  if (s == "critical") return WaypointKind::Critical;
  n.fail("expected start, goal, inspection or critical, got " + json::describe(n.value()));
}

UnknownSpace parse_policy(const Node& n) {
  const std::string& s = n.string();
  if (s == "risk") return UnknownSpace::Risk;
  if (s == "free") return UnknownSpace::Free;
  if (s == "occupied") return UnknownSpace::Occupied;
  n.fail("expected risk, free or occupied, got " + json::describe(n.value()));
}

Json options_json(const RoadmapOptions& o) {
  return Json{{"vehicle_radius_m", o.vehicle_radius_m},
              {"margin_m", o.margin_m},
              {"critical_clearance_m", o.critical_clearance_m},
              {"max_edge_length_m", o.max_edge_length_m},
              {"nav_sigma_m", o.nav_sigma_m},
              {"nav_vertical_sigma_m", o.nav_vertical_sigma_m},
              {"nav_correlation_length_m", o.nav_correlation_length_m},
              {"unknown_space", to_string(o.unknown_space)},
              {"unknown_probability", o.unknown_probability},
              {"unknown_hazard_length_m", o.unknown_hazard_length_m},
              {"cruise_speed_mps", o.cruise_speed_mps},
              {"slow_speed_mps", o.slow_speed_mps},
              {"find_critical", o.find_critical},
              {"critical_grid_m", o.critical_grid_m},
              {"critical_suppression_m", o.critical_suppression_m},
              {"max_critical", o.max_critical},
              {"sample_spacing_m", o.sample_spacing_m}};
}

RoadmapOptions read_options(const Node& n) {
  n.only_keys({"vehicle_radius_m", "margin_m", "critical_clearance_m", "max_edge_length_m", "nav_sigma_m",
               "nav_vertical_sigma_m", "nav_correlation_length_m", "unknown_space", "unknown_probability",
               "unknown_hazard_length_m", "cruise_speed_mps", "slow_speed_mps", "find_critical", "critical_grid_m",
               "critical_suppression_m", "max_critical", "sample_spacing_m"});
  RoadmapOptions o;
  o.vehicle_radius_m = n["vehicle_radius_m"].number();
  o.margin_m = n["margin_m"].number();
  o.critical_clearance_m = n["critical_clearance_m"].number();
  o.max_edge_length_m = n["max_edge_length_m"].number();
  o.nav_sigma_m = n["nav_sigma_m"].number();
  o.nav_vertical_sigma_m = n["nav_vertical_sigma_m"].number();
  o.nav_correlation_length_m = n["nav_correlation_length_m"].number();
  o.unknown_space = parse_policy(n["unknown_space"]);
  o.unknown_probability = n["unknown_probability"].number();
  o.unknown_hazard_length_m = n["unknown_hazard_length_m"].number();
  o.cruise_speed_mps = n["cruise_speed_mps"].number();
  o.slow_speed_mps = n["slow_speed_mps"].number();
  o.find_critical = n["find_critical"].boolean();
  o.critical_grid_m = n["critical_grid_m"].number();
  o.critical_suppression_m = n["critical_suppression_m"].number();
  o.max_critical = static_cast<std::size_t>(n["max_critical"].count());
  o.sample_spacing_m = n["sample_spacing_m"].number();
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    // "RoadmapOptions.margin_m: expected ..." becomes "options.margin_m: expected ...".
    std::string what = e.what();
    const std::string prefix = "RoadmapOptions.";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const std::size_t colon = what.find(": ");
    if (colon == std::string::npos) n.fail(what);
    throw ArtifactError(n.file(), n.key() + "." + what.substr(0, colon), what.substr(colon + 2));
  }
  return o;
}

RoadmapWaypoint read_waypoint(const Node& n) {
  n.only_keys({"name", "kind", "position_m", "clearance_m", "automatic", "required", "inspection_time_s"});
  RoadmapWaypoint w;
  const Node name = n["name"];
  w.name = name.string();
  if (!detail::ppddl_name(w.name)) name.fail("'" + w.name + "' is not a PPDDL name (a letter, then letters, digits, '_' or '-')");
  w.kind = parse_kind(n["kind"]);
  w.position = n["position_m"].vector3();
  w.clearance_m = n["clearance_m"].number_in(0.0);
  w.automatic = n["automatic"].boolean();
  w.required = n["required"].boolean();
  w.inspection_time_s = n["inspection_time_s"].number_in(0.0);
  return w;
}

RoadmapEdge read_edge(const Node& n, std::size_t waypoints) {
  n.only_keys({"a", "b", "length_m", "min_clearance_m", "travel_time_s", "collision_probability", "nav_probability",
               "map_probability", "samples", "unknown_voxels"});
  RoadmapEdge e;
  e.a = n["a"].index(waypoints, "waypoints");
  const Node b = n["b"];
  e.b = b.index(waypoints, "waypoints");
  if (e.b <= e.a) b.fail("expected a waypoint after a (" + std::to_string(e.a) + "), got " + std::to_string(e.b));
  e.length_m = n["length_m"].number_in(0.0);
  e.min_clearance_m = n["min_clearance_m"].number_in(0.0);
  e.travel_time_s = n["travel_time_s"].number_in(0.0);
  e.collision_probability = n["collision_probability"].number_in(0.0, 1.0);
  e.nav_probability = n["nav_probability"].number_in(0.0, 1.0);
  e.map_probability = n["map_probability"].number_in(0.0, 1.0);
  e.samples = static_cast<std::size_t>(n["samples"].count());
  e.unknown_voxels = static_cast<std::size_t>(n["unknown_voxels"].count());
  return e;
}

/// Waypoint indices by lower-cased name.
using NameIndex = std::map<std::string, std::size_t>;

/// The waypoint a name in the action table stands for.
std::size_t waypoint_named(const Node& n, const NameIndex& names) {
  const auto it = names.find(detail::lower(n.string()));
  if (it == names.end()) n.fail("no waypoint is named " + json::describe(n.value()));
  return it->second;
}

RoadmapAction read_action(const Node& n, const Roadmap& rm, const NameIndex& names) {
  RoadmapAction a;
  const Node name = n["name"];
  a.name = name.string();
  if (!detail::ppddl_name(a.name)) name.fail("'" + a.name + "' is not a PPDDL name");
  const Node kind = n["kind"];
  if (kind.string() == "move") {
    n.only_keys({"name", "kind", "edge", "from", "to"});
    a.kind = ActionKind::Move;
    a.edge = n["edge"].index(rm.edges.size(), "edges");
    a.from = waypoint_named(n["from"], names);
    a.to = waypoint_named(n["to"], names);
    const RoadmapEdge& e = rm.edges[a.edge];
    if (!((a.from == e.a && a.to == e.b) || (a.from == e.b && a.to == e.a)))
      n.fail("moves from '" + rm.waypoints[a.from].name + "' to '" + rm.waypoints[a.to].name + "', but edge " +
             std::to_string(a.edge) + " joins '" + rm.waypoints[e.a].name + "' and '" + rm.waypoints[e.b].name + "'");
  } else if (kind.string() == "inspect") {
    n.only_keys({"name", "kind", "target", "waypoint"});
    a.kind = ActionKind::Inspect;
    const Node wp = n["waypoint"];
    a.waypoint = wp.index(rm.waypoints.size(), "waypoints");
    const RoadmapWaypoint& w = rm.waypoints[a.waypoint];
    if (w.kind != WaypointKind::Inspection)
      wp.fail("waypoint " + std::to_string(a.waypoint) + " ('" + w.name + "') is a " + to_string(w.kind) +
              " waypoint, not an inspection target");
    const Node target = n["target"];
    if (waypoint_named(target, names) != a.waypoint)
      target.fail("'" + target.string() + "' is not waypoint " + std::to_string(a.waypoint) + " ('" + w.name + "')");
  } else {
    kind.fail("expected move or inspect, got " + json::describe(kind.value()));
  }
  return a;
}

RoadmapStats read_stats(const Node& n, double resolution_m) {
  n.only_keys({"candidates", "passage_points", "pairs_tested", "edges_blocked", "clearance_s", "critical_s", "edges_s", "warnings"});
  RoadmapStats s;
  s.resolution_m = resolution_m;
  s.candidates = static_cast<std::size_t>(n["candidates"].count());
  s.passage_points = static_cast<std::size_t>(n["passage_points"].count());
  s.pairs_tested = static_cast<std::size_t>(n["pairs_tested"].count());
  s.edges_blocked = static_cast<std::size_t>(n["edges_blocked"].count());
  s.clearance_s = n["clearance_s"].number_in(0.0);
  s.critical_s = n["critical_s"].number_in(0.0);
  s.edges_s = n["edges_s"].number_in(0.0);
  s.warnings = n["warnings"].strings();
  return s;
}

/// The writer's consistency checks: what the reader would refuse is never written.
void check_references(const Roadmap& rm) {
  const std::size_t n = rm.waypoints.size();
  for (std::size_t i = 0; i < rm.edges.size(); ++i)
    if (rm.edges[i].a >= n || rm.edges[i].b >= n || rm.edges[i].a >= rm.edges[i].b)
      throw std::invalid_argument("Roadmap.edges[" + std::to_string(i) + "]: expected waypoint indices a < b < " + std::to_string(n));
  for (std::size_t i = 0; i < rm.actions.size(); ++i) {
    const RoadmapAction& a = rm.actions[i];
    const std::string where = "Roadmap.actions[" + std::to_string(i) + "] ('" + a.name + "'): ";
    if (a.kind == ActionKind::Move) {
      if (a.edge >= rm.edges.size()) throw std::invalid_argument(where + "edge " + std::to_string(a.edge) + " does not exist");
      const RoadmapEdge& e = rm.edges[a.edge];
      if (!((a.from == e.a && a.to == e.b) || (a.from == e.b && a.to == e.a)))
        throw std::invalid_argument(where + "from and to are not the endpoints of edge " + std::to_string(a.edge));
    } else if (a.waypoint >= n || rm.waypoints[a.waypoint].kind != WaypointKind::Inspection) {
      throw std::invalid_argument(where + "waypoint " + std::to_string(a.waypoint) + " is not an inspection target");
    }
  }
}

}  // namespace

std::string Roadmap::to_json() const {
  check_references(*this);
  Json wps = Json::array();
  for (const RoadmapWaypoint& w : waypoints)
    wps.push_back(Json{{"name", w.name},
                       {"kind", to_string(w.kind)},
                       {"position_m", json::vector3(w.position)},
                       {"clearance_m", w.clearance_m},
                       {"automatic", w.automatic},
                       {"required", w.required},
                       {"inspection_time_s", w.inspection_time_s}});
  Json es = Json::array();
  for (const RoadmapEdge& e : edges)
    es.push_back(Json{{"a", e.a},
                      {"b", e.b},
                      {"length_m", e.length_m},
                      {"min_clearance_m", e.min_clearance_m},
                      {"travel_time_s", e.travel_time_s},
                      {"collision_probability", e.collision_probability},
                      {"nav_probability", e.nav_probability},
                      {"map_probability", e.map_probability},
                      {"samples", e.samples},
                      {"unknown_voxels", e.unknown_voxels}});
  Json as = Json::array();
  for (const RoadmapAction& a : actions) {
    if (a.kind == ActionKind::Move)
      as.push_back(Json{{"name", a.name}, {"kind", "move"}, {"edge", a.edge}, {"from", waypoints[a.from].name}, {"to", waypoints[a.to].name}});
    else
      as.push_back(Json{{"name", a.name}, {"kind", "inspect"}, {"target", waypoints[a.waypoint].name}, {"waypoint", a.waypoint}});
  }
  const Json st{{"candidates", stats.candidates},   {"passage_points", stats.passage_points},
                {"pairs_tested", stats.pairs_tested}, {"edges_blocked", stats.edges_blocked},
                {"clearance_s", stats.clearance_s},   {"critical_s", stats.critical_s},
                {"edges_s", stats.edges_s},           {"warnings", stats.warnings}};
  const Json root{{"format", kFormat},      {"version", kVersion}, {"resolution_m", stats.resolution_m},
                  {"options", options_json(options)}, {"waypoints", std::move(wps)}, {"edges", std::move(es)},
                  {"actions", std::move(as)}, {"stats", st}};
  try {
    // The root and its lists one entry per line; each waypoint, edge and action on its line.
    return json::dump(root, 2);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Roadmap: ") + e.what());
  }
}

Roadmap Roadmap::from_json(const std::string& text, const std::string& file) {
  const Json doc = json::parse(text, file);
  const Node root(doc, file);
  json::check_header(root, kFormat, kVersion);
  root.only_keys({"format", "version", "resolution_m", "options", "waypoints", "edges", "actions", "stats"});
  Roadmap rm;
  const double resolution = root["resolution_m"].number();
  if (!(resolution > 0.0)) root["resolution_m"].fail("expected a number > 0, got " + json::describe(doc["resolution_m"]));
  rm.options = read_options(root["options"]);

  const Node wps = root["waypoints"];
  NameIndex names;
  for (std::size_t i = 0; i < wps.size(); ++i) {
    rm.waypoints.push_back(read_waypoint(wps.at(i)));
    if (!names.emplace(detail::lower(rm.waypoints.back().name), i).second)
      wps.at(i)["name"].fail("the name '" + rm.waypoints.back().name + "' is used by waypoint " +
                          std::to_string(names[detail::lower(rm.waypoints.back().name)]) + " too (names are case-insensitive)");
  }
  if (rm.waypoints.empty() || rm.waypoints[0].kind != WaypointKind::Start || detail::lower(rm.waypoints[0].name) != "start")
    wps.fail("expected the first waypoint to be 'start' of kind start");
  const int goal = rm.find("goal");
  if (goal < 0 || rm.waypoints[static_cast<std::size_t>(goal)].kind != WaypointKind::Goal) wps.fail("expected a waypoint 'goal' of kind goal");

  const Node es = root["edges"];
  for (std::size_t i = 0; i < es.size(); ++i) rm.edges.push_back(read_edge(es.at(i), rm.waypoints.size()));

  const Node as = root["actions"];
  std::map<std::string, std::size_t> action_names;
  for (std::size_t i = 0; i < as.size(); ++i) {
    rm.actions.push_back(read_action(as.at(i), rm, names));
    const std::string key = detail::lower(rm.actions.back().name);
    if (!action_names.emplace(key, i).second)
      as.at(i)["name"].fail("the name '" + rm.actions.back().name + "' is used by action " + std::to_string(action_names[key]) + " too");
  }
  rm.stats = read_stats(root["stats"], resolution);
  return rm;
}

void Roadmap::save(const std::string& path) const { write_file_atomically(path, to_json()); }

Roadmap Roadmap::load(const std::string& path) { return from_json(read_file(path), path); }

}  // namespace riskplan::mapping
