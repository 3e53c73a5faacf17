#include <Eigen/IterativeLinearSolvers>
#include <utility>

#include "solve_common.hpp"
#include "sparse_solve.hpp"

namespace riskplan::mdp::solver {

namespace {

/// BiCGSTAB with iterative refinement (residual recomputed, correction solved) until the
/// residual is at the rounding level of the system. False if the solver makes no progress.
template <class It>
bool refined_solve(const SparseMatrix& a, It& it, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                   Eigen::VectorXd& x) {
  // Restarted in chunks of iterations while the residual keeps falling (a policy with
  // infinite utility gives an indefinite system on which BiCGSTAB does not converge).
  x = guess;
  double prev = kInf;
  bool converged = false;
  for (int chunk = 0; chunk < 40 && !converged; ++chunk) {
    Eigen::VectorXd next = it.solveWithGuess(rhs, x);
    if (!next.allFinite()) return false;
    const double err = it.error();
    if (!(err < prev)) return false;
    x = std::move(next);
    converged = it.info() == Eigen::Success;
    if (!converged && chunk >= 2 && !(err < 0.7 * prev)) return false;
    prev = err;
  }
  if (!converged) return false;
  for (int round = 0; round < 6; ++round) {
    const Eigen::VectorXd r = rhs - a * x;
    const double scale = rhs.lpNorm<Eigen::Infinity>() + x.lpNorm<Eigen::Infinity>();
    if (r.lpNorm<Eigen::Infinity>() <= 1e-15 * scale) break;
    const Eigen::VectorXd dx = it.solve(r);
    if (!dx.allFinite() || (it.info() != Eigen::Success && !(it.error() < 1e-3))) break;
    x += dx;
  }
  return true;
}

}  // namespace

bool bicgstab_solve(const SparseMatrix& a, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                    Eigen::VectorXd& x, Eigen::VectorXd* y) {
  Eigen::BiCGSTAB<SparseMatrix> it;
  it.setTolerance(1e-10);
  it.setMaxIterations(100);
  it.compute(a);
  if (it.info() != Eigen::Success) return false;
  if (!refined_solve(a, it, rhs, guess, x)) return false;
  const Eigen::Index n = a.rows();
  return !y || refined_solve(a, it, Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n), *y);
}

}  // namespace riskplan::mdp::solver
