// The other stochastic-model residuals of the smoother (autodiff):
//
// ArFitFactor: the AR(1) prediction error of the paper's eq. 15 on the
// window's bias sequence of one axis,
//   r = w (b_{k+1} - a1 b_k) / s_ar,   a1 = exp(-beta dt),
// with s_ar = sigma_id sqrt(1 - exp(-2 beta_id dt)), the innovation standard
// deviation of the identified AR(1)/1GMP at the node spacing (fixed), and a
// weight w (smoother.ar_weight). It ties a1 = exp(-beta dt) to the data
// through the prediction error alone, as the paper's Burg / Yule-Walker /
// modified-covariance fits do; unlike GmBiasFactor its scale does not move.
// BLOCKS: b_k [3], b_{k+1} [3], log_beta [1].
//
// LogParameterPrior: r = (x - mean) / sd on a log-parametrised scalar (beta
// or sigma; mean and sd of its logarithm from identification).
// BLOCKS: x [1].
//
// RandomWalkBiasFactor: r = (b_{k+1} - b_k) / sqrt(q dt) per axis, q the
// random-walk PSD per axis (the ekf-rw bias model). BLOCKS: b_k [3], b_{k+1} [3].
#ifndef BRIDGENAV_FACTORS_STOCHASTIC_FACTORS_H_
#define BRIDGENAV_FACTORS_STOCHASTIC_FACTORS_H_

#include <cmath>

#include <Eigen/Core>

namespace bridgenav::factors {

class ArFitFactor {
 public:
  ArFitFactor(int axis, double dt_s, double innovation_std, double weight)
      : axis_(axis), dt_(dt_s), scale_(weight / innovation_std) {}
  template <typename T>
  bool operator()(const T* b0, const T* b1, const T* log_beta, T* residual) const {
    using std::exp;
    const T a1 = exp(-exp(log_beta[0]) * T(dt_));
    residual[0] = (b1[axis_] - a1 * b0[axis_]) * T(scale_);
    return true;
  }

 private:
  int axis_;
  double dt_, scale_;
};

class LogParameterPrior {
 public:
  LogParameterPrior(double mean, double sd) : mean_(mean), inv_sd_(1.0 / sd) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[0] - T(mean_)) * T(inv_sd_);
    return true;
  }

 private:
  double mean_, inv_sd_;
};

class RandomWalkBiasFactor {
 public:
  RandomWalkBiasFactor(const Eigen::Vector3d& psd, double dt_s)
      : inv_std_((psd * dt_s).cwiseSqrt().cwiseInverse()) {}
  template <typename T>
  bool operator()(const T* b0, const T* b1, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (b1[k] - b0[k]) * T(inv_std_[k]);
    return true;
  }

 private:
  Eigen::Vector3d inv_std_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_STOCHASTIC_FACTORS_H_
