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
// LogParameterJointPrior: the bivariate Gaussian prior of (ln beta,
// ln sigma) around (mean_b, mean_s) with sds s_b, s_s and correlation rho
// (identification's joint width, GmLogJointStdDev), whitened by the
// Cholesky factor: r0 = d_b / s_b, r1 = (d_s - rho s_s r0) / (s_s sqrt(1 -
// rho^2)), so r0^2 + r1^2 = d' Sigma^-1 d. |rho| is capped at 0.99.
// BLOCKS: ln beta [1], ln sigma [1].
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

class LogParameterJointPrior {
 public:
  LogParameterJointPrior(double mean_b, double mean_s, double sd_b, double sd_s, double rho)
      : mean_b_(mean_b), mean_s_(mean_s), inv_sd_b_(1.0 / sd_b), sd_s_(sd_s),
        rho_(rho > 0.99 ? 0.99 : (rho < -0.99 ? -0.99 : rho)),
        inv_cond_(1.0 / (sd_s * std::sqrt(1.0 - rho_ * rho_))) {}
  template <typename T>
  bool operator()(const T* log_beta, const T* log_sigma, T* residual) const {
    residual[0] = (log_beta[0] - T(mean_b_)) * T(inv_sd_b_);
    residual[1] = (log_sigma[0] - T(mean_s_) - T(rho_ * sd_s_) * residual[0]) * T(inv_cond_);
    return true;
  }

 private:
  double mean_b_, mean_s_, inv_sd_b_, sd_s_, rho_, inv_cond_;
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
