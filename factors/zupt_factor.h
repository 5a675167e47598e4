// Zero-velocity factor at a node the stationary detector marks as at rest
// (the filter's ZUPT of filters/constraints.h as a smoother factor;
// docs/constraints.md): r = v_n / sigma. BLOCKS: v [3].
#ifndef BRIDGENAV_FACTORS_ZUPT_FACTOR_H_
#define BRIDGENAV_FACTORS_ZUPT_FACTOR_H_

namespace bridgenav::factors {

class ZuptFactor {
 public:
  explicit ZuptFactor(double std_mps) : inv_std_(1.0 / std_mps) {}

  template <typename T>
  bool operator()(const T* v, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = v[k] * T(inv_std_);
    return true;
  }

 private:
  double inv_std_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_ZUPT_FACTOR_H_
