// roadmap.json (docs/formats.md): the action table of the generated model (names as the PPDDL
// writer writes them, with hyphenated waypoint names and "-2" suffixes), the exact round trip,
// and one malformed file per class of bad input, each refused naming the file and the key.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "helpers.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/ppddl/parser.hpp"

using namespace riskplan::mapping;
namespace ppddl = riskplan::ppddl;
using riskplan::mapping::testing::read_bytes;
using riskplan::mapping::testing::TempDir;
using riskplan::mapping::testing::write_text;
using Json = nlohmann::ordered_json;

namespace {

RoadmapWaypoint wp(const std::string& name, WaypointKind kind, double x, double y) {
  RoadmapWaypoint w;
  w.name = name;
  w.kind = kind;
  w.position = {x, y, -15.25};
  w.clearance_m = 2.0 + 0.1 * x;
  w.required = kind == WaypointKind::Inspection;
  w.inspection_time_s = kind == WaypointKind::Inspection ? 95.5 : 0.0;
  return w;
}

RoadmapEdge edge(std::size_t a, std::size_t b, double p) {
  RoadmapEdge e;
  e.a = a;
  e.b = b;
  e.length_m = 10.0 + static_cast<double>(a) + 0.1 * static_cast<double>(b);
  e.min_clearance_m = 1.5;
  e.travel_time_s = e.length_m / 0.6;
  e.collision_probability = p;
  e.nav_probability = p;
  e.samples = 41;
  e.unknown_voxels = a;
  return e;
}

/// Waypoint names whose move actions collide once joined with '-': a -> b-c and a-b -> c are both
/// "move-a-b-c" (the second becomes "move-a-b-c-2"), and a -> b-c-2 then needs "move-a-b-c-2-2".
Roadmap hyphenated() {
  Roadmap rm;
  rm.waypoints = {wp("start", WaypointKind::Start, 0, 0),       wp("goal", WaypointKind::Goal, 40, 0),
                  wp("a", WaypointKind::Inspection, 10, 0),     wp("b-c", WaypointKind::Critical, 20, 5),
                  wp("a-b", WaypointKind::Critical, 10, -10),   wp("c", WaypointKind::Critical, 20, -10),
                  wp("b-c-2", WaypointKind::Inspection, 20, 10)};
  rm.waypoints[6].required = false;
  rm.edges = {edge(0, 2, 0.0), edge(2, 3, 0.01), edge(4, 5, 0.02), edge(2, 6, 0.0),
              edge(1, 3, 0.0), edge(1, 5, 1e-7), edge(0, 4, 0.0),  edge(1, 6, 0.0)};
  rm.stats.resolution_m = 0.5;
  rm.stats.candidates = 1200;
  rm.stats.passage_points = 7;
  rm.stats.pairs_tested = 21;
  rm.stats.edges_blocked = 13;
  rm.stats.clearance_s = 0.125;
  rm.stats.warnings = {"optional target 'x' at (1, 2, 3) cannot be reached; dropped"};
  return rm;
}

/// The roadmap with the action table of its generated model.
Roadmap with_table(Roadmap rm) {
  rm.actions = generate_model(rm).action_table();
  return rm;
}

/// (at X) precondition and (at Y) add effect of a move as the PPDDL reader reads them back.
std::pair<std::string, std::string> move_ends(const ppddl::Action& a) {
  std::string from, to;
  std::function<void(const ppddl::Effect&)> visit = [&](const ppddl::Effect& e) {
    if (e.kind == ppddl::Effect::Kind::Add && e.atom.predicate == "at") to = e.atom.args.at(0).name;
    for (const ppddl::Effect& c : e.children) visit(c);
  };
  visit(a.effect);
  if (a.precondition.kind == ppddl::Condition::Kind::Atom) from = a.precondition.atom.args.at(0).name;
  return {from, to};
}

TEST(ActionTable, NamesAreThoseOfTheWrittenDomain) {
  const Roadmap rm = hyphenated();
  const GeneratedModel m = generate_model(rm);
  const std::vector<RoadmapAction> table = m.action_table();
  // Read the PPDDL text back: the table must describe every action exactly as written.
  const ppddl::ParsedTask t = ppddl::parse_sources({{"domain.pddl", m.domain_text()}, {"problem.pddl", m.problem_text()}});
  ASSERT_EQ(table.size(), t.domain.actions.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    const ppddl::Action& a = t.domain.actions[i];
    const RoadmapAction& r = table[i];
    EXPECT_EQ(r.name, a.name);
    const auto [from, to] = move_ends(a);
    if (r.kind == ActionKind::Move) {
      EXPECT_EQ(rm.waypoints[r.from].name, from) << r.name;
      EXPECT_EQ(rm.waypoints[r.to].name, to) << r.name;
      const RoadmapEdge& e = rm.edges[r.edge];
      EXPECT_TRUE((e.a == r.from && e.b == r.to) || (e.a == r.to && e.b == r.from)) << r.name;
    } else {
      EXPECT_EQ(a.name, "inspect-" + rm.waypoints[r.waypoint].name);
      EXPECT_EQ(rm.waypoints[r.waypoint].kind, WaypointKind::Inspection);
    }
  }
  // The colliding names: the first edge's move keeps the plain name, the later ones get suffixes.
  Roadmap with = rm;
  with.actions = table;
  const auto named = [&](const char* name) -> const RoadmapAction& {
    const int i = with.find_action(name);
    EXPECT_GE(i, 0) << name;
    return with.actions.at(static_cast<std::size_t>(i < 0 ? 0 : i));
  };
  EXPECT_EQ(rm.waypoints[named("move-a-b-c").from].name, "a");
  EXPECT_EQ(rm.waypoints[named("move-a-b-c").to].name, "b-c");
  EXPECT_EQ(rm.waypoints[named("move-a-b-c-2").from].name, "a-b");
  EXPECT_EQ(rm.waypoints[named("MOVE-A-B-C-2").to].name, "c");  // PPDDL names are case-insensitive
  EXPECT_EQ(rm.waypoints[named("move-a-b-c-2-2").to].name, "b-c-2");
  EXPECT_EQ(named("move-a-b-c-2-2").edge, 3u);
  EXPECT_EQ(rm.waypoints[named("inspect-b-c-2").waypoint].name, "b-c-2");
  EXPECT_EQ(with.find_action("move-c-b"), -1);
}

TEST(RoadmapJson, RoundTripKeepsEveryFieldAndTheTable) {
  const Roadmap rm = with_table(hyphenated());
  TempDir dir;
  rm.save(dir.file("roadmap.json"));
  const Roadmap back = Roadmap::load(dir.file("roadmap.json"));
  ASSERT_EQ(back.waypoints.size(), rm.waypoints.size());
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i) {
    EXPECT_EQ(back.waypoints[i].name, rm.waypoints[i].name);
    EXPECT_EQ(back.waypoints[i].kind, rm.waypoints[i].kind);
    EXPECT_EQ(back.waypoints[i].position, rm.waypoints[i].position);
    EXPECT_EQ(back.waypoints[i].clearance_m, rm.waypoints[i].clearance_m);
    EXPECT_EQ(back.waypoints[i].required, rm.waypoints[i].required);
    EXPECT_EQ(back.waypoints[i].inspection_time_s, rm.waypoints[i].inspection_time_s);
  }
  ASSERT_EQ(back.edges.size(), rm.edges.size());
  for (std::size_t i = 0; i < rm.edges.size(); ++i) {
    EXPECT_EQ(back.edges[i].a, rm.edges[i].a);
    EXPECT_EQ(back.edges[i].b, rm.edges[i].b);
    EXPECT_EQ(back.edges[i].travel_time_s, rm.edges[i].travel_time_s);
    EXPECT_EQ(back.edges[i].collision_probability, rm.edges[i].collision_probability);
    EXPECT_EQ(back.edges[i].unknown_voxels, rm.edges[i].unknown_voxels);
  }
  ASSERT_EQ(back.actions.size(), rm.actions.size());
  for (std::size_t i = 0; i < rm.actions.size(); ++i) {
    EXPECT_EQ(back.actions[i].name, rm.actions[i].name);
    EXPECT_EQ(back.actions[i].kind, rm.actions[i].kind);
    if (rm.actions[i].kind == ActionKind::Move) {
      EXPECT_EQ(back.actions[i].edge, rm.actions[i].edge);
      EXPECT_EQ(back.actions[i].from, rm.actions[i].from);
      EXPECT_EQ(back.actions[i].to, rm.actions[i].to);
    } else {
      EXPECT_EQ(back.actions[i].waypoint, rm.actions[i].waypoint);
    }
  }
  EXPECT_EQ(back.stats.warnings, rm.stats.warnings);
  EXPECT_EQ(back.stats.candidates, 1200u);
  EXPECT_EQ(back.stats.resolution_m, 0.5);
  EXPECT_EQ(back.to_json(), rm.to_json());
  // The file is strict JSON with the documented header and the table's entries as documented.
  const Json doc = Json::parse(read_bytes(dir.file("roadmap.json")));
  EXPECT_EQ(doc.begin().key(), "format");
  EXPECT_EQ(doc["format"], "riskplan.roadmap");
  EXPECT_EQ(doc["version"], 1);
  const Json& move = doc["actions"][2];  // the second edge's first direction
  EXPECT_EQ(move, Json::parse(R"({"name": "move-a-b-c", "kind": "move", "edge": 1, "from": "a", "to": "b-c"})"));
  const Json& inspect = doc["actions"].back();
  EXPECT_EQ(inspect, Json::parse(R"({"name": "inspect-b-c-2", "kind": "inspect", "target": "b-c-2", "waypoint": 6})"));
}

TEST(RoadmapJson, TheWriterRefusesWhatTheReaderWould) {
  Roadmap rm = with_table(hyphenated());
  rm.actions[0].edge = 99;
  EXPECT_THROW(rm.to_json(), std::invalid_argument);
  rm = hyphenated();
  rm.edges[2].length_m = std::numeric_limits<double>::quiet_NaN();
  try {
    rm.to_json();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "Roadmap: edges[2].length_m: not a finite number (JSON has no NaN or Infinity)");
  }
}

/// The roadmap's JSON, changed by `edit`, read back from a file: the ArtifactError's message.
std::string error_of(const std::function<void(Json&)>& edit) {
  Json doc = Json::parse(with_table(hyphenated()).to_json());
  edit(doc);
  TempDir dir;
  write_text(dir.file("rm.json"), doc.dump(1));
  try {
    Roadmap::load(dir.file("rm.json"));
  } catch (const ArtifactError& e) {
    EXPECT_EQ(e.file(), dir.file("rm.json"));
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(dir.file("rm.json") + ":", 0), 0u) << what;
    return what.substr(dir.file("rm.json").size());
  }
  ADD_FAILURE() << "no error for " << doc.dump();
  return "";
}

/// The error of a file holding `text`.
std::string error_of_text(const std::string& text) {
  TempDir dir;
  write_text(dir.file("rm.json"), text);
  try {
    Roadmap::load(dir.file("rm.json"));
  } catch (const ArtifactError& e) {
    return std::string(e.what()).substr(dir.file("rm.json").size());
  }
  ADD_FAILURE() << "no error for " << text.substr(0, 200);
  return "";
}

TEST(RoadmapJson, EachClassOfBadInputNamesTheFileAndKey) {
  EXPECT_EQ(error_of_text("null"), ": expected an object (a riskplan.roadmap document), got null");
  EXPECT_EQ(error_of_text("[1, 2]"), ": expected an object (a riskplan.roadmap document), got a list");
  EXPECT_EQ(error_of([](Json& d) { d["edges"][1].erase("collision_probability"); }),
            ": edges[1]: missing key 'collision_probability'");
  EXPECT_EQ(error_of([](Json& d) { d["edges"][3]["collision_probability"] = "x"; }),
            ": edges[3].collision_probability: expected a number, got \"x\"");
  EXPECT_EQ(error_of([](Json& d) { d["waypoints"][2]["required"] = 1; }), ": waypoints[2].required: expected true or false, got 1");
  EXPECT_EQ(error_of([](Json& d) { d["format"] = "riskplan.trajectory"; }), ": format 'riskplan.trajectory' is not 'riskplan.roadmap'");
  EXPECT_EQ(error_of([](Json& d) { d.erase("format"); }), ": no 'format' key: not a riskplan.roadmap document");
  EXPECT_EQ(error_of([](Json& d) { d["version"] = 3; }), ": version 3 is newer than the 1 this riskplan reads");
  EXPECT_EQ(error_of([](Json& d) { d["version"] = 0; }), ": version: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([](Json& d) { d["version"] = 1.5; }), ": version: expected an integer, got 1.5");
  EXPECT_EQ(error_of([](Json& d) { d["edges"][0]["b"] = 99; }),
            ": edges[0].b: expected an index into the 7 waypoints (0 to 6), got 99");
  EXPECT_EQ(error_of([](Json& d) { d["actions"][0]["edge"] = -1; }),
            ": actions[0].edge: expected an index into the 8 edges (0 to 7), got -1");
  EXPECT_EQ(error_of([](Json& d) { d["edges"][4]["collision_probability"] = 1.5; }),
            ": edges[4].collision_probability: expected a number in [0.0, 1.0], got 1.5");
  EXPECT_EQ(error_of([](Json& d) { d["stats"]["colour"] = "red"; }), ": stats: unknown key 'colour'");
  EXPECT_EQ(error_of([](Json& d) { d["options"]["margin_m"] = -1.0; }), ": options.margin_m: expected a finite number >= 0, got -1");
  EXPECT_EQ(error_of([](Json& d) { d["waypoints"][5]["name"] = "B-C"; }),
            ": waypoints[5].name: the name 'B-C' is used by waypoint 3 too (names are case-insensitive)");
  EXPECT_EQ(error_of([](Json& d) { d["waypoints"][3]["kind"] = "tank"; }),
            ": waypoints[3].kind: expected start, goal, inspection or critical, got \"tank\"");
  // The action table must agree with the roadmap.
  EXPECT_EQ(error_of([](Json& d) { d["actions"][2]["to"] = "goal"; }),
            ": actions[2]: moves from 'a' to 'goal', but edge 1 joins 'a' and 'b-c'");
  EXPECT_EQ(error_of([](Json& d) { d["actions"][2]["from"] = "nowhere"; }), ": actions[2].from: no waypoint is named \"nowhere\"");
  EXPECT_EQ(error_of([](Json& d) { d["actions"].back()["waypoint"] = 3; }),
            ": actions[17].waypoint: waypoint 3 ('b-c') is a critical waypoint, not an inspection target");
  EXPECT_EQ(error_of([](Json& d) { d["actions"][1]["name"] = d["actions"][0]["name"]; }),
            ": actions[1].name: the name 'move-start-a' is used by action 0 too");
  EXPECT_EQ(error_of([](Json& d) { d["actions"][0]["kind"] = "teleport"; }),
            ": actions[0].kind: expected move or inspect, got \"teleport\"");
}

TEST(RoadmapJson, SyntaxErrorsGiveLineAndColumn) {
  // A missing comma at the end of line 3: the parser stops at the end of the next token, the
  // key on line 4 ("resolution_m" ends at column 16).
  std::string text = with_table(hyphenated()).to_json();
  const std::size_t comma = text.find("\"version\": 1,") + std::string("\"version\": 1").size();
  text.erase(comma, 1);
  const std::string e = error_of_text(text);
  EXPECT_EQ(e.rfind(":4:16: invalid JSON: syntax error while parsing object - unexpected string literal", 0), 0u) << e;
  EXPECT_EQ(error_of_text("").rfind(":1:1: invalid JSON: syntax error while parsing value - unexpected end of input", 0), 0u);
  // NaN and Infinity are not JSON (RFC 8259).
  EXPECT_EQ(error_of_text("{\"format\": NaN}").rfind(":1:12: invalid JSON: syntax error", 0), 0u) << error_of_text("{\"format\": NaN}");
  // A key twice in one object.
  EXPECT_EQ(error_of_text("{\"format\": \"riskplan.roadmap\", \"edges\": [{\"a\": 1, \"a\": 2}]}"),
            ": edges[0]: the key 'a' appears twice");
}

TEST(RoadmapJson, AnObjectOfManyKeysIsRefusedAtTheLimit) {
  // 300,000 keys in one object: nlohmann's ordered objects insert in linear time, so reading them
  // all took minutes; the reader stops at key 257. 256 keys (the limit) are read.
  const auto stats = [](int n) {
    std::string text = "{\"format\": \"riskplan.roadmap\", \"stats\": {";
    for (int i = 0; i < n; ++i) text += (i ? ", \"k" : "\"k") + std::to_string(i) + "\": 0";
    return text + "}}";
  };
  EXPECT_EQ(error_of_text(stats(300000)), ": stats: an object with more than 256 keys (riskplan artifacts have a few dozen)");
  EXPECT_EQ(error_of_text(stats(256)), ": missing key 'version'");
}

TEST(RoadmapJson, LongKeysAreShortenedInMessages) {
  // A key of 100,000 bytes is echoed as its first 57 bytes and "...", cut before a multi-byte
  // UTF-8 character rather than inside it (the message stays valid UTF-8).
  const std::string key = std::string(56, 'k') + "\xc3\xa9" + std::string(100000, 'x');
  const std::string shown = std::string(56, 'k') + "...";
  EXPECT_EQ(error_of_text("{\"format\": \"riskplan.roadmap\", \"stats\": {\"" + key + "\": 0, \"" + key + "\": 1}}"),
            ": stats: the key '" + shown + "' appears twice");
  EXPECT_EQ(error_of_text("{\"format\": \"" + key + "\"}"), ": format '" + shown + "' is not 'riskplan.roadmap'");
  Json doc = Json::parse(with_table(hyphenated()).to_json());
  doc["stats"][key] = 1;
  EXPECT_EQ(error_of_text(doc.dump()), ": stats: unknown key '" + shown + "'");
}

TEST(RoadmapJson, DeepNestingIsRefusedNotACrash) {
  // 200,000 levels would overflow the stack of a recursive reader or destructor.
  const std::string deep = "{\"format\": \"riskplan.roadmap\", \"options\": " + std::string(200000, '[') + std::string(200000, ']') + "}";
  const std::string e = error_of_text(deep);
  EXPECT_EQ(e, ": options" + [] {
    std::string p;
    for (int i = 0; i < 15; ++i) p += "[0]";
    return p;
  }() + ": nested deeper than 16 levels (riskplan artifacts nest a few levels)");
  const std::string lists = error_of_text(std::string(100000, '['));
  EXPECT_EQ(lists.rfind(": [0][0][0]", 0), 0u) << lists;
  EXPECT_NE(lists.find("]: nested deeper than 16 levels"), std::string::npos) << lists;
}

}  // namespace
