// Bindings of riskplan::sim into riskplan._core.sim: the parameter structs (kwargs constructors,
// vectors as tuples), ThrusterModel, Simulator (run and monte_carlo release the GIL; the progress
// callback and Ctrl-C checks reacquire it), and the results: RunResult, Incident, History (arrays are
// read-only NumPy views kept alive by the History) and MonteCarloResult (per-run NumPy columns).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "riskplan/mapping/scene.hpp"
#include "riskplan/motion/trajectory.hpp"
#include "riskplan/sim/params.hpp"
#include "riskplan/sim/simulator.hpp"
#include "riskplan/sim/thrusters.hpp"

using namespace pybind11::literals;

namespace riskplan::bindings {
namespace {

using namespace riskplan::sim;
using Vec6 = std::array<double, 6>;

Vec6 arr6(const Vector6d& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }
Vector6d vec6(const Vec6& a) { return (Vector6d() << a[0], a[1], a[2], a[3], a[4], a[5]).finished(); }

const std::string kKwargsDoc = numpy_doc("The defaults, with fields set by name.", {{"**kwargs", "", "field values"}}, "",
                                         "TypeError\n    For an unknown field name.");

/// Adds the kwargs constructor, validate() and the fields repr of a parameter struct.
template <typename T>
void options_common(py::class_<T>& c, const char* name) {
  c.def(py::init([name](py::kwargs kwargs) { return from_kwargs<T>(kwargs, name); }), kKwargsDoc.c_str())
      .def("validate", &T::validate, "Raise ValueError naming a bad field.")
      .def("__repr__", [](py::object self) { return fields_repr(self); });
}

#define RP_VEC3(Class, field, doc)                                                                             \
  def_property(                                                                                               \
      #field, [](const Class& o) { return arr(o.field); }, [](Class& o, const Vec3& v) { o.field = vec(v); }, \
      doc)
#define RP_VEC6(Class, field, doc)                                                                                \
  def_property(                                                                                                  \
      #field, [](const Class& o) { return arr6(o.field); }, [](Class& o, const Vec6& v) { o.field = vec6(v); }, \
      doc)

std::string xyz(const Eigen::Vector3d& v) { return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")"; }

void declare_classes(py::module_& m) {
  py::class_<Thruster>(m, "Thruster", "One thruster: position and unit thrust direction in the body frame (FLU, m).");
  py::class_<ThrusterParams>(m, "ThrusterParams", "Thruster layout, T200 curve, lag and power model; see params.hpp.");
  py::class_<VehicleParams>(m, "VehicleParams", "Rigid body, hydrodynamics (Fossen, diagonal) and hull; see params.hpp.");
  py::class_<EnvironmentParams>(m, "EnvironmentParams", "Water density and gravity.");
  py::class_<CurrentParams>(m, "CurrentParams", "Ocean current: exact Ornstein-Uhlenbeck process per world axis.");
  py::class_<NavigationParams>(m, "NavigationParams", "Dead-reckoning error model (DVL + INS); see params.hpp.");
  py::class_<Perturbation>(m, "Perturbation",
                           "Per-run offset of one scene object: r uniform in [0, radius_m], angle uniform, dz uniform in "
                           "[0, height_m].");
  py::class_<ControllerParams>(m, "ControllerParams",
                               "Cascaded position/velocity PID with feed-forward on the estimated state; attitude PD.");
  py::class_<SimOptions>(m, "SimOptions", "Step, monitoring, end conditions and history rate of the runs.");
  py::class_<SimConfig>(m, "SimConfig", "Everything a Simulator needs besides the scene.");
  py::class_<ThrusterModel>(m, "ThrusterModel", "Configuration matrix, curve inverse, allocation and power of a thruster set.");
  py::class_<Incident>(m, "Incident", "A near-miss or contact episode with one object.");
  py::class_<ObjectOffset>(m, "ObjectOffset", "The offset a run applied to one perturbed object.");
  py::class_<RunResult>(m, "RunResult", "What one run gives.");
  py::class_<History>(m, "History", "A run's state at the history rate (arrays are read-only NumPy views).");
  py::class_<MonteCarloResult>(m, "MonteCarloResult", "N runs of one trajectory: per-run NumPy columns and the runs.");
  py::class_<Simulator>(m, "Simulator", "Flies refined trajectories in the true scene (Bullet + FCL); see simulator.hpp.");
}

void define_vehicle(py::module_& m) {
  registered<Thruster>(m, "Thruster")
      .def(py::init([](py::kwargs kwargs) { return from_kwargs<Thruster>(kwargs, "Thruster"); }), kKwargsDoc.c_str())
      .RP_VEC3(Thruster, position_m, "(x, y, z) relative to the centre of gravity (m, body FLU)")
      .RP_VEC3(Thruster, direction, "unit direction of positive thrust (body FLU; ThrusterParams.validate checks it)")
      .def("__repr__", [](py::object self) { return fields_repr(self); });

  auto tp = registered<ThrusterParams>(m, "ThrusterParams");
  options_common(tp, "ThrusterParams");
  tp.def_readwrite("layout", &ThrusterParams::layout,
                   "list of Thruster (assign the whole list; default: BlueROV2 Heavy, 4 vectored horizontal + 4 vertical)")
      .def_readwrite("curve_coefficients", &ThrusterParams::curve_coefficients,
                     "thrust F(V) = sum c_k V^(2k+1) (N), coefficients of V, V^3, V^5, ... for V in [-1, 1]")
      .def_readwrite("time_constant_s", &ThrusterParams::time_constant_s, "first-order lag of the thrust (s)")
      .def_readwrite("power_coefficient", &ThrusterParams::power_coefficient, "k of P = k |F|^1.5 per thruster (W/N^1.5)")
      .def_readwrite("hotel_power_w", &ThrusterParams::hotel_power_w, "electronics and sensors, always on (W)");

  auto vp = registered<VehicleParams>(m, "VehicleParams");
  options_common(vp, "VehicleParams");
  vp.def_readwrite("mass_kg", &VehicleParams::mass_kg, "mass (kg)")
      .def_readwrite("displaced_volume_m3", &VehicleParams::displaced_volume_m3, "buoyancy = rho g V (m^3)")
      .RP_VEC3(VehicleParams, center_of_buoyancy_m, "centre of buoyancy relative to the centre of gravity (m, body)")
      .RP_VEC3(VehicleParams, inertia_kgm2, "principal inertia about the CG (kg m^2)")
      .RP_VEC6(VehicleParams, added_mass, "added mass: 3 x kg, 3 x kg m^2 (surge, sway, heave, roll, pitch, yaw)")
      .RP_VEC6(VehicleParams, linear_damping, "linear damping: 3 x N s/m, 3 x N m s/rad")
      .RP_VEC6(VehicleParams, quadratic_damping, "quadratic damping: 3 x N s^2/m^2, 3 x N m s^2/rad^2")
      .RP_VEC3(VehicleParams, hull_size_m, "hull box (length, width, height) centred on the CG (m)")
      .def_readwrite("thrusters", &VehicleParams::thrusters, "ThrusterParams");

  auto env = registered<EnvironmentParams>(m, "EnvironmentParams");
  options_common(env, "EnvironmentParams");
  env.def_readwrite("water_density_kgpm3", &EnvironmentParams::water_density_kgpm3, "rho (kg/m^3)")
      .def_readwrite("gravity_mps2", &EnvironmentParams::gravity_mps2, "g (m/s^2)");

  auto cur = registered<CurrentParams>(m, "CurrentParams");
  options_common(cur, "CurrentParams");
  cur.RP_VEC3(CurrentParams, mean_mps, "mean current, world frame (m/s)")
      .def_readwrite("sigma_mps", &CurrentParams::sigma_mps, "stationary standard deviation per horizontal axis (m/s)")
      .def_readwrite("vertical_sigma_mps", &CurrentParams::vertical_sigma_mps, "same for the vertical axis (m/s)")
      .def_readwrite("correlation_time_s", &CurrentParams::correlation_time_s, "correlation time T (s)");

  auto nav = registered<NavigationParams>(m, "NavigationParams");
  options_common(nav, "NavigationParams");
  nav.def_readwrite("heading_bias_sigma_rad", &NavigationParams::heading_bias_sigma_rad, "per-run heading bias, 1 sigma (rad)")
      .def_readwrite("scale_factor_sigma", &NavigationParams::scale_factor_sigma, "per-run velocity scale-factor error, 1 sigma")
      .def_readwrite("random_walk_m_per_sqrt_m", &NavigationParams::random_walk_m_per_sqrt_m,
                     "random walk per horizontal axis (m per sqrt(m) travelled)")
      .def_readwrite("depth_sigma_m", &NavigationParams::depth_sigma_m, "pressure-sensor depth noise (m)")
      .def_readwrite("velocity_sigma_mps", &NavigationParams::velocity_sigma_mps, "noise of the velocity the controller sees (m/s)")
      .def_readwrite("fix_sigma_m", &NavigationParams::fix_sigma_m, "horizontal error left by a position fix (m per axis)")
      .def_readwrite("fixes_at_inspections", &NavigationParams::fixes_at_inspections,
                     "riskplan simulate passes the inspection actions as fix_actions when set");

  auto pert = registered<Perturbation>(m, "Perturbation");
  options_common(pert, "Perturbation");
  pert.def_readwrite("object", &Perturbation::object, "the scene object's name")
      .def_readwrite("radius_m", &Perturbation::radius_m, "horizontal offset radius bound (m)")
      .def_readwrite("height_m", &Perturbation::height_m, "vertical offset bound, upwards (m)");

  auto ctl = registered<ControllerParams>(m, "ControllerParams");
  options_common(ctl, "ControllerParams");
  ctl.def_readwrite("kp_position", &ControllerParams::kp_position, "position gain (1/s)")
      .def_readwrite("ki_position", &ControllerParams::ki_position, "position integral gain (1/s^2)")
      .def_readwrite("kp_velocity", &ControllerParams::kp_velocity, "velocity gain (1/s)")
      .def_readwrite("ki_velocity", &ControllerParams::ki_velocity, "velocity integral gain (1/s^2)")
      .def_readwrite("integral_limit_mps", &ControllerParams::integral_limit_mps,
                     "bound on the velocity integral's acceleration contribution (m/s^2)")
      .def_readwrite("kp_attitude", &ControllerParams::kp_attitude, "attitude gain (1/s^2)")
      .def_readwrite("kd_attitude", &ControllerParams::kd_attitude, "attitude rate gain (1/s)")
      .def_readwrite("velocity_feedforward", &ControllerParams::velocity_feedforward, "add the trajectory's velocity")
      .def_readwrite("acceleration_feedforward", &ControllerParams::acceleration_feedforward, "add the trajectory's acceleration")
      .def_readwrite("model_compensation", &ControllerParams::model_compensation, "damping and restoring compensation")
      .def_readwrite("rate_hz", &ControllerParams::rate_hz, "control rate (Hz; whole steps)")
      .def_readwrite("governor", &ControllerParams::governor,
                     "progress-based reference time: it slows as the estimate lags (False: time-indexed tracking)")
      .def_readwrite("governor_lag_start_m", &ControllerParams::governor_lag_start_m,
                     "along-track lag below which the reference time runs at full rate (m)")
      .def_readwrite("governor_lag_span_m", &ControllerParams::governor_lag_span_m,
                     "further lag over which the reference time's rate falls from 1 to 0 (m)")
      .def_readwrite("governor_min_rate", &ControllerParams::governor_min_rate,
                     "lower bound of the reference time's rate, in [0, 1]");

  auto so = registered<SimOptions>(m, "SimOptions");
  options_common(so, "SimOptions");
  so.def_readwrite("step_s", &SimOptions::step_s, "fixed physics step (s)")
      .def_readwrite("warning_distance_m", &SimOptions::warning_distance_m, "near miss below this clearance (m)")
      .def_readwrite("contact_ends_mission", &SimOptions::contact_ends_mission, "a contact ends the run ('collision')")
      .def_readwrite("timeout_factor", &SimOptions::timeout_factor, "timeout = duration * factor + margin")
      .def_readwrite("timeout_margin_s", &SimOptions::timeout_margin_s, "timeout margin (s)")
      .def_readwrite("goal_tolerance_m", &SimOptions::goal_tolerance_m, "goal reached within this of the end (estimate, m)")
      .def_readwrite("cull", &SimOptions::cull, "broad-phase culling of the monitor (exact either way)")
      .def_readwrite("history_rate_hz", &SimOptions::history_rate_hz, "rate of History rows (Hz)")
      .def_readwrite("max_speed_mps", &SimOptions::max_speed_mps, "above this speed a run is 'diverged' (m/s)")
      .def_readwrite("max_excursion_m", &SimOptions::max_excursion_m,
                     "farther than this from its reference position a run is 'diverged' (m)");

  auto cfg = registered<SimConfig>(m, "SimConfig");
  options_common(cfg, "SimConfig");
  cfg.def_readwrite("vehicle", &SimConfig::vehicle, "VehicleParams")
      .def_readwrite("environment", &SimConfig::environment, "EnvironmentParams")
      .def_readwrite("current", &SimConfig::current, "CurrentParams")
      .def_readwrite("navigation", &SimConfig::navigation, "NavigationParams")
      .def_readwrite("perturbations", &SimConfig::perturbations, "list of Perturbation (assign the whole list)")
      .def_readwrite("controller", &SimConfig::controller, "ControllerParams")
      .def_readwrite("options", &SimConfig::options, "SimOptions");

  m.def("bluerov2_heavy_layout", &bluerov2_heavy_layout,
        "The default thruster layout (list of Thruster): BlueROV2 Heavy, FLU, from von Benzon et al. 2022.");

  registered<ThrusterModel>(m, "ThrusterModel")
      .def(py::init<const ThrusterParams&>(), py::arg_v("params", ThrusterParams{}, "ThrusterParams()"),
           numpy_doc("Precompute the configuration matrix, its pseudo-inverse and the curve inverse.",
                     {{"params", "ThrusterParams", "the thrusters"}}, "",
                     "ValueError\n    For bad parameters or a layout that cannot produce every wrench.").c_str())
      .def_property_readonly("size", &ThrusterModel::size, "number of thrusters")
      .def_property_readonly("matrix", [](const ThrusterModel& t) {
        py::array_t<double> a({static_cast<py::ssize_t>(6), static_cast<py::ssize_t>(t.size())});
        auto w = a.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < 6; ++i)
          for (py::ssize_t j = 0; j < static_cast<py::ssize_t>(t.size()); ++j) w(i, j) = t.matrix()(i, j);
        return a;
      }, "(6, n) configuration matrix: column j is thruster j's body wrench per newton")
      .def_property_readonly("max_thrust_n", &ThrusterModel::max_thrust_n, "saturation thrust: the curve's maximum (N)")
      .def("thrust", &ThrusterModel::thrust, "command"_a,
           numpy_doc("The thrust of a command.", {{"command", "float", "V, clamped to [-1, 1]"}}, "float\n    N").c_str())
      .def("command", &ThrusterModel::command, "thrust_n"_a,
           numpy_doc("The command of a thrust (the curve inverted on its rising part).",
                     {{"thrust_n", "float", "N, clamped to the saturation thrust"}}, "float\n    V in [-1, 1]").c_str())
      .def("allocate", [](const ThrusterModel& t, const Vec6& w) {
        double scale = 1.0;
        Eigen::VectorXd f = t.allocate(vec6(w), &scale);
        return py::make_tuple(adopt(std::vector<double>(f.data(), f.data() + f.size())), scale);
      }, "wrench"_a,
           numpy_doc("Thrusts for a body wrench: the minimum-norm allocation, scaled down as a whole when saturated.",
                     {{"wrench", "6 floats", "(Fx, Fy, Fz, Mx, My, Mz), body frame (N, N m)"}},
                     "tuple[numpy.ndarray, float]\n    The (n,) thrusts (N) and the scale in (0, 1] (1: not saturated).")
               .c_str())
      .def("wrench", [](const ThrusterModel& t, const std::vector<double>& f) {
        if (f.size() != t.size()) throw py::value_error("ThrusterModel.wrench: expected " + std::to_string(t.size()) + " thrusts");
        return arr6(t.wrench(Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()))));
      }, "thrusts"_a,
           numpy_doc("The body wrench of thrusts.", {{"thrusts", "list of float", "one per thruster (N)"}},
                     "tuple of 6 floats\n    (Fx, Fy, Fz, Mx, My, Mz)").c_str())
      .def("power_w", [](const ThrusterModel& t, const std::vector<double>& f) {
        return t.power_w(Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size())));
      }, "thrusts"_a,
           numpy_doc("Thruster power k sum |F|^1.5 (hotel power excluded).", {{"thrusts", "list of float", "N"}},
                     "float\n    W").c_str())
      .def("__repr__", [](const ThrusterModel& t) {
        return "<ThrusterModel thrusters=" + std::to_string(t.size()) + " max_thrust_n=" + num(t.max_thrust_n(), 5) + ">";
      });
}

template <typename T>
py::array_t<double> column(const MonteCarloResult& r, T RunResult::*field) {
  std::vector<double> v;
  v.reserve(r.runs.size());
  for (const RunResult& x : r.runs) v.push_back(static_cast<double>(x.*field));
  return adopt(std::move(v));
}
template <typename T>
py::array_t<std::int64_t> int_column(const MonteCarloResult& r, T RunResult::*field) {
  std::vector<std::int64_t> v;
  v.reserve(r.runs.size());
  for (const RunResult& x : r.runs) v.push_back(static_cast<std::int64_t>(x.*field));
  return adopt(std::move(v));
}

py::array_t<double> points_view(const mapping::Points& p, py::handle owner) {
  return readonly_view<double>({static_cast<py::ssize_t>(p.rows()), 3}, p.data(), owner);
}

void define_results(py::module_& m) {
  registered<Incident>(m, "Incident")
      .def_property_readonly("kind", [](const Incident& i) { return std::string(to_string(i.kind)); }, "'near_miss' or 'contact'")
      .def_readonly("run", &Incident::run, "run index")
      .def_readonly("t_s", &Incident::t_s, "when the episode began (s)")
      .def_readonly("duration_s", &Incident::duration_s, "how long it lasted (s)")
      .def_property_readonly("position_m", [](const Incident& i) { return arr(i.position_m); },
                             "vehicle position at the closest approach (m)")
      .def_readonly("object", &Incident::object, "the object's name")
      .def_readonly("distance_m", &Incident::distance_m, "smallest hull-to-object distance of the episode (m; <= 0: contact)")
      .def("__repr__", [](const Incident& i) {
        return "<Incident " + std::string(to_string(i.kind)) + " run=" + std::to_string(i.run) + " object=" + quoted(i.object) +
               " t_s=" + num(i.t_s, 5) + " distance_m=" + num(i.distance_m, 4) + " position_m=" + xyz(i.position_m) + ">";
      });

  registered<ObjectOffset>(m, "ObjectOffset")
      .def(py::init([](const std::string& object, const Vec3& offset) { return ObjectOffset{object, vec(offset)}; }), "object"_a,
           "offset_m"_a,
           numpy_doc("An object offset.", {{"object", "str", "the object's name"}, {"offset_m", "(dx, dy, dz)", "m"}}).c_str())
      .def_readonly("object", &ObjectOffset::object, "the object's name")
      .def_property_readonly("offset_m", [](const ObjectOffset& o) { return arr(o.offset_m); }, "(dx, dy, dz) (m)")
      .def("__repr__", [](const ObjectOffset& o) { return "<ObjectOffset " + quoted(o.object) + " " + xyz(o.offset_m) + ">"; });

  registered<RunResult>(m, "RunResult")
      .def_property_readonly("outcome", [](const RunResult& r) { return std::string(to_string(r.outcome)); },
                             "'completed', 'timeout', 'collision' or 'diverged'")
      .def_readonly("run", &RunResult::run, "run index")
      .def_readonly("exec_time_s", &RunResult::exec_time_s, "simulated time until the run ended (s)")
      .def_readonly("min_clearance_m", &RunResult::min_clearance_m, "smallest hull-to-structure distance (m)")
      .def_readonly("min_clearance_object", &RunResult::min_clearance_object, "its object")
      .def_readonly("contacts", &RunResult::contacts, "contact episodes")
      .def_readonly("near_misses", &RunResult::near_misses, "near-miss episodes")
      .def_readonly("energy_j", &RunResult::energy_j, "thruster and hotel energy (J)")
      .def_readonly("distance_m", &RunResult::distance_m, "true path length travelled (m)")
      .def_readonly("rms_tracking_error_m", &RunResult::rms_tracking_error_m, "RMS of |true - reference position| (m)")
      .def_readonly("max_tracking_error_m", &RunResult::max_tracking_error_m, "its maximum (m)")
      .def_readonly("final_nav_error_m", &RunResult::final_nav_error_m, "|estimated - true position| at the end (m)")
      .def_property_readonly("final_position_m", [](const RunResult& r) { return arr(r.final_position_m); },
                             "true position at the end (m)")
      .def_readonly("steps", &RunResult::steps, "physics steps")
      .def_readonly("distance_queries", &RunResult::distance_queries, "primitive distance queries of the monitor")
      .def_readonly("incidents", &RunResult::incidents, "list of Incident, in order of beginning")
      .def_readonly("offsets", &RunResult::offsets, "list of ObjectOffset, one per perturbation")
      .def("__repr__", [](const RunResult& r) {
        return "<RunResult run=" + std::to_string(r.run) + " outcome=" + to_string(r.outcome) + " exec_time_s=" +
               num(r.exec_time_s, 5) + " min_clearance_m=" + num(r.min_clearance_m, 4) + " (" + r.min_clearance_object +
               ") contacts=" + std::to_string(r.contacts) + " near_misses=" + std::to_string(r.near_misses) +
               " energy_j=" + num(r.energy_j, 5) + " rms_tracking_error_m=" + num(r.rms_tracking_error_m, 3) + ">";
      });

  registered<History>(m, "History")
      .def_readonly("run", &History::run, "run index")
      .def_property_readonly("t_s", [](py::object self) {
        const auto& h = self.cast<const History&>();
        return readonly_view<double>({static_cast<py::ssize_t>(h.t_s.size())}, h.t_s.data(), self);
      }, "(N,) s")
      .def_property_readonly("position_m", [](py::object self) { return points_view(self.cast<const History&>().position_m, self); },
                             "(N, 3) true position, world (m)")
      .def_property_readonly("velocity_mps", [](py::object self) { return points_view(self.cast<const History&>().velocity_mps, self); },
                             "(N, 3) true velocity, world (m/s)")
      .def_property_readonly("attitude_rad", [](py::object self) { return points_view(self.cast<const History&>().attitude_rad, self); },
                             "(N, 3) roll, pitch, yaw (rad)")
      .def_property_readonly("estimated_position_m",
                             [](py::object self) { return points_view(self.cast<const History&>().estimated_position_m, self); },
                             "(N, 3) the controller's estimate (m)")
      .def_property_readonly("reference_position_m",
                             [](py::object self) { return points_view(self.cast<const History&>().reference_position_m, self); },
                             "(N, 3) the trajectory at t (m)")
      .def_property_readonly("current_mps", [](py::object self) { return points_view(self.cast<const History&>().current_mps, self); },
                             "(N, 3) water velocity, world (m/s)")
      .def_property_readonly("thrust_n", [](py::object self) {
        const auto& h = self.cast<const History&>();
        return readonly_view<double>({static_cast<py::ssize_t>(h.thrust_n.rows()), static_cast<py::ssize_t>(h.thrust_n.cols())},
                                     h.thrust_n.data(), self);
      }, "(N, thrusters) actual thrusts (N)")
      .def_property_readonly("clearance_m", [](py::object self) {
        const auto& h = self.cast<const History&>();
        return readonly_view<double>({static_cast<py::ssize_t>(h.clearance_m.size())}, h.clearance_m.data(), self);
      }, "(N,) smallest distance to any object (m)")
      .def("__len__", &History::size, "The number of rows.")
      .def("__repr__", [](const History& h) {
        return "<History run=" + std::to_string(h.run) + " rows=" + std::to_string(h.size()) +
               (h.size() ? " t_s=[0, " + num(h.t_s.back(), 5) + "]" : std::string()) + ">";
      });

  registered<MonteCarloResult>(m, "MonteCarloResult")
      .def_readonly("runs", &MonteCarloResult::runs, "list of RunResult, by run index (only finished runs when stopped)")
      .def_readonly("histories", &MonteCarloResult::histories, "list of History of the requested runs")
      .def_readonly("simulated_s", &MonteCarloResult::simulated_s, "sum of the runs' exec_time_s (s)")
      .def_readonly("wall_s", &MonteCarloResult::wall_s, "wall-clock time of the call (s)")
      .def_readonly("threads", &MonteCarloResult::threads, "worker threads used")
      .def_readonly("stopped", &MonteCarloResult::stopped, "stopped before every run finished")
      .def_property_readonly("real_time_factor", &MonteCarloResult::real_time_factor, "simulated_s / wall_s (all threads)")
      .def_property_readonly("incidents", &MonteCarloResult::incidents, "every run's incidents (list of Incident), by run")
      .def_property_readonly("run", [](const MonteCarloResult& r) { return int_column(r, &RunResult::run); }, "(N,) run indices")
      .def_property_readonly("outcome", [](const MonteCarloResult& r) {
        py::list names;
        for (const RunResult& x : r.runs) names.append(to_string(x.outcome));
        return py::module_::import("numpy").attr("array")(names, "dtype"_a = "U9");
      }, "(N,) str: 'completed', 'timeout', 'collision', 'diverged'")
      .def_property_readonly("collided", [](const MonteCarloResult& r) {
        py::array_t<bool> a(static_cast<py::ssize_t>(r.runs.size()));
        for (std::size_t i = 0; i < r.runs.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = r.runs[i].contacts > 0;
        return a;
      }, "(N,) bool: at least one contact")
      .def_property_readonly("exec_time_s", [](const MonteCarloResult& r) { return column(r, &RunResult::exec_time_s); }, "(N,) s")
      .def_property_readonly("min_clearance_m", [](const MonteCarloResult& r) { return column(r, &RunResult::min_clearance_m); },
                             "(N,) m")
      .def_property_readonly("contacts", [](const MonteCarloResult& r) { return int_column(r, &RunResult::contacts); }, "(N,) int")
      .def_property_readonly("near_misses", [](const MonteCarloResult& r) { return int_column(r, &RunResult::near_misses); },
                             "(N,) int")
      .def_property_readonly("energy_j", [](const MonteCarloResult& r) { return column(r, &RunResult::energy_j); }, "(N,) J")
      .def_property_readonly("distance_m", [](const MonteCarloResult& r) { return column(r, &RunResult::distance_m); }, "(N,) m")
      .def_property_readonly("rms_tracking_error_m",
                             [](const MonteCarloResult& r) { return column(r, &RunResult::rms_tracking_error_m); }, "(N,) m")
      .def_property_readonly("max_tracking_error_m",
                             [](const MonteCarloResult& r) { return column(r, &RunResult::max_tracking_error_m); }, "(N,) m")
      .def_property_readonly("final_nav_error_m", [](const MonteCarloResult& r) { return column(r, &RunResult::final_nav_error_m); },
                             "(N,) m")
      .def_property_readonly("distance_queries", [](const MonteCarloResult& r) { return int_column(r, &RunResult::distance_queries); },
                             "(N,) primitive distance queries of the monitor")
      .def("__len__", [](const MonteCarloResult& r) { return r.runs.size(); }, "The number of finished runs.")
      .def("__repr__", [](const MonteCarloResult& r) {
        std::size_t done = 0, collided = 0;
        for (const RunResult& x : r.runs) done += x.outcome == Outcome::Completed, collided += x.contacts > 0;
        return "<MonteCarloResult runs=" + std::to_string(r.runs.size()) + " completed=" + std::to_string(done) + " collided=" +
               std::to_string(collided) + " simulated_s=" + num(r.simulated_s, 6) + " wall_s=" + num(r.wall_s, 4) +
               " threads=" + std::to_string(r.threads) + " real_time_factor=" + num(r.real_time_factor(), 4) +
               (r.stopped ? " stopped" : "") + ">";
      });
}

void define_simulator(py::module_& m) {
  registered<Simulator>(m, "Simulator")
      .def(py::init<const mapping::Scene&, SimConfig>(), "scene"_a, py::arg_v("config", SimConfig{}, "SimConfig()"),
           py::call_guard<py::gil_scoped_release>(),
           numpy_doc("Build the shared collision shapes (Bullet, FCL) of the true scene.",
                     {{"scene", "Scene", "the true scene (never the occupancy map)"}, {"config", "SimConfig", "the configuration"}},
                     "", "ValueError\n    Naming the bad field, or a perturbed object missing from the scene.").c_str())
      .def_property_readonly("config", &Simulator::config, "the SimConfig (a copy)")
      .def_property_readonly("object_names", &Simulator::object_names, "the scene's object names")
      .def("run", [](const Simulator& s, const motion::Trajectory& t, std::uint64_t seed, std::uint64_t run_index,
                     const std::vector<int>& fix_actions) {
        py::gil_scoped_release release;
        return s.run(t, seed, run_index, fix_actions);
      }, "trajectory"_a, "seed"_a = 0, "run_index"_a = 0, "fix_actions"_a = std::vector<int>{},
           numpy_doc("Fly the trajectory once (the GIL is released).",
                     {{"trajectory", "Trajectory", "the refined trajectory"},
                      {"seed", "int", "experiment seed"},
                      {"run_index", "int", "the run's index: its random streams come from (seed, run_index)"},
                      {"fix_actions", "list of int", "action indices after whose end a position fix happens"}},
                     "RunResult", "ValueError\n    For an invalid trajectory or a fix action out of range.").c_str())
      .def("run_with_history", [](const Simulator& s, const motion::Trajectory& t, std::uint64_t seed, std::uint64_t run_index,
                                  const std::vector<int>& fix_actions) {
        History h;
        RunResult r;
        {
          py::gil_scoped_release release;
          r = s.run(t, seed, run_index, fix_actions, &h);
        }
        return py::make_tuple(std::move(r), std::move(h));
      }, "trajectory"_a, "seed"_a = 0, "run_index"_a = 0, "fix_actions"_a = std::vector<int>{},
           numpy_doc("Fly the trajectory once and record its History.",
                     {{"trajectory", "Trajectory", "the refined trajectory"},
                      {"seed", "int", "experiment seed"},
                      {"run_index", "int", "the run's index"},
                      {"fix_actions", "list of int", "action indices after whose end a position fix happens"}},
                     "tuple[RunResult, History]", "ValueError\n    As run().").c_str())
      .def("monte_carlo", [](const Simulator& s, const motion::Trajectory& t, std::size_t runs, std::uint64_t seed,
                             std::size_t threads, const std::vector<int>& fix_actions, const std::vector<std::size_t>& history_runs,
                             const std::optional<std::function<void(std::size_t, std::size_t)>>& progress) {
        MonteCarloOptions o;
        o.fix_actions = fix_actions;
        o.history_runs = history_runs;
        // Called from this thread: take the GIL, let Ctrl-C through, then the user's callback.
        o.progress = [&progress](std::size_t done, std::size_t total) {
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (progress) (*progress)(done, total);
        };
        py::gil_scoped_release release;
        return s.monte_carlo(t, runs, seed, threads, o);
      }, "trajectory"_a, "runs"_a, "seed"_a = 0, "threads"_a = 0, "fix_actions"_a = std::vector<int>{},
           "history_runs"_a = std::vector<std::size_t>{}, "progress"_a = py::none(),
           numpy_doc("Fly the trajectory `runs` times on a thread pool (the GIL is released); identical for any thread count.",
                     {{"trajectory", "Trajectory", "the refined trajectory"},
                      {"runs", "int", "number of runs (indices 0 .. runs-1)"},
                      {"seed", "int", "experiment seed"},
                      {"threads", "int", "worker threads (0: all cores)"},
                      {"fix_actions", "list of int", "as run()"},
                      {"history_runs", "list of int", "runs whose History is kept"},
                      {"progress", "callable or None", "called as progress(done, total) about every 0.1 s and at the end; "
                                                       "an exception it raises (KeyboardInterrupt) stops the runs"}},
                     "MonteCarloResult", "ValueError\n    For an invalid trajectory, fix action or history run.").c_str())
      .def("distances", [](const Simulator& s, const Vec3& position, const Vec3& rpy, const std::vector<ObjectOffset>& offsets) {
        const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX())).toRotationMatrix();
        return s.distances(vec(position), R, offsets);
      }, "position"_a, "attitude_rad"_a = Vec3{0, 0, 0}, "offsets"_a = std::vector<ObjectOffset>{},
           numpy_doc("The monitor's FCL distance from the hull to every object.",
                     {{"position", "(x, y, z)", "hull centre (m)"},
                      {"attitude_rad", "(roll, pitch, yaw)", "Z-Y-X Euler angles (rad)"},
                      {"offsets", "list of ObjectOffset", "object offsets (e.g. a RunResult's)"}},
                     "list of float\n    One per object_names entry (m; <= 0 in contact).").c_str())
      .def("__repr__", [](const Simulator& s) {
        return "<Simulator objects=" + std::to_string(s.object_names().size()) + " perturbations=" +
               std::to_string(s.config().perturbations.size()) + " step_s=" + num(s.config().options.step_s) + " cull=" +
               boolean(s.config().options.cull) + ">";
      });
}

}  // namespace

void declare_sim(py::module_& m) { declare_classes(m); }

void define_sim(py::module_& m) {
  define_vehicle(m);
  define_results(m);
  define_simulator(m);
}

}  // namespace riskplan::bindings
