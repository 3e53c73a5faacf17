// The trajectory JSON (docs/formats.md, format "riskplan.trajectory"; DESIGN §4): the writer and
// the checked reader, on riskplan::mapping's JSON helpers.
#include "riskplan/motion/trajectory.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/files.hpp"
#include "riskplan/mapping/json.hpp"

namespace riskplan::motion {
namespace {

using mapping::json::Json;
using mapping::json::Node;

constexpr const char* kFormat = "riskplan.trajectory";
constexpr int kVersion = 1;

Json rows_json(const Points& m) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(Json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return out;
}

}  // namespace

void Trajectory::validate() const {
  const std::size_t n = t.size();
  auto same = [&](std::size_t m, const char* name) {
    if (m != n)
      throw std::invalid_argument(std::string("Trajectory.") + name + ": expected " + std::to_string(n) + " samples (as t), got " +
                                  std::to_string(m));
  };
  same(static_cast<std::size_t>(position.rows()), "position");
  same(static_cast<std::size_t>(velocity.rows()), "velocity");
  same(heading.size(), "heading");
  same(action.size(), "action");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) throw std::invalid_argument("Trajectory.t: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1])) throw std::invalid_argument("Trajectory.t: not strictly increasing at sample " + std::to_string(i));
    if (!position.row(i).allFinite() || !velocity.row(i).allFinite() || !std::isfinite(heading[i]))
      throw std::invalid_argument("Trajectory: sample " + std::to_string(i) + " has a non-finite position, velocity or heading");
    if (action[i] < 0 || (!action_names.empty() && static_cast<std::size_t>(action[i]) >= action_names.size()))
      throw std::invalid_argument("Trajectory.action: sample " + std::to_string(i) + " names action " + std::to_string(action[i]) +
                                  ", not one of the " + std::to_string(action_names.size()) + " actions");
  }
}

std::string Trajectory::to_json() const {
  validate();
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw std::invalid_argument("Trajectory.sample_rate_hz: expected a finite number > 0");
  const Json root{{"format", kFormat},
                  {"version", kVersion},
                  {"plan_id", plan_id},
                  {"sample_rate_hz", sample_rate_hz},
                  {"length_m", length_m},
                  {"duration_s", duration_s},
                  {"min_clearance_m", mapping::json::number_or_null(min_clearance_m)},
                  {"actions", action_names},
                  {"t", t},
                  {"position", rows_json(position)},
                  {"velocity", rows_json(velocity)},
                  {"heading", heading},
                  {"action", action}};
  try {
    // One key per line, each array on its line.
    return mapping::json::dump(root, 1);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Trajectory: ") + e.what());
  }
}

Trajectory Trajectory::from_json(const std::string& text, const std::string& file) {
  const Json doc = mapping::json::parse(text, file);
  const Node root(doc, file);
  mapping::json::check_header(root, kFormat, kVersion);
  root.only_keys({"format", "version", "plan_id", "sample_rate_hz", "length_m", "duration_s", "min_clearance_m", "actions", "t",
                  "position", "velocity", "heading", "action"});
  Trajectory tr;
  tr.plan_id = root["plan_id"].string();
  const Node rate = root["sample_rate_hz"];
  tr.sample_rate_hz = rate.number();
  if (!(tr.sample_rate_hz > 0.0)) rate.fail("expected a number > 0, got " + mapping::json::describe(rate.value()));
  tr.length_m = root["length_m"].number_in(0.0);
  tr.duration_s = root["duration_s"].number_in(0.0);
  tr.min_clearance_m = root["min_clearance_m"].number_or_null();
  tr.action_names = root["actions"].strings();
  tr.t = root["t"].numbers();
  const std::size_t n = tr.t.size();
  // Every per-sample array has one entry per time.
  auto same_length = [&](const char* key) {
    const Node a = root[key];
    if (a.size() != n)
      a.fail("expected " + std::to_string(n) + " samples (as many as t), got " + std::to_string(a.size()));
    return a;
  };
  tr.position = same_length("position").points();
  tr.velocity = same_length("velocity").points();
  tr.heading = same_length("heading").numbers();
  const Node action = same_length("action");
  const std::vector<std::int64_t> indices = action.integers();
  // Indices into the plan's actions (any action index when the names are not given).
  const std::size_t actions = tr.action_names.empty() ? static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())
                                                      : tr.action_names.size();
  tr.action.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (indices[i] < 0 || static_cast<std::uint64_t>(indices[i]) >= actions) action.at(i).index(actions, "actions");
    tr.action[i] = static_cast<std::int32_t>(indices[i]);
  }
  for (std::size_t i = 1; i < n; ++i)
    if (!(tr.t[i] > tr.t[i - 1]))
      root["t"].at(i).fail("expected a time after the previous sample's " + Json(tr.t[i - 1]).dump() + " s, got " +
                           Json(tr.t[i]).dump());
  return tr;
}

void Trajectory::save(const std::string& path) const { mapping::write_file_atomically(path, to_json()); }

Trajectory Trajectory::load(const std::string& path) { return from_json(mapping::read_file(path), path); }

}  // namespace riskplan::motion
