// The thruster system: configuration matrix, curve inverse, allocation with saturation, power.
#include "riskplan/sim/thrusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace riskplan::sim {
namespace {
constexpr int kTable = 512;    // intervals of the inverse table on [0, v_max]
constexpr int kSearch = 4000;  // grid of the search for the curve's maximum
}  // namespace

ThrusterModel::ThrusterModel(const ThrusterParams& params) : params_(params) {
  params_.validate();
  const auto n = static_cast<Eigen::Index>(params_.layout.size());
  matrix_.resize(6, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Thruster& t = params_.layout[static_cast<std::size_t>(j)];
    matrix_.col(j).head<3>() = t.direction;
    matrix_.col(j).tail<3>() = t.position_m.cross(t.direction);
  }
  const Eigen::Matrix<double, 6, 6> gram = matrix_ * matrix_.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(gram);
  if (eig.eigenvalues().minCoeff() <= 1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff()))
    throw std::invalid_argument("ThrusterParams.layout: the " + std::to_string(n) +
                                " thrusters cannot produce every body wrench (configuration matrix of rank < 6)");
  pinv_ = matrix_.transpose() * gram.inverse();

  // The curve's maximum on [0, 1]: grid search, then bisection on F' inside the best cell.
  double best = 0.0, best_v = 0.0;
  for (int i = 1; i <= kSearch; ++i) {
    const double v = static_cast<double>(i) / kSearch, f = thrust(v);
    if (f > best) best = f, best_v = v;
  }
  if (best_v < 1.0) {
    double lo = std::max(0.0, best_v - 1.0 / kSearch), hi = std::min(1.0, best_v + 1.0 / kSearch);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (curve_derivative(mid) > 0 ? lo : hi) = mid;
    }
    best_v = 0.5 * (lo + hi);
    best = thrust(best_v);
  }
  v_max_ = best_v;
  max_thrust_ = best;
  table_thrust_.resize(kTable + 1);
  for (int i = 0; i <= kTable; ++i) {
    table_thrust_[static_cast<std::size_t>(i)] = thrust(v_max_ * i / kTable);
    if (i > 0 && !(table_thrust_[static_cast<std::size_t>(i)] > table_thrust_[static_cast<std::size_t>(i - 1)]))
      throw std::invalid_argument("ThrusterParams.curve_coefficients: the thrust curve is not increasing from 0 to its "
                                  "maximum (at V = " + std::to_string(v_max_) + ")");
  }
}

double ThrusterModel::thrust(double command) const {
  const double v = std::clamp(command, -1.0, 1.0), v2 = v * v;
  double sum = 0.0;
  for (auto it = params_.curve_coefficients.rbegin(); it != params_.curve_coefficients.rend(); ++it) sum = sum * v2 + *it;
  return sum * v;
}

double ThrusterModel::curve_derivative(double v) const {
  const double v2 = v * v;
  double sum = 0.0;
  for (std::size_t k = params_.curve_coefficients.size(); k-- > 0;) sum = sum * v2 + (2.0 * k + 1.0) * params_.curve_coefficients[k];
  return sum;
}

double ThrusterModel::command(double thrust_n) const {
  const double sign = thrust_n < 0 ? -1.0 : 1.0, f = std::min(std::abs(thrust_n), max_thrust_);
  if (f >= max_thrust_) return sign * v_max_;
  const auto it = std::upper_bound(table_thrust_.begin(), table_thrust_.end(), f);
  const auto i = std::max<std::ptrdiff_t>(1, it - table_thrust_.begin());
  const double f0 = table_thrust_[static_cast<std::size_t>(i - 1)], f1 = table_thrust_[static_cast<std::size_t>(i)];
  double lo = v_max_ * static_cast<double>(i - 1) / kTable, hi = v_max_ * static_cast<double>(i) / kTable;
  double v = lo + (hi - lo) * (f - f0) / (f1 - f0);
  // Newton inside the monotone bracket [lo, hi] (bisection if a step leaves it).
  for (int k = 0; k < 20; ++k) {
    const double r = thrust(v) - f;
    if (std::abs(r) < 1e-11) break;
    (r > 0 ? hi : lo) = v;
    const double d = curve_derivative(v);
    double next = d > 0 ? v - r / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    v = next;
  }
  return sign * v;
}

void ThrusterModel::allocate(const Vector6d& wrench, Eigen::Ref<Eigen::VectorXd> out, double* scale) const {
  out.noalias() = pinv_ * wrench;
  const double peak = out.cwiseAbs().maxCoeff();
  double s = 1.0;
  if (peak > max_thrust_) {
    s = max_thrust_ / peak;
    out *= s;
  }
  if (scale) *scale = s;
}

Eigen::VectorXd ThrusterModel::allocate(const Vector6d& wrench, double* scale) const {
  Eigen::VectorXd out(size());
  allocate(wrench, out, scale);
  return out;
}

double ThrusterModel::power_w(const Eigen::Ref<const Eigen::VectorXd>& thrusts) const {
  double p = 0.0;
  for (Eigen::Index j = 0; j < thrusts.size(); ++j) {
    const double a = std::abs(thrusts[j]);
    p += a * std::sqrt(a);
  }
  return params_.power_coefficient * p;
}

}  // namespace riskplan::sim
