// Bindings of riskplan::mapping into riskplan._core.mapping: its errors; Scene; SonarModel and
// surveys; OccupancyMap; the roadmap (MissionSpec, RoadmapOptions, build_roadmap, Roadmap with its
// action table and JSON file); model generation (ModelOptions, generate_model). Point sets are
// (N, 3) float64 arrays (other dtypes and layouts are converted once on the way in); results are
// NumPy arrays that own the C++ buffers (no copies on the way out); single positions cross as
// 3-tuples. Long calls release the GIL.
#include <pybind11/stl.h>
#include <pybind11/typing.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/sonar.hpp"

using namespace pybind11::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::mapping;
using Bounds = py::typing::Tuple<py::array_t<double>, py::array_t<double>>;
using Voxels = py::typing::Tuple<py::array_t<double>, py::array_t<double>, py::array_t<double>>;

/// A read-write 3-vector property of a struct.
template <typename C>
void position_property(py::class_<C>& cls, const char* name, Eigen::Vector3d C::*field, const char* doc) {
  cls.def_property(
      name, [field](const C& c) { return arr(c.*field); }, [field](C& c, const Vec3& v) { c.*field = vec(v); }, doc);
}

std::string rational_str(const ppddl::Rational& r) { return r.str(); }

/// A move's field, None for an inspection (and the other way round).
py::typing::Optional<py::int_> if_kind(const RoadmapAction& a, ActionKind kind, std::size_t value) {
  return a.kind == kind ? py::cast(value) : py::none();
}

/// (min, max) corners as two (3,) arrays.
Bounds bounds_tuple(const Aabb& b) {
  return py::make_tuple(adopt(std::vector<double>{b.min.x(), b.min.y(), b.min.z()}),
                        adopt(std::vector<double>{b.max.x(), b.max.y(), b.max.z()}));
}

/// A (min, max) pair of corners from Python.
using Corners = std::pair<Vec3, Vec3>;

/// The box of `corners`, empty for None; ValueError with `message` when min > max.
Aabb box(const std::optional<Corners>& corners, const char* message) {
  Aabb b;
  if (!corners) return b;
  b.min = vec(corners->first);
  b.max = vec(corners->second);
  if (b.empty()) throw py::value_error(message);
  return b;
}

Voxels voxel_tuple(VoxelSet&& v) {
  return py::make_tuple(adopt<3>(std::move(v.centers)), adopt(std::move(v.probabilities)), adopt(std::move(v.sizes)));
}

/// `s` as a Python str, bytes that are not UTF-8 replaced by U+FFFD.
py::object text(const std::string& s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
  if (o == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(o);
}

/// MeshError and ArtifactError (ValueError) with their location, FileError (OSError) with .path and
/// its MapFileError, RoadmapError (ValueError) with .waypoint.
void declare_errors(py::module_& m) {
  static py::exception<MeshError> mesh_error(m, "MeshError", PyExc_ValueError);
  static py::exception<FileError> file_error(m, "FileError", PyExc_OSError);
  static py::exception<MapFileError> map_file_error(m, "MapFileError", file_error.ptr());
  static py::exception<ArtifactError> artifact_error(m, "ArtifactError", PyExc_ValueError);
  static py::exception<RoadmapError> roadmap_error(m, "RoadmapError", PyExc_ValueError);
  set_doc(mesh_error,
          "A mesh file (OBJ, STL) that cannot be read (a ValueError); str() is 'file:line: reason'.\n\nAttributes\n"
          "----------\nfile : str\nline : int\n    0 when the problem is not tied to a line\nreason : str\n"
          "    the message without the location");
  set_doc(file_error,
          "A file that cannot be read or written (an OSError); str() is 'path: reason'.\n\nAttributes\n----------\n"
          "path : str\nreason : str\n    the message without the path");
  set_doc(map_file_error,
          "An occupancy map file that cannot be written or read: bad path, not an octree, truncated (a FileError).\n\n"
          "Attributes\n----------\npath : str");
  set_doc(artifact_error,
          "A JSON artifact (roadmap.json, a trajectory; docs/formats.md) that is not what its format says (a "
          "ValueError); str() is 'file: key: reason', or 'file:line:column: invalid JSON: reason'.\n\nAttributes\n"
          "----------\nfile : str\nkey : str\n    the key path of the offending value ('' for the document or a "
          "syntax error)\nline, column : int\n    of a syntax error, else 0\nreason : str");
  set_doc(roadmap_error,
          "A fixed waypoint that is blocked, or a goal or required target that cannot be reached (a ValueError).\n\n"
          "Attributes\n----------\nwaypoint : str\n    its name");
  // Class-level defaults: what an instance raised from Python has, and what the stubs type.
  auto defaults = [](const py::handle& type, std::initializer_list<const char*> strings,
                     std::initializer_list<const char*> numbers) {
    for (const char* name : strings) type.attr(name) = "";
    for (const char* name : numbers) type.attr(name) = 0;
  };
  defaults(mesh_error, {"file", "reason"}, {"line"});
  defaults(file_error, {"path", "reason"}, {});
  defaults(artifact_error, {"file", "key", "reason"}, {"line", "column"});
  defaults(roadmap_error, {"waypoint"}, {});
  py::register_exception_translator([](std::exception_ptr p) {
    // The instance of `type` with what() and the attributes set by `attrs`. Messages and paths
    // can hold bytes that are not UTF-8 (a file name, nlohmann's echo of the bad byte): they
    // become U+FFFD rather than a UnicodeDecodeError in place of the error.
    auto raise = [](const py::object& type, const std::exception& e, const auto& attrs) {
      py::object err = type(text(e.what()));
      attrs(err);
      PyErr_SetObject(type.ptr(), err.ptr());
    };
    auto type = [](const auto& exc) { return py::reinterpret_borrow<py::object>(exc.ptr()); };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const MeshError& e) {
      raise(type(mesh_error), e, [&](py::object& err) {
        err.attr("file") = text(e.file());
        err.attr("line") = e.line();
        err.attr("reason") = text(e.reason());
      });
    } catch (const MapFileError& e) {
      raise(type(map_file_error), e, [&](py::object& err) { err.attr("path") = text(e.path()); });
    } catch (const FileError& e) {
      raise(type(file_error), e, [&](py::object& err) {
        err.attr("path") = text(e.path());
        err.attr("reason") = text(e.reason());
      });
    } catch (const ArtifactError& e) {
      raise(type(artifact_error), e, [&](py::object& err) {
        err.attr("file") = text(e.file());
        err.attr("key") = text(e.key());
        err.attr("line") = e.line();
        err.attr("column") = e.column();
        err.attr("reason") = text(e.reason());
      });
    } catch (const RoadmapError& e) {
      raise(type(roadmap_error), e, [&](py::object& err) { err.attr("waypoint") = text(e.waypoint()); });
    }
  });
}

void declare_enums(py::module_& m) {
  py::enum_<BeamStatus>(m, "BeamStatus", "Why a beam has or lacks a return (SonarScan.status).")
      .value("no_return", BeamStatus::NoReturn, "clear water up to max range")
      .value("hit", BeamStatus::Hit, "a return; the endpoint is the noisy hit")
      .value("dropout", BeamStatus::Dropout, "a surface was there but the echo was lost")
      .value("too_close", BeamStatus::TooClose, "only surfaces inside the blind zone")
      .value("beyond", BeamStatus::Beyond, "the noisy range fell beyond max range");
  py::enum_<VoxelState>(m, "VoxelState", "OccupancyMap.state codes.")
      .value("unknown", VoxelState::Unknown, "never observed (or outside the octree)")
      .value("free", VoxelState::Free, "observed free")
      .value("occupied", VoxelState::Occupied, "observed occupied");
  py::enum_<UnknownSpace>(m, "UnknownSpace", "How never-observed voxels count in the roadmap.")
      .value("risk", UnknownSpace::Risk, "free for the collision check, occupied with unknown_probability in the risk")
      .value("free", UnknownSpace::Free, "free, no risk")
      .value("occupied", UnknownSpace::Occupied, "obstacles (the clearance counts them)");
  py::enum_<WaypointKind>(m, "WaypointKind", "Role of a roadmap waypoint.")
      .value("start", WaypointKind::Start, "the mission's start")
      .value("goal", WaypointKind::Goal, "the mission's goal")
      .value("inspection", WaypointKind::Inspection, "where an inspection target's pattern starts")
      .value("critical", WaypointKind::Critical, "in a narrow passage (named by the user or found in the map)");
  py::enum_<CollisionOutcome>(m, "CollisionOutcome", "What a collision does in the generated model.")
      .value("recovery", CollisionOutcome::Recovery, "back off to the edge's origin, pay recovery_cost_s, try again")
      .value("dead_end", CollisionOutcome::DeadEnd, "the mission is lost");
  py::enum_<ActionKind>(m, "ActionKind", "What a ground action of the generated model does.")
      .value("move", ActionKind::Move, "a move along a roadmap edge")
      .value("inspect", ActionKind::Inspect, "an inspection at a target's waypoint");
}

void declare_classes(py::module_& m) {
  py::class_<Scene>(m, "Scene",
                    "The true scene: primitives, triangle meshes and a seafloor grouped into named objects, with "
                    "BVH-accelerated ray casting and distance queries. World frame, metres, z up.");
  py::class_<SonarModel>(m, "SonarModel",
                         "Forward-looking multibeam sonar (P900-90 class defaults). Keyword arguments set fields.");
  py::class_<SonarScan, std::shared_ptr<SonarScan>>(m, "SonarScan",
                                                   "A sonar survey. Array properties are read-only views (no copy).");
  py::class_<MapQuality>(m, "MapQuality", "Map quality against the true scene (map_quality).");
  py::class_<SensorModel>(m, "SensorModel", "OctoMap's sensor model (defaults are OctoMap's).");
  py::class_<OccupancyMap>(m, "OccupancyMap",
                           "OctoMap occupancy octree filled from sonar pings; .bt/.ot files readable by OctoMap's tools.");
  py::class_<InspectionSpec>(m, "InspectionSpec", "An inspection target: its waypoint is where the pattern starts.");
  py::class_<NamedWaypoint>(m, "NamedWaypoint", "A waypoint named by the user (a known critical spot).");
  py::class_<MissionSpec>(m, "MissionSpec", "The fixed waypoints of a mission.");
  py::class_<RoadmapOptions>(m, "RoadmapOptions",
                             "How the roadmap is built (lengths m, speeds m/s); see roadmap.hpp for the model.");
  py::class_<RoadmapWaypoint>(m, "RoadmapWaypoint", "A waypoint of the roadmap.");
  py::class_<RoadmapEdge>(m, "RoadmapEdge", "An undirected straight edge between waypoints a < b.");
  py::class_<RoadmapStats>(m, "RoadmapStats", "Figures of a roadmap build.");
  py::class_<RoadmapAction>(m, "RoadmapAction", "A ground action of the generated model by name (roadmap.json's action table).");
  py::class_<Roadmap>(m, "Roadmap", "Waypoints and collision-free edges with clearance, travel time and collision probability.");
  py::class_<ModelOptions>(m, "ModelOptions", "How a roadmap becomes PPDDL (costs in units of cost_unit_s seconds).");
  py::class_<MoveAction>(m, "MoveAction", "One generated move action (numbers as exact rationals 'num/den').");
  py::class_<InspectAction>(m, "InspectAction", "One generated inspection action (numbers as exact rationals 'num/den').");
  py::class_<GeneratedModel>(m, "GeneratedModel", "A PPDDL domain and problem generated from a roadmap.");
}

constexpr const char* kDeepCopyDoc = "A deep copy.\n\nParameters\n----------\nmemo : dict\n    copy.deepcopy's memo (not used)";
constexpr const char* kThreads = "threads : int\n    Threads (0: all cores); results do not depend on it.\n";

void define_scene(py::module_& m) {
  registered<Scene>(m, "Scene")
      .def(py::init<>(), "An empty scene.")
      .def("add_box", [](Scene& s, Vec3 center, Vec3 half_extents, double yaw_rad, const std::string& object) {
             return s.add_box(vec(center), vec(half_extents), yaw_rad, object);
           }, "center"_a, "half_extents"_a, "yaw_rad"_a = 0.0, "object"_a = "",
           numpy_doc("Add a box.", {{"center", "(x, y, z)", "its centre (m)"},
                                    {"half_extents", "(x, y, z)", "half extents in its own frame (m), > 0"},
                                    {"yaw_rad", "float", "rotation about +z (rad)"},
                                    {"object", "str", "the object's name ('' makes a new object '<kind>_<index>')"}},
                     "int\n    The primitive index.").c_str())
      .def("add_cylinder", [](Scene& s, Vec3 center, double radius, double height, Vec3 axis, const std::string& object) {
             return s.add_cylinder(vec(center), radius, height, vec(axis), object);
           }, "center"_a, "radius"_a, "height"_a, "axis"_a = Vec3{0, 0, 1}, "object"_a = "",
           numpy_doc("Add a closed cylinder.", {{"center", "(x, y, z)", "the middle of its axis (m)"},
                                                {"radius", "float", "radius (m)"},
                                                {"height", "float", "full length along the axis (m)"},
                                                {"axis", "(x, y, z)", "axis direction (normalised here)"},
                                                {"object", "str", "the object's name ('' makes a new object)"}},
                     "int\n    The primitive index.").c_str())
      .def("add_sphere", [](Scene& s, Vec3 center, double radius, const std::string& object) {
             return s.add_sphere(vec(center), radius, object);
           }, "center"_a, "radius"_a, "object"_a = "", numpy_doc("Add a sphere.", {{"center", "(x, y, z)", "its centre (m)"}, {"radius", "float", "radius (m)"},
                                       {"object", "str", "the object's name ('' makes a new object)"}},
                     "int\n    The primitive index.").c_str())
      .def("add_capsule", [](Scene& s, Vec3 p0, Vec3 p1, double radius, const std::string& object) {
             return s.add_capsule(vec(p0), vec(p1), radius, object);
           }, "p0"_a, "p1"_a, "radius"_a, "object"_a = "",
           numpy_doc("Add a capsule: all points within radius of the segment p0-p1.",
                     {{"p0, p1", "(x, y, z)", "the segment's ends (m; equal ends make a sphere)"},
                      {"radius", "float", "radius (m)"}, {"object", "str", "the object's name ('' makes a new object)"}},
                     "int\n    The primitive index.").c_str())
      .def("add_mesh", [](Scene& s, const std::string& path, std::array<double, 4> pose, double scale, const std::string& object) {
             py::gil_scoped_release release;
             return s.add_mesh(path, MeshPose{pose[0], pose[1], pose[2], pose[3]}, scale, object);
           }, "path"_a, "pose"_a = std::array<double, 4>{0, 0, 0, 0}, "scale"_a = 1.0, "object"_a = "",
           R"doc(Add a triangle mesh from an OBJ or STL file.

Parameters
----------
path : str
    The file.
pose : (x, y, z, yaw_rad)
    The file's coordinates are scaled, yawed about +z and moved to (x, y, z) (m).
scale : float
    Scale factor.
object : str
    The object's name ('' makes a new object).

Returns
-------
int
    The primitive index.

Raises
------
MeshError
    Naming file and line, for a file that cannot be read.)doc")
      .def("add_seafloor", &Scene::add_seafloor, "z0"_a,
           numpy_doc("Add (or move) the seafloor plane (object 'seafloor').",
                     {{"z0", "float", "its height z = z0 (m)"}}).c_str())
      .def("raycast", [](const Scene& s, const InArray& origins, const InArray& directions, double max_range, std::size_t threads) {
             const auto o = matrix<3>(origins, "origins");
             const auto d = matrix<3>(directions, "directions");
             RaycastResult r;
             {
               py::gil_scoped_release release;
               r = s.raycast_batch(o, d, max_range, threads);
             }
             py::typing::Dict<py::str, py::array> out;
             out["distance"] = adopt(std::move(r.distance));
             out["point"] = adopt<3>(std::move(r.point));
             out["normal"] = adopt<3>(std::move(r.normal));
             out["object"] = adopt(std::move(r.object));
             out["primitive"] = adopt(std::move(r.primitive));
             return out;
           }, "origins"_a, "directions"_a, "max_range"_a, "threads"_a = 0,
           (std::string(R"doc(The nearest hit of each ray within max_range.

Parameters
----------
origins, directions : (N, 3) array
    Ray origins (m) and directions (normalised here, non-zero).
max_range : float
    Longest distance along a ray (m).
)doc") + kThreads + R"doc(
Returns
-------
dict of arrays
    distance (N,) (inf for a miss); point (N, 3) and normal (N, 3) (NaN for a miss; normals face
    the ray); object (N,) (index into object_names, -1 for a miss); primitive (N,) (-2 for the
    seafloor).)doc").c_str())
      .def("distance", [](const Scene& s, const InArray& points, std::size_t threads) {
             const auto p = matrix<3>(points, "points");
             std::vector<double> d;
             {
               py::gil_scoped_release release;
               d = s.distance_batch(p, threads);
             }
             return adopt(std::move(d));
           }, "points"_a, "threads"_a = 0,
           (std::string("Unsigned distance (m) from each point to the nearest surface.\n\nParameters\n----------\n"
                        "points : (N, 3) array\n    Points (m).\n") + kThreads +
            "\nReturns\n-------\n(N,) array\n    inf for an empty scene.").c_str())
      .def_property_readonly("object_names", &Scene::object_names, "object names, by index")
      .def("find_object", &Scene::find_object, "name"_a,
           numpy_doc("Find an object.", {{"name", "str", "its name"}}, "int\n    Its index, or -1.").c_str())
      .def_property_readonly("bounds", [](const Scene& s) { return bounds_tuple(s.bounds()); },
                             "(min, max) corners of the finite primitives; the seafloor extends z only")
      .def_property_readonly("num_primitives", [](const Scene& s) { return s.primitives().size(); }, "number of primitives")
      .def_property_readonly("num_triangles", &Scene::num_triangles, "triangles of the meshes")
      .def_property_readonly("seafloor_z", &Scene::seafloor_z, "the seafloor's height (m), NaN without a seafloor")
      .def("__copy__", [](const Scene& s) { return Scene(s); }, "A deep copy.")
      .def("__deepcopy__", [](const Scene& s, py::dict) { return Scene(s); }, "memo"_a, kDeepCopyDoc)
      .def("__repr__", [](const Scene& s) {
        return "<Scene objects=" + std::to_string(s.object_names().size()) + " primitives=" +
               std::to_string(s.primitives().size()) + " triangles=" + std::to_string(s.num_triangles()) +
               " seafloor_z=" + num(s.seafloor_z()) + ">";
      });
}

void define_sonar(py::module_& m) {
  registered<SonarModel>(m, "SonarModel")
      .def(py::init([](py::kwargs kwargs) {
        SonarModel s;
        py::object self = py::cast(&s, py::return_value_policy::reference);
        for (auto item : kwargs) {
          const auto key = item.first.cast<std::string>();
          if (!py::hasattr(self, key.c_str()) || key.rfind("_", 0) == 0 || key == "validate" || key == "rays_per_ping" ||
              key == "dropout_probability")
            throw py::type_error("SonarModel: unknown field '" + key + "'");
          self.attr(key.c_str()) = item.second;
        }
        return s;
      }), numpy_doc("The P900-90 defaults, with fields set by name.", {{"**kwargs", "", "field values"}}, "",
                   "TypeError\n    For an unknown field name.").c_str())
      .def_readwrite("horizontal_fov_deg", &SonarModel::horizontal_fov_deg, "total horizontal aperture (deg), (0, 360)")
      .def_readwrite("vertical_fov_deg", &SonarModel::vertical_fov_deg, "vertical aperture of each beam's fan (deg)")
      .def_readwrite("beams", &SonarModel::beams, "beams across the horizontal aperture, >= 1")
      .def_readwrite("elevation_rays", &SonarModel::elevation_rays, "rays per beam across the vertical aperture")
      .def_readwrite("min_range_m", &SonarModel::min_range_m, "blind zone (m)")
      .def_readwrite("max_range_m", &SonarModel::max_range_m, "no return beyond (m)")
      .def_readwrite("range_noise_sigma_m", &SonarModel::range_noise_sigma_m, "Gaussian range noise (m)")
      .def_readwrite("dropout_normal", &SonarModel::dropout_normal, "dropout probability head-on")
      .def_readwrite("dropout_grazing", &SonarModel::dropout_grazing, "dropout probability at grazing incidence")
      .def_readwrite("dropout_exponent", &SonarModel::dropout_exponent,
                     "p(theta) = normal + (grazing - normal) * (theta / 90 deg) ** exponent")
      .def_readwrite("ping_rate_hz", &SonarModel::ping_rate_hz, "pings per second for surveys built from a path (Hz)")
      .def_readwrite("elevation_ambiguity", &SonarModel::elevation_ambiguity,
                     "True: endpoints on the beam's centre plane (a 2-D imaging sonar)")
      .def_property_readonly("rays_per_ping", &SonarModel::rays_per_ping, "beams * elevation_rays")
      .def("dropout_probability", &SonarModel::dropout_probability, "incidence_rad"_a,
           numpy_doc("Probability that a return drops out.",
                     {{"incidence_rad", "float", "incidence angle (rad) from 0 (head-on) to pi/2 (grazing)"}},
                     "float").c_str())
      .def("validate", &SonarModel::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  // Per-beam arrays are (pings, beams[, 3]) views of the scan's ping-major storage.
  auto shape = [](const SonarScan& s, std::vector<py::ssize_t> tail) {
    tail.insert(tail.begin(), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams)});
    return tail;
  };
  auto pings = [](const SonarScan& s, py::ssize_t cols) -> std::vector<py::ssize_t> {
    return {static_cast<py::ssize_t>(s.pings), cols};
  };
  registered<SonarScan, std::shared_ptr<SonarScan>>(m, "SonarScan")
      .def_readonly("rays", &SonarScan::rays, "rays cast in total")
      .def_readonly("num_pings", &SonarScan::pings, "number of pings")
      .def_readonly("num_beams", &SonarScan::beams, "beams per ping")
      .def_readonly("max_range", &SonarScan::max_range_m, "the sonar's max range (m)")
      .def_readonly("min_range", &SonarScan::min_range_m, "the sonar's blind zone (m)")
      .def_property_readonly("poses", [pings](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<double>(pings(s, 5), s.poses.data(), self);
      }, "(pings, 5) x, y, z, yaw, pitch (m, rad)")
      .def_property_readonly("origins", [pings](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<double>(pings(s, 3), s.origins.data(), self);
      }, "(pings, 3) sensor positions (m)")
      .def_property_readonly("endpoints", [shape](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<double>(shape(s, {3}), s.endpoints.data(), self);
      }, "(pings, beams, 3) noisy hits (m); max-range points on the beam axis where hit is False")
      .def_property_readonly("hit", [shape](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<bool>(shape(s, {}), s.hit.data(), self);
      }, "(pings, beams) bool")
      .def_property_readonly("status", [shape](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<std::uint8_t>(shape(s, {}), s.status.data(), self);
      }, "(pings, beams) uint8 BeamStatus values")
      .def_property_readonly("true_points", [shape](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<double>(shape(s, {3}), s.true_points.data(), self);
      }, "(pings, beams, 3) noise-free nearest return in range (m; NaN where none)")
      .def_property_readonly("incidence", [shape](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return readonly_view<double>(shape(s, {}), s.incidence_rad.data(), self);
      }, "(pings, beams) incidence angle (rad) of the true return, NaN where none")
      .def("__repr__", [](const SonarScan& s) {
        return "<SonarScan pings=" + std::to_string(s.pings) + " beams=" + std::to_string(s.beams) + " rays=" +
               std::to_string(s.rays) + " range_m=[" + num(s.min_range_m) + ", " + num(s.max_range_m) + "]>";
      });

  m.def("sonar_survey", [](const Scene& scene, const SonarModel& sonar, const InArray& poses, std::uint64_t seed, std::size_t threads) {
          const auto p = matrix<5>(poses, "poses");
          auto scan = std::make_shared<SonarScan>();
          {
            py::gil_scoped_release release;
            *scan = sonar_survey(scene, sonar, p, seed, threads, signal_check());
          }
          return scan;
        }, "scene"_a, "sonar"_a, "poses"_a, "seed"_a, "threads"_a = 0,
        (std::string(R"doc(Ping from each pose (Ctrl-C stops it within a few pings: KeyboardInterrupt).

Parameters
----------
scene : Scene
    The true scene.
sonar : SonarModel
    The sonar.
poses : (N, 5) array
    x, y, z, yaw, pitch (m, rad; positive pitch looks down).
seed : int
    Noise and dropouts of ping i come from (seed, i) only.
)doc") + kThreads + "\nReturns\n-------\nSonarScan").c_str());
  m.def("survey_poses", [](const InArray& path, double speed_mps, double ping_rate_hz, double pitch_rad) {
          return adopt<5>(survey_poses(matrix<3>(path, "path"), speed_mps, ping_rate_hz, pitch_rad));
        }, "path"_a, "speed_mps"_a, "ping_rate_hz"_a, "pitch_rad"_a = 0.0,
        R"doc(Poses every speed_mps / ping_rate_hz metres along a polyline, heading along the path.

Parameters
----------
path : (N, 3) array
    The polyline (m).
speed_mps : float
    Survey speed (m/s).
ping_rate_hz : float
    Pings per second (Hz).
pitch_rad : float
    Pitch of every pose (rad; positive looks down).

Returns
-------
(M, 5) array
    x, y, z, yaw, pitch.)doc");
}

void define_occupancy_map(py::module_& m) {
  registered<MapQuality>(m, "MapQuality")
      .def_readonly("precision", &MapQuality::precision, "share of occupied voxels within one voxel of a surface")
      .def_readonly("recall", &MapQuality::recall, "share of visible surface voxels the map has occupied (or next to it)")
      .def_readonly("occupied_voxels", &MapQuality::occupied_voxels, "full-resolution occupied voxels counted for precision")
      .def_readonly("visible_voxels", &MapQuality::visible_voxels, "full-resolution voxels holding visible surface samples")
      .def("__repr__", [](const MapQuality& q) {
        return "<MapQuality precision=" + num(q.precision, 4) + " recall=" + num(q.recall, 4) + " occupied_voxels=" +
               std::to_string(q.occupied_voxels) + " visible_voxels=" + std::to_string(q.visible_voxels) + ">";
      });

  registered<SensorModel>(m, "SensorModel")
      .def(py::init([](double prob_hit, double prob_miss, double clamp_min, double clamp_max, double occupancy_threshold) {
             SensorModel s{prob_hit, prob_miss, clamp_min, clamp_max, occupancy_threshold};
             s.validate();
             return s;
           }), "prob_hit"_a = 0.7, "prob_miss"_a = 0.4, "clamp_min"_a = 0.1192, "clamp_max"_a = 0.971,
           "occupancy_threshold"_a = 0.5,
           numpy_doc("A sensor model.", {{"prob_hit", "float", "occupancy probability a hit updates a voxel with, (0.5, 1)"},
                                         {"prob_miss", "float", "the same for a miss, (0, 0.5)"},
                                         {"clamp_min, clamp_max", "float", "clamping bounds of the stored probability"},
                                         {"occupancy_threshold", "float", "occupied above this probability"}},
                     "", "ValueError\n    Naming a bad field and its range.").c_str())
      .def_readwrite("prob_hit", &SensorModel::prob_hit, "occupancy probability a hit updates a voxel with, (0.5, 1)")
      .def_readwrite("prob_miss", &SensorModel::prob_miss, "occupancy probability a miss updates a voxel with, (0, 0.5)")
      .def_readwrite("clamp_min", &SensorModel::clamp_min, "lower clamping bound of the stored probability")
      .def_readwrite("clamp_max", &SensorModel::clamp_max, "upper clamping bound of the stored probability")
      .def_readwrite("occupancy_threshold", &SensorModel::occupancy_threshold, "occupied above this probability")
      .def("validate", &SensorModel::validate, "Raise ValueError naming a bad field and its range.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<OccupancyMap>(m, "OccupancyMap")
      .def(py::init<double>(), "resolution_m"_a = 0.5,
           numpy_doc("An empty map with OctoMap's sensor model.", {{"resolution_m", "float", "voxel edge (m), > 0"}}, "",
                     "ValueError\n    For a resolution that is not positive.").c_str())
      .def(py::init<double, const SensorModel&>(), "resolution_m"_a, "sensor"_a,
           numpy_doc("An empty map.", {{"resolution_m", "float", "voxel edge (m), > 0"},
                                       {"sensor", "SensorModel", "the sensor model of insertions and queries"}},
                     "", "ValueError\n    For a resolution that is not positive.").c_str())
      .def_property_readonly("resolution", &OccupancyMap::resolution, "voxel edge (m)")
      .def_property("sensor_model", &OccupancyMap::sensor_model, &OccupancyMap::set_sensor_model,
                    "sensor model of later insertions and of occupancy queries (files do not store it)")
      .def_property("bounds", [](const OccupancyMap& map) -> py::typing::Optional<Bounds> {
             const Aabb b = map.bounds();
             if (b.empty()) return py::none();
             return bounds_tuple(b);
           }, [](OccupancyMap& map, const std::optional<Corners>& bounds) {
             const Aabb b = box(bounds, "OccupancyMap.bounds: expected (min, max) with min <= max, or None");
             py::gil_scoped_release release;
             map.set_bounds(b);
           }, "mapped volume (min, max) (m) or None: voxels whose centre lies outside are dropped after each insertion")
      .def("insert_scan", [](OccupancyMap& map, const SonarScan& scan, bool dropouts_as_free, std::size_t threads) {
             py::gil_scoped_release release;
             map.insert_scan(scan, dropouts_as_free, threads, signal_check());
           }, "scan"_a, "dropouts_as_free"_a = false, "threads"_a = 0,
           (std::string(R"doc(Insert every ping of a survey, each as one insertPointCloud. Ctrl-C stops it within a
few pings (KeyboardInterrupt; the map keeps the pings inserted so far).

Parameters
----------
scan : SonarScan
    Hits insert occupied endpoints, clear-water beams free space up to max range.
dropouts_as_free : bool
    Also count dropped, too-close and beyond beams as clear water (else they insert nothing).
)doc") + kThreads).c_str())
      .def("insert_ping", [](OccupancyMap& map, Vec3 origin, const InArray& points, double max_range_m) {
             const auto p = matrix<3>(points, "points");
             py::gil_scoped_release release;
             map.insert_ping(vec(origin), p, max_range_m);
           }, "origin"_a, "points"_a, "max_range_m"_a,
           R"doc(One scan as OctoMap's insertPointCloud.

Parameters
----------
origin : (x, y, z)
    The sensor (m).
points : (N, 3) array
    Endpoints (m), inserted occupied; the voxels along each ray free.
max_range_m : float
    A point farther than this (> 0) inserts free space up to max_range_m only.)doc")
      .def("save", &OccupancyMap::save, "path"_a, py::call_guard<py::gil_scoped_release>(),
           numpy_doc("Write the map atomically (temp file + rename).",
                     {{"path", "str", ".bt (free/occupied) or .ot (log-odds), by the extension"}}, "",
                     "MapFileError\n    On I/O errors.\nValueError\n    For another extension.").c_str())
      .def_static("load", &OccupancyMap::load, "path"_a, py::call_guard<py::gil_scoped_release>(),
                  numpy_doc("Read a map.", {{"path", "str", "a .bt or .ot file"}}, "OccupancyMap",
                            "MapFileError\n    When it cannot be opened or is not an octree.\nValueError\n"
                            "    For another extension.").c_str())
      .def("probability", [](const OccupancyMap& map, const InArray& points) {
             const auto p = matrix<3>(points, "points");
             std::vector<double> out;
             {
               py::gil_scoped_release release;
               out = map.probability(p);
             }
             return adopt(std::move(out));
           }, "points"_a,
           numpy_doc("Occupancy probability of each point's voxel.", {{"points", "(N, 3) array", "query points (m)"}},
                     "(N,) array\n    NaN where unknown.").c_str())
      .def("state", [](const OccupancyMap& map, const InArray& points) {
             const auto p = matrix<3>(points, "points");
             std::vector<VoxelState> st;
             {
               py::gil_scoped_release release;
               st = map.state(p);
             }
             std::vector<std::uint8_t> codes(st.size());
             for (std::size_t i = 0; i < st.size(); ++i) codes[i] = static_cast<std::uint8_t>(st[i]);
             return adopt(std::move(codes));
           }, "points"_a,
           numpy_doc("State of each point's voxel.", {{"points", "(N, 3) array", "query points (m)"}},
                     "(N,) uint8 array\n    VoxelState codes: 0 unknown, 1 free, 2 occupied.").c_str())
      .def("clearance", [](const OccupancyMap& map, const InArray& points, double max_distance_m,
                           const std::optional<Corners>& bounds, bool unknown_as_occupied) {
             const auto p = matrix<3>(points, "points");
             ClearanceOptions o;
             o.max_distance_m = max_distance_m;
             o.unknown_as_occupied = unknown_as_occupied;
             o.bounds = box(bounds, "clearance: bounds must be (min, max) with min <= max");
             std::vector<double> out;
             {
               py::gil_scoped_release release;
               out = map.clearance(p, o);
             }
             return adopt(std::move(out));
           }, "points"_a, "max_distance_m"_a, "bounds"_a = py::none(), "unknown_as_occupied"_a = false,
           R"doc(Distance to the nearest occupied voxel (dynamicEDT3D), voxel centre to voxel centre.

Parameters
----------
points : (N, 3) array
    Query points (m).
max_distance_m : float
    Distances are clamped here (m), > 0.
bounds : (min, max) or None
    Region of the distance transform (about 40 bytes per voxel); None: the known space.
unknown_as_occupied : bool
    Treat unknown voxels as obstacles.

Returns
-------
(N,) array
    m; NaN outside the bounds.)doc")
      .def("occupied_voxels", [](const OccupancyMap& map) { return voxel_tuple(map.occupied_voxels()); },
           "(centers (N, 3), probabilities (N,), sizes (N,)) of the occupied leaves (m; a pruned node is one voxel).")
      .def("free_voxels", [](const OccupancyMap& map) { return voxel_tuple(map.free_voxels()); },
           "(centers (N, 3), probabilities (N,), sizes (N,)) of the free leaves (m).")
      .def_property_readonly("num_occupied", &OccupancyMap::num_occupied, "occupied leaves (a pruned node counts once)")
      .def_property_readonly("num_free", &OccupancyMap::num_free, "free leaves (a pruned node counts once)")
      .def_property_readonly("known_bounds", [](const OccupancyMap& map) { return bounds_tuple(map.known_bounds()); },
                             "(min, max) corners of the known space (m)")
      .def("quality", [](const OccupancyMap& map, const Scene& scene, const SonarScan& scan) {
             py::gil_scoped_release release;
             const MapQuality q = map_quality(map, scene, scan);
             return std::make_pair(q.precision, q.recall);
           }, "scene"_a, "scan"_a,
           numpy_doc("Map quality against the true scene (map_quality's two figures).",
                     {{"scene", "Scene", "the true scene"},
                      {"scan", "SonarScan", "the survey (its noise-free returns sample the visible surface)"}},
                     "(precision, recall)\n    The share of occupied voxels within one voxel of a surface; the share "
                     "of visible\n    surface voxels with an occupied voxel among themselves and their 26 neighbours.")
               .c_str())
      .def("__copy__", [](const OccupancyMap& map) { return OccupancyMap(map); }, "A deep copy.")
      .def("__deepcopy__", [](const OccupancyMap& map, py::dict) { return OccupancyMap(map); }, "memo"_a, kDeepCopyDoc)
      .def("__repr__", [](const OccupancyMap& map) {
        return "<OccupancyMap resolution_m=" + num(map.resolution()) + " occupied_voxels=" +
               std::to_string(map.num_occupied()) + " free_voxels=" + std::to_string(map.num_free()) + ">";
      });

  m.def("map_quality", &map_quality, "map"_a, "scene"_a, "scan"_a, "threads"_a = 0, py::call_guard<py::gil_scoped_release>(),
        (std::string(R"doc(Map quality against the true scene and the survey that built the map.

Parameters
----------
map : OccupancyMap
scene : Scene
    The true scene.
scan : SonarScan
    The survey (its noise-free returns sample the visible surface).
)doc") + kThreads + "\nReturns\n-------\nMapQuality\n    precision, recall and the voxel counts behind them.").c_str());
  m.def("octomap_insert_baseline_s", [](const SonarScan& scan, double resolution_m, bool dropouts_as_free) {
          return octomap_insert_baseline_s(scan, resolution_m, dropouts_as_free);
        }, "scan"_a, "resolution_m"_a, "dropouts_as_free"_a = false, py::call_guard<py::gil_scoped_release>(),
        numpy_doc("Benchmark baseline: raw insertPointCloud calls on the clouds insert_scan builds.",
                  {{"scan", "SonarScan", "the survey"}, {"resolution_m", "float", "voxel edge of the fresh octree (m)"},
                   {"dropouts_as_free", "bool", "as for insert_scan"}},
                  "float\n    Seconds spent in the calls.").c_str());
}

void define_mission(py::module_& m) {
  auto insp = registered<InspectionSpec>(m, "InspectionSpec");
  insp.def(py::init([](const std::string& name, const Vec3& position, bool required, double duration_s) {
             return InspectionSpec{name, vec(position), required, duration_s};
           }),
           "name"_a, "position"_a, "required"_a = true, "duration_s"_a = 0.0,
           numpy_doc("An inspection target.", {{"name", "str", "target and waypoint name (a PPDDL name)"},
                                               {"position", "(x, y, z)", "where its pattern starts (m)"},
                                               {"required", "bool", "the mission's goal needs it"},
                                               {"duration_s", "float", "time from and back to its waypoint (s), >= 0"}})
               .c_str())
      .def_readwrite("name", &InspectionSpec::name, "target and waypoint name (PPDDL object name)")
      .def_readwrite("required", &InspectionSpec::required, "the mission's goal needs it")
      .def_readwrite("duration_s", &InspectionSpec::duration_s, "time of the inspection (s)")
      .def("__repr__", [](const InspectionSpec& s) {
        return "<InspectionSpec " + quoted(s.name) + " position=(" + num(s.position.x()) + ", " + num(s.position.y()) +
               ", " + num(s.position.z()) + ") required=" + boolean(s.required) + " duration_s=" + num(s.duration_s) + ">";
      });
  position_property(insp, "position", &InspectionSpec::position, "[x, y, z] (m)");

  auto named = registered<NamedWaypoint>(m, "NamedWaypoint");
  named.def(py::init([](const std::string& name, const Vec3& position) { return NamedWaypoint{name, vec(position)}; }),
            "name"_a, "position"_a,
            numpy_doc("A named waypoint.", {{"name", "str", "a PPDDL name"}, {"position", "(x, y, z)", "m"}}).c_str())
      .def_readwrite("name", &NamedWaypoint::name, "its name (PPDDL object name)")
      .def("__repr__", [](const NamedWaypoint& w) {
        return "<NamedWaypoint " + quoted(w.name) + " position=(" + num(w.position.x()) + ", " + num(w.position.y()) +
               ", " + num(w.position.z()) + ")>";
      });
  position_property(named, "position", &NamedWaypoint::position, "[x, y, z] (m)");

  auto mission = registered<MissionSpec>(m, "MissionSpec");
  mission.def(py::init([](const Vec3& start, const Vec3& goal, std::vector<InspectionSpec> targets,
                          std::vector<NamedWaypoint> critical_waypoints) {
                MissionSpec s;
                s.start = vec(start);
                s.goal = vec(goal);
                s.targets = std::move(targets);
                s.critical_waypoints = std::move(critical_waypoints);
                return s;
              }),
              "start"_a, "goal"_a, "targets"_a = std::vector<InspectionSpec>{}, "critical_waypoints"_a = std::vector<NamedWaypoint>{},
              numpy_doc("A mission.", {{"start, goal", "(x, y, z)", "where it starts and ends (m)"},
                                       {"targets", "list of InspectionSpec", "the inspection targets"},
                                       {"critical_waypoints", "list of NamedWaypoint", "known critical spots"}})
                  .c_str())
      .def_readwrite("targets", &MissionSpec::targets, "InspectionSpec list")
      .def_readwrite("critical_waypoints", &MissionSpec::critical_waypoints, "NamedWaypoint list")
      .def("validate", &MissionSpec::validate, "Raise ValueError naming a bad name or value.")
      .def("__repr__", [](const MissionSpec& s) {
        return "<MissionSpec targets=" + std::to_string(s.targets.size()) + " critical_waypoints=" +
               std::to_string(s.critical_waypoints.size()) + ">";
      });
  position_property(mission, "start", &MissionSpec::start, "[x, y, z] (m)");
  position_property(mission, "goal", &MissionSpec::goal, "[x, y, z] (m)");
}

void define_roadmap_options(py::module_& m) {
  registered<RoadmapOptions>(m, "RoadmapOptions")
      .def(py::init<>(), "The defaults (a 0.4 m vehicle at 0.6 m/s cruise, 0.2 m/s slow).")
      .def_readwrite("vehicle_radius_m", &RoadmapOptions::vehicle_radius_m, "radius of the sphere bounding the vehicle (m)")
      .def_readwrite("margin_m", &RoadmapOptions::margin_m, "clearance required beyond the radius (m)")
      .def_readwrite("critical_clearance_m", &RoadmapOptions::critical_clearance_m,
                     "passages narrower than this clearance (m) are critical; cruise speed from here on")
      .def_readwrite("max_edge_length_m", &RoadmapOptions::max_edge_length_m, "longest edge (m)")
      .def_readwrite("nav_sigma_m", &RoadmapOptions::nav_sigma_m, "horizontal navigation error per axis (m)")
      .def_readwrite("nav_vertical_sigma_m", &RoadmapOptions::nav_vertical_sigma_m, "vertical navigation error (m)")
      .def_readwrite("nav_correlation_length_m", &RoadmapOptions::nav_correlation_length_m,
                     "distance over which the navigation error stays correlated (m)")
      .def_readwrite("unknown_space", &RoadmapOptions::unknown_space, "how never-observed voxels count (UnknownSpace)")
      .def_readwrite("unknown_probability", &RoadmapOptions::unknown_probability,
                     "occupancy probability of unknown voxels under UnknownSpace.risk, [0, 1]")
      .def_readwrite("unknown_hazard_length_m", &RoadmapOptions::unknown_hazard_length_m,
                     "distance through doubtful space of risk 1 over which one hidden obstacle is met on average (m)")
      .def_readwrite("cruise_speed_mps", &RoadmapOptions::cruise_speed_mps, "nominal speed in open water (m/s)")
      .def_readwrite("slow_speed_mps", &RoadmapOptions::slow_speed_mps, "nominal speed at the free-space limit (m/s)")
      .def_readwrite("find_critical", &RoadmapOptions::find_critical, "find critical waypoints in narrow passages")
      .def_readwrite("critical_grid_m", &RoadmapOptions::critical_grid_m, "spacing of the candidate grid (m)")
      .def_readwrite("critical_suppression_m", &RoadmapOptions::critical_suppression_m,
                     "suppression radius between critical waypoints (m; 0: critical_clearance_m)")
      .def_readwrite("max_critical", &RoadmapOptions::max_critical, "most automatic critical waypoints kept (0: no limit)")
      .def_readwrite("sample_spacing_m", &RoadmapOptions::sample_spacing_m,
                     "sample spacing along edges (m; 0: half the map resolution)")
      .def_readwrite("threads", &RoadmapOptions::threads, "threads for the edge checks (0: all cores)")
      .def("validate", &RoadmapOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });
}

void define_roadmap(py::module_& m) {
  registered<RoadmapWaypoint>(m, "RoadmapWaypoint")
      .def_readonly("name", &RoadmapWaypoint::name, "its name")
      .def_readonly("kind", &RoadmapWaypoint::kind, "its role (WaypointKind)")
      .def_property_readonly("position", [](const RoadmapWaypoint& w) { return arr(w.position); }, "[x, y, z] (m)")
      .def_readonly("clearance_m", &RoadmapWaypoint::clearance_m, "clearance at the position (m)")
      .def_readonly("automatic", &RoadmapWaypoint::automatic, "a critical waypoint found in the map")
      .def_readonly("required", &RoadmapWaypoint::required, "inspection: the goal needs it")
      .def_readonly("inspection_time_s", &RoadmapWaypoint::inspection_time_s, "inspection: its duration (s)")
      .def("__repr__", [](const RoadmapWaypoint& w) {
        return "<RoadmapWaypoint " + w.name + " (" + to_string(w.kind) + (w.automatic ? ", automatic" : "") +
               ") position=(" + num(w.position.x()) + ", " + num(w.position.y()) + ", " + num(w.position.z()) +
               ") clearance_m=" + num(w.clearance_m, 4) + ">";
      });

  registered<RoadmapEdge>(m, "RoadmapEdge")
      .def_readonly("a", &RoadmapEdge::a, "first waypoint index")
      .def_readonly("b", &RoadmapEdge::b, "second waypoint index (> a)")
      .def_readonly("length_m", &RoadmapEdge::length_m, "length (m)")
      .def_readonly("min_clearance_m", &RoadmapEdge::min_clearance_m, "smallest clearance over the samples (m)")
      .def_readonly("travel_time_s", &RoadmapEdge::travel_time_s, "travel time by the speed law (s)")
      .def_readonly("collision_probability", &RoadmapEdge::collision_probability, "the combined collision model")
      .def_readonly("nav_probability", &RoadmapEdge::nav_probability, "the navigation term alone")
      .def_readonly("map_probability", &RoadmapEdge::map_probability, "the map (occupancy) term alone")
      .def_readonly("samples", &RoadmapEdge::samples, "sample points checked")
      .def_readonly("unknown_voxels", &RoadmapEdge::unknown_voxels, "never-observed voxels the vehicle sweeps")
      .def("__repr__", [](const RoadmapEdge& e) {
        return "<RoadmapEdge " + std::to_string(e.a) + "-" + std::to_string(e.b) + " length_m=" + num(e.length_m, 4) +
               " travel_time_s=" + num(e.travel_time_s, 4) + " collision_probability=" + num(e.collision_probability, 3) + ">";
      });

  registered<RoadmapStats>(m, "RoadmapStats")
      .def_readonly("resolution_m", &RoadmapStats::resolution_m, "the map's resolution (m)")
      .def_readonly("candidates", &RoadmapStats::candidates, "grid points tested for critical waypoints")
      .def_readonly("passage_points", &RoadmapStats::passage_points, "of those, in narrow passages (before suppression)")
      .def_readonly("pairs_tested", &RoadmapStats::pairs_tested, "waypoint pairs within max_edge_length_m")
      .def_readonly("edges_blocked", &RoadmapStats::edges_blocked, "pairs whose segment is not free")
      .def_readonly("clearance_s", &RoadmapStats::clearance_s, "time of the distance field and occupancy grid (s)")
      .def_readonly("critical_s", &RoadmapStats::critical_s, "time of the critical waypoint search (s)")
      .def_readonly("edges_s", &RoadmapStats::edges_s, "time of the edge checks and probabilities (s)")
      .def_readonly("warnings", &RoadmapStats::warnings, "e.g. optional targets dropped as unreachable")
      .def("__repr__", [](const RoadmapStats& s) {
        return "<RoadmapStats pairs_tested=" + std::to_string(s.pairs_tested) + " edges_blocked=" +
               std::to_string(s.edges_blocked) + " warnings=" + std::to_string(s.warnings.size()) + " seconds=" +
               num(s.clearance_s + s.critical_s + s.edges_s, 4) + ">";
      });

  registered<RoadmapAction>(m, "RoadmapAction")
      .def_readonly("name", &RoadmapAction::name, "the PPDDL action name, as the domain writes it")
      .def_readonly("kind", &RoadmapAction::kind, "move or inspect (ActionKind)")
      .def_property_readonly("edge", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.edge); },
                             "index into Roadmap.edges (None for an inspection)")
      .def_property_readonly("from_", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.from); },
                             "waypoint index the move starts at (None for an inspection)")
      .def_property_readonly("to", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.to); },
                             "waypoint index the move ends at (None for an inspection)")
      .def_property_readonly("waypoint", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Inspect, a.waypoint); },
                             "the inspected target's waypoint index (None for a move)")
      .def("__repr__", [](const RoadmapAction& a) { return "<RoadmapAction " + a.name + " (" + to_string(a.kind) + ")>"; });

  registered<Roadmap>(m, "Roadmap")
      .def_readonly("waypoints", &Roadmap::waypoints, "RoadmapWaypoint list (a copy)")
      .def_readonly("edges", &Roadmap::edges, "RoadmapEdge list (a copy)")
      .def_readwrite("actions", &Roadmap::actions,
                     "the generated model's action table (GeneratedModel.action_table()), saved in roadmap.json; a copy")
      .def_readonly("options", &Roadmap::options, "the RoadmapOptions it was built with")
      .def_readonly("stats", &Roadmap::stats, "figures of the build (RoadmapStats)")
      .def("find", &Roadmap::find, "name"_a,
           numpy_doc("Find a waypoint.", {{"name", "str", "its name (case-insensitive)"}},
                     "int\n    Its index into waypoints, or -1.").c_str())
      .def("find_action", &Roadmap::find_action, "name"_a,
           numpy_doc("Find an action of the action table.", {{"name", "str", "its PPDDL name (case-insensitive)"}},
                     "int\n    Its index into actions, or -1.").c_str())
      .def_property_readonly("num_critical", &Roadmap::num_critical, "critical waypoints (named and automatic)")
      .def_property_readonly("num_automatic", &Roadmap::num_automatic, "critical waypoints found in the map")
      .def("to_json", &Roadmap::to_json, "roadmap.json's text (docs/formats.md); ValueError for an inconsistent roadmap.")
      .def_static("from_json", &Roadmap::from_json, "text"_a, "file"_a = "roadmap JSON",
                  numpy_doc("Read roadmap.json's text.", {{"text", "str", "the JSON"}, {"file", "str", "its name in messages"}},
                            "Roadmap", "ArtifactError\n    A ValueError naming file and the key when it is not a roadmap.")
                      .c_str())
      .def("save", &Roadmap::save, "path"_a,
           numpy_doc("Write roadmap.json atomically.", {{"path", "str", "the file"}}, "",
                     "FileError\n    An OSError, on I/O errors.").c_str())
      .def_static("load", &Roadmap::load, "path"_a,
                  numpy_doc("Read roadmap.json.", {{"path", "str", "the file"}}, "Roadmap",
                            "ArtifactError\n    A ValueError naming the file and the key when it is not a roadmap.\n"
                            "FileError\n    An OSError, when it cannot be read.").c_str())
      .def("__repr__", [](const Roadmap& r) {
        return "<Roadmap waypoints=" + std::to_string(r.waypoints.size()) + " edges=" + std::to_string(r.edges.size()) +
               " critical=" + std::to_string(r.num_critical()) + " actions=" + std::to_string(r.actions.size()) + ">";
      });

  m.def("build_roadmap", &build_roadmap, "map"_a, "mission"_a, py::arg_v("options", RoadmapOptions{}, "RoadmapOptions()"),
        py::call_guard<py::gil_scoped_release>(),
        R"doc(The roadmap of a mission on an occupancy map.

Parameters
----------
map : OccupancyMap
    The map.
mission : MissionSpec
    Start, goal, targets and named critical waypoints.
options : RoadmapOptions
    Vehicle, collision model, speed law and critical-waypoint search.

Returns
-------
Roadmap

Raises
------
RoadmapError
    A ValueError naming (attribute waypoint) a fixed waypoint that is blocked, or the goal or a
    required target that cannot be reached.
ValueError
    For bad options or mission.)doc");
  m.def("normal_cdf", &normal_cdf, "x"_a, numpy_doc("The standard normal CDF.", {{"x", "float", "the argument"}}, "float\n    Phi(x).").c_str());
  m.def("collision_probability", &collision_probability, "clearance_m"_a, "spacing_m"_a, "two_sided"_a, "unknown_q"_a,
        "options"_a,
        R"doc(The roadmap's collision model on a given clearance profile.

Parameters
----------
clearance_m : list of float
    Clearance c at each sample (m).
spacing_m : float
    Distance between samples (m).
two_sided : bool
    True: both sides of the horizontal cross-track axis at distance c (a passage); False: one (a wall).
unknown_q : list of float
    The largest voxel risk q the vehicle's ball touches at each sample (0 for none).
options : RoadmapOptions
    Vehicle radius, navigation error and its correlation length, hazard length.

Returns
-------
float
    The collision probability.)doc");
}

void define_model(py::module_& m) {
  registered<ModelOptions>(m, "ModelOptions")
      .def(py::init<>(), "The defaults: recovery collisions, costs in minutes.")
      .def_readwrite("domain_name", &ModelOptions::domain_name, "a PPDDL name")
      .def_readwrite("problem_name", &ModelOptions::problem_name, "a PPDDL name")
      .def_readwrite("collision", &ModelOptions::collision, "what a collision does (CollisionOutcome)")
      .def_readwrite("recovery_cost_s", &ModelOptions::recovery_cost_s, "extra time of a recovery (s)")
      .def_readwrite("inspection_success_probability", &ModelOptions::inspection_success_probability,
                     "per inspection attempt, (0, 1]")
      .def_readwrite("cost_unit_s", &ModelOptions::cost_unit_s, "seconds per unit of total-cost (60: minutes)")
      .def_readwrite("cost_denominator", &ModelOptions::cost_denominator, "costs are multiples of 1/this unit")
      .def_readwrite("probability_denominator", &ModelOptions::probability_denominator,
                     "probabilities are multiples of 1/this")
      .def_readwrite("optional_inspections", &ModelOptions::optional_inspections,
                     "also give optional targets an inspect action")
      .def("validate", &ModelOptions::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  registered<MoveAction>(m, "MoveAction")
      .def_readonly("action", &MoveAction::action, "PPDDL action name")
      .def_readonly("edge", &MoveAction::edge, "index into Roadmap.edges")
      .def_readonly("from_", &MoveAction::from, "waypoint index it starts at")
      .def_readonly("to", &MoveAction::to, "waypoint index it ends at")
      .def_property_readonly("cost", [](const MoveAction& a) { return rational_str(a.cost); }, "travel cost (cost units)")
      .def_property_readonly("collision_probability", [](const MoveAction& a) { return rational_str(a.collision_probability); },
                             "the edge's collision probability, rounded")
      .def("__repr__", [](const MoveAction& a) {
        return "<MoveAction " + a.action + " cost=" + a.cost.str() + " collision_probability=" +
               a.collision_probability.str() + ">";
      });
  registered<InspectAction>(m, "InspectAction")
      .def_readonly("action", &InspectAction::action, "PPDDL action name")
      .def_readonly("waypoint", &InspectAction::waypoint, "index into Roadmap.waypoints")
      .def_readonly("required", &InspectAction::required, "the goal needs the inspection")
      .def_property_readonly("cost", [](const InspectAction& a) { return rational_str(a.cost); }, "cost (cost units)")
      .def_property_readonly("success_probability", [](const InspectAction& a) { return rational_str(a.success_probability); },
                             "probability that one attempt succeeds")
      .def("__repr__", [](const InspectAction& a) {
        return "<InspectAction " + a.action + " cost=" + a.cost.str() + " success_probability=" +
               a.success_probability.str() + ">";
      });

  registered<GeneratedModel>(m, "GeneratedModel")
      .def_readonly("moves", &GeneratedModel::moves, "MoveAction list")
      .def_readonly("inspections", &GeneratedModel::inspections, "InspectAction list")
      .def_property_readonly("domain_name", [](const GeneratedModel& g) { return g.domain.name; }, "the domain's name")
      .def_property_readonly("problem_name", [](const GeneratedModel& g) { return g.problem.name; }, "the problem's name")
      .def_property_readonly("num_actions", [](const GeneratedModel& g) { return g.domain.actions.size(); },
                             "actions of the domain")
      .def("domain_text", &GeneratedModel::domain_text, "The domain as PPDDL text.")
      .def("problem_text", &GeneratedModel::problem_text, "The problem as PPDDL text.")
      .def("write", &GeneratedModel::write, "domain_path"_a, "problem_path"_a, py::call_guard<py::gil_scoped_release>(),
           numpy_doc("Write the domain and problem files atomically.",
                     {{"domain_path, problem_path", "str", "the files"}}, "",
                     "FileError\n    An OSError naming the file, on I/O errors.").c_str())
      .def("action_table", &GeneratedModel::action_table,
           "Every ground action by name, in the domain's order (RoadmapAction list): what Roadmap.actions holds in "
           "the roadmap.json saved with this model.")
      .def("__repr__", [](const GeneratedModel& g) {
        return "<GeneratedModel domain=" + quoted(g.domain.name) + " moves=" + std::to_string(g.moves.size()) +
               " inspections=" + std::to_string(g.inspections.size()) + ">";
      });
  m.def("generate_model", &generate_model, "roadmap"_a, py::arg_v("options", ModelOptions{}, "ModelOptions()"),
        py::call_guard<py::gil_scoped_release>(),
        R"doc(The PPDDL model of a roadmap: moves with collision outcomes, inspections, the goal.

Parameters
----------
roadmap : Roadmap
    The roadmap (with start and goal).
options : ModelOptions
    Names, collision outcome, costs and rounding.

Returns
-------
GeneratedModel

Raises
------
ValueError
    For bad options, a roadmap without start or goal, or waypoint names that collide once
    lower-cased.)doc");
}

}  // namespace

void declare_mapping(py::module_& m) {
  declare_errors(m);
  declare_enums(m);
  declare_classes(m);
}

void define_mapping(py::module_& m) {
  define_scene(m);
  define_sonar(m);
  define_occupancy_map(m);
  define_mission(m);
  define_roadmap_options(m);
  define_roadmap(m);
  define_model(m);
}

}  // namespace riskplan::bindings
