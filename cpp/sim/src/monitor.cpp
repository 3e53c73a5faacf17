// Collision monitoring with exact broad-phase culling, per primitive. The hull-to-primitive
// distance is 1-Lipschitz in the displacement of the hull's points; over one step a hull point at
// body position b moves by at most |dp| + |b| |R_prev - R| = |dp| + r sqrt(3 - tr(R_prev^T R))
// (r: the hull's half diagonal), so the odometer M summing that bound over steps gives the lower
// bound d_k - (M - M_k) on the distance since the last exact query k. A primitive is skipped while it
// stays
// above both the warning distance and the run's current minimum clearance: an object's distance is
// then exact whenever it is below that threshold, and above it whenever it is not, so neither the
// minimum nor any incident can differ from querying everything at every step. Inside an open
// near-miss episode a part is also skipped while its bound stays above the episode's smallest
// distance and its upper bound (last distance plus the odometer since) below the warning distance:
// the episode can then neither gain a new minimum nor end through that part.
#include "monitor.hpp"

#include <algorithm>
#include <cmath>

#include "simulator_impl.hpp"

namespace riskplan::sim {

Monitor::Monitor(const Simulator::Impl& sim, std::vector<Eigen::Vector3d> offsets, std::size_t run)
    : sim_(sim), offsets_(std::move(offsets)), run_(run), state_(sim.object_names.size()), parts_(sim.parts.size()) {}

const std::string& Monitor::min_clearance_object() const {
  static const std::string none;
  return min_object_ < 0 ? none : sim_.object_names[static_cast<std::size_t>(min_object_)];
}

double Monitor::update(double t, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation, bool all) {
  const SimOptions& o = sim_.config.options;
  const bool cull = o.cull && !all;
  fcl::Transform3d hull = fcl::Transform3d::Identity();
  hull.linear() = rotation;
  hull.translation() = position;
  if (started_) {
    const double trace = (last_rotation_.array() * rotation.array()).sum();  // tr(R_prev^T R)
    odometer_ += (position - last_position_).norm() + sim_.hull_radius * std::sqrt(std::max(0.0, 3.0 - trace));
  }
  started_ = true;
  last_position_ = position;
  last_rotation_ = rotation;
  double step_min = std::numeric_limits<double>::infinity();
  lower_bound_ = std::numeric_limits<double>::infinity();
  // Fast path: when every primitive's bound clears the threshold (which can only fall during the
  // step), only the seafloor needs looking at.
  const bool skip_parts = cull && min_key_ - odometer_ > std::max(o.warning_distance_m, min_clearance_);
  if (skip_parts) lower_bound_ = min_key_ - odometer_;
  double min_key = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < state_.size(); ++k) {
    if (skip_parts && static_cast<int>(k) != sim_.seafloor_object) continue;
    double d = std::numeric_limits<double>::infinity();
    bool inside = false;  // a skipped part is known to be within the warning distance
    if (static_cast<int>(k) == sim_.seafloor_object) {
      d = sim_.seafloor_distance(position, rotation);
      lower_bound_ = std::min(lower_bound_, d);
    } else {
      bool queried = false;
      const double threshold = std::max(o.warning_distance_m, min_clearance_);
      // Inside an open near-miss episode (no contact), the floor a part's bound must clear: the
      // episode's smallest distance (which bounds the run's minimum too) and zero.
      const ObjectState& os = state_[k];
      const double floor = os.near_episode >= 0 && os.contact_episode < 0
                               ? std::max(incidents_[static_cast<std::size_t>(os.near_episode)].distance_m, 0.0)
                               : std::numeric_limits<double>::infinity();
      for (int index : sim_.object_parts[k]) {
        PartState& s = parts_[static_cast<std::size_t>(index)];
        if (cull && s.known) {
          const double bound = s.key - odometer_;
          // Far: neither an incident nor the minimum can come from this part.
          // In an episode: it can neither lower the episode's minimum nor have left the warning
          // distance (an upper bound, the same odometer), so the episode goes on without it.
          const bool far = bound > threshold;
          const bool held = !far && bound > floor && s.dist + (odometer_ - s.odo) < o.warning_distance_m;
          if (far || held) {
            inside = inside || held;
            lower_bound_ = std::min(lower_bound_, bound);
            min_key = std::min(min_key, s.key);
            continue;
          }
        }
        const double dp = sim_.part_distance(sim_.parts[static_cast<std::size_t>(index)], offsets_[k], hull);
        ++queries_;
        s.known = true;
        s.key = dp + odometer_;
        s.dist = dp;
        s.odo = odometer_;
        min_key = std::min(min_key, s.key);
        d = std::min(d, dp);
        lower_bound_ = std::min(lower_bound_, dp);
        queried = true;
      }
      if (!queried) continue;
    }
    step_min = std::min(step_min, d);
    record(k, d, t, position, inside);
  }
  if (!skip_parts) min_key_ = min_key;
  return step_min;
}

void Monitor::record(std::size_t k, double d, double t, const Eigen::Vector3d& position, bool inside) {
  ObjectState& s = state_[k];
  const SimOptions& o = sim_.config.options;
  if (d < min_clearance_) {
    min_clearance_ = d;
    min_object_ = static_cast<int>(k);
  }
  auto episode = [&](int& open, bool inside, IncidentKind kind, std::size_t& count) {
    if (inside) {
      if (open < 0) {
        Incident inc;
        inc.kind = kind;
        inc.run = run_;
        inc.t_s = t;
        inc.object = sim_.object_names[k];
        inc.distance_m = d;
        inc.position_m = position;
        incidents_.push_back(std::move(inc));
        open = static_cast<int>(incidents_.size() - 1);
        ++count;
        if (kind == IncidentKind::Contact) ++contacts_open_;
      } else {
        Incident& inc = incidents_[static_cast<std::size_t>(open)];
        if (d < inc.distance_m) {
          inc.distance_m = d;
          inc.position_m = position;
        }
      }
    } else if (open >= 0) {
      Incident& inc = incidents_[static_cast<std::size_t>(open)];
      inc.duration_s = t - inc.t_s;
      if (kind == IncidentKind::Contact) --contacts_open_;
      open = -1;
    }
  };
  episode(s.near_episode, inside || d < o.warning_distance_m, IncidentKind::NearMiss, near_misses_);
  episode(s.contact_episode, d <= 0.0, IncidentKind::Contact, contacts_);
}

void Monitor::finish(double t) {
  for (ObjectState& s : state_)
    for (int* open : {&s.near_episode, &s.contact_episode})
      if (*open >= 0) {
        incidents_[static_cast<std::size_t>(*open)].duration_s = t - incidents_[static_cast<std::size_t>(*open)].t_s;
        *open = -1;
      }
  contacts_open_ = 0;
}

}  // namespace riskplan::sim
