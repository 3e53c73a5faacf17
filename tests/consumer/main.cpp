// Solves a PPDDL problem through the installed riskplan package and checks the risk-neutral
// expected cost against a value given on the command line; times a straight line and flies it in
// the simulator.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <riskplan/motion/timing.hpp>
#include <riskplan/ppddl/planner.hpp>
#include <riskplan/sim/simulator.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: consumer DOMAIN PROBLEM EXPECTED_COST\n";
    return 2;
  }
  try {
    auto planner = riskplan::ppddl::Planner::from_files({argv[1], argv[2]});
    const auto neutral = planner.solve(1.0);
    const auto averse = planner.solve(0.5);
    std::cout << "gamma 1: E[C] = " << neutral.expected_cost << ", plan:";
    for (const auto& a : neutral.plan) std::cout << ' ' << a;
    std::cout << "\ngamma 0.5: CE = " << averse.certainty_equivalent << ", E[C] = " << averse.expected_cost << '\n';
    // riskplan::motion links (FCL and OMPL through the package config): a timed straight line.
    const riskplan::motion::PathRun run{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6, 0, 0)}, {0}, {0.5}, {}, 0.0, -1};
    const auto tr = riskplan::motion::time_parameterize({run}, riskplan::motion::TimingOptions{}, {});
    if (std::abs(tr.length_m - 6.0) > 1e-9) {
      std::cerr << "consumer: trajectory length " << tr.length_m << " differs from 6\n";
      return 1;
    }
    // riskplan::sim links (Bullet through the package config): that line flown once in a scene with
    // a seafloor, which ends at the goal in about the nominal duration.
    riskplan::mapping::Scene scene;
    scene.add_seafloor(-20.0);
    const riskplan::sim::Simulator simulator(scene, riskplan::sim::SimConfig{});
    const auto flown = simulator.run(tr, 1, 0);
    if (flown.outcome != riskplan::sim::Outcome::Completed || flown.exec_time_s > tr.duration_s + 5.0) {
      std::cerr << "consumer: simulated run " << riskplan::sim::to_string(flown.outcome) << " after " << flown.exec_time_s
                << " s (nominal " << tr.duration_s << " s)\n";
      return 1;
    }
    const double expected = std::stod(argv[3]);
    if (!neutral.feasible || std::abs(neutral.expected_cost - expected) > 1e-6) {
      std::cerr << "consumer: expected cost " << neutral.expected_cost << " differs from " << expected << '\n';
      return 1;
    }
    // Risk aversion can only raise the certainty equivalent above the optimal expected cost.
    if (!averse.feasible || averse.certainty_equivalent < neutral.expected_cost - 1e-9) {
      std::cerr << "consumer: certainty equivalent below the risk-neutral optimum\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
