#include <Eigen/SparseLU>

#include "sparse_solve.hpp"

namespace riskplan::mdp::solver {

bool sparse_lu_solve(const SparseMatrix& a, Eigen::VectorXd& x, Eigen::VectorXd* y) {
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success) return false;
  x = lu.solve(Eigen::VectorXd(x));
  if (lu.info() != Eigen::Success) return false;
  if (y) *y = lu.solve(Eigen::VectorXd(*y));
  return true;
}

}  // namespace riskplan::mdp::solver
