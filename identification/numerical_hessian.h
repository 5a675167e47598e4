// Central-difference Hessian of a scalar function of a few variables, used
// for the observed information of the ML fits (gm_white_ml.cc,
// gm2_white_ml.cc):
//   H_ii = (f(x + h e_i) - 2 f(x) + f(x - h e_i)) / h^2,
//   H_ij = (f(x + h e_i + h e_j) - f(x + h e_i - h e_j) - f(x - h e_i + h e_j)
//           + f(x - h e_i - h e_j)) / (4 h^2).
#ifndef BRIDGENAV_IDENTIFICATION_NUMERICAL_HESSIAN_H_
#define BRIDGENAV_IDENTIFICATION_NUMERICAL_HESSIAN_H_

#include <Eigen/Core>

namespace bridgenav::identification {

// The Hessian of f at x0 over the leading `dim` coordinates (the others'
// rows and columns stay zero); f0 = f(x0), step h in every coordinate.
template <int N, typename F>
Eigen::Matrix<double, N, N> CentralDifferenceHessian(const F& f,
                                                     const Eigen::Matrix<double, N, 1>& x0,
                                                     double f0, double h, int dim = N) {
  using Vec = Eigen::Matrix<double, N, 1>;
  Eigen::Matrix<double, N, N> hess = Eigen::Matrix<double, N, N>::Zero();
  for (int i = 0; i < dim; ++i) {
    Vec e = Vec::Zero();
    e[i] = h;
    hess(i, i) = (f(Vec(x0 + e)) - 2.0 * f0 + f(Vec(x0 - e))) / (h * h);
    for (int j = i + 1; j < dim; ++j) {
      Vec e2 = Vec::Zero();
      e2[j] = h;
      hess(i, j) = hess(j, i) = (f(Vec(x0 + e + e2)) - f(Vec(x0 + e - e2)) -
                                 f(Vec(x0 - e + e2)) + f(Vec(x0 - e - e2))) /
                                (4.0 * h * h);
    }
  }
  return hess;
}

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_NUMERICAL_HESSIAN_H_
