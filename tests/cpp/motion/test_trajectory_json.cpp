// The trajectory JSON (docs/formats.md): the exact round trip with an unknown minimum clearance
// (null), and one malformed file per class of bad input, each refused naming the file and key.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace riskplan::motion {
namespace {

using Json = nlohmann::ordered_json;

/// Three samples of a plan of two actions, every value chosen so that a changed bit shows.
Trajectory sample() {
  Trajectory tr;
  tr.plan_id = "P3";
  tr.sample_rate_hz = 10.0;
  tr.t = {0.0, 0.1, 0.2 + 1e-17};
  tr.position = Points(3, 3);
  tr.position << 0.1, -2.5, -15.0, 0.15, -2.5, -15.0, 1.0 / 3.0, -2.5, -14.75;
  tr.velocity = Points(3, 3);
  tr.velocity << 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.6, 0.0, 0.125;
  tr.heading = {0.0, 0.0, -M_PI / 7};
  tr.action = {0, 0, 1};
  tr.action_names = {"move-start-a-b", "inspect-a-b-2"};
  tr.length_m = 0.3;
  tr.duration_s = 0.2;
  tr.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  return tr;
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("riskplan_traj_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(TrajectoryFile, RoundTripWithAnUnknownClearance) {
  const Trajectory tr = sample();
  const std::string path = temp_file("round.json");
  tr.save(path);
  const Trajectory back = Trajectory::load(path);
  std::ifstream in(path);
  const Json doc = Json::parse(in);
  std::filesystem::remove(path);
  EXPECT_EQ(back.t, tr.t);
  EXPECT_EQ(back.position, tr.position);
  EXPECT_EQ(back.velocity, tr.velocity);
  EXPECT_EQ(back.heading, tr.heading);
  EXPECT_EQ(back.action, tr.action);
  EXPECT_EQ(back.action_names, tr.action_names);
  EXPECT_TRUE(std::isnan(back.min_clearance_m));
  EXPECT_EQ(back.to_json(), tr.to_json());
  // Strict JSON: the unknown clearance is null; the DESIGN §4 keys are there.
  EXPECT_TRUE(doc["min_clearance_m"].is_null());
  EXPECT_EQ(doc["format"], "riskplan.trajectory");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["position"][2][2], -14.75);
  EXPECT_EQ(doc["plan_id"], "P3");
}

/// The message of the error reading sample()'s JSON changed by `edit`, less the file name.
std::string error_of(const std::function<void(Json&)>& edit) {
  Json doc = Json::parse(sample().to_json());
  edit(doc);
  try {
    Trajectory::from_json(doc.dump(), "P3.json");
  } catch (const mapping::ArtifactError& e) {
    EXPECT_EQ(e.file(), "P3.json");
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("P3.json:", 0), 0u) << what;
    return what.substr(7);
  }
  ADD_FAILURE() << "no error for " << doc.dump();
  return "";
}

std::string error_of_text(const std::string& text) {
  try {
    Trajectory::from_json(text, "P3.json");
  } catch (const mapping::ArtifactError& e) {
    return std::string(e.what()).substr(7);
  }
  ADD_FAILURE() << "no error for " << text.substr(0, 200);
  return "";
}

TEST(TrajectoryFile, EachClassOfBadInputNamesTheFileAndKey) {
  EXPECT_EQ(error_of_text("null"), ": expected an object (a riskplan.trajectory document), got null");
  EXPECT_EQ(error_of_text("[]"), ": expected an object (a riskplan.trajectory document), got an empty list");
  EXPECT_EQ(error_of([](Json& d) { d.erase("heading"); }), ": missing key 'heading'");
  EXPECT_EQ(error_of([](Json& d) { d["t"][1] = "x"; }), ": t[1]: expected a number, got \"x\"");
  EXPECT_EQ(error_of([](Json& d) { d["plan_id"] = 3; }), ": plan_id: expected a string, got 3");
  EXPECT_EQ(error_of([](Json& d) { d["position"][1] = Json::array({1, 2}); }), ": position[1]: expected [x, y, z], got a list");
  EXPECT_EQ(error_of([](Json& d) { d["velocity"][0][2] = nullptr; }), ": velocity[0][2]: expected a number, got null");
  EXPECT_EQ(error_of([](Json& d) { d["length_m"] = nullptr; }), ": length_m: expected a number, got null");
  EXPECT_EQ(error_of([](Json& d) { d["format"] = "riskplan.roadmap"; }), ": format 'riskplan.roadmap' is not 'riskplan.trajectory'");
  EXPECT_EQ(error_of([](Json& d) { d["version"] = 2; }), ": version 2 is newer than the 1 this riskplan reads");
  EXPECT_EQ(error_of([](Json& d) { d["action"][2] = 5; }), ": action[2]: expected an index into the 2 actions (0 to 1), got 5");
  EXPECT_EQ(error_of([](Json& d) { d["action"][0] = 0.5; }), ": action[0]: expected an integer, got 0.5");
  EXPECT_EQ(error_of([](Json& d) { d["heading"].push_back(1.0); }), ": heading: expected 3 samples (as many as t), got 4");
  EXPECT_EQ(error_of([](Json& d) { d["position"].erase(0); }), ": position: expected 3 samples (as many as t), got 2");
  EXPECT_EQ(error_of([](Json& d) { d["t"][2] = 0.1; }), ": t[2]: expected a time after the previous sample's 0.1 s, got 0.1");
  EXPECT_EQ(error_of([](Json& d) { d["speed"] = 1; }), ": unknown key 'speed'");
  const std::string e = error_of_text("{\"format\": \"riskplan.trajectory\",\n \"t\": [0, 0.1,]}");
  EXPECT_EQ(e.rfind(":2:15: invalid JSON: syntax error while parsing value - unexpected ']'", 0), 0u) << e;
  // Deep nesting is refused (the hand-written reader this replaced recursed until it crashed).
  const std::string deep = error_of_text("{\"t\": " + std::string(500000, '['));
  EXPECT_EQ(deep.rfind(": t[0][0]", 0), 0u) << deep.substr(0, 100);
  EXPECT_NE(deep.find("]: nested deeper than 16 levels"), std::string::npos) << deep.substr(0, 100);
}

TEST(TrajectoryFile, FileErrorsNameThePath) {
  try {
    Trajectory::load("/nonexistent/P1.json");
    FAIL();
  } catch (const mapping::FileError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/P1.json: cannot open: No such file or directory");
  }
  EXPECT_THROW(sample().save("/nonexistent/P1.json"), mapping::FileError);
  // A sample time that is not finite cannot be written: JSON has no NaN.
  Trajectory tr = sample();
  tr.t[1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(tr.to_json(), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan::motion
