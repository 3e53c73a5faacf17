// Bindings of riskplan::mapping: its errors; Scene; SonarModel and surveys; OccupancyMap; the
// roadmap (MissionSpec, RoadmapOptions, build_roadmap, Roadmap with its action table and JSON
// file); model generation (ModelOptions, generate_model). Point sets are (N, 3) float64 arrays
// (other dtypes and layouts are converted once on the way in); results are NumPy arrays that own
// the C++ buffers (no copies on the way out); single positions cross as 3-tuples. Long calls
// release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/sonar.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::mapping;
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Poses = Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>;
using Vec3 = std::array<double, 3>;

Eigen::Vector3d vec(const Vec3& a) { return {a[0], a[1], a[2]}; }
Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A read-write 3-vector property of a struct.
template <typename C>
void position_property(py::class_<C>& cls, const char* name, Eigen::Vector3d C::*field, const char* doc) {
  cls.def_property(
      name, [field](const C& c) { return arr(c.*field); }, [field](C& c, const Vec3& v) { c.*field = vec(v); }, doc);
}

std::string rational_str(const ppddl::Rational& r) { return r.str(); }

/// A move's field, None for an inspection (and the other way round).
py::object if_kind(const RoadmapAction& a, ActionKind kind, std::size_t value) {
  return a.kind == kind ? py::cast(value) : py::none();
}

/// A (rows, cols) view of a C-contiguous float64 array; ValueError naming `what` otherwise.
template <int Cols>
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>> matrix(const InArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != Cols)
    throw py::value_error(std::string(what) + ": expected an (N, " + std::to_string(Cols) + ") array, got shape " +
                          py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))).cast<std::string>());
  return {a.data(), a.shape(0), Cols};
}

/// Moves a buffer into a NumPy array that owns it.
template <typename T>
py::array adopt(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

template <int Cols>
py::array adopt(Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>&& m) {
  using M = Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor>;
  auto* heap = new M(std::move(m));
  py::capsule owner(heap, [](void* p) { delete static_cast<M*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(heap->rows()), static_cast<py::ssize_t>(Cols)}, heap->data(), owner);
}

/// A read-only view of memory owned by `owner`.
py::array view(py::dtype dtype, std::vector<py::ssize_t> shape, const void* data, py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = dtype.itemsize();
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = s;
    s *= shape[i];
  }
  py::array a(dtype, shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::tuple bounds_tuple(const Aabb& b) {
  auto lo = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>(1, 3), hi = lo;
  lo.row(0) = b.min.transpose();
  hi.row(0) = b.max.transpose();
  return py::make_tuple(adopt<3>(std::move(lo)).attr("reshape")(3), adopt<3>(std::move(hi)).attr("reshape")(3));
}

py::tuple voxel_tuple(VoxelSet&& v) {
  const auto n = static_cast<py::ssize_t>(v.sizes.size());
  return py::make_tuple(adopt<3>(std::move(v.centers)), adopt(std::move(v.probabilities), {n}), adopt(std::move(v.sizes), {n}));
}

/// MeshError and ArtifactError (ValueError) with their location, FileError (OSError) with .path and
/// its MapFileError, RoadmapError (ValueError) with .waypoint.
void bind_errors(py::module_& m) {
  static py::exception<MeshError> mesh_error(m, "MeshError", PyExc_ValueError);
  static py::exception<FileError> file_error(m, "FileError", PyExc_OSError);
  static py::exception<MapFileError> map_file_error(m, "MapFileError", file_error.ptr());
  static py::exception<ArtifactError> artifact_error(m, "ArtifactError", PyExc_ValueError);
  static py::exception<RoadmapError> roadmap_error(m, "RoadmapError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    // The instance of `type` with what() and the attributes set by `attrs`.
    auto raise = [](const py::object& type, const std::exception& e, const auto& attrs) {
      py::object err = type(e.what());
      attrs(err);
      PyErr_SetObject(type.ptr(), err.ptr());
    };
    auto type = [](const auto& exc) { return py::reinterpret_borrow<py::object>(exc.ptr()); };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const MeshError& e) {
      raise(type(mesh_error), e, [&](py::object& err) {
        err.attr("file") = e.file();
        err.attr("line") = e.line();
        err.attr("reason") = e.reason();
      });
    } catch (const MapFileError& e) {
      raise(type(map_file_error), e, [&](py::object& err) { err.attr("path") = e.path(); });
    } catch (const FileError& e) {
      raise(type(file_error), e, [&](py::object& err) {
        err.attr("path") = e.path();
        err.attr("reason") = e.reason();
      });
    } catch (const ArtifactError& e) {
      raise(type(artifact_error), e, [&](py::object& err) {
        err.attr("file") = e.file();
        err.attr("key") = e.key();
        err.attr("line") = e.line();
        err.attr("column") = e.column();
        err.attr("reason") = e.reason();
      });
    } catch (const RoadmapError& e) {
      raise(type(roadmap_error), e, [&](py::object& err) { err.attr("waypoint") = e.waypoint(); });
    }
  });
}

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene",
                    "The true scene: primitives, triangle meshes and a seafloor grouped into named objects, with "
                    "BVH-accelerated ray casting and distance queries. World frame, metres, z up.")
      .def(py::init<>())
      .def("add_box", [](Scene& s, Vec3 center, Vec3 half_extents, double yaw, const std::string& object) {
             return s.add_box(vec(center), vec(half_extents), yaw, object);
           }, "center"_a, "half_extents"_a, "yaw"_a = 0.0, "object"_a = "",
           "Box with half extents in its own frame, yawed (rad) about +z. Returns the primitive index. An empty "
           "object name makes a new object '<kind>_<index>'.")
      .def("add_cylinder", [](Scene& s, Vec3 center, double radius, double height, Vec3 axis, const std::string& object) {
             return s.add_cylinder(vec(center), radius, height, vec(axis), object);
           }, "center"_a, "radius"_a, "height"_a, "axis"_a = Vec3{0, 0, 1}, "object"_a = "",
           "Closed cylinder; center is the middle of its axis, height its full length.")
      .def("add_sphere", [](Scene& s, Vec3 center, double radius, const std::string& object) {
             return s.add_sphere(vec(center), radius, object);
           }, "center"_a, "radius"_a, "object"_a = "")
      .def("add_capsule", [](Scene& s, Vec3 p0, Vec3 p1, double radius, const std::string& object) {
             return s.add_capsule(vec(p0), vec(p1), radius, object);
           }, "p0"_a, "p1"_a, "radius"_a, "object"_a = "", "All points within radius of the segment p0-p1.")
      .def("add_mesh", [](Scene& s, const std::string& path, std::array<double, 4> pose, double scale, const std::string& object) {
             py::gil_scoped_release release;
             return s.add_mesh(path, MeshPose{pose[0], pose[1], pose[2], pose[3]}, scale, object);
           }, "path"_a, "pose"_a = std::array<double, 4>{0, 0, 0, 0}, "scale"_a = 1.0, "object"_a = "",
           "Triangle mesh from an OBJ or STL file, scaled, yawed by pose[3] (rad) and moved to pose[:3]. Bad files "
           "raise MeshError naming file and line.")
      .def("add_seafloor", &Scene::add_seafloor, "z"_a, "The seafloor plane z = z (object 'seafloor').")
      .def("raycast", [](const Scene& s, const InArray& origins, const InArray& directions, double max_range, std::size_t threads) {
             const auto o = matrix<3>(origins, "origins");
             const auto d = matrix<3>(directions, "directions");
             RaycastResult r;
             {
               py::gil_scoped_release release;
               r = s.raycast_batch(o, d, max_range, threads);
             }
             const auto n = static_cast<py::ssize_t>(r.distance.size());
             py::dict out;
             out["distance"] = adopt(std::move(r.distance), {n});
             out["point"] = adopt<3>(std::move(r.point));
             out["normal"] = adopt<3>(std::move(r.normal));
             out["object"] = adopt(std::move(r.object), {n});
             out["primitive"] = adopt(std::move(r.primitive), {n});
             return out;
           }, "origins"_a, "directions"_a, "max_range"_a, "threads"_a = 0,
           "Nearest hit of each ray within max_range. Returns a dict of arrays: distance (N,) (inf for a miss), "
           "point (N, 3) and normal (N, 3) (NaN for a miss; normals face the ray), object (N,) (index into "
           "object_names, -1 for a miss), primitive (N,) (-2 for the seafloor). threads=0 uses all cores.")
      .def("distance", [](const Scene& s, const InArray& points, std::size_t threads) {
             const auto p = matrix<3>(points, "points");
             std::vector<double> d;
             {
               py::gil_scoped_release release;
               d = s.distance_batch(p, threads);
             }
             const auto n = static_cast<py::ssize_t>(d.size());
             return adopt(std::move(d), {n});
           }, "points"_a, "threads"_a = 0, "Unsigned distance (m) from each point to the nearest surface, (N,).")
      .def_property_readonly("object_names", &Scene::object_names)
      .def("find_object", &Scene::find_object, "name"_a, "Index of the named object, or -1.")
      .def_property_readonly("bounds", [](const Scene& s) { return bounds_tuple(s.bounds()); },
                             "(min, max) corners of the finite primitives; the seafloor extends z only.")
      .def_property_readonly("num_primitives", [](const Scene& s) { return s.primitives().size(); })
      .def_property_readonly("num_triangles", &Scene::num_triangles)
      .def_property_readonly("seafloor_z", &Scene::seafloor_z, "NaN without a seafloor")
      .def("__copy__", [](const Scene& s) { return Scene(s); })
      .def("__deepcopy__", [](const Scene& s, py::dict) { return Scene(s); }, "memo"_a);
}

void bind_sonar(py::module_& m) {
  py::class_<SonarModel>(m, "SonarModel",
                         "Forward-looking multibeam sonar (P900-90 class defaults). Keyword arguments set fields.")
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
      }))
      .def_readwrite("horizontal_fov_deg", &SonarModel::horizontal_fov_deg, "total horizontal aperture (deg)")
      .def_readwrite("vertical_fov_deg", &SonarModel::vertical_fov_deg, "vertical aperture of each beam's fan (deg)")
      .def_readwrite("beams", &SonarModel::beams)
      .def_readwrite("elevation_rays", &SonarModel::elevation_rays, "rays per beam across the vertical aperture")
      .def_readwrite("min_range_m", &SonarModel::min_range_m, "blind zone (m)")
      .def_readwrite("max_range_m", &SonarModel::max_range_m, "no return beyond (m)")
      .def_readwrite("range_noise_sigma_m", &SonarModel::range_noise_sigma_m, "Gaussian range noise (m)")
      .def_readwrite("dropout_normal", &SonarModel::dropout_normal, "dropout probability head-on")
      .def_readwrite("dropout_grazing", &SonarModel::dropout_grazing, "dropout probability at grazing incidence")
      .def_readwrite("dropout_exponent", &SonarModel::dropout_exponent,
                     "p(theta) = normal + (grazing - normal) * (theta / 90 deg) ** exponent")
      .def_readwrite("ping_rate_hz", &SonarModel::ping_rate_hz)
      .def_readwrite("elevation_ambiguity", &SonarModel::elevation_ambiguity,
                     "True: endpoints on the beam's centre plane (a 2-D imaging sonar)")
      .def_property_readonly("rays_per_ping", &SonarModel::rays_per_ping)
      .def("dropout_probability", &SonarModel::dropout_probability, "incidence"_a)
      .def("validate", &SonarModel::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](const SonarModel& s) {
        return "SonarModel(horizontal_fov_deg=" + std::to_string(s.horizontal_fov_deg) + ", vertical_fov_deg=" +
               std::to_string(s.vertical_fov_deg) + ", beams=" + std::to_string(s.beams) + ", elevation_rays=" +
               std::to_string(s.elevation_rays) + ", min_range_m=" + std::to_string(s.min_range_m) +
               ", max_range_m=" + std::to_string(s.max_range_m) + ")";
      });

  py::enum_<BeamStatus>(m, "BeamStatus", "Why a beam has or lacks a return (SonarScan.status).")
      .value("no_return", BeamStatus::NoReturn, "clear water up to max range")
      .value("hit", BeamStatus::Hit)
      .value("dropout", BeamStatus::Dropout, "a surface was there but the echo was lost")
      .value("too_close", BeamStatus::TooClose, "only surfaces inside the blind zone")
      .value("beyond", BeamStatus::Beyond, "the noisy range fell beyond max range");

  py::class_<SonarScan, std::shared_ptr<SonarScan>>(m, "SonarScan",
                                                   "A sonar survey. Array properties are read-only views (no copy).")
      .def_readonly("rays", &SonarScan::rays, "rays cast in total")
      .def_readonly("num_pings", &SonarScan::pings)
      .def_readonly("num_beams", &SonarScan::beams)
      .def_readonly("max_range", &SonarScan::max_range_m)
      .def_readonly("min_range", &SonarScan::min_range_m)
      .def_property_readonly("poses", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<double>(), {static_cast<py::ssize_t>(s.pings), 5}, s.poses.data(), self);
      }, "(pings, 5) x, y, z, yaw, pitch")
      .def_property_readonly("origins", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<double>(), {static_cast<py::ssize_t>(s.pings), 3}, s.origins.data(), self);
      }, "(pings, 3) sensor positions")
      .def_property_readonly("endpoints", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<double>(), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams), 3},
                    s.endpoints.data(), self);
      }, "(pings, beams, 3) noisy hits; max-range points on the beam axis where hit is False")
      .def_property_readonly("hit", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype("bool"), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams)}, s.hit.data(), self);
      }, "(pings, beams) bool")
      .def_property_readonly("status", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams)},
                    s.status.data(), self);
      }, "(pings, beams) uint8 BeamStatus values")
      .def_property_readonly("true_points", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<double>(), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams), 3},
                    s.true_points.data(), self);
      }, "(pings, beams, 3) noise-free nearest return in range (NaN where none)")
      .def_property_readonly("incidence", [](py::object self) {
        const auto& s = self.cast<const SonarScan&>();
        return view(py::dtype::of<double>(), {static_cast<py::ssize_t>(s.pings), static_cast<py::ssize_t>(s.beams)},
                    s.incidence_rad.data(), self);
      }, "(pings, beams) incidence angle (rad) of the true return, NaN where none");

  m.def("sonar_survey", [](const Scene& scene, const SonarModel& sonar, const InArray& poses, std::uint64_t seed, std::size_t threads) {
          const auto p = matrix<5>(poses, "poses");
          auto scan = std::make_shared<SonarScan>();
          {
            py::gil_scoped_release release;
            *scan = sonar_survey(scene, sonar, p, seed, threads);
          }
          return scan;
        }, "scene"_a, "sonar"_a, "poses"_a, "seed"_a, "threads"_a = 0,
        "Ping from each pose (N, 5) [x, y, z, yaw, pitch] (m, rad; positive pitch looks down). Noise and dropouts "
        "of ping i come from (seed, i) only: results are identical for any thread count (0: all cores).");
  m.def("survey_poses", [](const InArray& path, double speed, double ping_rate, double pitch) {
          return adopt<5>(survey_poses(matrix<3>(path, "path"), speed, ping_rate, pitch));
        }, "path"_a, "speed"_a, "ping_rate"_a, "pitch"_a = 0.0,
        "Poses (M, 5) every speed/ping_rate metres along the polyline path (N, 3), heading along the path.");
}

void bind_occupancy_map(py::module_& m) {
  py::enum_<VoxelState>(m, "VoxelState", "OccupancyMap.state codes.")
      .value("unknown", VoxelState::Unknown)
      .value("free", VoxelState::Free)
      .value("occupied", VoxelState::Occupied);

  py::class_<MapQuality>(m, "MapQuality")
      .def_readonly("precision", &MapQuality::precision)
      .def_readonly("recall", &MapQuality::recall)
      .def_readonly("occupied_voxels", &MapQuality::occupied_voxels)
      .def_readonly("visible_voxels", &MapQuality::visible_voxels);

  py::class_<SensorModel>(m, "SensorModel", "OctoMap's sensor model (defaults are OctoMap's).")
      .def(py::init([](double hit, double miss, double lo, double hi, double thr) {
             SensorModel s{hit, miss, lo, hi, thr};
             s.validate();
             return s;
           }), "prob_hit"_a = 0.7, "prob_miss"_a = 0.4, "clamp_min"_a = 0.1192, "clamp_max"_a = 0.971,
           "occupancy_threshold"_a = 0.5)
      .def_readwrite("prob_hit", &SensorModel::prob_hit)
      .def_readwrite("prob_miss", &SensorModel::prob_miss)
      .def_readwrite("clamp_min", &SensorModel::clamp_min)
      .def_readwrite("clamp_max", &SensorModel::clamp_max)
      .def_readwrite("occupancy_threshold", &SensorModel::occupancy_threshold)
      .def("validate", &SensorModel::validate);

  py::class_<OccupancyMap>(m, "OccupancyMap",
                           "OctoMap occupancy octree filled from sonar pings; .bt/.ot files readable by OctoMap's tools.")
      .def(py::init<double>(), "resolution"_a = 0.5)
      .def(py::init<double, const SensorModel&>(), "resolution"_a, "sensor"_a)
      .def_property_readonly("resolution", &OccupancyMap::resolution)
      .def_property("sensor_model", &OccupancyMap::sensor_model, &OccupancyMap::set_sensor_model,
                    "Sensor model of later insertions and of occupancy queries (files do not store it).")
      .def_property("bounds", [](const OccupancyMap& map) -> py::object {
             const Aabb b = map.bounds();
             if (b.empty()) return py::none();
             return bounds_tuple(b);
           }, [](OccupancyMap& map, py::object bounds) {
             Aabb b;
             if (!bounds.is_none()) {
               const auto v = bounds.cast<std::pair<Vec3, Vec3>>();
               b.min = vec(v.first);
               b.max = vec(v.second);
               if (b.empty()) throw py::value_error("OccupancyMap.bounds: expected (min, max) with min <= max, or None");
             }
             py::gil_scoped_release release;
             map.set_bounds(b);
           }, "Mapped volume (min, max) or None: voxels whose centre lies outside are dropped after each insertion.")
      .def("insert_scan", &OccupancyMap::insert_scan, "scan"_a, "dropouts_as_free"_a = false, "threads"_a = 0,
           py::call_guard<py::gil_scoped_release>(),
           "Insert every ping (each as one insertPointCloud): hits occupied, clear-water beams free up to max range; "
           "dropped beams are skipped unless dropouts_as_free. threads > 1 (0: all cores) traces the next pings' rays "
           "while updates are applied in ping order: the same map for any thread count.")
      .def("insert_ping", [](OccupancyMap& map, Vec3 origin, const InArray& points, double max_range) {
             const auto p = matrix<3>(points, "points");
             py::gil_scoped_release release;
             map.insert_ping(vec(origin), p, max_range);
           }, "origin"_a, "points"_a, "max_range"_a,
           "OctoMap insertPointCloud: points farther than max_range insert free space up to max_range only.")
      .def("save", &OccupancyMap::save, "path"_a, py::call_guard<py::gil_scoped_release>(),
           "Write .bt (free/occupied) or .ot (log-odds) by extension, atomically (temp file + rename).")
      .def_static("load", &OccupancyMap::load, "path"_a, py::call_guard<py::gil_scoped_release>())
      .def("probability", [](const OccupancyMap& map, const InArray& points) {
             const auto p = matrix<3>(points, "points");
             std::vector<double> out;
             {
               py::gil_scoped_release release;
               out = map.probability(p);
             }
             const auto n = static_cast<py::ssize_t>(out.size());
             return adopt(std::move(out), {n});
           }, "points"_a, "Occupancy probability of each point's voxel, NaN where unknown.")
      .def("state", [](const OccupancyMap& map, const InArray& points) {
             const auto p = matrix<3>(points, "points");
             std::vector<VoxelState> st;
             {
               py::gil_scoped_release release;
               st = map.state(p);
             }
             std::vector<std::uint8_t> codes(st.size());
             for (std::size_t i = 0; i < st.size(); ++i) codes[i] = static_cast<std::uint8_t>(st[i]);
             const auto n = static_cast<py::ssize_t>(codes.size());
             return adopt(std::move(codes), {n});
           }, "points"_a, "uint8 VoxelState codes: 0 unknown, 1 free, 2 occupied.")
      .def("clearance", [](const OccupancyMap& map, const InArray& points, double max_distance, py::object bounds, bool unknown_as_occupied) {
             const auto p = matrix<3>(points, "points");
             ClearanceOptions o;
             o.max_distance_m = max_distance;
             o.unknown_as_occupied = unknown_as_occupied;
             if (!bounds.is_none()) {
               const auto b = bounds.cast<std::pair<Vec3, Vec3>>();
               o.bounds.min = vec(b.first);
               o.bounds.max = vec(b.second);
               if (o.bounds.empty()) throw py::value_error("clearance: bounds must be (min, max) with min <= max");
             }
             std::vector<double> out;
             {
               py::gil_scoped_release release;
               out = map.clearance(p, o);
             }
             const auto n = static_cast<py::ssize_t>(out.size());
             return adopt(std::move(out), {n});
           }, "points"_a, "max_distance"_a, "bounds"_a = py::none(), "unknown_as_occupied"_a = false,
           "Distance (m) to the nearest occupied voxel (dynamicEDT3D over bounds=(min, max), default the known "
           "space), clamped at max_distance; NaN outside the bounds.")
      .def("occupied_voxels", [](const OccupancyMap& map) { return voxel_tuple(map.occupied_voxels()); },
           "(centers (N, 3), probabilities (N,), sizes (N,)) of the occupied leaves.")
      .def("free_voxels", [](const OccupancyMap& map) { return voxel_tuple(map.free_voxels()); })
      .def_property_readonly("num_occupied", &OccupancyMap::num_occupied, "occupied leaves (a pruned node counts once)")
      .def_property_readonly("num_free", &OccupancyMap::num_free)
      .def_property_readonly("known_bounds", [](const OccupancyMap& map) { return bounds_tuple(map.known_bounds()); })
      .def("quality", [](const OccupancyMap& map, const Scene& scene, const SonarScan& scan) {
             py::gil_scoped_release release;
             const MapQuality q = map_quality(map, scene, scan);
             return std::make_pair(q.precision, q.recall);
           }, "scene"_a, "scan"_a,
           "(precision, recall) against the true scene: occupied voxels within one voxel of a surface; visible surface "
           "voxels (from the scan's noise-free returns) with an occupied voxel among themselves and their 26 neighbours.")
      .def("__copy__", [](const OccupancyMap& map) { return OccupancyMap(map); })
      .def("__deepcopy__", [](const OccupancyMap& map, py::dict) { return OccupancyMap(map); }, "memo"_a);

  m.def("map_quality", &map_quality, "map"_a, "scene"_a, "scan"_a, "threads"_a = 0, py::call_guard<py::gil_scoped_release>(),
        "MapQuality with precision, recall and the voxel counts behind them.");
  m.def("octomap_insert_baseline_s", [](const SonarScan& scan, double resolution, bool dropouts_as_free) {
          return octomap_insert_baseline_s(scan, resolution, dropouts_as_free);
        }, "scan"_a, "resolution"_a, "dropouts_as_free"_a = false, py::call_guard<py::gil_scoped_release>(),
        "Benchmark baseline: seconds of raw OcTree::insertPointCloud calls on the clouds insert_scan builds.");
}

void bind_roadmap(py::module_& m) {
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

  py::enum_<ActionKind>(m, "ActionKind", "What a ground action of the generated model does.")
      .value("move", ActionKind::Move)
      .value("inspect", ActionKind::Inspect);
  py::class_<RoadmapAction>(m, "RoadmapAction", "A ground action of the generated model by name (roadmap.json's action table).")
      .def_readonly("name", &RoadmapAction::name, "the PPDDL action name, as the domain writes it")
      .def_readonly("kind", &RoadmapAction::kind)
      .def_property_readonly("edge", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.edge); },
                             "index into Roadmap.edges (None for an inspection)")
      .def_property_readonly("from_", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.from); },
                             "waypoint index the move starts at (None for an inspection)")
      .def_property_readonly("to", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Move, a.to); },
                             "waypoint index the move ends at (None for an inspection)")
      .def_property_readonly("waypoint", [](const RoadmapAction& a) { return if_kind(a, ActionKind::Inspect, a.waypoint); },
                             "the inspected target's waypoint index (None for a move)")
      .def("__repr__", [](const RoadmapAction& a) { return "<RoadmapAction " + a.name + " (" + to_string(a.kind) + ")>"; });

  py::class_<Roadmap>(m, "Roadmap", "Waypoints and collision-free edges with clearance, travel time and collision probability.")
      .def_readonly("waypoints", &Roadmap::waypoints)
      .def_readonly("edges", &Roadmap::edges)
      .def_readwrite("actions", &Roadmap::actions,
                     "The generated model's action table (GeneratedModel.action_table()), saved in roadmap.json; a copy.")
      .def_readonly("options", &Roadmap::options)
      .def_readonly("stats", &Roadmap::stats)
      .def("find", &Roadmap::find, "name"_a, "Index of the named waypoint (case-insensitive), or -1.")
      .def("find_action", &Roadmap::find_action, "name"_a, "Index into actions of the named action (case-insensitive), or -1.")
      .def_property_readonly("num_critical", &Roadmap::num_critical)
      .def_property_readonly("num_automatic", &Roadmap::num_automatic)
      .def("to_json", &Roadmap::to_json, "roadmap.json's text (docs/formats.md).")
      .def_static("from_json", &Roadmap::from_json, "text"_a, "file"_a = "roadmap JSON",
                  "Read roadmap.json's text; ArtifactError (a ValueError) naming `file` and the key when it is not one.")
      .def("save", &Roadmap::save, "path"_a, "Write roadmap.json atomically.")
      .def_static("load", &Roadmap::load, "path"_a,
                  "Read roadmap.json: ArtifactError (a ValueError) naming the file and the key when it is not one, "
                  "FileError (an OSError) when it cannot be read.");

  m.def("build_roadmap", &build_roadmap, "map"_a, "mission"_a, "options"_a = RoadmapOptions{},
        py::call_guard<py::gil_scoped_release>(),
        "Roadmap of the mission on the occupancy map. Raises RoadmapError (a ValueError with attribute "
        "'waypoint') naming a target or waypoint that is blocked or cannot be reached.");
  m.def("normal_cdf", &normal_cdf, "x"_a);
  m.def("collision_probability", &collision_probability, "clearance"_a, "spacing"_a, "two_sided"_a, "unknown_q"_a,
        "options"_a, "The roadmap's collision model on a given clearance profile (samples spacing m apart).");
}

void bind_model(py::module_& m) {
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
           "Write domain and problem files atomically.")
      .def("action_table", &GeneratedModel::action_table,
           "Every ground action by name, in the domain's order (RoadmapAction list): what Roadmap.actions holds in "
           "the roadmap.json saved with this model.");
  m.def("generate_model", &generate_model, "roadmap"_a, "options"_a = ModelOptions{}, py::call_guard<py::gil_scoped_release>(),
        "The PPDDL model of a roadmap (moves with collision outcomes, inspections, goal).");
}

}  // namespace

void bind_mapping(py::module_& m) {
  bind_errors(m);
  bind_scene(m);
  bind_sonar(m);
  bind_occupancy_map(m);
  bind_roadmap(m);
  bind_model(m);
}

}  // namespace riskplan::bindings
