// Bindings of riskplan::motion: RefineOptions / TimingOptions (kwargs), HelixSpec, ActionSpec,
// Refiner (refine_plan releases the GIL), PlanResult / ActionReport, Trajectory (arrays are
// read-only NumPy views of the C++ buffers, kept alive by the trajectory; JSON save/load).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/motion/refiner.hpp"
#include "riskplan/motion/timing.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::motion;
using Vec3 = std::array<double, 3>;
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec(const Vec3& a) { return {a[0], a[1], a[2]}; }

Eigen::Map<const Points> points_in(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected an (N, 3) array of points");
  return {a.data(), a.shape(0), 3};
}

/// A read-only NumPy view of `data` owned by the Python object `owner`.
template <typename T>
py::array view(std::vector<py::ssize_t> shape, const T* data, py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = sizeof(T);
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = s;
    s *= shape[i];
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array points_view(const Points& p, py::handle owner) {
  return view<double>({static_cast<py::ssize_t>(p.rows()), 3}, p.data(), owner);
}

py::array path_array(const std::vector<Eigen::Vector3d>& path) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(3)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = path[i][k];
  return a;
}

/// Sets the attributes of `obj` from kwargs; TypeError for an unknown name.
void apply_kwargs(py::object obj, const py::kwargs& kwargs, const char* type) {
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (!py::hasattr(obj, key.c_str()) || key.rfind('_', 0) == 0)
      throw py::type_error(std::string(type) + ": unexpected keyword argument '" + key + "'");
    obj.attr(key.c_str()) = item.second;
  }
}

}  // namespace

void bind_motion(py::module_& m) {
  py::class_<TimingOptions>(m, "TimingOptions",
                            "Speed law and limits of the time parameterization (m/s, m/s^2, m, Hz); see timing.hpp.")
      .def(py::init([](py::kwargs kwargs) {
        py::object o = py::cast(TimingOptions{});
        apply_kwargs(o, kwargs, "TimingOptions");
        return o.cast<TimingOptions>();
      }))
      .def_readwrite("max_speed_mps", &TimingOptions::max_speed_mps)
      .def_readwrite("cruise_speed_mps", &TimingOptions::cruise_speed_mps)
      .def_readwrite("slow_speed_mps", &TimingOptions::slow_speed_mps)
      .def_readwrite("critical_clearance_m", &TimingOptions::critical_clearance_m)
      .def_readwrite("free_clearance_m", &TimingOptions::free_clearance_m)
      .def_readwrite("max_accel_mps2", &TimingOptions::max_accel_mps2)
      .def_readwrite("corner_radius_m", &TimingOptions::corner_radius_m)
      .def_readwrite("sample_rate_hz", &TimingOptions::sample_rate_hz)
      .def_readwrite("profile_spacing_m", &TimingOptions::profile_spacing_m)
      .def("validate", &TimingOptions::validate, "Raise ValueError naming a bad field.")
      .def("clearance_speed", &TimingOptions::clearance_speed, "clearance_m"_a, "The clearance law v(c) (m/s).");

  py::class_<RefineOptions>(m, "RefineOptions", "How plans are refined (lengths m, times s); see refiner.hpp.")
      .def(py::init([](py::kwargs kwargs) {
        py::object o = py::cast(RefineOptions{});
        apply_kwargs(o, kwargs, "RefineOptions");
        return o.cast<RefineOptions>();
      }))
      .def_readwrite("vehicle_radius_m", &RefineOptions::vehicle_radius_m)
      .def_readwrite("margin_m", &RefineOptions::margin_m)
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
      .def_readwrite("time_limit_s", &RefineOptions::time_limit_s)
      .def_readwrite("max_iterations", &RefineOptions::max_iterations)
      .def_readwrite("try_straight_line", &RefineOptions::try_straight_line)
      .def_readwrite("simplify", &RefineOptions::simplify)
      .def_readwrite("seed", &RefineOptions::seed)
      .def_readwrite("max_clearance_m", &RefineOptions::max_clearance_m)
      .def_readwrite("helix_max_expansion_m", &RefineOptions::helix_max_expansion_m)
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
          "planning region [xmin, ymin, zmin, xmax, ymax, zmax] or None (the map's known box)")
      .def_readwrite("timing", &RefineOptions::timing)
      .def_property_readonly("collision_radius_m", &RefineOptions::collision_radius_m)
      .def("validate", &RefineOptions::validate, "Raise ValueError naming a bad field.");

  py::class_<HelixSpec> helix(m, "HelixSpec", "A helical inspection path (see refiner.hpp for the closed form).");
  helix.def(py::init([](py::kwargs kwargs) {
         py::object o = py::cast(HelixSpec{});
         apply_kwargs(o, kwargs, "HelixSpec");
         return o.cast<HelixSpec>();
       }))
      .def_property(
          "center", [](const HelixSpec& h) { return arr(h.center); }, [](HelixSpec& h, const Vec3& v) { h.center = vec(v); }, "[x, y, z] (m)")
      .def_readwrite("radius_m", &HelixSpec::radius_m)
      .def_readwrite("turns", &HelixSpec::turns)
      .def_readwrite("dz_m", &HelixSpec::dz_m)
      .def_readwrite("points", &HelixSpec::points)
      .def_readwrite("start_angle_rad", &HelixSpec::start_angle_rad)
      .def_readwrite("speed_mps", &HelixSpec::speed_mps)
      .def("validate", &HelixSpec::validate)
      .def("point", [](const HelixSpec& h, double u) { return arr(h.point(u)); }, "u"_a)
      .def("vertices", [](const HelixSpec& h) {
        const Points p = h.vertices();
        std::vector<Eigen::Vector3d> v;
        for (Eigen::Index i = 0; i < p.rows(); ++i) v.push_back(p.row(i).transpose());
        return path_array(v);
      }, "The (points, 3) vertices.")
      .def_property_readonly("length_m", &HelixSpec::length_m, "arc length of the exact helix (m)");

  py::class_<ActionSpec>(m, "ActionSpec", "One plan action to refine: a move, a helix inspection or a station inspection.")
      .def_static("move", [](const std::string& name, const Vec3& from, const Vec3& to, double speed_mps) {
        return ActionSpec::move(name, vec(from), vec(to), speed_mps);
      }, "name"_a, "from_"_a, "to"_a, "speed_mps"_a = 0.0)
      .def_static("inspect_helix", &ActionSpec::inspect_helix, "name"_a, "helix"_a)
      .def_static("inspect_station", [](const std::string& name, const Vec3& position, double dwell_s) {
        return ActionSpec::inspect_station(name, vec(position), dwell_s);
      }, "name"_a, "position"_a, "dwell_s"_a)
      .def_property_readonly("kind", [](const ActionSpec& a) { return std::string(to_string(a.kind)); })
      .def_readonly("name", &ActionSpec::name)
      .def_property_readonly("start", [](const ActionSpec& a) { return arr(a.start()); })
      .def_property_readonly("end", [](const ActionSpec& a) { return arr(a.end()); })
      .def("__repr__", [](const ActionSpec& a) { return "<ActionSpec " + std::string(to_string(a.kind)) + " " + a.name + ">"; });

  py::class_<Trajectory>(m, "Trajectory", "A refined plan sampled at a fixed rate (DESIGN §4); arrays are read-only views.")
      .def_readonly("plan_id", &Trajectory::plan_id)
      .def_readonly("sample_rate_hz", &Trajectory::sample_rate_hz)
      .def_property_readonly("t", [](py::object self) {
        const auto& tr = self.cast<const Trajectory&>();
        return view<double>({static_cast<py::ssize_t>(tr.t.size())}, tr.t.data(), self);
      }, "(N,) s")
      .def_property_readonly("position", [](py::object self) { return points_view(self.cast<const Trajectory&>().position, self); }, "(N, 3) m")
      .def_property_readonly("velocity", [](py::object self) { return points_view(self.cast<const Trajectory&>().velocity, self); }, "(N, 3) m/s")
      .def_property_readonly("heading", [](py::object self) {
        const auto& tr = self.cast<const Trajectory&>();
        return view<double>({static_cast<py::ssize_t>(tr.heading.size())}, tr.heading.data(), self);
      }, "(N,) rad")
      .def_property_readonly("action", [](py::object self) {
        const auto& tr = self.cast<const Trajectory&>();
        return view<std::int32_t>({static_cast<py::ssize_t>(tr.action.size())}, tr.action.data(), self);
      }, "(N,) index into action_names")
      .def_readonly("action_names", &Trajectory::action_names)
      .def_readonly("length_m", &Trajectory::length_m)
      .def_readonly("duration_s", &Trajectory::duration_s)
      .def_readonly("min_clearance_m", &Trajectory::min_clearance_m)
      .def("__len__", &Trajectory::size)
      .def("to_json", &Trajectory::to_json, "The trajectory JSON's text (docs/formats.md).")
      .def_static("from_json", &Trajectory::from_json, "text"_a, "file"_a = "trajectory JSON",
                  "Read a trajectory JSON's text; ArtifactError (a ValueError) naming `file` and the key when it is not one.")
      .def("save", &Trajectory::save, "path"_a, "Write the JSON atomically.")
      .def_static("load", &Trajectory::load, "path"_a,
                  "Read a trajectory JSON file: ArtifactError (a ValueError) naming the file and the key when it is not "
                  "one, FileError (an OSError) when it cannot be read.");

  py::class_<ActionReport>(m, "RefinedAction", "What refining one action gave (C++ riskplan::motion::ActionReport).")
      .def_readonly("index", &ActionReport::index)
      .def_readonly("name", &ActionReport::name)
      .def_property_readonly("kind", [](const ActionReport& r) { return std::string(to_string(r.kind)); })
      .def_readonly("ok", &ActionReport::ok)
      .def_readonly("reason", &ActionReport::reason)
      .def_readonly("method", &ActionReport::method)
      .def_readonly("planning_s", &ActionReport::planning_s)
      .def_readonly("path_length_m", &ActionReport::path_length_m)
      .def_readonly("straight_length_m", &ActionReport::straight_length_m)
      .def_readonly("vertices", &ActionReport::vertices)
      .def_readonly("hit_time_limit", &ActionReport::hit_time_limit)
      .def_readonly("helix_radius_m", &ActionReport::helix_radius_m)
      .def_property_readonly("path", [](const ActionReport& r) { return path_array(r.path); }, "(vertices, 3) polyline (m)");

  py::class_<PlanResult>(m, "RefinedPlan", "One refined plan (C++ riskplan::motion::PlanResult): its actions' reports and (when ok) its trajectory.")
      .def_readonly("plan_id", &PlanResult::plan_id)
      .def_readonly("ok", &PlanResult::ok)
      .def_readonly("actions", &PlanResult::actions)
      .def_readonly("failed_action", &PlanResult::failed_action)
      .def_readonly("reason", &PlanResult::reason)
      .def_readonly("trajectory", &PlanResult::trajectory)
      .def_readonly("blends_reduced", &PlanResult::blends_reduced)
      .def_readonly("refine_s", &PlanResult::refine_s)
      .def_readonly("timing_s", &PlanResult::timing_s);

  py::class_<Refiner>(m, "Refiner", "Refines plans on one occupancy map (FCL + OMPL); see refiner.hpp.")
      .def(py::init<const mapping::OccupancyMap&, const RefineOptions&>(), "map"_a, "options"_a = RefineOptions{},
           py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("options", &Refiner::options)
      .def_property_readonly("setup_s", &Refiner::setup_s, "time the constructor took (s)")
      .def_property_readonly("bounds", [](const Refiner& r) {
        const auto b = r.bounds();
        return std::array<double, 6>{b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()};
      })
      .def("refine_plan", &Refiner::refine_plan, "plan_id"_a, "actions"_a, py::call_guard<py::gil_scoped_release>(),
           "Refine the actions in order; a failed action stops the plan (RefinedPlan.ok False with the reason).")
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
      }, "points"_a, "Whether the vehicle sphere at each point is free.")
      .def("clearance", [](const Refiner& r, const InArray& p) {
        const auto pts = points_in(p, "clearance");
        std::vector<double> c;
        {
          py::gil_scoped_release release;
          c = r.clearance(pts);
        }
        return py::array_t<double>(static_cast<py::ssize_t>(c.size()), c.data());
      }, "points"_a, "Clearance c(p) (m; NaN outside the region).")
      .def("segment_free", [](const Refiner& r, const Vec3& a, const Vec3& b) { return r.segment_free(vec(a), vec(b)); }, "a"_a, "b"_a)
      .def("why_blocked", [](const Refiner& r, const Vec3& p) { return r.why_blocked(vec(p)); }, "p"_a);
}

}  // namespace riskplan::bindings
