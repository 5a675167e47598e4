// Second-order terms of the SOEKF (SPEC section 4, the paper's eqs. 2-7):
// the Hessians of the error-state propagation and of the GNSS measurement,
// and the two expectations the SOEKF adds to the EKF,
//   mean:       m_i    = 1/2 tr(A_i P)
//   covariance: S_ij   = 1/2 tr(A_i P A_j P)
// for Hessians A_i of output component i with respect to the error state.
//
// SPARSITY. Every significant second-order term of the navigation error
// dynamics and of the GNSS measurement involves the attitude error psi: psi
// with itself (the rotation of f_n, of the lever arm) or psi with a bias error
// (the bias error rotated by the attitude error). So the Hessians are stored
// on the 9-dimensional sub-state s = [psi | dbg | dba] (error-state indices
// kAtt..kBa+2), for at most 6 output rows, and the traces cost 9 x 9
// products. The terms in dr and dv (transport rate and Coriolis in dv x dv,
// radii in dr x dv) are of relative size |dv| / R_earth and are neglected;
// tests/filters/second_order_test.cc bounds what is neglected against
// automatic differentiation of the full step.
//
// DERIVATION (errors = estimate - truth, C = Exp(psi) C_hat, f = f_hat + dba,
// w_ib = w_hat_ib + dbg; core/nav_state.h and core/error_state_model.h):
//  Velocity. dv' = C_hat f_hat - Exp(psi) C_hat (f_hat + dba) + ..., so with
//    Exp(psi) = I + [psi x] + [psi x]^2 / 2 + O(3):
//    dv'  = (linear) - 1/2 psi x (psi x f_n) - psi x (C_hat dba) + O(3).
//  Attitude. C' = C [w_ib x] - [w_in x] C for truth and estimate gives
//    J_l(psi) psi' = Exp(psi) (C_hat dbg + w_in_hat) - w_in_hat + dw_in,
//    and with J_l(psi)^-1 = I - [psi x] / 2 + O(2):
//    psi' = (linear) + 1/2 psi x (C_hat dbg) - 1/2 psi x dw_in + O(3)
//    (the psi x (psi x w_in) terms cancel; the dw_in one is neglected, above).
//  Over a covariance interval dt the discrete Hessians are dt times the
//  continuous ones (first order in dt, the order of Phi's leading term; the
//  test checks that the difference vanishes with dt).
//  GNSS position (innovation z = measured - predicted, l_n = C_hat l):
//    z_r = (linear) + 1/2 psi x (psi x l_n).
//  GNSS velocity, v_a = v + C (w_ib x l) - w_in x (C l), u = C_hat (w_hat x l):
//    z_v = (linear) + 1/2 psi x (psi x u) - 1/2 w_in x (psi x (psi x l_n))
//          - psi x (C_hat [l x] dbg).
// Expectations used by the tests and docs/filters.md: for the psi x psi
// terms E[psi x (psi x w)] = (P_psi - tr(P_psi) I) w: with a 10 deg sigma on
// both tilt axes and f_n = (0, 0, g) the mean of dv' is 0.30 m/s^2 up, which
// the EKF omits (after alignment, at 0.1 deg, it is 3e-5 m/s^2).
#ifndef BRIDGENAV_FILTERS_SECOND_ORDER_H_
#define BRIDGENAV_FILTERS_SECOND_ORDER_H_

#include <Eigen/Core>

#include "core/nav_state.h"

namespace bridgenav::filters {

constexpr int kSubStart = kAtt;  // first error-state index of s = [psi dbg dba]
constexpr int kSubDim = 9;
constexpr int kMaxSecondOrderRows = 6;
using SubMatrix = Eigen::Matrix<double, kSubDim, kSubDim>;

// Hessians A_i (symmetric, on the sub-state) of `rows` output components; an
// output component is row[i] of the error state (process) or of the
// measurement vector (measurement).
struct SecondOrderTerms {
  int rows = 0;
  int row[kMaxSecondOrderRows] = {};
  SubMatrix A[kMaxSecondOrderRows];
};

// Process: the dv and psi rows of the discrete error propagation over dt at
// state x with the bias-corrected mean specific force f_ib_b of the interval.
SecondOrderTerms ProcessSecondOrderTerms(const NavState<double>& x,
                                         const Eigen::Vector3d& f_ib_b, double dt);

// Measurement: the position rows 0..2 and, when has_velocity, the velocity
// rows 3..5 of the GNSS innovation of filters/gnss_measurement.h at state x
// with the bias-corrected body rate w_ib_b and lever arm l_ba_b.
SecondOrderTerms MeasurementSecondOrderTerms(const NavState<double>& x,
                                             const Eigen::Vector3d& w_ib_b,
                                             const Eigen::Vector3d& l_ba_b, bool has_velocity);

// m_i = 1/2 tr(A_i P_s) for each term i (P_s = the sub-state block of P).
Eigen::Matrix<double, kMaxSecondOrderRows, 1> SecondOrderMean(const SecondOrderTerms& t,
                                                              const ErrorStateMatrix& P);

// S_ij = 1/2 tr(A_i P_s A_j P_s) (rows x rows, symmetric positive
// semi-definite).
Eigen::Matrix<double, kMaxSecondOrderRows, kMaxSecondOrderRows> SecondOrderCovariance(
    const SecondOrderTerms& t, const ErrorStateMatrix& P);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_SECOND_ORDER_H_
