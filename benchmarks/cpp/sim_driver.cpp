// Quick simulator driver: the real-time factor of riskplan::sim on a scene shaped like the
// default tank field (the structures of scenarios/tank_field.yaml as primitives at their poses,
// approximately) and one closed tour through it at 0.5 m/s with corners blended at 2 m, the small
// tank perturbed and a noisy current. benchmarks/sim_bench.py is the suite on the scenario's own
// trajectories; this is the C++ engineer's check of the per-step path.
//
//   sim_driver [--runs N] [--threads K] [--no-cull] [--seed S]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "riskplan/motion/timing.hpp"
#include "riskplan/sim/simulator.hpp"

using namespace riskplan;

namespace {

mapping::Scene tank_field_like() {
  mapping::Scene s;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  auto post = [&](double x, double y, double z0, double r, double h, const char* o) { s.add_cylinder({x, y, z0 + h / 2}, r, h, z, o); };
  post(20, 7, -19.5, 2.8, 1, "large_vertical_tank");
  post(20, 7, -19, 2.5, 12, "large_vertical_tank");
  s.add_cylinder({16.5, 7, -18}, 0.3, 2, Eigen::Vector3d::UnitX(), "large_vertical_tank");
  for (double dx : {-4.0, 4.0})
    for (double dy : {-4.0, 4.0}) post(dx, -20 + dy, -19, 0.4, 8, "platform");
  s.add_box({0, -20, -11.5}, {5, 5, 0.5}, 0, "platform");
  s.add_box({1, -19, -9.75}, {2, 1.5, 1.25}, 0, "platform");
  s.add_capsule({-3.5, 22, -18}, {3.5, 22, -18}, 1.5, "horizontal_tank_pair");
  s.add_capsule({-3.5, 18, -18}, {3.5, 18, -18}, 1.5, "horizontal_tank_pair");
  for (double dx : {-2.75, 2.75})
    for (double dy : {-2.75, 2.75}) post(-20 + dx, dy, -20, 1.5, 8, "vertical_tank_quad");
  s.add_box({-20, 0, -11.75}, {4.25, 4.25, 0.25}, 0, "vertical_tank_quad");
  post(-30, -10.5, -19.5, 2.8, 1, "large_vertical_tank_clone");
  post(-30, -10.5, -19, 2.5, 12, "large_vertical_tank_clone");
  post(-30, 0, -20, 1.2, 0.5, "small_vertical_tank");
  post(-30, 0, -19.75, 1.0, 7, "small_vertical_tank");
  s.add_box({10, 10, -18.8}, {3.03, 1.22, 1.3}, 0, "shipping_container");
  s.add_cylinder({-10, 15, -19}, 0.3, 6, Eigen::Vector3d::UnitY(), "rust_pipe");
  post(5, 5, -20, 0.29, 0.88, "oil_drum");
  s.add_seafloor(-20);
  return s;
}

motion::Trajectory tour() {
  motion::PathRun run;
  run.vertices = {{20, 0, -13},  {12, -5, -14}, {5, -8, -15},   {-8, -8, -16}, {-12, 6, -16}, {-25, 6, -16}, {-27, -4, -15},
                  {-36, -4, -15}, {-36, 5, -15}, {-26, 5, -15}, {-10, 10, -14}, {8, 4, -13},  {20, 0, -13}};
  run.segment_action.assign(run.vertices.size() - 1, 0);
  run.segment_speed_mps.assign(run.vertices.size() - 1, 0.5);
  motion::TimingOptions t;
  t.corner_radius_m = 2.0;
  motion::Trajectory tr = motion::time_parameterize({run}, t, {}, "tour");
  tr.action_names = {"tour"};
  return tr;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t runs = 16, threads = 1;
  std::uint64_t seed = 1;
  bool cull = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--threads" && i + 1 < argc) threads = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--no-cull") cull = false;
    else {
      std::fprintf(stderr, "usage: sim_driver [--runs N] [--threads K] [--no-cull] [--seed S]\n");
      return 2;
    }
  }
  const motion::Trajectory tr = tour();
  sim::SimConfig c;
  c.perturbations.push_back({"small_vertical_tank", 0.5, 1.0});
  c.current.sigma_mps = 0.05;
  c.options.cull = cull;
  const sim::Simulator simulator(tank_field_like(), c);
  const sim::MonteCarloResult r = simulator.monte_carlo(tr, runs, seed, threads);
  std::size_t steps = 0, queries = 0, completed = 0;
  for (const auto& x : r.runs) {
    steps += x.steps;
    queries += x.distance_queries;
    completed += x.outcome == sim::Outcome::Completed;
  }
  const double per_core = r.real_time_factor() / static_cast<double>(r.threads);
  std::printf("trajectory %.1f s, %.1f m; %zu runs (%zu completed) on %zu threads, cull %s\n", tr.duration_s, tr.length_m,
              r.runs.size(), completed, r.threads, cull ? "on" : "off");
  std::printf("simulated %.1f s in %.3f s wall: real-time factor %.0f (%.0f per thread), a 550 s mission in %.1f ms per "
              "thread; %.3f primitive distance queries per step\n",
              r.simulated_s, r.wall_s, r.real_time_factor(), per_core, 550.0 / per_core * 1e3,
              static_cast<double>(queries) / static_cast<double>(steps));
  return 0;
}
