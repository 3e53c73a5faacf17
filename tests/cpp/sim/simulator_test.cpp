// Closed-loop runs: tracking, contacts and the monitor against an independent distance, culling,
// position fixes, divergence, determinism across thread counts, configuration errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "riskplan/motion/timing.hpp"
#include "riskplan/sim/simulator.hpp"

namespace riskplan::sim {
namespace {

motion::Trajectory straight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed, int actions = 1) {
  motion::TimingOptions t;
  t.max_speed_mps = t.cruise_speed_mps = speed;
  t.slow_speed_mps = speed;
  std::vector<motion::PathRun> runs;
  for (int k = 0; k < actions; ++k) {
    const Eigen::Vector3d p0 = a + (b - a) * k / actions, p1 = a + (b - a) * (k + 1) / actions;
    runs.push_back(motion::PathRun{{p0, p1}, {k}, {speed}, {}, 0.0, -1});
  }
  motion::Trajectory tr = motion::time_parameterize(runs, t, {}, "test");
  for (int k = 0; k < actions; ++k) tr.action_names.push_back("move-" + std::to_string(k));
  return tr;
}

SimConfig quiet() {
  SimConfig c;
  c.navigation = NavigationParams{};
  return c;
}

TEST(Simulator, StraightTrajectoryIsTrackedInAboutLengthOverSpeed) {
  mapping::Scene scene;
  scene.add_seafloor(-20.0);
  const Simulator sim(scene, quiet());
  const double length = 12.0, v = 0.5;
  const auto tr = straight({0, 0, -10}, {length, 0, -10}, v);
  History h;
  const RunResult r = sim.run(tr, 1, 0, {}, &h);
  EXPECT_EQ(r.outcome, Outcome::Completed);
  // The profile accelerates at 0.3 m/s^2: duration = L/v + v/a.
  EXPECT_NEAR(tr.duration_s, length / v + v / 0.3, 0.2);
  EXPECT_GE(r.exec_time_s, tr.duration_s);
  EXPECT_LT(r.exec_time_s, tr.duration_s + 3.0);
  EXPECT_LT(r.max_tracking_error_m, 0.25);
  EXPECT_LT(r.rms_tracking_error_m, 0.1);
  EXPECT_NEAR(r.distance_m, length, 0.5);
  EXPECT_GT(r.energy_j, sim.config().vehicle.thrusters.hotel_power_w * r.exec_time_s);
  EXPECT_EQ(r.min_clearance_object, "seafloor");
  EXPECT_NEAR(r.min_clearance_m, 10.0 - 0.127, 0.3);
  EXPECT_EQ(r.contacts, 0u);
  EXPECT_EQ(r.near_misses, 0u);
  ASSERT_GT(h.size(), 100u);
  EXPECT_EQ(h.t_s.back(), r.exec_time_s);
  EXPECT_EQ(h.thrust_n.cols(), 8);
  EXPECT_LT(std::abs(h.attitude_rad.col(2).maxCoeff()), 0.05);  // heading held at 0
}

// Time-indexed tracking (governor off) completes at the first step at or past the end time; the
// governor (on) never runs the reference ahead of the clock and, unhindered, barely slows it.
TEST(Simulator, UnhinderedStraightRunTakesTheNominalTime) {
  mapping::Scene scene;
  scene.add_seafloor(-20.0);
  const auto tr = straight({0, 0, -10}, {12, 0, -10}, 0.5);
  SimConfig off = quiet();
  off.controller.governor = false;
  const RunResult a = Simulator(scene, off).run(tr, 1, 0);
  ASSERT_EQ(a.outcome, Outcome::Completed);
  const double dt = off.options.step_s;
  EXPECT_NEAR(a.exec_time_s, std::ceil(tr.duration_s / dt - 1e-9) * dt, 1e-9);
  const RunResult b = Simulator(scene, quiet()).run(tr, 1, 0);
  ASSERT_EQ(b.outcome, Outcome::Completed);
  EXPECT_GE(b.exec_time_s, a.exec_time_s);
  EXPECT_LT(b.exec_time_s, tr.duration_s + 0.2);
}

/// Largest thrust of the T200 curve on [0, 1] (a fine grid; the curve's own maximum is at V = 1).
double max_thrust(const ThrusterParams& p) {
  double best = 0.0;
  for (int i = 0; i <= 10000; ++i) {
    const double v = i / 10000.0;
    double f = 0.0, pw = v;
    for (double c : p.curve_coefficients) {
      f += c * pw;
      pw *= v * v;
    }
    best = std::max(best, f);
  }
  return best;
}

// Against a head current of 0.4 m/s the vehicle commanded at 0.5 m/s can make only u_max - 0.4 over
// the ground, u_max the surge speed at which the four horizontal thrusters at full thrust (at 45
// degrees) balance the damping. With the governor the run then takes about L / (u_max - 0.4) and the
// reference waits: the lag settles near e0 + e1 (1 - rate), rate = (u_max - 0.4) / 0.5.
TEST(Simulator, GovernorMakesAHeadCurrentRunLateByTheSpeedDeficit) {
  mapping::Scene scene;
  scene.add_seafloor(-20.0);
  const double length = 20.0, v = 0.5, head = 0.4;
  const auto tr = straight({0, 0, -10}, {length, 0, -10}, v);
  SimConfig c = quiet();
  c.current.mean_mps = Eigen::Vector3d(-head, 0, 0);
  const VehicleParams& vp = c.vehicle;
  const double thrust = 4.0 * max_thrust(vp.thrusters) * std::cos(M_PI / 4);
  const double a = vp.quadratic_damping[0], b = vp.linear_damping[0];
  const double u_max = (-b + std::sqrt(b * b + 4 * a * thrust)) / (2 * a);
  const double ground = u_max - head;
  ASSERT_GT(ground, 0.2);
  ASSERT_LT(ground, v - 0.1);
  const RunResult r = Simulator(scene, c).run(tr, 1, 0);
  ASSERT_EQ(r.outcome, Outcome::Completed);
  const double predicted = length / ground;
  EXPECT_NEAR(r.exec_time_s, predicted, 0.05 * predicted);
  EXPECT_GT(r.exec_time_s, tr.duration_s + 0.5 * (predicted - tr.duration_s));
  const double lag = c.controller.governor_lag_start_m + c.controller.governor_lag_span_m * (1.0 - ground / v);
  EXPECT_LT(r.max_tracking_error_m, lag + 0.5);  // plus the sinking of the scaled-down heave and the nav error
  // Time-indexed, the reference runs away: the vehicle ends many metres behind it.
  c.controller.governor = false;
  const RunResult off = Simulator(scene, c).run(tr, 1, 0);
  EXPECT_GT(off.max_tracking_error_m, 0.5 * (v - ground) * tr.duration_s);
}

/// Smallest distance from samples (spacing <= h) on the hull's surface to `scene`.
double sampled_clearance(const mapping::Scene& scene, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& half, double h) {
  std::vector<Eigen::Vector3d> pts;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const int na = static_cast<int>(std::ceil(2 * half[a] / h)), nb = static_cast<int>(std::ceil(2 * half[b] / h));
    for (double side : {-1.0, 1.0})
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          Eigen::Vector3d q;
          q[axis] = side * half[axis];
          q[a] = -half[a] + 2 * half[a] * i / na;
          q[b] = -half[b] + 2 * half[b] * j / nb;
          pts.push_back(p + R * q);
        }
  }
  mapping::Points m(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  const auto d = scene.distance_batch(m, 1);
  return *std::min_element(d.begin(), d.end());
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A box below the path, 0.573 m under the hull, is lifted by dz uniform in [0, 1] m: lifted by
// much more than that the run ends in a contact, by much less it passes.
TEST(Simulator, ObstaclePerturbedOntoThePathGivesAContactAndTheMonitorAgreesWithSampledDistances) {
  mapping::Scene scene;
  scene.add_box({4, 0, -11.2}, {1.0, 1.0, 0.5}, 0.0, "block");
  SimConfig c = quiet();
  c.perturbations.push_back({"block", 0.0, 1.0});
  const Simulator sim(scene, c);
  const auto tr = straight({0, 0, -10}, {8, 0, -10}, 0.5);
  int hits = 0, passes = 0;
  bool checked = false;
  for (std::uint64_t run = 0; run < 24; ++run) {
    History h;
    const RunResult r = sim.run(tr, 5, run, {}, &h);
    ASSERT_EQ(r.offsets.size(), 1u);
    const double dz = r.offsets[0].offset_m.z();
    EXPECT_EQ(r.offsets[0].offset_m.head<2>().norm(), 0.0);
    if (dz > 0.75) {
      ++hits;
      EXPECT_EQ(r.outcome, Outcome::Collision) << dz;
      EXPECT_GE(r.contacts, 1u);
      EXPECT_LE(r.min_clearance_m, 0.0);
      EXPECT_EQ(r.min_clearance_object, "block");
      bool contact = false;
      for (const Incident& i : r.incidents) contact |= i.kind == IncidentKind::Contact && i.object == "block";
      EXPECT_TRUE(contact);
    } else if (dz < 0.4) {
      ++passes;
      EXPECT_EQ(r.outcome, Outcome::Completed) << dz;
      EXPECT_EQ(r.contacts, 0u);
      EXPECT_NEAR(r.min_clearance_m, 0.573 - dz, 0.1);
      EXPECT_EQ(r.near_misses, 1u);  // below the 1 m warning distance once
      if (!checked) {
        // The independent computation: the perturbed scene, distances from the hull's surface.
        mapping::Scene moved;
        moved.add_box(Eigen::Vector3d(4, 0, -11.2) + r.offsets[0].offset_m, {1.0, 1.0, 0.5}, 0.0, "block");
        const Eigen::Vector3d half = 0.5 * c.vehicle.hull_size_m;
        for (std::size_t i = 0; i < h.size(); i += 5) {
          const Eigen::Vector3d p = h.position_m.row(static_cast<Eigen::Index>(i)).transpose();
          const Eigen::Matrix3d R = rotation(h.attitude_rad.row(static_cast<Eigen::Index>(i)).transpose());
          const double sampled = sampled_clearance(moved, p, R, half, 0.02);
          EXPECT_GE(sampled, h.clearance_m[i] - 1e-5) << i;
          EXPECT_LE(sampled, h.clearance_m[i] + 0.015) << i;
          EXPECT_NEAR(sim.distances(p, R, r.offsets)[0], h.clearance_m[i], 1e-6);
        }
        checked = true;
      }
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(passes, 0);
  EXPECT_TRUE(checked);
}

void expect_same(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.exec_time_s, b.exec_time_s);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_EQ(a.min_clearance_object, b.min_clearance_object);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.near_misses, b.near_misses);
  EXPECT_EQ(a.energy_j, b.energy_j);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.rms_tracking_error_m, b.rms_tracking_error_m);
  EXPECT_EQ(a.max_tracking_error_m, b.max_tracking_error_m);
  EXPECT_EQ(a.final_nav_error_m, b.final_nav_error_m);
  EXPECT_EQ(a.final_position_m, b.final_position_m);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.incidents.size(), b.incidents.size());
  for (std::size_t i = 0; i < a.incidents.size(); ++i) {
    EXPECT_EQ(a.incidents[i].kind, b.incidents[i].kind);
    EXPECT_EQ(a.incidents[i].t_s, b.incidents[i].t_s);
    EXPECT_EQ(a.incidents[i].duration_s, b.incidents[i].duration_s);
    EXPECT_EQ(a.incidents[i].position_m, b.incidents[i].position_m);
    EXPECT_EQ(a.incidents[i].object, b.incidents[i].object);
    EXPECT_EQ(a.incidents[i].distance_m, b.incidents[i].distance_m);
  }
  ASSERT_EQ(a.offsets.size(), b.offsets.size());
  for (std::size_t i = 0; i < a.offsets.size(); ++i) EXPECT_EQ(a.offsets[i].offset_m, b.offsets[i].offset_m);
}

/// Three posts beside a diagonal path, two of them perturbed, a noisy current.
struct Field {
  mapping::Scene scene;
  SimConfig config;
  motion::Trajectory trajectory;
  Field() {
    scene.add_cylinder({2.0, 0.6, -10}, 0.3, 4.0, Eigen::Vector3d::UnitZ(), "post_a");
    scene.add_cylinder({4.0, 3.0, -10}, 0.3, 4.0, Eigen::Vector3d::UnitZ(), "post_b");
    scene.add_sphere({5.0, 6.5, -10}, 0.5, "ball");
    scene.add_capsule({9.0, 0.0, -12}, {9.0, 0.0, -6}, 0.4, "pipe");
    scene.add_seafloor(-14.0);
    config.perturbations = {{"post_a", 0.5, 1.0}, {"ball", 0.5, 1.0}};
    config.current.mean_mps = {0.05, 0.02, 0.0};
    config.current.sigma_mps = 0.05;
    config.current.correlation_time_s = 20.0;
    config.options.warning_distance_m = 1.2;
    trajectory = straight({0, 0, -10}, {6, 6, -10}, 0.5, 2);
  }
};

TEST(Simulator, ResultsAreIdenticalForAnyThreadCount) {
  const Field f;
  const Simulator sim(f.scene, f.config);
  MonteCarloOptions o;
  o.history_runs = {3};
  const MonteCarloResult one = sim.monte_carlo(f.trajectory, 6, 77, 1, o);
  ASSERT_EQ(one.runs.size(), 6u);
  std::size_t incidents = 0;
  for (const RunResult& r : one.runs) incidents += r.incidents.size();
  EXPECT_GT(incidents, 0u);  // the comparison covers incidents
  for (std::size_t threads : {2, 3}) {
    const MonteCarloResult many = sim.monte_carlo(f.trajectory, 6, 77, threads, o);
    EXPECT_EQ(many.threads, threads);
    ASSERT_EQ(many.runs.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) expect_same(one.runs[i], many.runs[i]);
    ASSERT_EQ(many.histories.size(), 1u);
    EXPECT_EQ(many.histories[0].position_m, one.histories[0].position_m);
    EXPECT_EQ(many.histories[0].clearance_m, one.histories[0].clearance_m);
  }
  // And run() alone gives the same as the pool.
  expect_same(sim.run(f.trajectory, 77, 4), one.runs[4]);
  EXPECT_NE(sim.run(f.trajectory, 78, 4).final_position_m, one.runs[4].final_position_m);
}

TEST(Simulator, CullingChangesNoClearanceOrIncident) {
  Field f;
  const Simulator culled(f.scene, f.config);
  f.config.options.cull = false;
  const Simulator full(f.scene, f.config);
  std::size_t q_culled = 0, q_full = 0;
  for (std::uint64_t run = 0; run < 4; ++run) {
    const RunResult a = culled.run(f.trajectory, 12, run), b = full.run(f.trajectory, 12, run);
    expect_same(a, b);
    q_culled += a.distance_queries;
    q_full += b.distance_queries;
  }
  EXPECT_LT(q_culled, q_full);
}

TEST(Simulator, CullingInsideALongNearMissChangesNothing) {
  // A corridor: one object of two walls, both within the 1 m warning distance of the whole
  // flight, so every run is one long near-miss episode, in which parts are skipped while they can
  // neither lower the episode's minimum nor have left the warning distance.
  mapping::Scene scene;
  scene.add_box({10.0, 0.9, -10.0}, {12.0, 0.05, 2.0}, 0.0, "corridor");
  scene.add_box({10.0, -1.15, -10.0}, {12.0, 0.05, 2.0}, 0.0, "corridor");
  SimConfig c;
  c.current.mean_mps = {0.0, 0.03, 0.0};
  c.current.sigma_mps = 0.02;
  const Simulator culled(scene, c);
  c.options.cull = false;
  const Simulator full(scene, c);
  const auto tr = straight({0, 0, -10}, {20, 0, -10}, 0.5);
  std::size_t q_culled = 0, q_full = 0;
  for (std::uint64_t run = 0; run < 3; ++run) {
    const RunResult a = culled.run(tr, 21, run), b = full.run(tr, 21, run);
    expect_same(a, b);
    EXPECT_GE(a.near_misses, 1u);
    EXPECT_GT(a.min_clearance_m, 0.0);
    EXPECT_LT(a.min_clearance_m, 1.0);
    q_culled += a.distance_queries;
    q_full += b.distance_queries;
  }
  // Without the in-episode rule both walls would be queried at every step.
  EXPECT_LT(2 * q_culled, q_full);
}

TEST(Simulator, PositionFixResetsTheNavigationError) {
  mapping::Scene scene;
  SimConfig c;
  c.navigation.heading_bias_sigma_rad = 0.05;
  c.navigation.random_walk_m_per_sqrt_m = 0.0;
  c.navigation.depth_sigma_m = 0.0;
  c.navigation.fix_sigma_m = 0.0;
  const Simulator sim(scene, c);
  const auto tr = straight({0, 0, -10}, {10, 0, -10}, 0.5, 2);
  const RunResult plain = sim.run(tr, 3, 0), fixed = sim.run(tr, 3, 0, {0});
  // With the fix at the end of the first half, only the second half's drift remains (about half).
  EXPECT_GT(plain.final_nav_error_m, 0.05);
  EXPECT_LT(fixed.final_nav_error_m, 0.7 * plain.final_nav_error_m);
  EXPECT_GT(fixed.final_nav_error_m, 0.3 * plain.final_nav_error_m);
  EXPECT_THROW(sim.run(tr, 3, 0, {2}), std::invalid_argument);
}

TEST(Simulator, DivergenceIsRecordedNotThrown) {
  mapping::Scene scene;
  SimConfig c;
  c.options.max_speed_mps = 0.1;  // the trajectory asks for 0.5 m/s: "absurd" by this limit
  const Simulator sim(scene, c);
  const RunResult r = sim.run(straight({0, 0, -10}, {10, 0, -10}, 0.5), 1, 0);
  EXPECT_EQ(r.outcome, Outcome::Diverged);
  EXPECT_GT(r.exec_time_s, 0.0);
  EXPECT_LT(r.exec_time_s, 10.0);
}

TEST(Simulator, AnUnstableVehicleDivergesAndIsRecorded) {
  // A vehicle of 1 g without added mass: the damping's explicit step (D dt / m far above 2)
  // blows the state up within a few steps; the run ends "diverged" with finite figures, no throw.
  mapping::Scene scene;
  SimConfig c;
  c.vehicle.mass_kg = 1e-3;
  c.vehicle.inertia_kgm2 = Eigen::Vector3d::Constant(1e-6);
  c.vehicle.added_mass.setZero();
  const Simulator sim(scene, c);
  const RunResult r = sim.run(straight({0, 0, -10}, {10, 0, -10}, 0.5), 1, 0);
  EXPECT_EQ(r.outcome, Outcome::Diverged);
  EXPECT_LT(r.exec_time_s, 5.0);
  EXPECT_TRUE(std::isfinite(r.distance_m));
  // Leaving the envelope around the reference is divergence too (here: any 1 mm off it).
  SimConfig tight;
  tight.options.max_excursion_m = 1e-3;
  const RunResult off = Simulator(scene, tight).run(straight({0, 0, -10}, {10, 0, -10}, 0.5), 1, 0);
  EXPECT_EQ(off.outcome, Outcome::Diverged);
  // The default envelope leaves the same run completed.
  EXPECT_EQ(Simulator(scene, SimConfig{}).run(straight({0, 0, -10}, {10, 0, -10}, 0.5), 1, 0).outcome, Outcome::Completed);
  tight.options.max_excursion_m = 0.0;
  EXPECT_THROW(tight.validate(), std::invalid_argument);
}

TEST(Simulator, StopFlagAndProgress) {
  const Field f;
  const Simulator sim(f.scene, f.config);
  std::atomic<bool> stop{true};
  MonteCarloOptions o;
  o.stop = &stop;
  const MonteCarloResult r = sim.monte_carlo(f.trajectory, 4, 1, 2, o);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.runs.empty());
  MonteCarloOptions p;
  std::size_t last = 0, calls = 0;
  p.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 2u);
    EXPECT_GE(done, last);
    last = done;
    ++calls;
  };
  const MonteCarloResult all = sim.monte_carlo(f.trajectory, 2, 1, 2, p);
  EXPECT_FALSE(all.stopped);
  EXPECT_EQ(last, 2u);
  EXPECT_GE(calls, 1u);
  EXPECT_GT(all.real_time_factor(), 0.0);
  MonteCarloOptions bad;
  bad.progress = [](std::size_t, std::size_t) { throw std::runtime_error("interrupted"); };
  EXPECT_THROW(sim.monte_carlo(f.trajectory, 2, 1, 1, bad), std::runtime_error);
}

TEST(Simulator, ConfigurationErrorsNameTheField) {
  mapping::Scene scene;
  scene.add_sphere({0, 0, 0}, 1.0, "rock");
  SimConfig c;
  c.perturbations.push_back({"tank", 0.5, 1.0});
  try {
    Simulator s(scene, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SimConfig.perturbations[0].object: no object 'tank'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rock"), std::string::npos) << e.what();
  }
  c = SimConfig{};
  c.vehicle.added_mass[4] = -1;
  try {
    Simulator s(scene, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SimConfig.vehicle: VehicleParams.added_mass[4]"), std::string::npos) << e.what();
  }
  c = SimConfig{};
  c.options.step_s = 0;
  EXPECT_THROW(Simulator(scene, c), std::invalid_argument);
  c = SimConfig{};
  c.controller.governor_min_rate = 1.5;
  try {
    Simulator s(scene, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SimConfig.controller: ControllerParams.governor_min_rate: expected at most 1"),
              std::string::npos) << e.what();
  }
  c = SimConfig{};
  c.controller.governor_lag_span_m = 0;
  EXPECT_THROW(Simulator(scene, c), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan::sim

namespace riskplan::sim {
namespace {

/// The surface of an axis-aligned box as a triangle mesh.
mapping::TriangleMesh box_mesh(const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  mapping::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

TEST(Simulator, MeshStructuresGiveTheDistancesOfTheSameSolid) {
  const Eigen::Vector3d c(4, 0, -11.2), h(1.0, 1.0, 0.5);
  mapping::Scene prim, mesh;
  prim.add_box(c, h, 0.0, "block");
  mesh.add_mesh(box_mesh(c, h), {}, 1.0, "block");
  SimConfig config;
  config.perturbations.push_back({"block", 0.0, 1.0});
  const Simulator a(prim, config), b(mesh, config);
  const std::vector<ObjectOffset> up = {{"block", {0.0, 0.0, 0.2}}};
  for (const Eigen::Vector3d p : {Eigen::Vector3d(4, 0, -10), Eigen::Vector3d(6, 1.5, -10.3), Eigen::Vector3d(2.2, -0.4, -11)}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
    EXPECT_NEAR(a.distances(p, R)[0], b.distances(p, R)[0], 1e-6);
    EXPECT_NEAR(a.distances(p, R, up)[0], b.distances(p, R, up)[0], 1e-6);
    EXPECT_GT(b.distances(p, R)[0], 0.0);
  }
  // Penetrating: the primitive gives a depth, the mesh reports touching (0).
  EXPECT_LT(a.distances({4, 0, -10.6}, Eigen::Matrix3d::Identity())[0], 0.0);
  EXPECT_EQ(b.distances({4, 0, -10.6}, Eigen::Matrix3d::Identity())[0], 0.0);
  // And a run over the raised mesh block ends in a contact, as over the primitive one.
  const auto tr = straight({0, 0, -10}, {8, 0, -10}, 0.5);
  for (std::uint64_t run = 0; run < 24; ++run) {
    const RunResult ra = a.run(tr, 5, run), rb = b.run(tr, 5, run);
    EXPECT_EQ(ra.outcome, rb.outcome) << run;
    EXPECT_EQ(ra.contacts > 0, rb.contacts > 0) << run;
    if (ra.contacts == 0) EXPECT_NEAR(ra.min_clearance_m, rb.min_clearance_m, 1e-6) << run;
  }
}

}  // namespace
}  // namespace riskplan::sim

namespace riskplan::sim {
namespace {

// With contacts not ending the mission, Bullet keeps the hull out of a wall across the path: the
// vehicle presses against it (a contact episode, a penetration of at most a few centimetres, as
// Bullet's contact margin allows) and never reaches the goal behind it.
TEST(Simulator, BulletResolvesContactWithAStructure) {
  mapping::Scene scene;
  scene.add_box({3.5, 0, -10}, {0.2, 3.0, 3.0}, 0.0, "wall");
  SimConfig c = quiet();
  c.options.contact_ends_mission = false;
  c.options.timeout_factor = 1.0;
  c.options.timeout_margin_s = 10.0;
  const Simulator sim(scene, c);
  const auto tr = straight({0, 0, -10}, {7, 0, -10}, 0.5);
  const RunResult r = sim.run(tr, 1, 0);
  EXPECT_EQ(r.outcome, Outcome::Timeout);
  EXPECT_GE(r.contacts, 1u);
  EXPECT_EQ(r.min_clearance_object, "wall");
  EXPECT_LE(r.min_clearance_m, 0.0);
  EXPECT_GT(r.min_clearance_m, -0.05);
  EXPECT_LT(r.final_position_m.x(), 3.3 - 0.2285 + 0.05);  // the hull's front stays at the wall's face
  EXPECT_GT(r.final_position_m.x(), 2.5);
}

}  // namespace
}  // namespace riskplan::sim
