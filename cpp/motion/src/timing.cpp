// LIPB-style corner blends and the speed profile (see timing.hpp).
#include "riskplan/motion/timing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace riskplan::motion {
namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

void positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("TimingOptions.") + name + ": expected a finite value > 0, got " + fmt(v));
}

// Quintic Bezier blend of a corner at V between directions u_in and u_out, with control points
// on the two lines (three on each), so its ends have the lines' tangent and zero curvature.
struct Blend {
  Eigen::Vector3d p[6];
  Blend(const Eigen::Vector3d& v, const Eigen::Vector3d& u_in, const Eigen::Vector3d& u_out, double d) {
    p[0] = v - d * u_in;
    p[1] = v - (2.0 / 3.0) * d * u_in;
    p[2] = v - (1.0 / 3.0) * d * u_in;
    p[3] = v + (1.0 / 3.0) * d * u_out;
    p[4] = v + (2.0 / 3.0) * d * u_out;
    p[5] = v + d * u_out;
  }
  // Value and first two derivatives at t (de Casteljau on the Bernstein form).
  void eval(double t, Eigen::Vector3d& x, Eigen::Vector3d& dx, Eigen::Vector3d& ddx) const {
    static const double binom5[6] = {1, 5, 10, 10, 5, 1};
    static const double binom4[5] = {1, 4, 6, 4, 1};
    static const double binom3[4] = {1, 3, 3, 1};
    const double s = 1.0 - t;
    x.setZero();
    dx.setZero();
    ddx.setZero();
    for (int i = 0; i <= 5; ++i) x += binom5[i] * std::pow(t, i) * std::pow(s, 5 - i) * p[i];
    for (int i = 0; i <= 4; ++i) dx += 5.0 * binom4[i] * std::pow(t, i) * std::pow(s, 4 - i) * (p[i + 1] - p[i]);
    for (int i = 0; i <= 3; ++i)
      ddx += 20.0 * binom3[i] * std::pow(t, i) * std::pow(s, 3 - i) * (p[i + 2] - 2.0 * p[i + 1] + p[i]);
  }
};

}  // namespace

void TimingOptions::validate() const {
  positive(max_speed_mps, "max_speed_mps");
  positive(cruise_speed_mps, "cruise_speed_mps");
  positive(slow_speed_mps, "slow_speed_mps");
  positive(max_accel_mps2, "max_accel_mps2");
  positive(sample_rate_hz, "sample_rate_hz");
  positive(profile_spacing_m, "profile_spacing_m");
  if (max_samples < 1) throw std::invalid_argument("TimingOptions.max_samples: expected at least 1, got 0");
  if (cruise_speed_mps > max_speed_mps)
    throw std::invalid_argument("TimingOptions.cruise_speed_mps: expected at most max_speed_mps (" + fmt(max_speed_mps) + "), got " +
                                fmt(cruise_speed_mps));
  if (slow_speed_mps > cruise_speed_mps)
    throw std::invalid_argument("TimingOptions.slow_speed_mps: expected at most cruise_speed_mps (" + fmt(cruise_speed_mps) + "), got " +
                                fmt(slow_speed_mps));
  if (!(free_clearance_m >= 0.0) || !std::isfinite(free_clearance_m))
    throw std::invalid_argument("TimingOptions.free_clearance_m: expected a finite value >= 0, got " + fmt(free_clearance_m));
  if (!(critical_clearance_m > free_clearance_m) || !std::isfinite(critical_clearance_m))
    throw std::invalid_argument("TimingOptions.critical_clearance_m: expected more than free_clearance_m (" + fmt(free_clearance_m) +
                                "), got " + fmt(critical_clearance_m));
  if (!(corner_radius_m >= 0.0) || !std::isfinite(corner_radius_m))
    throw std::invalid_argument("TimingOptions.corner_radius_m: expected a finite value >= 0, got " + fmt(corner_radius_m));
}

double TimingOptions::clearance_speed(double c) const {
  if (std::isnan(c)) return slow_speed_mps;
  const double f = std::clamp((c - free_clearance_m) / (critical_clearance_m - free_clearance_m), 0.0, 1.0);
  return slow_speed_mps + (cruise_speed_mps - slow_speed_mps) * f;
}

BlendedPath blend_run(const PathRun& run_in, const TimingOptions& o) {
  const std::size_t n_in = run_in.vertices.size();
  if (n_in == 0) throw std::invalid_argument("PathRun: no vertices");
  if (run_in.segment_action.size() != n_in - 1 || run_in.segment_speed_mps.size() != n_in - 1)
    throw std::invalid_argument("PathRun: segment_action and segment_speed_mps need one entry per segment (" + std::to_string(n_in - 1) +
                                "), got " + std::to_string(run_in.segment_action.size()) + " and " +
                                std::to_string(run_in.segment_speed_mps.size()));
  if (!run_in.corner_radius_m.empty() && run_in.corner_radius_m.size() != (n_in >= 2 ? n_in - 2 : 0))
    throw std::invalid_argument("PathRun: corner_radius_m needs one entry per interior vertex or none");
  for (const auto& v : run_in.vertices)
    if (!v.allFinite()) throw std::invalid_argument("PathRun: a vertex is not finite");
  for (double s : run_in.segment_speed_mps)
    if (!(s > 0.0)) throw std::invalid_argument("PathRun: segment speeds must be > 0, got " + fmt(s));
  // Drop zero-length segments (keeping the later segment's action).
  std::vector<Eigen::Vector3d> v{run_in.vertices[0]};
  std::vector<std::int32_t> act;
  std::vector<double> spd, rad;
  std::vector<std::size_t> orig_vertex{0};
  for (std::size_t i = 1; i < n_in; ++i) {
    if ((run_in.vertices[i] - v.back()).norm() < 1e-9) continue;
    v.push_back(run_in.vertices[i]);
    act.push_back(run_in.segment_action[i - 1]);
    spd.push_back(run_in.segment_speed_mps[i - 1]);
    orig_vertex.push_back(i);
  }
  const std::size_t n = v.size();
  BlendedPath out;
  out.blend_range.assign(n_in >= 2 ? n_in - 2 : 0, {1, 0});
  if (n == 1) {
    out.points.push_back(v[0]);
    out.tangents.push_back(Eigen::Vector3d::UnitX());
    out.s.push_back(0.0);
    out.curvature.push_back(0.0);
    out.action.push_back(run_in.segment_action.empty() ? run_in.hold_action : run_in.segment_action.back());
    out.speed_limit.push_back(0.0);
    return out;
  }
  std::vector<Eigen::Vector3d> u(n - 1);
  std::vector<double> len(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    len[i] = (v[i + 1] - v[i]).norm();
    u[i] = (v[i + 1] - v[i]) / len[i];
  }
  // Blend distance d at every vertex (0 at the ends); stop[i]: a sharp corner the vehicle stops at.
  std::vector<double> d(n, 0.0);
  std::vector<char> stop(n, 0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double r = run_in.corner_radius_m.empty() ? o.corner_radius_m : run_in.corner_radius_m[orig_vertex[i] - 1];
    const double turn = u[i - 1].dot(u[i]);
    if (turn > 1.0 - 1e-12) continue;  // straight through
    d[i] = std::min({r, 0.5 * len[i - 1], 0.5 * len[i]});
    // A reversal cannot be blended: the blend would stop dead at its apex (a cusp, where its
    // tangent and curvature are 0/0), so the vehicle stops there as at any sharp corner.
    if (d[i] <= 1e-9 || turn < -1.0 + 1e-12) {
      d[i] = 0.0;
      stop[i] = 1;
    }
  }
  const double sp = o.profile_spacing_m;
  auto push = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& t, double k, std::int32_t a, double lim) {
    if (!out.points.empty()) {
      const double ds = (p - out.points.back()).norm();
      if (ds < 1e-12) {  // same point (a stop corner or a straight-through vertex): keep the outgoing
        out.tangents.back() = t;  // direction, and the lower of the two limits, since the point now
        out.action.back() = a;    // starts the new action's intervals
        out.speed_limit.back() = std::min(out.speed_limit.back(), lim);
        return;
      }
      out.s.push_back(out.s.back() + ds);
    } else {
      out.s.push_back(0.0);
    }
    // Where the action (and so the segment's limit) changes, the first point of the new one also
    // keeps the old limit: every interval then respects the limit of the action it is labelled with.
    if (!out.points.empty() && out.action.back() != a) lim = std::min(lim, out.speed_limit.back());
    out.points.push_back(p);
    out.tangents.push_back(t);
    out.curvature.push_back(k);
    out.action.push_back(a);
    out.speed_limit.push_back(lim);
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // Straight part of segment i.
    const Eigen::Vector3d a = v[i] + d[i] * u[i], b = v[i + 1] - d[i + 1] * u[i];
    const double l = (b - a).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(l / sp)));
    for (int j = 0; j <= m; ++j) {
      if (j == 0 && i > 0 && d[i] > 0.0) continue;  // the blend's end already added it
      push(a + (b - a) * (static_cast<double>(j) / m), u[i], 0.0, act[i], spd[i]);
      if (j == 0 && stop[i]) out.speed_limit.back() = 0.0;
    }
    if (i + 2 < n && d[i + 1] > 0.0) {
      // Blend at vertex i + 1.
      const Blend bl(v[i + 1], u[i], u[i + 1], d[i + 1]);
      const double approx = 2.0 * d[i + 1];
      const int mb = std::max(16, static_cast<int>(std::ceil(approx / sp)));
      const std::size_t first = out.points.size() - 1;
      for (int j = 1; j <= mb; ++j) {
        const double t = static_cast<double>(j) / mb;
        Eigen::Vector3d x, dx, ddx;
        bl.eval(t, x, dx, ddx);
        const double nd = dx.norm();
        const double k = dx.cross(ddx).norm() / (nd * nd * nd);
        const bool incoming = t < 0.5;
        push(x, dx / nd, k, incoming ? act[i] : act[i + 1], incoming ? spd[i] : spd[i + 1]);
      }
      out.blend_range[orig_vertex[i + 1] - 1] = {first, out.points.size() - 1};
    }
  }
  out.speed_limit.front() = 0.0;
  out.speed_limit.back() = 0.0;
  return out;
}

Trajectory time_parameterize(const std::vector<PathRun>& runs, const TimingOptions& o, const ClearanceFn& clearance,
                             const std::string& plan_id) {
  o.validate();
  if (runs.empty()) throw std::invalid_argument("time_parameterize: no runs");
  // The profile: points with time, speed and acceleration; holds are intervals of zero length.
  struct Node {
    Eigen::Vector3d p, tangent;
    double t, v, a_next;  // a_next: acceleration on the interval to the next node
    std::int32_t action;
    bool stop_dir;        // use the chord direction on the interval to the next node
  };
  std::vector<Node> nodes;
  Trajectory tr;
  tr.plan_id = plan_id;
  tr.sample_rate_hz = o.sample_rate_hz;
  double t_now = 0.0, length = 0.0, min_c = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const PathRun& run = runs[r];
    if (!(run.hold_s >= 0.0) || !std::isfinite(run.hold_s)) throw std::invalid_argument("PathRun: hold_s must be finite and >= 0");
    if (!nodes.empty() && (run.vertices.front() - nodes.back().p).norm() > 1e-6)
      throw std::invalid_argument("time_parameterize: run " + std::to_string(r) + " does not start where run " + std::to_string(r - 1) +
                                  " ends");
    double run_length = 0.0;
    for (std::size_t i = 0; i + 1 < run.vertices.size(); ++i) run_length += (run.vertices[i + 1] - run.vertices[i]).norm();
    if (!(run_length / o.profile_spacing_m <= static_cast<double>(o.max_samples)))
      throw std::invalid_argument("time_parameterize: run " + std::to_string(r) + " is " + fmt(run_length) +
                                  " m long: " + fmt(run_length / o.profile_spacing_m) + " speed-profile points at " +
                                  fmt(o.profile_spacing_m) + " m, more than TimingOptions.max_samples (" +
                                  std::to_string(o.max_samples) + ")");
    const BlendedPath bp = blend_run(run, o);
    const std::size_t m = bp.points.size();
    std::vector<double> lim = bp.speed_limit;
    std::vector<double> c(m, std::numeric_limits<double>::quiet_NaN());
    if (clearance) {
      Points pts(static_cast<Eigen::Index>(m), 3);
      for (std::size_t i = 0; i < m; ++i) pts.row(static_cast<Eigen::Index>(i)) = bp.points[i].transpose();
      c = clearance(pts);
      if (c.size() != m) throw std::invalid_argument("time_parameterize: the clearance function returned a wrong number of values");
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (!std::isnan(c[i])) min_c = std::min(min_c, c[i]);
      double v = std::min(lim[i], o.max_speed_mps);
      v = std::min(v, clearance ? o.clearance_speed(c[i]) : o.cruise_speed_mps);  // no field: open water
      if (bp.curvature[i] > 1e-12) v = std::min(v, std::sqrt(o.max_accel_mps2 / bp.curvature[i]));
      lim[i] = v;
    }
    // Forward and backward passes: v_{i+1}^2 <= v_i^2 + 2 a ds.
    std::vector<double> v(m, 0.0);
    for (std::size_t i = 1; i < m; ++i) {
      const double ds = bp.s[i] - bp.s[i - 1];
      v[i] = std::min(lim[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * o.max_accel_mps2 * ds));
    }
    v[m - 1] = 0.0;
    for (std::size_t i = m - 1; i-- > 0;) {
      const double ds = bp.s[i + 1] - bp.s[i];
      v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * o.max_accel_mps2 * ds));
    }
    length += m ? bp.s.back() : 0.0;
    const std::size_t base = nodes.size();
    for (std::size_t i = 0; i < m; ++i) {
      if (i == 0 && !nodes.empty()) {
        // The previous run's last node is this run's first point (at rest).
        nodes.back().action = bp.action[0];
        nodes.back().tangent = bp.tangents[0];
        continue;
      }
      nodes.push_back({bp.points[i], bp.tangents[i], t_now, v[i], 0.0, bp.action[i], false});
      if (i > 0) {
        Node& prev = nodes[nodes.size() - 2];
        const double ds = bp.s[i] - bp.s[i - 1];
        const double vs = prev.v + v[i];
        double dt;
        if (vs > 1e-9) {
          dt = 2.0 * ds / vs;
          prev.a_next = (v[i] * v[i] - prev.v * prev.v) / (2.0 * ds);
        } else {  // both ends at rest (a stop right after a stop): accelerate and brake
          dt = 2.0 * std::sqrt(ds / o.max_accel_mps2);
          prev.a_next = 0.0;
        }
        prev.stop_dir = prev.v < 1e-12 || v[i] < 1e-12;
        t_now += dt;
        nodes.back().t = t_now;
      }
    }
    (void)base;
    if (run.hold_s > 0.0) {
      Node h = nodes.back();
      h.action = run.hold_action >= 0 ? run.hold_action : h.action;
      nodes.back().action = h.action;
      t_now += run.hold_s;
      h.t = t_now;
      h.v = 0.0;
      nodes.push_back(h);
    }
  }
  tr.length_m = length;
  tr.duration_s = t_now;
  tr.min_clearance_m = std::isfinite(min_c) ? min_c : std::numeric_limits<double>::quiet_NaN();
  // Samples at i / rate, and the end.
  const double samples = t_now * o.sample_rate_hz + 2.0;
  if (!(samples <= static_cast<double>(o.max_samples)))
    throw std::invalid_argument("time_parameterize: the trajectory lasts " + fmt(t_now) + " s: " + fmt(samples) +
                                " samples at sample_rate_hz " + fmt(o.sample_rate_hz) + " Hz, more than "
                                "TimingOptions.max_samples (" + std::to_string(o.max_samples) + ")");
  std::vector<double> ts;
  ts.reserve(static_cast<std::size_t>(samples));
  const double dt = 1.0 / o.sample_rate_hz;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > t_now - 1e-9) break;
    ts.push_back(t);
  }
  ts.push_back(t_now);
  const std::size_t ns = ts.size();
  tr.t = ts;
  tr.position.resize(static_cast<Eigen::Index>(ns), 3);
  tr.velocity.resize(static_cast<Eigen::Index>(ns), 3);
  tr.heading.assign(ns, 0.0);
  tr.action.assign(ns, 0);
  std::size_t j = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    const double t = ts[k];
    while (j + 2 < nodes.size() && nodes[j + 1].t <= t) ++j;
    if (nodes.size() == 1) {
      tr.position.row(k) = nodes[0].p.transpose();
      tr.velocity.row(k).setZero();
      tr.action[k] = nodes[0].action;
      continue;
    }
    const Node& a = nodes[j];
    const Node& b = nodes[j + 1];
    const Eigen::Vector3d chord = b.p - a.p;
    const double ds = chord.norm();
    const double tau = std::clamp(t - a.t, 0.0, b.t - a.t);
    Eigen::Vector3d p, vel;
    if (ds < 1e-12) {  // a hold
      p = a.p;
      vel.setZero();
    } else {
      double s_loc, speed;
      if (a.v + b.v > 1e-9) {
        s_loc = a.v * tau + 0.5 * a.a_next * tau * tau;
        speed = a.v + a.a_next * tau;
      } else {  // rest to rest on one interval: accelerate for half the time, then brake
        const double half = 0.5 * (b.t - a.t);
        if (tau <= half) {
          s_loc = 0.5 * o.max_accel_mps2 * tau * tau;
          speed = o.max_accel_mps2 * tau;
        } else {
          const double r = (b.t - a.t) - tau;
          s_loc = ds - 0.5 * o.max_accel_mps2 * r * r;
          speed = o.max_accel_mps2 * r;
        }
      }
      const double f = std::clamp(s_loc / ds, 0.0, 1.0);
      p = a.p + f * chord;
      Eigen::Vector3d dir = a.stop_dir ? Eigen::Vector3d(chord / ds) : Eigen::Vector3d((1.0 - f) * a.tangent + f * b.tangent);
      const double dn = dir.norm();
      dir = dn > 1e-12 ? Eigen::Vector3d(dir / dn) : Eigen::Vector3d(chord / ds);
      vel = std::max(0.0, speed) * dir;
    }
    tr.position.row(k) = p.transpose();
    tr.velocity.row(k) = vel.transpose();
    tr.action[k] = (tau >= b.t - a.t - 1e-12 && k + 1 == ns) ? b.action : a.action;
  }
  // Heading: yaw of the horizontal velocity, held where the vehicle hovers or moves vertically.
  double h = 0.0;
  bool have = false;
  for (std::size_t k = 0; k < ns && !have; ++k)
    if (std::hypot(tr.velocity(k, 0), tr.velocity(k, 1)) > 1e-3) {
      h = std::atan2(tr.velocity(k, 1), tr.velocity(k, 0));
      have = true;
    }
  for (std::size_t k = 0; k < ns; ++k) {
    if (std::hypot(tr.velocity(k, 0), tr.velocity(k, 1)) > 1e-3) h = std::atan2(tr.velocity(k, 1), tr.velocity(k, 0));
    tr.heading[k] = h;
  }
  return tr;
}

}  // namespace riskplan::motion
