// Chi-square quantiles for innovation gating (error tier (c) of
// docs/architecture.md: outliers are gated, counted and logged).
#ifndef BRIDGENAV_FILTERS_CHI_SQUARE_H_
#define BRIDGENAV_FILTERS_CHI_SQUARE_H_

namespace bridgenav::filters {

// P(X <= x) for X ~ chi-square with `dof` degrees of freedom: the regularised
// lower incomplete gamma function P(dof / 2, x / 2), by its power series below
// a + 1 and Lentz's continued fraction above (Press et al. 2007, sec. 6.2),
// to ~1e-14.
double ChiSquareCdf(int dof, double x);

// The x with ChiSquareCdf(dof, x) = p, 0 < p < 1, by bisection on the CDF
// (to 1e-12 relative). E.g. dof 3, p 0.999: 16.266; dof 6: 22.458.
double ChiSquareQuantile(int dof, double p);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_CHI_SQUARE_H_
