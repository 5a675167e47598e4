// Marginal covariances of a chain-structured Ceres problem from its
// Jacobian, in O(N) instead of ceres::Covariance's sparse QR of the whole
// problem and one back-substitution per requested column.
//
// STRUCTURE. The free parameter blocks are split into N stages (a smoother
// node: lla, v, q, bg, ba) and a border of global blocks (the window's
// turn-on constants cg, ca; the constant-bias model's one bias pair). Every
// residual block may touch one stage, two consecutive stages, and the border;
// a coupling of stages further apart is an error (not a chain). J comes from
// Problem::Evaluate at the current values (loss functions applied, columns in
// the tangent space of each block's manifold): the covariance is
// (J^T J)^-1, what ceres::Covariance computes.
//
// FACTORIZATION (square-root information smoother). The rows of J are
// grouped by the first stage they touch; stage by stage, Householder QR of
// [rows carried from the previous stage; the stage's rows] over the columns
// [stage i | stage i+1 | border] gives the factor rows [R_ii R_i,i+1 R_ib]
// and the rows carried to stage i+1; the border's rows left at the end give
// R_bb. So J = Q R with R block upper bidiagonal plus a border column, and
// J^T J is never formed (its condition number is the square of J's; on a
// whole drive the normal equations lost positive definiteness).
//
// COVARIANCE RECOVERY (Sigma = R^-1 R^-T, Golub and Plemmons' recursion as
// in iSAM's covariance recovery), from the border and the last stage back:
//   Sigma_bb    = R_bb^-1 R_bb^-T,
//   Sigma_ib    = -R_ii^-1 (R_i,i+1 Sigma_i+1,b + R_ib Sigma_bb),
//   Sigma_i,i+1 = -R_ii^-1 (R_i,i+1 Sigma_i+1,i+1 + R_ib Sigma_b,i+1),
//   Sigma_ii    = R_ii^-1 (R_ii^-T - R_i,i+1 Sigma_i+1,i - R_ib Sigma_b,i).
// Cost O(N (n + n_b)^3) for stages of dimension n (15) and a border of n_b
// (6). Checked against ceres::Covariance in
// tests/estimation/chain_covariance_test.cc.
#ifndef BRIDGENAV_ESTIMATION_CHAIN_COVARIANCE_H_
#define BRIDGENAV_ESTIMATION_CHAIN_COVARIANCE_H_

#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

#include "core/status.h"

namespace bridgenav::estimation {

struct ChainCovariance {
  // Per stage, in the order of its blocks (tangent dimensions): Sigma_ii,
  // and Sigma_{i,i+1} for i < N - 1.
  std::vector<Eigen::MatrixXd> diagonal;
  std::vector<Eigen::MatrixXd> next;
};

// stages[i]: the parameter blocks of stage i; border: the global blocks.
// Constant blocks are skipped (their rows and columns are not in H). An
// error when a block is unknown to the problem, a residual couples stages
// that are not consecutive, or H is not positive definite.
StatusOr<ChainCovariance> ComputeChainCovariance(ceres::Problem* problem,
                                                 const std::vector<std::vector<double*>>& stages,
                                                 const std::vector<double*>& border);

}  // namespace bridgenav::estimation

#endif  // BRIDGENAV_ESTIMATION_CHAIN_COVARIANCE_H_
