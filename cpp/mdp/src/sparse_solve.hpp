#pragma once
// Sparse linear solves of the policy evaluations (internal), each in a translation unit of its
// own: Eigen's SparseLU and BiCGSTAB are the solver's heaviest templates to compile.

#include <Eigen/SparseCore>

namespace riskplan::mdp::solver {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// Solves a x' = x (and a y' = y) in place by a sparse LU (COLAMD ordering). False when the
/// factorization or the first solve fails.
bool sparse_lu_solve(const SparseMatrix& a, Eigen::VectorXd& x, Eigen::VectorXd* y);

/// Solves a x = rhs by BiCGSTAB (tolerance 1e-10, 100 iterations per restart) from @p guess, with
/// iterative refinement; with @p y, also a y = 1 from 1. False when the solver makes no progress.
bool bicgstab_solve(const SparseMatrix& a, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                    Eigen::VectorXd& x, Eigen::VectorXd* y);

}  // namespace riskplan::mdp::solver
