// Bindings of riskplan::motion into riskplan._core.motion: RefineOptions / TimingOptions (kwargs),
// HelixSpec, ActionSpec, Refiner (refine_plan releases the GIL), RefinedPlan / RefinedAction (C++
// PlanResult / ActionReport), Trajectory (arrays are read-only NumPy views of the C++ buffers, kept
// alive by the trajectory; JSON save/load).
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/motion/refiner.hpp"
#include "riskplan/motion/timing.hpp"
#include "riskplan/motion/trajectory.hpp"

using namespace pybind11::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::motion;

Eigen::Map<const Points> points_in(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected an (N, 3) array of points");
  return {a.data(), a.shape(0), 3};
}

py::array_t<double> points_view(const Points& p, py::handle owner) {
  return readonly_view<double>({static_cast<py::ssize_t>(p.rows()), 3}, p.data(), owner);
}

py::array_t<double> path_array(const std::vector<Eigen::Vector3d>& path) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(3)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = path[i][k];
  return a;
}


std::string xyz(const Eigen::Vector3d& v) { return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")"; }

void declare_classes(py::module_& m) {
  py::class_<TimingOptions>(m, "TimingOptions",
                            "Speed law and limits of the time parameterization (m/s, m/s^2, m, Hz); see timing.hpp.");
  py::class_<RefineOptions>(m, "RefineOptions", "How plans are refined (lengths m, times s); see refiner.hpp.");
  py::class_<HelixSpec>(m, "HelixSpec", "A helical inspection path (see refiner.hpp for the closed form).");
  py::class_<ActionSpec>(m, "ActionSpec", "One plan action to refine: a move, a helix inspection or a station inspection.");
  py::class_<Trajectory>(m, "Trajectory", "A refined plan sampled at a fixed rate (DESIGN section 4); arrays are read-only views.");
  py::class_<ActionReport>(m, "RefinedAction", "What refining one action gave (C++ ActionReport).");
  py::class_<PlanResult>(m, "RefinedPlan",
                         "One refined plan (C++ PlanResult): its actions' reports and (when ok) its trajectory.");
  py::class_<Refiner>(m, "Refiner", "Refines plans on one occupancy map (FCL + OMPL); see refiner.hpp.");
}

void define_options(py::module_& m) {
  registered<TimingOptions>(m, "TimingOptions")
      .def(py::init([](py::kwargs kwargs) { return from_kwargs<TimingOptions>(kwargs, "TimingOptions"); }),
           numpy_doc("The defaults, with fields set by name.", {{"**kwargs", "", "field values"}}, "",
                     "TypeError\n    For an unknown field name.").c_str())
      .def_readwrite("max_speed_mps", &TimingOptions::max_speed_mps, "absolute speed limit (m/s)")
      .def_readwrite("cruise_speed_mps", &TimingOptions::cruise_speed_mps, "clearance law: speed in open water (m/s)")
      .def_readwrite("slow_speed_mps", &TimingOptions::slow_speed_mps, "clearance law: speed at the free-space limit (m/s)")
      .def_readwrite("critical_clearance_m", &TimingOptions::critical_clearance_m, "clearance law: cruise from here on (m)")
      .def_readwrite("free_clearance_m", &TimingOptions::free_clearance_m,
                     "clearance law: the free-space limit, vehicle radius + margin (m)")
      .def_readwrite("max_accel_mps2", &TimingOptions::max_accel_mps2, "tangential and lateral acceleration limit (m/s^2)")
      .def_readwrite("corner_radius_m", &TimingOptions::corner_radius_m, "blend radius at corners (m; 0: stop at corners)")
      .def_readwrite("sample_rate_hz", &TimingOptions::sample_rate_hz, "trajectory sample rate (Hz)")
      .def_readwrite("profile_spacing_m", &TimingOptions::profile_spacing_m, "spacing of the speed-profile points (m)")
      .def_readwrite("max_samples", &TimingOptions::max_samples,
                     "limit on the trajectory's samples (duration x sample_rate_hz) and speed-profile points (length / "
                     "profile_spacing_m), checked before they are made")
      .def("validate", &TimingOptions::validate, "Raise ValueError naming a bad field.")
      .def("clearance_speed", &TimingOptions::clearance_speed, "clearance_m"_a,
           numpy_doc("The clearance law v(c).", {{"clearance_m", "float", "clearance c (m)"}}, "float\n    m/s").c_str())
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<RefineOptions>(m, "RefineOptions")
      .def(py::init([](py::kwargs kwargs) { return from_kwargs<RefineOptions>(kwargs, "RefineOptions"); }),
           numpy_doc("The defaults, with fields set by name.", {{"**kwargs", "", "field values"}}, "",
                     "TypeError\n    For an unknown field name.").c_str())
      .def_readwrite("vehicle_radius_m", &RefineOptions::vehicle_radius_m, "radius of the sphere bounding the vehicle (m)")
      .def_readwrite("margin_m", &RefineOptions::margin_m, "safety margin added to the radius (m)")
      .def_property(
          "unknown_space", [](const RefineOptions& o) { return std::string(to_string(o.unknown_space)); },
          [](RefineOptions& o, const std::string& s) {
            if (s == "obstacle") o.unknown_space = UnknownSpace::Obstacle;
            else if (s == "free") o.unknown_space = UnknownSpace::Free;
            else throw py::value_error("RefineOptions.unknown_space: expected 'obstacle' or 'free', got '" + s + "'");
          },
          "'obstacle' (default) or 'free'")
      .def_property(
          "planner", [](const RefineOptions& o) { return std::string(to_string(o.planner)); },
          [](RefineOptions& o, const std::string& s) { o.planner = planner_kind(s); },
          "'rrt_connect' (default), 'rrt_star', 'informed_rrt_star' or 'bit_star'")
      .def_readwrite("time_limit_s", &RefineOptions::time_limit_s, "wall-clock budget of one move query (s)")
      .def_readwrite("max_iterations", &RefineOptions::max_iterations, "iterations of the optimizing planners")
      .def_readwrite("try_straight_line", &RefineOptions::try_straight_line,
                     "take the straight segment when it is free (no OMPL query)")
      .def_readwrite("simplify", &RefineOptions::simplify, "OMPL shortcutting and vertex reduction of planned paths")
      .def_readwrite("seed", &RefineOptions::seed, "seed of the planning queries")
      .def_readwrite("max_clearance_m", &RefineOptions::max_clearance_m, "clearance is capped here (m)")
      .def_readwrite("helix_max_expansion_m", &RefineOptions::helix_max_expansion_m,
                     "a helix that is not free is pushed outwards up to this much (m; 0: report it)")
      .def_property(
          "bounds",
          [](const RefineOptions& o) -> std::optional<std::array<double, 6>> {
            if (o.bounds.empty()) return std::nullopt;
            return std::array<double, 6>{o.bounds.min.x(), o.bounds.min.y(), o.bounds.min.z(), o.bounds.max.x(), o.bounds.max.y(),
                                         o.bounds.max.z()};
          },
          [](RefineOptions& o, const std::optional<std::array<double, 6>>& b) {
            o.bounds = mapping::Aabb{};
            if (b) {
              o.bounds.min = {(*b)[0], (*b)[1], (*b)[2]};
              o.bounds.max = {(*b)[3], (*b)[4], (*b)[5]};
            }
          },
          "planning region [xmin, ymin, zmin, xmax, ymax, zmax] (m) or None (the map's known box)")
      .def_readwrite("timing", &RefineOptions::timing, "speed law and limits (TimingOptions)")
      .def_property_readonly("collision_radius_m", &RefineOptions::collision_radius_m, "vehicle_radius_m + margin_m")
      .def("validate", &RefineOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  auto helix = registered<HelixSpec>(m, "HelixSpec");
  helix.def(py::init([](py::kwargs kwargs) { return from_kwargs<HelixSpec>(kwargs, "HelixSpec"); }),
            numpy_doc("The defaults, with fields set by name.", {{"**kwargs", "", "field values"}}, "",
                     "TypeError\n    For an unknown field name.").c_str())
      .def_property(
          "center", [](const HelixSpec& h) { return arr(h.center); }, [](HelixSpec& h, const Vec3& v) { h.center = vec(v); },
          "[x, y, z] (m)")
      .def_readwrite("radius_m", &HelixSpec::radius_m, "radius (m)")
      .def_readwrite("turns", &HelixSpec::turns, "number of turns n")
      .def_readwrite("dz_m", &HelixSpec::dz_m, "rise over the whole helix (m)")
      .def_readwrite("points", &HelixSpec::points, "vertices, >= 2")
      .def_readwrite("start_angle_rad", &HelixSpec::start_angle_rad, "angle of the first vertex (rad)")
      .def_readwrite("speed_mps", &HelixSpec::speed_mps, "speed limit along the helix (m/s)")
      .def("validate", &HelixSpec::validate, "Raise ValueError naming a bad field.")
      .def("point", [](const HelixSpec& h, double u) { return arr(h.point(u)); }, "u"_a,
           numpy_doc("A point of the helix.", {{"u", "float", "parameter in [0, 1]"}}, "(x, y, z)\n    m").c_str())
      .def("vertices", [](const HelixSpec& h) {
        const Points p = h.vertices();
        std::vector<Eigen::Vector3d> v;
        for (Eigen::Index i = 0; i < p.rows(); ++i) v.push_back(p.row(i).transpose());
        return path_array(v);
      }, "The (points, 3) vertices (m).")
      .def_property_readonly("length_m", &HelixSpec::length_m, "arc length of the exact helix (m)")
      .def("__repr__", [](py::object self) { return fields_repr(self); });
}

void define_actions(py::module_& m) {
  registered<ActionSpec>(m, "ActionSpec")
      .def_static("move", [](const std::string& name, const Vec3& from, const Vec3& to, double speed_mps) {
        return ActionSpec::move(name, vec(from), vec(to), speed_mps);
      }, "name"_a, "from_"_a, "to"_a, "speed_mps"_a = 0.0,
                  numpy_doc("A move.", {{"name", "str", "the plan's action"},
                                        {"from_", "(x, y, z)", "where it starts: the previous action's end (m)"},
                                        {"to", "(x, y, z)", "where it ends (m)"},
                                        {"speed_mps", "float", "speed limit (m/s; 0: none beyond the speed law)"}},
                            "ActionSpec").c_str())
      .def_static("inspect_helix", &ActionSpec::inspect_helix, "name"_a, "helix"_a,
                  numpy_doc("A helical inspection; it starts and ends at the helix's first vertex.",
                            {{"name", "str", "the plan's action"}, {"helix", "HelixSpec", "the pattern"}}, "ActionSpec")
                      .c_str())
      .def_static("inspect_station", [](const std::string& name, const Vec3& position, double dwell_s) {
        return ActionSpec::inspect_station(name, vec(position), dwell_s);
      }, "name"_a, "position"_a, "dwell_s"_a,
                  numpy_doc("A station inspection.", {{"name", "str", "the plan's action"},
                                                      {"position", "(x, y, z)", "the station (m)"},
                                                      {"dwell_s", "float", "time held there (s), >= 0"}},
                            "ActionSpec").c_str())
      .def_property_readonly("kind", [](const ActionSpec& a) { return std::string(to_string(a.kind)); },
                             "'move', 'helix' or 'station'")
      .def_readonly("name", &ActionSpec::name, "the plan's action (e.g. 'move-start-lg_tank')")
      .def_property_readonly("start", [](const ActionSpec& a) { return arr(a.start()); }, "where the action starts (m)")
      .def_property_readonly("end", [](const ActionSpec& a) { return arr(a.end()); }, "where the action ends (m)")
      .def("__repr__", [](const ActionSpec& a) { return "<ActionSpec " + std::string(to_string(a.kind)) + " " + a.name + ">"; });

  registered<ActionReport>(m, "RefinedAction")
      .def_readonly("index", &ActionReport::index, "index of the action in the plan")
      .def_readonly("name", &ActionReport::name, "the plan's action")
      .def_property_readonly("kind", [](const ActionReport& r) { return std::string(to_string(r.kind)); },
                             "'move', 'helix' or 'station'")
      .def_readonly("ok", &ActionReport::ok, "whether it was refined")
      .def_readonly("reason", &ActionReport::reason, "why it failed (empty when ok)")
      .def_readonly("method", &ActionReport::method, "'straight', the planner's name, 'helix' or 'station'")
      .def_readonly("planning_s", &ActionReport::planning_s, "time spent refining it (s)")
      .def_readonly("path_length_m", &ActionReport::path_length_m, "length of its polyline path (m, before blending)")
      .def_readonly("straight_length_m", &ActionReport::straight_length_m,
                    "the straight-line lower bound (m; a helix's exact length plus the way back)")
      .def_readonly("vertices", &ActionReport::vertices, "path vertices")
      .def_readonly("hit_time_limit", &ActionReport::hit_time_limit, "the OMPL query stopped at time_limit_s (not reproducible)")
      .def_readonly("helix_radius_m", &ActionReport::helix_radius_m, "helix: the radius flown (m)")
      .def_property_readonly("path", [](const ActionReport& r) { return path_array(r.path); }, "(vertices, 3) polyline (m)")
      .def("__repr__", [](const ActionReport& r) {
        return "<RefinedAction " + std::to_string(r.index) + " " + r.name + " ok=" + boolean(r.ok) + " method=" +
               quoted(r.method) + " path_length_m=" + num(r.path_length_m, 5) + " planning_s=" + num(r.planning_s, 3) + ">";
      });
}

template <typename T>
py::array_t<T> samples_view(py::object self, const std::vector<T>& v) {
  return readonly_view<T>({static_cast<py::ssize_t>(v.size())}, v.data(), self);
}

void define_trajectory(py::module_& m) {
  registered<Trajectory>(m, "Trajectory")
      .def_readonly("plan_id", &Trajectory::plan_id, "the candidate plan (e.g. 'P1')")
      .def_readonly("sample_rate_hz", &Trajectory::sample_rate_hz, "rate of the samples (Hz)")
      .def_property_readonly("t", [](py::object self) { return samples_view(self, self.cast<const Trajectory&>().t); },
                             "(N,) s, from 0, strictly increasing")
      .def_property_readonly("position", [](py::object self) { return points_view(self.cast<const Trajectory&>().position, self); },
                             "(N, 3) m, world frame, z up")
      .def_property_readonly("velocity", [](py::object self) { return points_view(self.cast<const Trajectory&>().velocity, self); },
                             "(N, 3) m/s")
      .def_property_readonly("heading", [](py::object self) { return samples_view(self, self.cast<const Trajectory&>().heading); },
                             "(N,) rad, yaw of the horizontal velocity")
      .def_property_readonly("action", [](py::object self) { return samples_view(self, self.cast<const Trajectory&>().action); },
                             "(N,) int32 index into action_names")
      .def_readonly("action_names", &Trajectory::action_names, "the plan's actions")
      .def_readonly("length_m", &Trajectory::length_m, "arc length of the blended path (m)")
      .def_readonly("duration_s", &Trajectory::duration_s, "nominal duration, the last t (s)")
      .def_readonly("min_clearance_m", &Trajectory::min_clearance_m, "smallest clearance along the path (m; NaN when unknown)")
      .def("__len__", &Trajectory::size, "The number of samples.")
      .def("to_json", &Trajectory::to_json, "The trajectory JSON's text (docs/formats.md); ValueError for an invalid one.")
      .def_static("from_json", &Trajectory::from_json, "text"_a, "file"_a = "trajectory JSON",
                  numpy_doc("Read a trajectory JSON's text.", {{"text", "str", "the JSON"}, {"file", "str", "its name in messages"}},
                            "Trajectory", "ArtifactError\n    A ValueError naming file and the key when it is not a trajectory.")
                      .c_str())
      .def("save", &Trajectory::save, "path"_a,
           numpy_doc("Write the JSON atomically.", {{"path", "str", "the file"}}, "",
                     "FileError\n    An OSError, on I/O errors.").c_str())
      .def_static("load", &Trajectory::load, "path"_a,
                  numpy_doc("Read a trajectory JSON file.", {{"path", "str", "the file"}}, "Trajectory",
                            "ArtifactError\n    A ValueError naming the file and the key when it is not a trajectory.\n"
                            "FileError\n    An OSError, when it cannot be read.").c_str())
      .def("__repr__", [](const Trajectory& t) {
        return "<Trajectory plan_id=" + quoted(t.plan_id) + " samples=" + std::to_string(t.size()) + " duration_s=" +
               num(t.duration_s, 5) + " length_m=" + num(t.length_m, 5) + " min_clearance_m=" + num(t.min_clearance_m, 4) + ">";
      });

  registered<PlanResult>(m, "RefinedPlan")
      .def_readonly("plan_id", &PlanResult::plan_id, "the candidate plan")
      .def_readonly("ok", &PlanResult::ok, "every action was refined")
      .def_readonly("actions", &PlanResult::actions, "RefinedAction list")
      .def_readonly("failed_action", &PlanResult::failed_action, "index of the first action not refined, or -1")
      .def_readonly("reason", &PlanResult::reason, "its reason ('' when ok)")
      .def_readonly("trajectory", &PlanResult::trajectory, "the Trajectory (empty unless ok)")
      .def_readonly("blends_reduced", &PlanResult::blends_reduced, "corner blends whose radius had to shrink to stay free")
      .def_readonly("refine_s", &PlanResult::refine_s, "wall time of the whole plan (s)")
      .def_readonly("timing_s", &PlanResult::timing_s, "of which the time parameterization and its validation (s)")
      .def("__repr__", [](const PlanResult& r) {
        std::string out = "<RefinedPlan plan_id=" + quoted(r.plan_id) + " ok=" + boolean(r.ok) + " actions=" +
                          std::to_string(r.actions.size());
        if (r.ok) out += " samples=" + std::to_string(r.trajectory.size()) + " duration_s=" + num(r.trajectory.duration_s, 5) +
                         " length_m=" + num(r.trajectory.length_m, 5);
        else out += " failed_action=" + std::to_string(r.failed_action);
        return out + " refine_s=" + num(r.refine_s, 3) + ">";
      });
}

void define_refiner(py::module_& m) {
  registered<Refiner>(m, "Refiner")
      .def(py::init<const mapping::OccupancyMap&, const RefineOptions&>(), "map"_a,
           py::arg_v("options", RefineOptions{}, "RefineOptions()"), py::call_guard<py::gil_scoped_release>(),
           R"doc(Build the collision structures of a map (FCL's octree, a dense grid and its distance transform).

Parameters
----------
map : OccupancyMap
    The map (copied).
options : RefineOptions
    Vehicle, unknown space, planner, region and speed law.

Raises
------
ValueError
    For bad options or an empty map.)doc")
      .def_property_readonly("options", &Refiner::options, "the RefineOptions (a copy)")
      .def_property_readonly("setup_s", &Refiner::setup_s, "time the constructor took (s)")
      .def_property_readonly("bounds", [](const Refiner& r) {
        const auto b = r.bounds();
        return std::array<double, 6>{b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()};
      }, "the planning region [xmin, ymin, zmin, xmax, ymax, zmax] (m)")
      .def("refine_plan", &Refiner::refine_plan, "plan_id"_a, "actions"_a, py::call_guard<py::gil_scoped_release>(),
           R"doc(Refine a plan's actions in order into one trajectory.

Parameters
----------
plan_id : str
    The candidate plan (e.g. 'P1').
actions : list of ActionSpec
    Each move starts where the previous action ended.

Returns
-------
RefinedPlan
    A failed action stops the plan (ok False with its index and reason); no exception.

Raises
------
ValueError
    For malformed actions (a move that does not start where the previous action ended, a bad helix).)doc")
      .def("is_free", [](const Refiner& r, const InArray& p) {
        const auto pts = points_in(p, "is_free");
        std::vector<bool> f;
        {
          py::gil_scoped_release release;
          f = r.is_free(pts);
        }
        py::array_t<bool> out(static_cast<py::ssize_t>(f.size()));
        for (std::size_t i = 0; i < f.size(); ++i) out.mutable_at(static_cast<py::ssize_t>(i)) = f[i];
        return out;
      }, "points"_a,
           numpy_doc("Whether the vehicle sphere at each point is free.", {{"points", "(N, 3) array", "positions (m)"}},
                     "(N,) bool array").c_str())
      .def("clearance", [](const Refiner& r, const InArray& p) {
        const auto pts = points_in(p, "clearance");
        std::vector<double> c;
        {
          py::gil_scoped_release release;
          c = r.clearance(pts);
        }
        return adopt(std::move(c));
      }, "points"_a,
           numpy_doc("Clearance c(p) at each point.", {{"points", "(N, 3) array", "positions (m)"}},
                     "(N,) array\n    m; NaN outside the planning region.").c_str())
      .def("segment_free", [](const Refiner& r, const Vec3& a, const Vec3& b) { return r.segment_free(vec(a), vec(b)); },
           "a"_a, "b"_a,
           numpy_doc("Whether the vehicle sphere moving straight between two points stays free.",
                     {{"a, b", "(x, y, z)", "the segment's ends (m)"}}, "bool").c_str())
      .def("why_blocked", [](const Refiner& r, const Vec3& p) { return r.why_blocked(vec(p)); }, "p"_a,
           numpy_doc("Why a position is not free.", {{"p", "(x, y, z)", "the position (m)"}},
                     "str\n    Which obstacle (occupied / unknown / outside); '' when it is free.").c_str())
      .def("__repr__", [](const Refiner& r) {
        const auto b = r.bounds();
        return "<Refiner planner=" + quoted(to_string(r.options().planner)) + " collision_radius_m=" +
               num(r.options().collision_radius_m()) + " bounds=[" + num(b.min.x()) + ", " + num(b.min.y()) + ", " +
               num(b.min.z()) + ", " + num(b.max.x()) + ", " + num(b.max.y()) + ", " + num(b.max.z()) + "] setup_s=" +
               num(r.setup_s(), 3) + ">";
      });
}

}  // namespace

void declare_motion(py::module_& m) { declare_classes(m); }

void define_motion(py::module_& m) {
  define_options(m);
  define_actions(m);
  define_trajectory(m);
  define_refiner(m);
}

}  // namespace riskplan::bindings
