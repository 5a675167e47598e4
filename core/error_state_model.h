// The linearized error-state model of the navigation step (core/mechanization.h
// NavStep), shared by the EKF and the SOEKF, and its discretisation.
//
// Error state dx = [dr | dv | psi | dbg | dba] of core/nav_state.h (ENU,
// curvilinear dr in metres, psi with C_hat = (I - [psi x]) C, errors =
// estimate - truth). Continuous model d(dx)/dt = F dx + G w with
// w = [w_g | w_a | w_bg | w_ba] (gyro and accelerometer white noise, 1GMP
// driving noises). Notation: lat phi, height h, v = v_eb_n = (vE, vN, vU),
// M = R_M + h, N = R_N + h, w_ie = we (0, cos phi, sin phi),
// w_en = (-vN / M, vE / N, vE tan(phi) / N), w_in = w_ie + w_en,
// f_n = C_nb f_ib_b (bias-corrected), g_n = (0, 0, -gamma(phi, h)).
// Position errors relate to geodetic ones by dphi = dN / M, dlam = dE /
// (N cos phi), dh = dU.
//
// DERIVATION (Shin 2005, ch. 3; Groves 2013, sec. 14.2; KF-GINS in NED):
//  Position. dE = dlam N cos(phi), dN = dphi M, dU = dh, differentiated with
//  lam' = vE / (N cos phi), phi' = vN / M, h' = vU (radii held constant):
//    dE' = dvE + dE (vU / N - vN tan(phi) / M) + dN vE tan(phi) / M - dU vE / N
//    dN' = dvN + dN vU / M - dU vN / M
//    dU' = dvU
//  Velocity. v' = C_nb f_b - (2 w_ie + w_en) x v + g_n with C_hat =
//  (I - [psi x]) C and f_hat = f - dba (the bias error is removed wrongly):
//    dv' = [f_n x] psi - C_nb dba - (2 w_ie + w_en) x dv
//          + v x (2 dw_ie + dw_en) + dg,
//  dw_ie = d(w_ie)/dphi dN / M; dw_en = d(w_en)/dv dv + d(w_en)/dphi dN / M
//  + d(w_en)/dh dU; dg = (0, 0, -d(gamma)/dh dU) (the latitude derivative of
//  gravity, ~8e-9 1/s^2 per metre, is neglected).
//  Attitude. C' = C [w_ib x] - [w_in x] C; substituting C_hat gives
//    psi' = -w_in x psi + dw_in - C_nb dw_ib,   dw_ib = -dbg + w_g,
//  so F_psi,bg = +C_nb and G_psi,wg = -C_nb.
//  Biases. 1GMP (eq. 22 of the paper): db' = -beta db + w_b.
//
// BLOCKS (3 x 3; rows = derivative of, columns = with respect to)
//   F_rr  = [[vU/N - vN tan/M, vE tan/M, -vE/N], [0, vU/M, -vN/M], [0, 0, 0]]
//   F_rv  = I
//   F_vr  = [v x] (2 D_ie + D_en_r) + D_g
//   F_vv  = [v x] D_en_v - [(2 w_ie + w_en) x]
//   F_vpsi = [f_n x],  F_vba = -C_nb
//   F_psir = D_ie + D_en_r,  F_psiv = D_en_v,  F_psipsi = -[w_in x],
//   F_psibg = C_nb
//   F_bgbg = -diag(beta_g),  F_baba = -diag(beta_a)
//   D_ie   = columns (0, we(0, -sin, cos) / M, 0)
//   D_en_v = [[0, -1/M, 0], [1/N, 0, 0], [tan/N, 0, 0]]
//   D_en_r = columns (0, (0, 0, vE / (N cos^2)) / M, (vN/M^2, -vE/N^2, -vE tan/N^2))
//   D_g    = column U: (0, 0, -d(gamma)/dh)
//   G: G_v,wa = C_nb, G_psi,wg = -C_nb, G_bg,wbg = I, G_ba,wba = I.
// tests/core/error_state_model_test.cc checks every block against automatic
// differentiation (ceres::Jet) of NavStep through the boxplus of nav_state.h.
//
// DISCRETISATION over an interval dt (the only place it is done). F is
// block upper triangular, F = [[A, B], [0, D]] with the navigation states x
// = [dr dv psi], the biases b and D = -diag(beta):
//   Phi_xx = I + A dt + (A dt)^2 / 2,
//   Phi_xb = B diag(phi1) + A B diag(phi2),  Phi_bb = diag(e^(-beta dt)),
//   phi1 = (1 - e^(-beta dt)) / beta,  phi2 = (beta dt - 1 + e^(-beta dt)) / beta^2
// (the integrals of e^(-beta s) and (dt - s) e^(-beta s) over the interval;
// dt and dt^2 / 2 as beta -> 0, which is I + F dt + (F dt)^2 / 2 again).
// Exact in beta dt, so a short correlation time (the ACF of a 2-level
// denoised record gives beta ~ 70 1/s, beta dt = 7 at 0.1 s) stays stable:
// the Taylor form had a bias diagonal of 1 - 7 + 24.5 and the filter blew up.
//   Qd  = (Phi G_w Qw G_w^T Phi^T + G_w Qw G_w^T) dt / 2 for the white gyro and
// accelerometer noise (trapezoidal rule), plus the bias driving noise q_b
// exactly in beta dt: q_b int_0^dt of phi1(u)^2 B B^T (navigation block),
// phi1(u) e^(-beta u) B (cross) and e^(-2 beta u) (bias: q_b (1 - e^(-2 beta
// dt)) / (2 beta)), phi1(u) = (1 - e^(-beta u)) / beta; for beta dt >> 1 this
// is the white-noise equivalent 2 sigma^2 / beta of the 1GMP.
// Qc = diag(N_g^2, N_a^2, q_bg, q_ba): N the white-noise densities
// (ARW in rad/s/sqrt(Hz), VRW in m/s^2/sqrt(Hz)) and q_b = 2 beta sigma^2 for
// a 1GMP bias (its stationary variance is sigma^2; core/noise_discretization.h
// gives the exact scalar form) or the random-walk PSD when beta = 0.
#ifndef BRIDGENAV_CORE_ERROR_STATE_MODEL_H_
#define BRIDGENAV_CORE_ERROR_STATE_MODEL_H_

#include <Eigen/Core>

#include "core/mechanization.h"
#include "core/nav_state.h"
#include "core/noise_model.h"

namespace bridgenav {

// Noise-input indices of G and Qc.
constexpr int kNoiseGyro = 0;
constexpr int kNoiseAccel = 3;
constexpr int kNoiseGyroBias = 6;
constexpr int kNoiseAccelBias = 9;
constexpr int kNoiseDim = 12;

using NoiseInputMatrix = Eigen::Matrix<double, kErrorStateDim, kNoiseDim>;
using NoisePsd = Eigen::Matrix<double, kNoiseDim, 1>;  // diagonal of Qc

struct ErrorStateModel {
  ErrorStateMatrix F;
  NoiseInputMatrix G;
};

// F and G at state x with the bias-corrected specific force f_ib_b [m/s^2]
// of the interval (the body rate does not enter the first-order model).
ErrorStateModel LinearizeErrorState(const NavState<double>& x, const Eigen::Vector3d& f_ib_b,
                                    const BiasDecay& decay);

// Diagonal of Qc from the used terms of a noise model (white noise and 1GMP
// of each axis; q_b = 2 beta sigma^2, 0 for an axis without a 1GMP). The
// informative Allan terms are never read.
NoisePsd ContinuousNoisePsd(const ImuNoiseModel& model);

// The 1GMP betas of the model as a BiasDecay.
BiasDecay BiasDecayFromModel(const ImuNoiseModel& model);

// Phi and Qd over dt (see the header comment).
void DiscretizeErrorState(const ErrorStateModel& model, const NoisePsd& qc, double dt,
                          ErrorStateMatrix* Phi, ErrorStateMatrix* Qd);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_ERROR_STATE_MODEL_H_
