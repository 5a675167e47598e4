// Loosely coupled GNSS position and velocity measurements (eq. 20 of the
// paper) with the antenna lever arm, in the error state of core/nav_state.h.
//
// Antenna position and velocity predicted from the IMU state x:
//   r_a = r + C_nb l_ba_b               (curvilinear ENU offset, nav_state.h)
//   v_a = v + C_nb (w_nb_b x l_ba_b),   w_nb_b = w_ib_b - C_bn (w_ie_n + w_en_n)
// Innovation z = measured - predicted (ENU m, m/s). With C_hat =
// (I - [psi x]) C and the bias-corrected rate w_hat = w - dbg, to first order
//   z_r = -dr - [(C l) x] psi + n_r
//   z_v = -dv - [(C (w_nb x l)) x] psi + C [l x] C^T [w_in x] psi - C [l x] dbg + n_v
// (the second psi term: C_hat^T w_in = C^T w_in - C^T [w_in x] psi), so
// H_r = [-I, 0, -[(C l) x], 0, 0] and
// H_v = [0, -I, -[(C (w_nb x l)) x] + C [l x] C^T [w_in x], -C [l x], 0]
// (checked against numerical differentiation in tests/filters). R is diagonal
// from the receiver's reported standard deviations (ENU); where a format has
// none (NaN), the fallback of GnssStdFallback: with hdop_uere_m > 0 and an
// HDOP in the sample (NMEA GGA without GST), the horizontal error sigma_H =
// HDOP x UERE (Misra & Enge 2006, sec. 6.1: sigma_H^2 = sigma_E^2 +
// sigma_N^2 = HDOP^2 sigma_UERE^2), split equally, sigma_E = sigma_N =
// HDOP x UERE / sqrt(2); otherwise position_std_m on E and N. Up is
// vertical_std_ratio x that per-axis sigma in both cases.
#ifndef BRIDGENAV_FILTERS_GNSS_MEASUREMENT_H_
#define BRIDGENAV_FILTERS_GNSS_MEASUREMENT_H_

#include <Eigen/Core>

#include "core/nav_state.h"
#include "core/types.h"
#include "filters/covariance.h"

namespace bridgenav::filters {

struct GnssStdFallback {
  double position_std_m = 5.0;      // horizontal 1-sigma [m]
  double vertical_std_ratio = 1.5;  // vertical = ratio x horizontal
  double velocity_std_mps = 0.2;    // per axis [m/s]
  // User equivalent range error for the HDOP fallback [m]; <= 0 = off (the
  // fixed position_std_m only).
  double hdop_uere_m = 0.0;
};

// The per-axis horizontal (E, N) sigma for a sample without a reported
// position std (see the header comment) [m].
double FallbackHorizontalStd(const GnssSample& g, const GnssStdFallback& fallback);

struct GnssMeasurement {
  int dim = 0;                // 3 (position) or 6 (position and velocity)
  bool has_velocity = false;  // rows 3..5 are velocity
  MeasVector z;
  MeasJacobian H;
  MeasMatrix R;
};

// w_in_n = w_ie_n + w_en_n at state x (ENU) [rad/s].
Eigen::Vector3d NavFrameRate(const NavState<double>& x);

// Predicted antenna position (lat, lon, h) for the IMU state x.
Eigen::Vector3d AntennaPosition(const NavState<double>& x, const Eigen::Vector3d& l_ba_b);
// The IMU position under an antenna at lla_antenna (the inverse of
// AntennaPosition for the attitude q_nb).
Eigen::Vector3d ImuPositionFromAntenna(const Eigen::Vector3d& lla_antenna,
                                       const Eigen::Quaterniond& q_nb,
                                       const Eigen::Vector3d& l_ba_b);
// Predicted antenna velocity, ENU [m/s]; w_ib_b is the bias-corrected gyro rate.
Eigen::Vector3d AntennaVelocity(const NavState<double>& x, const Eigen::Vector3d& w_ib_b,
                                const Eigen::Vector3d& l_ba_b);

// The measurement of GNSS sample g at state x (velocity rows only when the
// sample has a velocity and use_velocity is set).
GnssMeasurement BuildGnssMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_ib_b,
                                     const GnssSample& g, const Eigen::Vector3d& l_ba_b,
                                     const GnssStdFallback& fallback, bool use_velocity);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_GNSS_MEASUREMENT_H_
