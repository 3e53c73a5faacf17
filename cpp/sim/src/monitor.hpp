#pragma once
// The collision monitor of one run: FCL distances from the hull to each perturbed object, with
// broad-phase culling that keeps the minimum clearance and the incidents exact (see monitor.cpp),
// and the incident episodes.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/sim/simulator.hpp"

namespace riskplan::sim {

class Monitor {
 public:
  /// `offsets`: one per scene object (zero for unperturbed ones).
  Monitor(const Simulator::Impl& sim, std::vector<Eigen::Vector3d> offsets, std::size_t run);
  /// The hull at (position, rotation) at time t. `all`: query every object (the History's
  /// clearance). Returns the smallest distance among the objects queried (inf if none).
  double update(double t, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation, bool all = false);
  /// Closes the open episodes at the end of the run (their duration runs until t).
  void finish(double t);
  bool in_contact() const { return contacts_open_ > 0; }
  double min_clearance() const { return min_clearance_; }
  const std::string& min_clearance_object() const;
  std::size_t contacts() const { return contacts_; }
  std::size_t near_misses() const { return near_misses_; }
  std::vector<Incident>& incidents() { return incidents_; }
  std::size_t queries() const { return queries_; }

 private:
  struct ObjectState {
    bool known = false;  // a distance has been computed
    double distance = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    int near_episode = -1, contact_episode = -1;  // open incidents (index into incidents_)
  };
  void record(std::size_t object, double d, double t, const Eigen::Vector3d& position);

  const Simulator::Impl& sim_;
  std::vector<Eigen::Vector3d> offsets_;
  std::size_t run_;
  std::vector<ObjectState> state_;
  std::vector<Incident> incidents_;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  int min_object_ = -1;
  std::size_t contacts_ = 0, near_misses_ = 0, queries_ = 0;
  int contacts_open_ = 0;
};

}  // namespace riskplan::sim
