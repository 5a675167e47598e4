#include "filters/gnss_measurement.h"

#include <cmath>

#include "core/earth.h"
#include "core/rotation.h"

namespace bridgenav::filters {
namespace {

double StdOr(double reported, double fallback) {
  return std::isfinite(reported) && reported > 0.0 ? reported : fallback;
}

Eigen::Vector3d BodyRateWrtNav(const NavState<double>& x, const Eigen::Vector3d& w_ib_b) {
  return w_ib_b - x.q_nb.conjugate() * NavFrameRate(x);
}

}  // namespace

Eigen::Vector3d NavFrameRate(const NavState<double>& x) {
  double r_m, r_n;
  RadiiOfCurvature(x.lla.x(), &r_m, &r_n);
  return EarthRateEnu(x.lla.x()) + TransportRateEnu(x.lla.x(), x.lla.z(), x.v_n, r_m, r_n);
}

Eigen::Vector3d AntennaPosition(const NavState<double>& x, const Eigen::Vector3d& l_ba_b) {
  return ApplyCurvilinearOffset<double>(x.lla, x.q_nb * l_ba_b);
}

Eigen::Vector3d ImuPositionFromAntenna(const Eigen::Vector3d& lla_antenna,
                                       const Eigen::Quaterniond& q_nb,
                                       const Eigen::Vector3d& l_ba_b) {
  return ApplyCurvilinearOffset<double>(lla_antenna, Eigen::Vector3d(-(q_nb * l_ba_b)));
}

Eigen::Vector3d AntennaVelocity(const NavState<double>& x, const Eigen::Vector3d& w_ib_b,
                                const Eigen::Vector3d& l_ba_b) {
  return x.v_n + x.q_nb * BodyRateWrtNav(x, w_ib_b).cross(l_ba_b);
}

double FallbackHorizontalStd(const GnssSample& g, const GnssStdFallback& fallback) {
  if (fallback.hdop_uere_m > 0.0 && std::isfinite(g.hdop) && g.hdop > 0.0) {
    return g.hdop * fallback.hdop_uere_m / std::sqrt(2.0);
  }
  return fallback.position_std_m;
}

GnssMeasurement BuildGnssMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_ib_b,
                                     const GnssSample& g, const Eigen::Vector3d& l_ba_b,
                                     const GnssStdFallback& fallback, bool use_velocity) {
  GnssMeasurement m;
  m.has_velocity = use_velocity && g.has_velocity;
  m.dim = m.has_velocity ? 6 : 3;
  m.z.resize(m.dim);
  m.H.setZero(m.dim, kErrorStateDim);
  m.R.setZero(m.dim, m.dim);
  const Eigen::Matrix3d C_nb = x.q_nb.toRotationMatrix();
  const Eigen::Vector3d l_n = C_nb * l_ba_b;
  m.z.head<3>() = CurvilinearOffset<double>(AntennaPosition(x, l_ba_b), g.lla);
  m.H.block<3, 3>(0, kPos) = -Eigen::Matrix3d::Identity();
  m.H.block<3, 3>(0, kAtt) = -Skew(l_n);
  const double h_std = FallbackHorizontalStd(g, fallback);
  const Eigen::Vector3d pos_std(StdOr(g.pos_std.x(), h_std), StdOr(g.pos_std.y(), h_std),
                                StdOr(g.pos_std.z(), h_std * fallback.vertical_std_ratio));
  m.R.topLeftCorner<3, 3>() = pos_std.cwiseAbs2().asDiagonal();
  if (m.has_velocity) {
    const Eigen::Vector3d w_nb_b = BodyRateWrtNav(x, w_ib_b);
    const Eigen::Vector3d lever_vel_n = C_nb * w_nb_b.cross(l_ba_b);
    m.z.tail<3>() = g.v_n - (x.v_n + lever_vel_n);
    m.H.block<3, 3>(3, kVel) = -Eigen::Matrix3d::Identity();
    // psi also rotates w_in into the body: w_nb_hat = w_nb + C^T [w_in x] psi.
    m.H.block<3, 3>(3, kAtt) =
        -Skew(lever_vel_n) + C_nb * Skew(l_ba_b) * C_nb.transpose() * Skew(NavFrameRate(x));
    m.H.block<3, 3>(3, kBg) = -C_nb * Skew(l_ba_b);
    Eigen::Vector3d vel_std;
    for (int i = 0; i < 3; ++i) vel_std[i] = StdOr(g.vel_std[i], fallback.velocity_std_mps);
    m.R.bottomRightCorner<3, 3>() = vel_std.cwiseAbs2().asDiagonal();
  }
  return m;
}

}  // namespace bridgenav::filters
