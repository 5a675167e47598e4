#include "core/nav_state.h"

namespace bridgenav {
namespace {

// Scale factors of the curvilinear offset and their latitude derivatives
// (Groves 2013, eqs. 2.105-2.106 differentiated):
//   dR_N/dlat = a e^2 sin cos / W^3,  dR_M/dlat = 3 a (1 - e^2) e^2 sin cos / W^5,
//   W = sqrt(1 - e^2 sin^2(lat)).
struct Scales {
  double s_e, s_n;        // (R_N + h) cos(lat), R_M + h
  double ds_e_dlat, ds_n_dlat;
  double ds_e_dh;         // cos(lat); ds_n/dh = 1
};

Scales ScalesAt(const Eigen::Vector3d& lla) {
  const double s = std::sin(lla.x()), c = std::cos(lla.x());
  const double w2 = 1.0 - wgs84::kE2 * s * s;
  const double w = std::sqrt(w2);
  const double r_n = wgs84::kA / w;
  const double r_m = wgs84::kA * (1.0 - wgs84::kE2) / (w2 * w);
  const double dr_n = wgs84::kA * wgs84::kE2 * s * c / (w2 * w);
  const double dr_m = 3.0 * wgs84::kA * (1.0 - wgs84::kE2) * wgs84::kE2 * s * c / (w2 * w2 * w);
  Scales k;
  k.s_e = (r_n + lla.z()) * c;
  k.s_n = r_m + lla.z();
  k.ds_e_dlat = dr_n * c - (r_n + lla.z()) * s;
  k.ds_n_dlat = dr_m;
  k.ds_e_dh = c;
  return k;
}

}  // namespace

void MinusJacobians(const NavState<double>& y, const NavState<double>& x,
                    ErrorStateMatrix* J_y, ErrorStateMatrix* J_x) {
  const Scales kx = ScalesAt(x.lla);
  const Eigen::Vector3d psi = QuaternionLog(Eigen::Quaterniond(x.q_nb * y.q_nb.conjugate()));
  const Eigen::Vector3d d_pos = CurvilinearOffset<double>(x.lla, y.lla);
  const double dlon = d_pos.x() / kx.s_e;
  const double dlat = y.lla.x() - x.lla.x();
  if (J_y != nullptr) {
    const Scales ky = ScalesAt(y.lla);
    J_y->setIdentity();
    (*J_y)(kPos + 0, kPos + 0) = kx.s_e / ky.s_e;
    (*J_y)(kPos + 1, kPos + 1) = kx.s_n / ky.s_n;
    J_y->block<3, 3>(kAtt, kAtt) = SO3RightJacobianInverse(psi);
  }
  if (J_x != nullptr) {
    *J_x = -ErrorStateMatrix::Identity();
    (*J_x)(kPos + 0, kPos + 1) = dlon * kx.ds_e_dlat / kx.s_n;
    (*J_x)(kPos + 0, kPos + 2) = dlon * kx.ds_e_dh;
    (*J_x)(kPos + 1, kPos + 1) = -1.0 + dlat * kx.ds_n_dlat / kx.s_n;
    (*J_x)(kPos + 1, kPos + 2) = dlat;
    J_x->block<3, 3>(kAtt, kAtt) = -SO3RightJacobianInverse(-psi);
  }
}

void PlusJacobians(const NavState<double>& x, const ErrorState& dx, ErrorStateMatrix* J_x,
                   ErrorStateMatrix* J_dx) {
  const Scales kx = ScalesAt(x.lla);
  const Eigen::Vector3d y_lla = ApplyCurvilinearOffset<double>(x.lla, dx.segment<3>(kPos));
  const Scales ky = ScalesAt(y_lla);
  const Eigen::Vector3d psi = dx.segment<3>(kAtt);
  const double d_e = dx(kPos + 0), d_n = dx(kPos + 1);
  if (J_x != nullptr) {
    J_x->setIdentity();
    (*J_x)(kPos + 0, kPos + 0) = ky.s_e / kx.s_e;
    (*J_x)(kPos + 0, kPos + 1) = -ky.s_e * d_e * kx.ds_e_dlat / (kx.s_e * kx.s_e * kx.s_n);
    (*J_x)(kPos + 0, kPos + 2) = -ky.s_e * d_e * kx.ds_e_dh / (kx.s_e * kx.s_e);
    (*J_x)(kPos + 1, kPos + 1) = ky.s_n / kx.s_n * (1.0 - d_n * kx.ds_n_dlat / (kx.s_n * kx.s_n));
    (*J_x)(kPos + 1, kPos + 2) = -ky.s_n * d_n / (kx.s_n * kx.s_n);
    J_x->block<3, 3>(kAtt, kAtt) = RotationExp<double>(psi).transpose();
  }
  if (J_dx != nullptr) {
    J_dx->setIdentity();
    (*J_dx)(kPos + 0, kPos + 0) = ky.s_e / kx.s_e;
    (*J_dx)(kPos + 1, kPos + 1) = ky.s_n / kx.s_n;
    J_dx->block<3, 3>(kAtt, kAtt) = SO3RightJacobian(psi);
  }
}

}  // namespace bridgenav
