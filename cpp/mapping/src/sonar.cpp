// The multibeam sonar: per-ping ray fans, the nearest in-range return per beam, incidence-law
// dropouts and Gaussian range noise from a counter-keyed SplitMix64 stream per ping.
#include "riskplan/mapping/sonar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "parallel.hpp"

namespace riskplan::mapping {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double deg(double d) { return d * kPi / 180.0; }

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// SplitMix64 (Steele, Lea, Flood 2014): the same sequence on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() { return mix64(state_ += 0x9E3779B97F4A7C15ULL); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  std::uint64_t state_;
};

/// The stream of ping i: a function of (seed, i) only.
std::uint64_t ping_stream(std::uint64_t seed, std::uint64_t ping) {
  return mix64(mix64(seed ^ 0x6A09E667F3BCC909ULL) + ping * 0x9E3779B97F4A7C15ULL);
}

void check(bool ok, const char* field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(std::string("SonarModel.") + field + ": expected " + expected);
}

double spread(std::size_t i, std::size_t n, double total) {
  return n <= 1 ? 0.0 : -0.5 * total + total * static_cast<double>(i) / static_cast<double>(n - 1);
}

}  // namespace

void SonarModel::validate() const {
  check(std::isfinite(horizontal_fov_deg) && horizontal_fov_deg > 0.0 && horizontal_fov_deg < 360.0, "horizontal_fov_deg",
        "a value in (0, 360), got " + std::to_string(horizontal_fov_deg));
  check(std::isfinite(vertical_fov_deg) && vertical_fov_deg >= 0.0 && vertical_fov_deg < 180.0, "vertical_fov_deg",
        "a value in [0, 180), got " + std::to_string(vertical_fov_deg));
  check(beams >= 1 && beams <= 1'000'000, "beams", "1 to 1000000 beams, got " + std::to_string(beams));
  check(elevation_rays >= 1 && elevation_rays <= 10'000, "elevation_rays", "1 to 10000 rays, got " + std::to_string(elevation_rays));
  check(std::isfinite(min_range_m) && min_range_m >= 0.0, "min_range_m", ">= 0 m, got " + std::to_string(min_range_m));
  check(std::isfinite(max_range_m) && max_range_m > min_range_m, "max_range_m",
        "a finite range > min_range_m (" + std::to_string(min_range_m) + " m), got " + std::to_string(max_range_m));
  check(std::isfinite(range_noise_sigma_m) && range_noise_sigma_m >= 0.0, "range_noise_sigma_m",
        ">= 0 m, got " + std::to_string(range_noise_sigma_m));
  check(dropout_normal >= 0.0 && dropout_normal <= 1.0, "dropout_normal", "a probability in [0, 1], got " + std::to_string(dropout_normal));
  check(dropout_grazing >= 0.0 && dropout_grazing <= 1.0, "dropout_grazing",
        "a probability in [0, 1], got " + std::to_string(dropout_grazing));
  check(std::isfinite(dropout_exponent) && dropout_exponent > 0.0, "dropout_exponent", "> 0, got " + std::to_string(dropout_exponent));
  check(std::isfinite(ping_rate_hz) && ping_rate_hz > 0.0, "ping_rate_hz", "> 0 Hz, got " + std::to_string(ping_rate_hz));
}

Eigen::Vector3d SonarModel::beam_direction(std::size_t b) const {
  const double az = deg(spread(b, beams, horizontal_fov_deg));
  return {std::cos(az), std::sin(az), 0.0};
}

Eigen::Vector3d SonarModel::ray_direction(std::size_t b, std::size_t e) const {
  const double az = deg(spread(b, beams, horizontal_fov_deg));
  const double el = deg(spread(e, elevation_rays, vertical_fov_deg));
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

double SonarModel::dropout_probability(double incidence_rad) const {
  const double x = std::clamp(incidence_rad / (0.5 * kPi), 0.0, 1.0);
  return std::clamp(dropout_normal + (dropout_grazing - dropout_normal) * std::pow(x, dropout_exponent), 0.0, 1.0);
}

Eigen::Matrix3d sonar_rotation(double yaw_rad, double pitch_rad) {
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad), cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  Eigen::Matrix3d rz, ry;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  return rz * ry;
}

SonarScan sonar_survey(const Scene& scene, const SonarModel& sonar,
                       const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>>& poses,
                       std::uint64_t seed, std::size_t threads, const std::function<void()>& check) {
  sonar.validate();
  if (!poses.allFinite()) throw std::invalid_argument("sonar_survey: poses must be finite");
  const auto pings = static_cast<std::size_t>(poses.rows());
  const std::size_t beams = sonar.beams, elev = sonar.elevation_rays;
  SonarScan scan;
  scan.pings = pings;
  scan.beams = beams;
  scan.max_range_m = sonar.max_range_m;
  scan.min_range_m = sonar.min_range_m;
  scan.rays = pings * beams * elev;
  scan.poses = poses;
  scan.origins.resize(static_cast<Eigen::Index>(pings), 3);
  const auto rows = static_cast<Eigen::Index>(pings * beams);
  scan.endpoints.resize(rows, 3);
  scan.true_points.resize(rows, 3);
  scan.hit.assign(pings * beams, 0);
  scan.status.assign(pings * beams, static_cast<std::uint8_t>(BeamStatus::NoReturn));
  scan.incidence_rad.assign(pings * beams, kNaN);

  // Sensor-frame directions, computed once.
  std::vector<Eigen::Vector3d> ray_dirs(beams * elev), beam_dirs(beams);
  for (std::size_t b = 0; b < beams; ++b) {
    beam_dirs[b] = sonar.beam_direction(b);
    for (std::size_t e = 0; e < elev; ++e) ray_dirs[b * elev + e] = sonar.ray_direction(b, e);
  }
  scene.build();

  detail::parallel_for(pings, threads, 2, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const auto pr = static_cast<Eigen::Index>(p);
      const Eigen::Vector3d o = poses.row(pr).head<3>().transpose();
      const Eigen::Matrix3d rot = sonar_rotation(poses(pr, 3), poses(pr, 4));
      scan.origins.row(pr) = o.transpose();
      SplitMix64 rng(ping_stream(seed, p));
      for (std::size_t b = 0; b < beams; ++b) {
        // Three draws per beam whatever happens, so the stream layout is fixed.
        const double u_drop = rng.uniform();
        const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
        const double gauss = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);

        RayHit best;
        Eigen::Vector3d best_dir;
        bool blocked = false;
        for (std::size_t e = 0; e < elev; ++e) {
          const Eigen::Vector3d d = rot * ray_dirs[b * elev + e];
          const RayHit h = detail::raycast_unchecked(scene, o, d, sonar.max_range_m);
          if (!h.hit()) continue;
          if (h.distance < sonar.min_range_m) {
            blocked = true;
            continue;
          }
          if (h.distance < best.distance) {
            best = h;
            best_dir = d;
          }
        }
        const std::size_t i = p * beams + b;
        const auto row = static_cast<Eigen::Index>(i);
        const Eigen::Vector3d axis = rot * beam_dirs[b];
        BeamStatus status = BeamStatus::NoReturn;
        Eigen::Vector3d endpoint = o + sonar.max_range_m * axis;
        scan.true_points.row(row).setConstant(kNaN);
        if (best.hit()) {
          const double incidence = std::acos(std::min(1.0, std::abs(best.normal.dot(best_dir))));
          scan.true_points.row(row) = best.point.transpose();
          scan.incidence_rad[i] = incidence;
          const double range = best.distance + sonar.range_noise_sigma_m * gauss;
          if (u_drop < sonar.dropout_probability(incidence)) {
            status = BeamStatus::Dropout;
          } else if (range > sonar.max_range_m) {
            status = BeamStatus::Beyond;
          } else {
            status = BeamStatus::Hit;
            endpoint = o + range * (sonar.elevation_ambiguity ? axis : best_dir);
          }
        } else if (blocked) {
          status = BeamStatus::TooClose;
        }
        scan.status[i] = static_cast<std::uint8_t>(status);
        scan.hit[i] = status == BeamStatus::Hit ? 1 : 0;
        scan.endpoints.row(row) = endpoint.transpose();
      }
    }
  }, check);
  return scan;
}

Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> survey_poses(const PointsRef& path, double speed_mps,
                                                                       double ping_rate_hz, double pitch_rad) {
  if (path.rows() < 1) throw std::invalid_argument("survey_poses: path must have at least one point");
  if (!path.allFinite()) throw std::invalid_argument("survey_poses: path must be finite");
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) throw std::invalid_argument("survey_poses: speed must be finite and > 0");
  if (!(ping_rate_hz > 0.0) || !std::isfinite(ping_rate_hz))
    throw std::invalid_argument("survey_poses: ping_rate must be finite and > 0");
  if (!std::isfinite(pitch_rad)) throw std::invalid_argument("survey_poses: pitch must be finite");
  const auto segs = static_cast<std::size_t>(path.rows() - 1);
  std::vector<double> cum(segs + 1, 0.0), heading(segs, kNaN);
  for (std::size_t s = 0; s < segs; ++s) {
    const Eigen::Vector3d d = (path.row(static_cast<Eigen::Index>(s + 1)) - path.row(static_cast<Eigen::Index>(s))).transpose();
    cum[s + 1] = cum[s] + d.norm();
    if (d.head<2>().norm() > 1e-9 * std::max(1.0, d.norm())) heading[s] = std::atan2(d.y(), d.x());
  }
  // Vertical segments keep the previous heading; leading ones take the first defined heading.
  double last = kNaN;
  for (std::size_t s = 0; s < segs; ++s) {
    if (std::isnan(heading[s])) heading[s] = last;
    else last = heading[s];
  }
  double first = 0.0;
  for (std::size_t s = 0; s < segs; ++s)
    if (!std::isnan(heading[s])) {
      first = heading[s];
      break;
    }
  for (auto& h : heading)
    if (std::isnan(h)) h = first;

  const double step = speed_mps / ping_rate_hz;
  const double total = cum[segs];
  const auto count = static_cast<std::size_t>(std::floor(total / step * (1.0 + 1e-12))) + 1;
  if (count > 100'000'000) throw std::invalid_argument("survey_poses: more than 1e8 pings; raise speed or lower ping_rate");
  Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> out(static_cast<Eigen::Index>(count), 5);
  std::size_t s = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double at = std::min(total, static_cast<double>(k) * step);
    while (s + 1 < segs && cum[s + 1] <= at) ++s;
    Eigen::Vector3d pos = path.row(0).transpose();
    double yaw = 0.0;
    if (segs > 0) {
      const double len = cum[s + 1] - cum[s];
      const double f = len > 0.0 ? std::clamp((at - cum[s]) / len, 0.0, 1.0) : 0.0;
      pos = ((1.0 - f) * path.row(static_cast<Eigen::Index>(s)) + f * path.row(static_cast<Eigen::Index>(s + 1))).transpose();
      yaw = heading[s];
    }
    out.row(static_cast<Eigen::Index>(k)) << pos.x(), pos.y(), pos.z(), yaw, pitch_rad;
  }
  return out;
}

}  // namespace riskplan::mapping
