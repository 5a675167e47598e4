#include "filters/second_order.h"

#include "core/rotation.h"
#include "filters/gnss_measurement.h"

namespace bridgenav::filters {
namespace {

// Sub-state offsets of s = [psi | dbg | dba].
constexpr int kSubPsi = 0;
constexpr int kSubBg = 3;
constexpr int kSubBa = 6;

// A += Hessian of c [psi x (psi x w)]_i with respect to psi:
// [psi x (psi x w)]_i = psi_i (psi . w) - w_i |psi|^2, so
// d2 / dpsi_j dpsi_k = delta_ij w_k + delta_ik w_j - 2 w_i delta_jk.
void AddDoubleCross(double c, const Eigen::Vector3d& w, int i, SubMatrix* A) {
  Eigen::Matrix3d h = -2.0 * w[i] * Eigen::Matrix3d::Identity();
  h.row(i) += w.transpose();
  h.col(i) += w;
  A->block<3, 3>(kSubPsi, kSubPsi) += c * h;
}

// A += Hessian of c [psi x (M y)]_i, y the sub-state block at y_offset:
// d2 / dpsi_j dy_l = c sum_k eps_ijk M_kl = -c ([e_i x] M)_jl.
void AddCrossBilinear(double c, const Eigen::Matrix3d& M, int i, int y_offset, SubMatrix* A) {
  const Eigen::Matrix3d B = -c * Skew<double>(Eigen::Vector3d::Unit(i)) * M;
  A->block<3, 3>(kSubPsi, y_offset) += B;
  A->block<3, 3>(y_offset, kSubPsi) += B.transpose();
}

void AddRow(int row, SecondOrderTerms* t) {
  t->row[t->rows] = row;
  t->A[t->rows].setZero();
  ++t->rows;
}

}  // namespace

SecondOrderTerms ProcessSecondOrderTerms(const NavState<double>& x,
                                         const Eigen::Vector3d& f_ib_b, double dt) {
  SecondOrderTerms t;
  const Eigen::Matrix3d C_nb = x.q_nb.toRotationMatrix();
  const Eigen::Vector3d f_n = C_nb * f_ib_b;
  for (int i = 0; i < 3; ++i) {
    // dv_i' = -1/2 [psi x (psi x f_n)]_i - [psi x (C dba)]_i
    AddRow(kVel + i, &t);
    AddDoubleCross(-0.5 * dt, f_n, i, &t.A[t.rows - 1]);
    AddCrossBilinear(-dt, C_nb, i, kSubBa, &t.A[t.rows - 1]);
  }
  for (int i = 0; i < 3; ++i) {
    // psi_i' = 1/2 [psi x (C dbg)]_i
    AddRow(kAtt + i, &t);
    AddCrossBilinear(0.5 * dt, C_nb, i, kSubBg, &t.A[t.rows - 1]);
  }
  return t;
}

SecondOrderTerms MeasurementSecondOrderTerms(const NavState<double>& x,
                                             const Eigen::Vector3d& w_ib_b,
                                             const Eigen::Vector3d& l_ba_b, bool has_velocity) {
  SecondOrderTerms t;
  const Eigen::Matrix3d C_nb = x.q_nb.toRotationMatrix();
  const Eigen::Vector3d l_n = C_nb * l_ba_b;
  for (int i = 0; i < 3; ++i) {
    // z_r,i = 1/2 [psi x (psi x l_n)]_i
    AddRow(i, &t);
    AddDoubleCross(0.5, l_n, i, &t.A[t.rows - 1]);
  }
  if (!has_velocity) return t;
  const Eigen::Matrix3d W = Skew(NavFrameRate(x));
  const Eigen::Vector3d u = C_nb * w_ib_b.cross(l_ba_b);
  const Eigen::Matrix3d M_bg = -C_nb * Skew(l_ba_b);  // C (dbg x l) = M_bg dbg
  for (int i = 0; i < 3; ++i) {
    // z_v,i = 1/2 [psi x (psi x u)]_i - 1/2 [w_in x (psi x (psi x l_n))]_i
    //         + [psi x (M_bg dbg)]_i
    AddRow(3 + i, &t);
    SubMatrix* A = &t.A[t.rows - 1];
    AddDoubleCross(0.5, u, i, A);
    for (int k = 0; k < 3; ++k) {
      if (W(i, k) != 0.0) AddDoubleCross(-0.5 * W(i, k), l_n, k, A);
    }
    AddCrossBilinear(1.0, M_bg, i, kSubBg, A);
  }
  return t;
}

Eigen::Matrix<double, kMaxSecondOrderRows, 1> SecondOrderMean(const SecondOrderTerms& t,
                                                              const ErrorStateMatrix& P) {
  const SubMatrix Ps = P.block<kSubDim, kSubDim>(kSubStart, kSubStart);
  Eigen::Matrix<double, kMaxSecondOrderRows, 1> m = Eigen::Matrix<double, kMaxSecondOrderRows, 1>::Zero();
  for (int i = 0; i < t.rows; ++i) m[i] = 0.5 * t.A[i].cwiseProduct(Ps).sum();  // A, P symmetric
  return m;
}

Eigen::Matrix<double, kMaxSecondOrderRows, kMaxSecondOrderRows> SecondOrderCovariance(
    const SecondOrderTerms& t, const ErrorStateMatrix& P) {
  const SubMatrix Ps = P.block<kSubDim, kSubDim>(kSubStart, kSubStart);
  SubMatrix AP[kMaxSecondOrderRows];
  for (int i = 0; i < t.rows; ++i) AP[i].noalias() = t.A[i] * Ps;
  Eigen::Matrix<double, kMaxSecondOrderRows, kMaxSecondOrderRows> S =
      Eigen::Matrix<double, kMaxSecondOrderRows, kMaxSecondOrderRows>::Zero();
  for (int i = 0; i < t.rows; ++i) {
    for (int j = 0; j <= i; ++j) {
      // tr(X Y) = sum (X .* Y^T)
      S(i, j) = S(j, i) = 0.5 * AP[i].cwiseProduct(AP[j].transpose()).sum();
    }
  }
  return S;
}

}  // namespace bridgenav::filters
