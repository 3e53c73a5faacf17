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
  /// A lower bound, at the last update, on the distance from the hull to every structure (exact
  /// distances where queried, the culling bound elsewhere).
  double lower_bound() const { return lower_bound_; }
  double min_clearance() const { return min_clearance_; }
  const std::string& min_clearance_object() const;
  std::size_t contacts() const { return contacts_; }
  std::size_t near_misses() const { return near_misses_; }
  std::vector<Incident>& incidents() { return incidents_; }
  std::size_t queries() const { return queries_; }  ///< primitive distance queries

 private:
  struct PartState {
    bool known = false;  // a distance has been computed
    double key = 0.0;    // distance at the last query + the odometer then
    double dist = 0.0;   // distance at the last query
    double odo = 0.0;    // the odometer then
  };
  struct ObjectState {
    int near_episode = -1, contact_episode = -1;  // open incidents (index into incidents_)
  };
  /// `inside`: a skipped part is known to be within the warning distance.
  void record(std::size_t object, double d, double t, const Eigen::Vector3d& position, bool inside);

  const Simulator::Impl& sim_;
  std::vector<Eigen::Vector3d> offsets_;
  std::size_t run_;
  std::vector<ObjectState> state_;
  std::vector<PartState> parts_;
  // The hull's odometer: the sum over steps of |dp| + r |R_prev - R| bounds how far any hull point
  // has moved between two calls.
  double odometer_ = 0.0;
  double lower_bound_ = std::numeric_limits<double>::infinity();
  double min_key_ = -std::numeric_limits<double>::infinity();  // min over primitives of key (-inf: query all)
  bool started_ = false;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d last_rotation_ = Eigen::Matrix3d::Identity();
  std::vector<Incident> incidents_;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  int min_object_ = -1;
  std::size_t contacts_ = 0, near_misses_ = 0, queries_ = 0;
  int contacts_open_ = 0;
};

}  // namespace riskplan::sim
