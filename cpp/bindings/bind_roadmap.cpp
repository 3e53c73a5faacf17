// Bindings of riskplan::mapping's roadmap and model generation: MissionSpec, RoadmapOptions,
// build_roadmap (GIL released), Roadmap (JSON save/load), ModelOptions and generate_model.
// Positions cross as 3-tuples of floats.
#include <pybind11/stl.h>

#include <array>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/roadmap.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::mapping;
using Vec3 = std::array<double, 3>;

Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec(const Vec3& a) { return {a[0], a[1], a[2]}; }

/// A read-write 3-vector property of a struct.
template <typename C>
void position_property(py::class_<C>& cls, const char* name, Eigen::Vector3d C::*field, const char* doc) {
  cls.def_property(
      name, [field](const C& c) { return arr(c.*field); }, [field](C& c, const Vec3& v) { c.*field = vec(v); }, doc);
}

std::string rational_str(const ppddl::Rational& r) { return r.str(); }

}  // namespace

void bind_roadmap(py::module_& m) {
  static py::exception<RoadmapError> roadmap_error(m, "RoadmapError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RoadmapError& e) {
      py::object err = py::reinterpret_borrow<py::object>(roadmap_error.ptr())(e.what());
      err.attr("waypoint") = e.waypoint();
      PyErr_SetObject(roadmap_error.ptr(), err.ptr());
    }
  });

  py::enum_<UnknownSpace>(m, "UnknownSpace", "How never-observed voxels count in the roadmap.")
      .value("risk", UnknownSpace::Risk)
      .value("free", UnknownSpace::Free)
      .value("occupied", UnknownSpace::Occupied);
  py::enum_<WaypointKind>(m, "WaypointKind")
      .value("start", WaypointKind::Start)
      .value("goal", WaypointKind::Goal)
      .value("inspection", WaypointKind::Inspection)
      .value("critical", WaypointKind::Critical);
  py::enum_<CollisionOutcome>(m, "CollisionOutcome", "What a collision does in the generated model.")
      .value("recovery", CollisionOutcome::Recovery)
      .value("dead_end", CollisionOutcome::DeadEnd);

  py::class_<InspectionSpec> insp(m, "InspectionSpec", "An inspection target: its waypoint is where the pattern starts.");
  insp.def(py::init([](const std::string& name, const Vec3& position, bool required, double duration_s) {
             return InspectionSpec{name, vec(position), required, duration_s};
           }),
           "name"_a, "position"_a, "required"_a = true, "duration_s"_a = 0.0)
      .def_readwrite("name", &InspectionSpec::name)
      .def_readwrite("required", &InspectionSpec::required)
      .def_readwrite("duration_s", &InspectionSpec::duration_s, "time of the inspection (s)");
  position_property(insp, "position", &InspectionSpec::position, "[x, y, z] (m)");

  py::class_<NamedWaypoint> named(m, "NamedWaypoint");
  named.def(py::init([](const std::string& name, const Vec3& position) { return NamedWaypoint{name, vec(position)}; }),
            "name"_a, "position"_a)
      .def_readwrite("name", &NamedWaypoint::name);
  position_property(named, "position", &NamedWaypoint::position, "[x, y, z] (m)");

  py::class_<MissionSpec> mission(m, "MissionSpec", "The fixed waypoints of a mission.");
  mission.def(py::init([](const Vec3& start, const Vec3& goal, std::vector<InspectionSpec> targets,
                          std::vector<NamedWaypoint> critical_waypoints) {
                MissionSpec s;
                s.start = vec(start);
                s.goal = vec(goal);
                s.targets = std::move(targets);
                s.critical_waypoints = std::move(critical_waypoints);
                return s;
              }),
              "start"_a, "goal"_a, "targets"_a = std::vector<InspectionSpec>{}, "critical_waypoints"_a = std::vector<NamedWaypoint>{})
      .def_readwrite("targets", &MissionSpec::targets)
      .def_readwrite("critical_waypoints", &MissionSpec::critical_waypoints)
      .def("validate", &MissionSpec::validate, "Raise ValueError naming a bad name or value.");
  position_property(mission, "start", &MissionSpec::start, "[x, y, z] (m)");
  position_property(mission, "goal", &MissionSpec::goal, "[x, y, z] (m)");

  py::class_<RoadmapOptions>(m, "RoadmapOptions", "How the roadmap is built (lengths m, speeds m/s); see roadmap.hpp for the model.")
      .def(py::init<>())
      .def_readwrite("vehicle_radius_m", &RoadmapOptions::vehicle_radius_m)
      .def_readwrite("margin_m", &RoadmapOptions::margin_m)
      .def_readwrite("critical_clearance_m", &RoadmapOptions::critical_clearance_m)
      .def_readwrite("max_edge_length_m", &RoadmapOptions::max_edge_length_m)
      .def_readwrite("nav_sigma_m", &RoadmapOptions::nav_sigma_m)
      .def_readwrite("nav_vertical_sigma_m", &RoadmapOptions::nav_vertical_sigma_m)
      .def_readwrite("nav_correlation_length_m", &RoadmapOptions::nav_correlation_length_m)
      .def_readwrite("unknown_space", &RoadmapOptions::unknown_space)
      .def_readwrite("unknown_probability", &RoadmapOptions::unknown_probability)
      .def_readwrite("unknown_hazard_length_m", &RoadmapOptions::unknown_hazard_length_m)
      .def_readwrite("cruise_speed_mps", &RoadmapOptions::cruise_speed_mps)
      .def_readwrite("slow_speed_mps", &RoadmapOptions::slow_speed_mps)
      .def_readwrite("find_critical", &RoadmapOptions::find_critical)
      .def_readwrite("critical_grid_m", &RoadmapOptions::critical_grid_m)
      .def_readwrite("critical_suppression_m", &RoadmapOptions::critical_suppression_m)
      .def_readwrite("max_critical", &RoadmapOptions::max_critical)
      .def_readwrite("sample_spacing_m", &RoadmapOptions::sample_spacing_m)
      .def_readwrite("threads", &RoadmapOptions::threads)
      .def("validate", &RoadmapOptions::validate, "Raise ValueError naming a bad field.");

  py::class_<RoadmapWaypoint>(m, "RoadmapWaypoint")
      .def_readonly("name", &RoadmapWaypoint::name)
      .def_readonly("kind", &RoadmapWaypoint::kind)
      .def_property_readonly("position", [](const RoadmapWaypoint& w) { return arr(w.position); })
      .def_readonly("clearance_m", &RoadmapWaypoint::clearance_m)
      .def_readonly("automatic", &RoadmapWaypoint::automatic)
      .def_readonly("required", &RoadmapWaypoint::required)
      .def_readonly("inspection_time_s", &RoadmapWaypoint::inspection_time_s)
      .def("__repr__", [](const RoadmapWaypoint& w) {
        return "<RoadmapWaypoint " + w.name + " (" + to_string(w.kind) + (w.automatic ? ", automatic" : "") + ")>";
      });

  py::class_<RoadmapEdge>(m, "RoadmapEdge", "An undirected straight edge between waypoints a < b.")
      .def_readonly("a", &RoadmapEdge::a)
      .def_readonly("b", &RoadmapEdge::b)
      .def_readonly("length_m", &RoadmapEdge::length_m)
      .def_readonly("min_clearance_m", &RoadmapEdge::min_clearance_m)
      .def_readonly("travel_time_s", &RoadmapEdge::travel_time_s)
      .def_readonly("collision_probability", &RoadmapEdge::collision_probability)
      .def_readonly("nav_probability", &RoadmapEdge::nav_probability)
      .def_readonly("map_probability", &RoadmapEdge::map_probability)
      .def_readonly("samples", &RoadmapEdge::samples)
      .def_readonly("unknown_voxels", &RoadmapEdge::unknown_voxels);

  py::class_<RoadmapStats>(m, "RoadmapStats")
      .def_readonly("resolution_m", &RoadmapStats::resolution_m)
      .def_readonly("candidates", &RoadmapStats::candidates)
      .def_readonly("passage_points", &RoadmapStats::passage_points)
      .def_readonly("pairs_tested", &RoadmapStats::pairs_tested)
      .def_readonly("edges_blocked", &RoadmapStats::edges_blocked)
      .def_readonly("clearance_s", &RoadmapStats::clearance_s)
      .def_readonly("critical_s", &RoadmapStats::critical_s)
      .def_readonly("edges_s", &RoadmapStats::edges_s)
      .def_readonly("warnings", &RoadmapStats::warnings);

  py::class_<Roadmap>(m, "Roadmap", "Waypoints and collision-free edges with clearance, travel time and collision probability.")
      .def_readonly("waypoints", &Roadmap::waypoints)
      .def_readonly("edges", &Roadmap::edges)
      .def_readonly("options", &Roadmap::options)
      .def_readonly("stats", &Roadmap::stats)
      .def("find", &Roadmap::find, "name"_a, "Index of the named waypoint (case-insensitive), or -1.")
      .def_property_readonly("num_critical", &Roadmap::num_critical)
      .def_property_readonly("num_automatic", &Roadmap::num_automatic)
      .def("to_json", &Roadmap::to_json)
      .def_static("from_json", &Roadmap::from_json, "text"_a)
      .def("save", &Roadmap::save, "path"_a, "Write the JSON form atomically.")
      .def_static("load", &Roadmap::load, "path"_a);

  m.def("build_roadmap", &build_roadmap, "map"_a, "mission"_a, "options"_a = RoadmapOptions{},
        py::call_guard<py::gil_scoped_release>(),
        "Roadmap of the mission on the occupancy map. Raises RoadmapError (a ValueError with attribute "
        "'waypoint') naming a target or waypoint that is blocked or cannot be reached.");
  m.def("normal_cdf", &normal_cdf, "x"_a);
  m.def("collision_probability", &collision_probability, "clearance"_a, "spacing"_a, "two_sided"_a, "unknown_q"_a,
        "options"_a, "The roadmap's collision model on a given clearance profile (samples spacing m apart).");

  py::class_<ModelOptions>(m, "ModelOptions", "How a roadmap becomes PPDDL (costs in units of cost_unit_s seconds).")
      .def(py::init<>())
      .def_readwrite("domain_name", &ModelOptions::domain_name)
      .def_readwrite("problem_name", &ModelOptions::problem_name)
      .def_readwrite("collision", &ModelOptions::collision)
      .def_readwrite("recovery_cost_s", &ModelOptions::recovery_cost_s)
      .def_readwrite("inspection_success_probability", &ModelOptions::inspection_success_probability)
      .def_readwrite("cost_unit_s", &ModelOptions::cost_unit_s)
      .def_readwrite("cost_denominator", &ModelOptions::cost_denominator)
      .def_readwrite("probability_denominator", &ModelOptions::probability_denominator)
      .def_readwrite("optional_inspections", &ModelOptions::optional_inspections)
      .def("validate", &ModelOptions::validate);

  py::class_<MoveAction>(m, "MoveAction")
      .def_readonly("action", &MoveAction::action)
      .def_readonly("edge", &MoveAction::edge)
      .def_readonly("from_", &MoveAction::from)
      .def_readonly("to", &MoveAction::to)
      .def_property_readonly("cost", [](const MoveAction& a) { return rational_str(a.cost); })
      .def_property_readonly("collision_probability", [](const MoveAction& a) { return rational_str(a.collision_probability); });
  py::class_<InspectAction>(m, "InspectAction")
      .def_readonly("action", &InspectAction::action)
      .def_readonly("waypoint", &InspectAction::waypoint)
      .def_readonly("required", &InspectAction::required)
      .def_property_readonly("cost", [](const InspectAction& a) { return rational_str(a.cost); })
      .def_property_readonly("success_probability", [](const InspectAction& a) { return rational_str(a.success_probability); });

  py::class_<GeneratedModel>(m, "GeneratedModel", "A PPDDL domain and problem generated from a roadmap.")
      .def_readonly("moves", &GeneratedModel::moves)
      .def_readonly("inspections", &GeneratedModel::inspections)
      .def_property_readonly("domain_name", [](const GeneratedModel& g) { return g.domain.name; })
      .def_property_readonly("problem_name", [](const GeneratedModel& g) { return g.problem.name; })
      .def_property_readonly("num_actions", [](const GeneratedModel& g) { return g.domain.actions.size(); })
      .def("domain_text", &GeneratedModel::domain_text)
      .def("problem_text", &GeneratedModel::problem_text)
      .def("write", &GeneratedModel::write, "domain_path"_a, "problem_path"_a, py::call_guard<py::gil_scoped_release>(),
           "Write domain and problem files atomically.");
  m.def("generate_model", &generate_model, "roadmap"_a, "options"_a = ModelOptions{}, py::call_guard<py::gil_scoped_release>(),
        "The PPDDL model of a roadmap (moves with collision outcomes, inspections, goal).");
}

}  // namespace riskplan::bindings
