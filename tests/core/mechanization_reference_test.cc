// An independent reference for the strapdown mechanization: a small ECEF
// integrator written here, sharing no code with core/mechanization.h or
// core/earth.h (no PropagatePosition, no InverseStrapdownStep, no radii of
// curvature, no transport-rate or Earth-rate formulas in ENU). It integrates,
// with classical RK4 at 400 Hz,
//   r_e'  = v_e
//   v_e'  = C_eb f_ib_b - 2 w_ie_e x v_e + g_e(r_e)
//   q_eb' = 1/2 q_eb (x) [0, w_ib_b] - 1/2 [0, w_ie_e] (x) q_eb
// plus the integrals of w_ib_b and f_ib_b (the IMU increments). Geodesy and
// gravity come from GeographicLib (Geocentric, NormalGravity).
//
// The IMU along a curved, climbing 10-minute drive is generated inside the
// reference itself: the body turns relative to the local level at a designed
// rate w_nb_b(t) (S-curves at up to 6 deg/s, pitch oscillation for climbs and
// descents), and the specific force cancels gravity and Coriolis and adds a
// designed body acceleration (centripetal in the turns, speed changes,
// vertical for the climbs). The rotation of the local-level frame relative
// to ECEF, w_en, is obtained numerically from the ECEF velocity through
// GeographicLib's latitude/longitude, never from the ENU formulas under
// test. Whatever the IMU, the reference is a valid integration of it; the
// mechanization integrates the same increments and must agree.
//
// Modelling difference, by design: the mechanization puts normal gravity
// along the ellipsoid normal. Here gravity is GeographicLib's up component
// along the normal too; the neglected northward component (~1e-6 m/s^2 at
// the heights of the drive) would add ~0.2 m over 10 minutes and is a model
// choice, not an integration error.
#include <cmath>
#include <functional>
#include <vector>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/mechanization.h"
#include "core/rotation.h"
#include "core/units.h"

namespace bridgenav {
namespace {

constexpr double kOmegaEarth = 7.292115e-5;  // WGS-84 [rad/s]

struct RefState {
  Eigen::Vector3d r, v;          // ECEF position, velocity relative to Earth
  Eigen::Quaterniond q;          // q_eb
  Eigen::Vector3d theta, dvel;   // integrals of w_ib_b and f_ib_b
};

struct RefDerivative {
  Eigen::Vector3d r, v;
  Eigen::Vector4d q;  // coefficients (x, y, z, w)
  Eigen::Vector3d theta, dvel;
};

// Geodetic latitude, longitude and the ENU basis at r (GeographicLib).
void Geodetic(const Eigen::Vector3d& r, double* lat, double* lon, double* h,
              Eigen::Matrix3d* C_en) {
  const GeographicLib::Geocentric& g = GeographicLib::Geocentric::WGS84();
  std::vector<double> m(9);
  double lat_deg, lon_deg;
  g.Reverse(r.x(), r.y(), r.z(), lat_deg, lon_deg, *h, m);
  *lat = DegToRad(lat_deg);
  *lon = DegToRad(lon_deg);
  if (C_en != nullptr) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) (*C_en)(i, j) = m[3 * i + j];
  }
}

// The designed motion relative to the local level (body RFU).
struct Design {
  // Body rate relative to the local-level frame [rad/s].
  static Eigen::Vector3d w_nb_b(double t) {
    const double yaw = DegToRad(6.0) * std::sin(2.0 * M_PI * t / 70.0);  // S-curves
    const double pitch = DegToRad(0.25) * std::cos(2.0 * M_PI * t / 95.0);  // zero-mean pitch
    return Eigen::Vector3d(pitch, 0.0, -yaw);  // heading rate = -w_z (RFU, ENU)
  }
  // Longitudinal acceleration [m/s^2]: speed up, cruise, slow down, ...
  static double a_long(double t) { return 0.6 * std::sin(2.0 * M_PI * t / 150.0); }
};

RefDerivative Derivative(const RefState& s, double t, Eigen::Vector3d* w_out = nullptr,
                         Eigen::Vector3d* f_out = nullptr) {
  const Eigen::Vector3d w_ie_e(0.0, 0.0, kOmegaEarth);
  double lat, lon, h;
  Eigen::Matrix3d C_en;
  Geodetic(s.r, &lat, &lon, &h, &C_en);
  // Rate of the local-level frame relative to ECEF from the numerical rate of
  // latitude and longitude along v (central difference over +-5 ms):
  // w_en_e = lon' z_e - lat' east_e.
  const double eps = 5e-3;
  double lat_p, lon_p, h_p, lat_m, lon_m, h_m;
  Geodetic(s.r + eps * s.v, &lat_p, &lon_p, &h_p, nullptr);
  Geodetic(s.r - eps * s.v, &lat_m, &lon_m, &h_m, nullptr);
  const double lat_dot = (lat_p - lat_m) / (2.0 * eps);
  const double lon_dot = (lon_p - lon_m) / (2.0 * eps);
  const Eigen::Vector3d w_en_e = lon_dot * Eigen::Vector3d::UnitZ() - lat_dot * C_en.col(0);

  const Eigen::Matrix3d C_eb = s.q.toRotationMatrix();
  const Eigen::Matrix3d C_be = C_eb.transpose();
  const Eigen::Vector3d w_ib_b = C_be * (w_ie_e + w_en_e) + Design::w_nb_b(t);

  // Gravity: GeographicLib's normal gravity, up component along the normal.
  double gy, gz;
  GeographicLib::NormalGravity::WGS84().Gravity(RadToDeg(lat), h, gy, gz);
  const Eigen::Vector3d g_e = gz * C_en.col(2);

  // Designed acceleration relative to the Earth, in body axes: centripetal
  // in the turns and climbs (w_nb x v rotates the velocity with the body, so
  // it stays along body forward), speed changes along forward.
  const Eigen::Vector3d v_b = C_be * s.v;
  const Eigen::Vector3d a_b =
      Design::w_nb_b(t).cross(v_b) + Eigen::Vector3d(0.0, Design::a_long(t), 0.0);
  const Eigen::Vector3d f_ib_b = C_be * (-g_e + 2.0 * w_ie_e.cross(s.v)) + a_b;

  RefDerivative d;
  d.r = s.v;
  d.v = C_eb * f_ib_b - 2.0 * w_ie_e.cross(s.v) + g_e;
  const Eigen::Quaterniond wb(0.0, w_ib_b.x(), w_ib_b.y(), w_ib_b.z());
  const Eigen::Quaterniond we(0.0, w_ie_e.x(), w_ie_e.y(), w_ie_e.z());
  d.q = 0.5 * (s.q * wb).coeffs() - 0.5 * (we * s.q).coeffs();
  d.theta = w_ib_b;
  d.dvel = f_ib_b;
  if (w_out != nullptr) *w_out = w_ib_b;
  if (f_out != nullptr) *f_out = f_ib_b;
  return d;
}

RefState Add(const RefState& s, const RefDerivative& d, double h) {
  RefState o;
  o.r = s.r + h * d.r;
  o.v = s.v + h * d.v;
  o.q.coeffs() = s.q.coeffs() + h * d.q;
  o.theta = s.theta + h * d.theta;
  o.dvel = s.dvel + h * d.dvel;
  return o;
}

void Rk4Step(RefState* s, double t, double h) {
  const RefDerivative k1 = Derivative(*s, t);
  const RefDerivative k2 = Derivative(Add(*s, k1, 0.5 * h), t + 0.5 * h);
  const RefDerivative k3 = Derivative(Add(*s, k2, 0.5 * h), t + 0.5 * h);
  const RefDerivative k4 = Derivative(Add(*s, k3, h), t + h);
  RefDerivative sum;
  sum.r = k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r;
  sum.v = k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v;
  sum.q = k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q;
  sum.theta = k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta;
  sum.dvel = k1.dvel + 2.0 * k2.dvel + 2.0 * k3.dvel + k4.dvel;
  *s = Add(*s, sum, h / 6.0);
  s->q.normalize();
}

TEST(MechanizationReferenceTest, AgreesWithAnIndependentEcefIntegratorOverACurvedClimbingDrive) {
  // Start: Montreal, 30 m, heading 60 deg, 15 m/s forward, level.
  const Eigen::Vector3d lla0(DegToRad(45.509), DegToRad(-73.557), 30.0);
  const Eigen::Quaterniond q_nb0 = AttitudeToQnb(0.0, 0.0, DegToRad(60.0));
  const Eigen::Matrix3d C_en0 = EcefFromEnuRotation(lla0);
  RefState ref;
  ref.r = LlaToEcef(lla0);
  ref.v = C_en0 * (q_nb0 * Eigen::Vector3d(0.0, 15.0, 0.0));
  ref.q = Eigen::Quaterniond(C_en0 * q_nb0.toRotationMatrix());
  ref.theta.setZero();
  ref.dvel.setZero();

  NavState<double> nav;
  nav.lla = lla0;
  nav.v_n = q_nb0 * Eigen::Vector3d(0.0, 15.0, 0.0);
  nav.q_nb = q_nb0;

  const double dt = 0.005;  // 200 Hz IMU
  const int substeps = 2;   // RK4 at 400 Hz (1 or 8 substeps change nothing above 1e-9 m)
  const int n = 120000;     // 10 minutes
  ImuIncrement<double> prev;
  prev.dt = 0.0;
  double max_h = 0.0, max_v = 0.0, climb = 0.0, turned = 0.0;
  double last_heading = DegToRad(60.0);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d theta0 = ref.theta, dvel0 = ref.dvel;
    for (int j = 0; j < substeps; ++j) {
      Rk4Step(&ref, k * dt + j * dt / substeps, dt / substeps);
    }
    ImuIncrement<double> inc;
    inc.dt = dt;
    inc.dtheta = ref.theta - theta0;
    inc.dvel = ref.dvel - dvel0;
    NavState<double> next;
    StrapdownStep(nav, prev, inc, &next);
    nav = next;
    prev = inc;
    if (k % 200 == 199) {
      const Eigen::Vector3d lla_ref = EcefToLla(ref.r);
      const Eigen::Vector3d d = EnuDifference(lla_ref, nav.lla);
      max_h = std::max(max_h, d.head<2>().norm());
      max_v = std::max(max_v, std::abs(d.z()));
      climb = std::max(climb, std::abs(lla_ref.z() - lla0.z()));
      const Eigen::Matrix3d C_nb_ref = EcefFromEnuRotation(lla_ref).transpose() *
                                       ref.q.toRotationMatrix();
      const double heading = CnbToAttitude(C_nb_ref).z();
      turned += std::abs(WrapPi(heading - last_heading));
      last_heading = heading;
    }
  }
  // The drive is what the test claims: kilometres, curves, climbs.
  const Eigen::Vector3d lla_end = EcefToLla(ref.r);
  const double distance = EnuDifference(lla0, lla_end).head<2>().norm();
  EXPECT_GT(distance, 3000.0);
  EXPECT_GT(turned, DegToRad(500.0));
  EXPECT_GT(climb, 10.0);

  const Eigen::Matrix3d C_en_end = EcefFromEnuRotation(lla_end);
  const Eigen::Vector3d v_ref_n = C_en_end.transpose() * ref.v;
  const Eigen::Quaterniond q_nb_ref(C_en_end.transpose() * ref.q.toRotationMatrix());
  // Agreement (measured: 0.25 mm horizontal, 0.3 mm vertical, 1e-6 m/s,
  // 6e-11 rad). The horizontal error is the mechanization's discretisation,
  // O(dt^2): 1.2 mm at 100 Hz, 0.25 mm at 200 Hz, 0.05 mm at 400 Hz. The
  // vertical carries the difference of the NIMA height expansion of normal
  // gravity from GeographicLib's closed form (independent of dt). Limits
  // 4x above the measurement; a sign error in a transport-rate or Earth-rate
  // term gives metres, and evaluating the transport rate of the attitude
  // update at the previous velocity (a first-order error this test found)
  // gave 1.3 cm.
  EXPECT_LT(max_h, 1e-3);
  EXPECT_LT(max_v, 2e-3);
  EXPECT_LT((nav.v_n - v_ref_n).norm(), 5e-6);
  EXPECT_LT(QuaternionLog(Eigen::Quaterniond(q_nb_ref.conjugate() * nav.q_nb)).norm(), 3e-10);
  RecordProperty("max_horizontal_m", std::to_string(max_h));
  RecordProperty("max_vertical_m", std::to_string(max_v));
  std::printf("drive %.0f m, turned %.0f deg, climb %.1f m; max horizontal %.2e m, "
              "vertical %.2e m\n",
              distance, RadToDeg(turned), climb, max_h, max_v);
}

}  // namespace
}  // namespace bridgenav
