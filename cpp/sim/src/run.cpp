// One simulated run: the loop that ties the physics, the controller on the estimated state, the
// navigation error, the current and the collision monitor together, and records the result.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "controller.hpp"
#include "monitor.hpp"
#include "riskplan/sim/processes.hpp"
#include "riskplan/sim/simulator.hpp"
#include "riskplan/sim/vehicle.hpp"
#include "simulator_impl.hpp"

namespace riskplan::sim {
namespace {

/// The times at which the fix actions end (their last sample), sorted.
std::vector<double> fix_times(const motion::Trajectory& tr, const std::vector<int>& fix_actions) {
  std::vector<double> out;
  for (int a : fix_actions) {
    if (a < 0 || static_cast<std::size_t>(a) >= std::max<std::size_t>(tr.action_names.size(), 1) ||
        (tr.action_names.empty() && a != 0))
      throw std::invalid_argument("Simulator.run: fix action " + std::to_string(a) + " is not an action of the trajectory (" +
                                  std::to_string(tr.action_names.size()) + " actions)");
    double last = -1.0;
    for (std::size_t i = 0; i < tr.size(); ++i)
      if (tr.action[i] == a) last = tr.t[i];
    if (last >= 0) out.push_back(last);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::Vector3d rpy(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

template <typename M>
void put_row(M& m, Eigen::Index row, const Eigen::Vector3d& v) {
  if (m.rows() <= row) m.conservativeResize(std::max<Eigen::Index>(16, 2 * m.rows()), Eigen::NoChange);
  m.row(row) = v.transpose();
}

void record_history(History& h, double t, const VehicleSim& veh, const Eigen::Vector3d& estimate, const Reference& ref,
                    const Eigen::Vector3d& current, double clearance) {
  const auto row = static_cast<Eigen::Index>(h.t_s.size());
  h.t_s.push_back(t);
  put_row(h.position_m, row, veh.position());
  put_row(h.velocity_mps, row, veh.velocity());
  put_row(h.attitude_rad, row, rpy(veh.rotation()));
  put_row(h.estimated_position_m, row, estimate);
  put_row(h.reference_position_m, row, ref.position);
  put_row(h.current_mps, row, current);
  const auto n = veh.thrust_n().size();
  if (h.thrust_n.rows() <= row) h.thrust_n.conservativeResize(std::max<Eigen::Index>(16, 2 * h.thrust_n.rows()), n);
  h.thrust_n.row(row) = veh.thrust_n().transpose();
  h.clearance_m.push_back(clearance);
}

void trim_history(History& h) {
  const auto n = static_cast<Eigen::Index>(h.t_s.size());
  for (auto* m : {&h.position_m, &h.velocity_mps, &h.attitude_rad, &h.estimated_position_m, &h.reference_position_m,
                  &h.current_mps})
    m->conservativeResize(n, Eigen::NoChange);
  h.thrust_n.conservativeResize(n, Eigen::NoChange);
}

}  // namespace

RunResult Simulator::run(const motion::Trajectory& trajectory, std::uint64_t seed, std::uint64_t run_index,
                         const std::vector<int>& fix_actions, History* history) const {
  const Impl& s = *impl_;
  trajectory.validate();
  if (trajectory.size() < 2)
    throw std::invalid_argument("Simulator.run: the trajectory needs at least 2 samples, got " + std::to_string(trajectory.size()));
  const std::vector<double> fixes = fix_times(trajectory, fix_actions);
  const SimOptions& opt = s.config.options;
  const double dt = opt.step_s;

  RunResult result;
  result.run = static_cast<std::size_t>(run_index);
  // Perturbation of the listed objects.
  std::vector<Eigen::Vector3d> offsets(s.object_names.size(), Eigen::Vector3d::Zero());
  {
    std::mt19937_64 rng(stream_seed(seed, run_index, Stream::Perturbation));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (std::size_t i = 0; i < s.config.perturbations.size(); ++i) {
      const Perturbation& p = s.config.perturbations[i];
      const double r = p.radius_m * u01(rng), a = 2.0 * M_PI * u01(rng), dz = p.height_m * u01(rng);
      const Eigen::Vector3d off(r * std::cos(a), r * std::sin(a), dz);
      offsets[static_cast<std::size_t>(s.perturbed_objects[i])] += off;
      result.offsets.push_back({p.object, off});
    }
  }
  VehicleSim vehicle(*this, result.offsets);
  Monitor monitor(s, offsets, result.run);
  OuCurrent current(s.config.current, dt, stream_seed(seed, run_index, Stream::Current));
  NavigationError nav(s.config.navigation, stream_seed(seed, run_index, Stream::Navigation));
  ReferenceTrack track(trajectory);
  const int control_every = std::max(1, static_cast<int>(std::lround(1.0 / (s.config.controller.rate_hz * dt))));
  Controller controller(s.config.controller, s.config.vehicle, s.weight_n, s.buoyancy_n, control_every * dt);

  const Eigen::Vector3d start = trajectory.position.row(0).transpose();
  vehicle.reset(start, Eigen::Quaterniond(Eigen::AngleAxisd(trajectory.heading[0], Eigen::Vector3d::UnitZ())));
  const double t_end = track.end_time();
  const Eigen::Vector3d goal = track.end_position();
  const double timeout = t_end * opt.timeout_factor + opt.timeout_margin_s;
  const int history_every = std::max(1, static_cast<int>(std::lround(1.0 / (opt.history_rate_hz * dt))));
  if (history) {
    *history = History{};
    history->run = result.run;
  }

  Eigen::VectorXd demand = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.thrusters.size()));
  double scale = 1.0, sq_error = 0.0, energy = 0.0, distance = 0.0;
  std::size_t next_fix = 0;
  long steps = 0;
  Eigen::Vector3d position = start, estimate = start;
  Outcome outcome = Outcome::Timeout;
  const bool governed = s.config.controller.governor;
  double tau = 0.0, rate = 1.0;  // the reference time and its rate (ControllerParams.governor)
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!governed) tau = t;
    const Eigen::Matrix3d R = vehicle.rotation();
    estimate = position + nav.error();
    Reference ref = track.at(tau);
    if (governed) {
      rate = governor_rate(s.config.controller, ref, estimate);
      ref = scale_reference(ref, rate);
    }
    const double clearance = monitor.update(t, position, R, history && k % history_every == 0);
    if (history && k % history_every == 0) record_history(*history, t, vehicle, estimate, ref, current.value(), clearance);
    const double err = (position - ref.position).norm();
    if (k > 0) {
      // End conditions on the state at t (reached by the k-th step).
      if (monitor.in_contact() && opt.contact_ends_mission) {
        outcome = Outcome::Collision;
        break;
      }
      if (tau >= t_end && (estimate - goal).norm() <= opt.goal_tolerance_m) {
        outcome = Outcome::Completed;
        break;
      }
      if (t >= timeout) break;
    }
    sq_error += err * err;
    result.max_tracking_error_m = std::max(result.max_tracking_error_m, err);
    ++steps;

    if (k % control_every == 0) {
      Estimate e{estimate, vehicle.velocity() + nav.velocity_noise(), R, R.transpose() * vehicle.angular_velocity()};
      s.thrusters.allocate(controller.wrench(e, ref, scale < 1.0), demand, &scale);
    }
    vehicle.set_current(current.value());
    vehicle.set_structures_far(monitor.lower_bound() > 0.25);
    vehicle.step(demand);
    current.step();
    const Eigen::Vector3d next = vehicle.position();
    const Eigen::Vector3d velocity = vehicle.velocity();
    if (!next.allFinite() || !velocity.allFinite() || !vehicle.angular_velocity().allFinite() ||
        velocity.norm() > opt.max_speed_mps || (next - ref.position).norm() > opt.max_excursion_m) {
      outcome = Outcome::Diverged;
      result.exec_time_s = static_cast<double>(k + 1) * dt;
      break;
    }
    const Eigen::Vector3d dp = next - position;
    distance += dp.norm();
    nav.advance(dp);
    position = next;
    energy += vehicle.power_w() * dt;
    // Fixes at the end of their action on the reference's clock.
    const double tau_next = governed ? tau + rate * dt : t + dt;
    while (next_fix < fixes.size() && tau_next >= fixes[next_fix]) {
      nav.fix();
      ++next_fix;
    }
    if (governed) tau = tau_next;
  }
  const double t_final = outcome == Outcome::Diverged ? result.exec_time_s : vehicle.time_s();
  if (history) {
    if (history->t_s.empty() || history->t_s.back() < t_final) {
      // The last state (re-querying the monitor at the same pose changes none of its results).
      const double clearance = outcome == Outcome::Diverged ? std::numeric_limits<double>::quiet_NaN()
                                                            : monitor.update(t_final, position, vehicle.rotation(), true);
      record_history(*history, t_final, vehicle, estimate, track.at(governed ? tau : t_final), current.value(),
                     clearance);
    }
    trim_history(*history);
  }
  monitor.finish(t_final);
  result.outcome = outcome;
  result.exec_time_s = t_final;
  result.min_clearance_m = monitor.min_clearance();
  result.min_clearance_object = monitor.min_clearance_object();
  result.contacts = monitor.contacts();
  result.near_misses = monitor.near_misses();
  result.energy_j = energy;
  result.distance_m = distance;
  result.rms_tracking_error_m = steps > 0 ? std::sqrt(sq_error / static_cast<double>(steps)) : 0.0;
  result.final_nav_error_m = (estimate - position).norm();
  result.final_position_m = position;
  result.steps = static_cast<std::size_t>(std::lround(t_final / dt));
  result.distance_queries = monitor.queries();
  result.incidents = std::move(monitor.incidents());
  return result;
}

}  // namespace riskplan::sim
