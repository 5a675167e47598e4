#include "estimation/chain_covariance.h"

#include <string>

#include <algorithm>

#include <Eigen/QR>
#include <ceres/crs_matrix.h>

namespace bridgenav::estimation {
namespace {

using Matrix = Eigen::MatrixXd;

}  // namespace

StatusOr<ChainCovariance> ComputeChainCovariance(ceres::Problem* problem,
                                                 const std::vector<std::vector<double*>>& stages,
                                                 const std::vector<double*>& border) {
  const int n_stages = static_cast<int>(stages.size());
  if (n_stages == 0) return Status::Error("chain covariance: no stages");
  // Column layout: the free blocks of each stage, then the border.
  ceres::Problem::EvaluateOptions eo;
  std::vector<int> offset(n_stages + 2, 0);  // offset[n_stages] = border start
  auto add = [&](double* b) -> Status {
    if (!problem->HasParameterBlock(b)) {
      return Status::Error("chain covariance: a block is not in the problem");
    }
    if (problem->IsParameterBlockConstant(b)) return Status::Ok();
    eo.parameter_blocks.push_back(b);
    return Status::Ok();
  };
  int cols = 0;
  for (int s = 0; s < n_stages; ++s) {
    offset[s] = cols;
    for (double* b : stages[s]) {
      BRIDGENAV_RETURN_IF_ERROR(add(b));
      if (!problem->IsParameterBlockConstant(b)) cols += problem->ParameterBlockTangentSize(b);
    }
  }
  offset[n_stages] = cols;
  for (double* b : border) {
    BRIDGENAV_RETURN_IF_ERROR(add(b));
    if (!problem->IsParameterBlockConstant(b)) cols += problem->ParameterBlockTangentSize(b);
  }
  offset[n_stages + 1] = cols;
  // Every free block of the problem must be in the layout: a block left out
  // would be held constant by Evaluate and its uncertainty silently lost.
  std::vector<double*> all;
  problem->GetParameterBlocks(&all);
  int free_blocks = 0;
  for (double* b : all) free_blocks += problem->IsParameterBlockConstant(b) ? 0 : 1;
  if (free_blocks != static_cast<int>(eo.parameter_blocks.size())) {
    return Status::Error("chain covariance: " + std::to_string(free_blocks) +
                         " free parameter blocks, " +
                         std::to_string(eo.parameter_blocks.size()) + " in stages and border");
  }

  ceres::CRSMatrix crs;
  if (!problem->Evaluate(eo, nullptr, nullptr, nullptr, &crs)) {
    return Status::Error("chain covariance: the Jacobian could not be evaluated");
  }
  const int nb = offset[n_stages + 1] - offset[n_stages];
  std::vector<int> stage_of(cols);
  for (int s = 0; s <= n_stages; ++s) {
    for (int c = offset[s]; c < offset[s + 1]; ++c) stage_of[c] = s;  // n_stages = border
  }
  auto dim = [&](int s) { return offset[s + 1] - offset[s]; };

  // Rows of J grouped by the first stage they touch (border-only rows last).
  std::vector<std::vector<int>> rows_of(n_stages + 1);
  for (int r = 0; r < crs.num_rows; ++r) {
    int lo = n_stages, hi = -1;
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      if (crs.values[k] == 0.0) continue;
      const int s = stage_of[crs.cols[k]];
      if (s == n_stages) continue;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    if (hi > lo + 1) {
      return Status::Error("chain covariance: stages " + std::to_string(lo) + " and " +
                           std::to_string(hi) + " are coupled (not a chain)");
    }
    rows_of[lo].push_back(r);
  }

  // Square-root information form: Householder QR stage by stage (a
  // square-root information smoother), never J^T J, whose condition number
  // is the square of J's (1e8 m^-1 against 1e-2 m^-1 information in one
  // node is common: the normal equations lost definiteness on long drives).
  // Stage i's factor rows: [R_ii | R_i,i+1 | R_ib]; the border's: R_bb.
  std::vector<Matrix> Rii(n_stages), Rin(n_stages), Rib(n_stages);
  Matrix carry_s, carry_b;  // rows over [stage i | border] left from stage i - 1
  for (int s = 0; s <= n_stages; ++s) {
    const int ni = s < n_stages ? dim(s) : 0;
    const int nn = s + 1 < n_stages ? dim(s + 1) : 0;
    const int width = ni + nn + nb;
    const int n_rows = static_cast<int>(carry_s.rows() + rows_of[s].size());
    Matrix M = Matrix::Zero(n_rows, width);
    const int nc = static_cast<int>(carry_s.rows());
    if (nc > 0) {
      // The carry's stage columns are stage s (for s = n_stages: none).
      M.block(0, 0, nc, ni) = carry_s;
      M.block(0, ni + nn, nc, nb) = carry_b;
    }
    for (size_t k = 0; k < rows_of[s].size(); ++k) {
      const int r = rows_of[s][k];
      for (int e = crs.rows[r]; e < crs.rows[r + 1]; ++e) {
        if (crs.values[e] == 0.0) continue;  // as in the grouping above
        const int c = crs.cols[e];
        const int st = stage_of[c];
        const int local = c - offset[st];
        const int at = st == n_stages ? ni + nn + local : (st == s ? local : ni + local);
        M(nc + static_cast<int>(k), at) = crs.values[e];
      }
    }
    if (n_rows < ni) {
      return Status::Error("chain covariance: stage " + std::to_string(s) +
                           " has fewer residuals than parameters (not positive definite)");
    }
    Matrix R;
    if (n_rows > 0) {
      Eigen::HouseholderQR<Matrix> qr(M);
      R = qr.matrixQR().topRows(std::min(n_rows, width)).triangularView<Eigen::Upper>();
    } else {
      R = Matrix::Zero(0, width);
    }
    if (s == n_stages) {
      if (nb > 0) {
        if (R.rows() < nb) {
          return Status::Error("chain covariance: the border is not observable");
        }
        Rii.push_back(R.topRows(nb));  // R_bb, stored after the stages
      }
      break;
    }
    Rii[s] = R.block(0, 0, ni, ni);
    Rin[s] = R.block(0, ni, ni, nn);
    Rib[s] = R.block(0, ni + nn, ni, nb);
    const int rest = static_cast<int>(R.rows()) - ni;
    carry_s = R.block(ni, ni, rest, nn);
    carry_b = R.block(ni, ni + nn, rest, nb);
    const double dmax = Rii[s].diagonal().cwiseAbs().maxCoeff();
    if (!(Rii[s].diagonal().cwiseAbs().minCoeff() > 1e-13 * dmax)) {
      return Status::Error("chain covariance: the information is singular at stage " +
                           std::to_string(s));
    }
  }

  // Covariance recovery from R (Sigma = R^-1 R^-T, R block upper
  // bidiagonal with a border; the recursion of Golub and Plemmons, as in
  // iSAM's covariance recovery), from the border and the last stage back:
  //   Sigma_bb = R_bb^-1 R_bb^-T,
  //   Sigma_ib = -R_ii^-1 (R_i,i+1 Sigma_i+1,b + R_ib Sigma_bb),
  //   Sigma_i,i+1 = -R_ii^-1 (R_i,i+1 Sigma_i+1,i+1 + R_ib Sigma_b,i+1),
  //   Sigma_ii = R_ii^-1 (R_ii^-T - R_i,i+1 Sigma_i+1,i - R_ib Sigma_b,i).
  Matrix Sbb = Matrix::Zero(nb, nb);
  if (nb > 0) {
    const Matrix& Rbb = Rii[n_stages];
    const Matrix Rbb_inv =
        Rbb.triangularView<Eigen::Upper>().solve(Matrix::Identity(nb, nb));
    Sbb = Rbb_inv * Rbb_inv.transpose();
  }
  ChainCovariance out;
  out.diagonal.resize(n_stages);
  out.next.resize(std::max(0, n_stages - 1));
  Matrix S_next_b;  // Sigma_{i+1,b}
  for (int s = n_stages - 1; s >= 0; --s) {
    const int ni = dim(s);
    const auto Rt = Rii[s].triangularView<Eigen::Upper>();
    // Without a border (nb = 0) Sigma_ib is ni x 0. Eigen's triangular solve
    // binds a reference to the first coefficient of its right-hand side, so
    // an empty one is undefined behaviour (UBSan): skip it.
    Matrix Sib(ni, nb);
    if (nb > 0) {
      Matrix rhs_b = Rib[s] * Sbb;
      if (s + 1 < n_stages) rhs_b += Rin[s] * S_next_b;
      Sib = -Rt.solve(rhs_b);
    }
    Matrix Sin;
    if (s + 1 < n_stages) {
      Matrix rhs_n = Rin[s] * out.diagonal[s + 1];
      if (nb > 0) rhs_n += Rib[s] * S_next_b.transpose();
      Sin = -Rt.solve(rhs_n);
      out.next[s] = Sin;
    }
    const Matrix Rinv_t = Rt.solve(Matrix::Identity(ni, ni)).transpose();  // R_ii^-T
    Matrix rhs = Rinv_t;
    if (s + 1 < n_stages) rhs -= Rin[s] * Sin.transpose();
    if (nb > 0) rhs -= Rib[s] * Sib.transpose();
    out.diagonal[s] = Rt.solve(rhs);
    out.diagonal[s] = 0.5 * (out.diagonal[s] + out.diagonal[s].transpose()).eval();
    S_next_b = Sib;
  }
  return out;
}

}  // namespace bridgenav::estimation
