#pragma once
/// @file
/// The simulator: flies one refined trajectory in the true scene (never the occupancy map) with a
/// double-precision Bullet rigid body per run, Fossen hydrodynamics applied in Bullet's pre-tick
/// callback, eight thrusters, a cascaded controller on the estimated state, an Ornstein-Uhlenbeck
/// current, dead-reckoning error and FCL collision monitoring against the perturbed structures;
/// and Monte Carlo over runs on a thread pool (results identical for any thread count).
///
/// Added mass (stable for a light vehicle; UUV Simulator's acceleration estimate is not): Bullet's
/// scalar mass is m_b = m + mean(m_A,lin) and its local inertia I + I_A (diagonal), with Bullet's
/// gyroscopic term on, so the rotational equation (I + I_A) w' + w x ((I + I_A) w) = T is exact.
/// For translation, in body axes and for a current constant in the world frame,
/// (m + m_A,i) dv_i/dt = F_i + [M_A (w x v_r) - w x (M_A v_r)]_i, so the external body forces
/// (thrust, damping, restoring, added Coriolis) are applied as F'_i = F_i m_b / (m + m_A,i); no
/// acceleration is estimated, hence no finite-difference instability. The Munk moment
/// -v_r x (M_A,lin v_r) is applied as a torque. docs/simulation.md derives it.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/types.hpp"
#include "riskplan/motion/trajectory.hpp"
#include "riskplan/sim/params.hpp"

namespace riskplan::sim {

/// How a run ended. Python: "completed", "timeout", "collision", "diverged".
enum class Outcome : std::uint8_t { Completed, Timeout, Collision, Diverged };
const char* to_string(Outcome o);

enum class IncidentKind : std::uint8_t { NearMiss, Contact };  ///< Python: "near_miss", "contact"
const char* to_string(IncidentKind k);

/// One incident episode with one object: a near miss is an episode below
/// SimOptions::warning_distance_m, a contact one at distance <= 0 (a contact lies inside a near
/// miss of the same object, and both are counted).
struct Incident {
  IncidentKind kind = IncidentKind::NearMiss;
  std::size_t run = 0;          ///< run index (Monte Carlo)
  double t_s = 0.0;             ///< when the episode began
  double duration_s = 0.0;      ///< how long it lasted (until the run ended, if it had not ended)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< vehicle (true) position at the closest approach
  std::string object;           ///< the scene object's name
  double distance_m = 0.0;      ///< smallest hull-to-object distance of the episode (<= 0: contact)
};

/// The offset a run applied to one perturbed object.
struct ObjectOffset {
  std::string object;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
};

/// What one run gives.
struct RunResult {
  Outcome outcome = Outcome::Timeout;
  std::size_t run = 0;             ///< run index
  double exec_time_s = 0.0;        ///< simulated time until the run ended
  double min_clearance_m = 0.0;    ///< smallest hull-to-structure distance (FCL; inf in an empty scene)
  std::string min_clearance_object;  ///< the object of min_clearance_m ("" in an empty scene)
  std::size_t contacts = 0;        ///< contact episodes
  std::size_t near_misses = 0;     ///< near-miss episodes
  double energy_j = 0.0;           ///< thruster plus hotel energy
  double distance_m = 0.0;         ///< true path length travelled
  double rms_tracking_error_m = 0.0;  ///< RMS over steps of |true position - reference position|
  double max_tracking_error_m = 0.0;
  double final_nav_error_m = 0.0;  ///< |estimated - true position| at the end
  Eigen::Vector3d final_position_m = Eigen::Vector3d::Zero();  ///< true position at the end
  std::size_t steps = 0;           ///< physics steps taken
  std::size_t distance_queries = 0;  ///< primitive distance queries of the monitor (what culling saves)
  std::vector<Incident> incidents;  ///< in order of beginning
  std::vector<ObjectOffset> offsets;  ///< one per SimConfig::perturbations entry, same order
};

/// The state of a run at SimOptions::history_rate_hz (and at the end); row i of every array is
/// one sample.
struct History {
  std::size_t run = 0;
  std::vector<double> t_s;
  mapping::Points position_m;            ///< true, world
  mapping::Points velocity_mps;          ///< true, world
  mapping::Points attitude_rad;          ///< roll, pitch, yaw (Z-Y-X Euler angles)
  mapping::Points estimated_position_m;  ///< what the controller saw
  mapping::Points reference_position_m;  ///< the trajectory at t
  mapping::Points current_mps;           ///< the water's velocity, world
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> thrust_n;  ///< (rows, thrusters)
  std::vector<double> clearance_m;       ///< smallest distance to any object (every object queried)
  std::size_t size() const { return t_s.size(); }
};

/// Monte Carlo settings besides the run count, seed and threads.
struct MonteCarloOptions {
  std::vector<int> fix_actions;            ///< as Simulator::run
  std::vector<std::size_t> history_runs;   ///< runs whose History is kept (indices < runs)
  /// Called from the calling thread (about every 0.1 s and once at the end) with (done, total);
  /// an exception thrown by it stops the workers and is rethrown by monte_carlo().
  std::function<void(std::size_t, std::size_t)> progress;
  /// Set to true (from anywhere) to stop after the runs in progress; the result then holds the
  /// runs done, `stopped` is true.
  const std::atomic<bool>* stop = nullptr;
};

/// N runs of one trajectory.
struct MonteCarloResult {
  std::vector<RunResult> runs;   ///< indexed by run (only the finished ones when stopped)
  std::vector<History> histories;  ///< for MonteCarloOptions::history_runs, in that order
  double simulated_s = 0.0;      ///< sum of exec_time_s
  double wall_s = 0.0;           ///< wall-clock time of the whole call
  std::size_t threads = 1;       ///< worker threads used
  bool stopped = false;
  /// simulated_s / wall_s (all threads together); per core: divide by threads.
  double real_time_factor() const { return wall_s > 0 ? simulated_s / wall_s : 0.0; }
  std::vector<Incident> incidents() const;  ///< every run's incidents, by run
};

/// A simulator for one true scene and configuration. Collision shapes (Bullet and FCL) are built
/// once here and shared read-only by the runs; each run builds its own Bullet world, so run() may
/// be called from several threads at once.
class Simulator {
 public:
  /// Validates `config` (std::invalid_argument naming the field) and checks that every perturbed
  /// object exists in the scene (std::invalid_argument naming SimConfig.perturbations[i].object).
  Simulator(const mapping::Scene& true_scene, SimConfig config);
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  const SimConfig& config() const;
  /// The scene's object names (as mapping::Scene::object_names()).
  const std::vector<std::string>& object_names() const;

  /// One run: the vehicle starts at rest on the trajectory's first sample (estimate = truth,
  /// heading = the first heading) and flies it until an end condition (see Outcome). The run's
  /// random streams (perturbation, current, navigation) come from (seed, run_index) by SplitMix64,
  /// so the result depends on nothing else. `fix_actions`: trajectory action indices after whose
  /// end a position fix happens. `history`: filled when given. Throws std::invalid_argument for a
  /// trajectory that fails validate() or has fewer than 2 samples, or a fix action out of range.
  RunResult run(const motion::Trajectory& trajectory, std::uint64_t seed, std::uint64_t run_index,
                const std::vector<int>& fix_actions = {}, History* history = nullptr) const;

  /// `runs` runs (indices 0..runs-1) on `threads` worker threads (0: hardware concurrency),
  /// identical for any thread count.
  MonteCarloResult monte_carlo(const motion::Trajectory& trajectory, std::size_t runs, std::uint64_t seed,
                               std::size_t threads = 0, const MonteCarloOptions& options = {}) const;

  /// The monitor's distance (FCL) from the hull at `position` with attitude `rotation` (body to
  /// world) to every object of the scene moved by `offsets` (unlisted objects stay put), one per
  /// object_names() entry. For tests and the independent check.
  std::vector<double> distances(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                                const std::vector<ObjectOffset>& offsets = {}) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }  ///< internals (src/simulator_impl.hpp), for VehicleSim

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace riskplan::sim
