// Stochastic-error sections of the reports (noise_report.h).
#include "report/noise_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/units.h"
#include "identification/allan_fit.h"
#include "identification/autocovariance.h"

namespace bridgenav::report {
namespace {

using identification::kNumAxes;

constexpr const char* kAxisKeys[kNumAxes] = {"gyr_x", "gyr_y", "gyr_z",
                                             "acc_x", "acc_y", "acc_z"};

// Display units: gyro deg/h, accelerometer mg.
double DisplayScale(int axis) {
  return identification::IsGyroAxis(axis) ? RadPerSToDegPerHour(1.0) : 1e3 / kStandardGravity;
}
const char* DisplayUnit(int axis) { return identification::IsGyroAxis(axis) ? "deg/h" : "mg"; }

std::string Sci(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

const AxisNoiseModel& ModelAxis(const ImuNoiseModel& m, int axis) {
  return identification::IsGyroAxis(axis) ? m.gyro[identification::SensorComponent(axis)]
                                          : m.accel[identification::SensorComponent(axis)];
}

std::vector<double> LogGrid(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    v.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  }
  return v;
}

struct Term {
  std::string name;
  std::function<double(double)> avar;  // tau -> AVAR [SI^2]
};

// Terms of a noise-model axis (what the filters use, then the informative
// Allan terms, which they do not).
std::vector<Term> ModelTerms(const AxisNoiseModel& a) {
  std::vector<Term> t;
  const double n = a.white_noise_density;
  if (n > 0) t.push_back({"white N^2/tau", [n](double tau) { return n * n / tau; }});
  if (a.gm_sigma > 0 && a.gm_beta_per_s > 0) {
    const double s = a.gm_sigma, tc = 1.0 / a.gm_beta_per_s;
    t.push_back({"1GMP (Tc " + Sci(tc) + " s)", [s, tc](double tau) {
                   return identification::GaussMarkovAvar(s, tc, tau);
                 }});
  }
  if (a.informative.bias_instability) {
    const double b = *a.informative.bias_instability;
    t.push_back({"B (informative)", [b](double) { return 2 * std::log(2.0) / kPi * b * b; }});
  }
  if (a.informative.random_walk) {
    const double k = *a.informative.random_walk;
    t.push_back({"K (informative)", [k](double tau) { return k * k * tau / 3; }});
  }
  if (a.informative.quantization) {
    const double q = *a.informative.quantization;
    t.push_back({"Q (informative)", [q](double tau) { return 3 * q * q / (tau * tau); }});
  }
  return t;
}

std::vector<Term> FitTerms(const identification::AllanNoiseTerms& f) {
  std::vector<Term> t;
  if (f.quantization > 0) {
    const double q = f.quantization;
    t.push_back({"Q", [q](double tau) { return 3 * q * q / (tau * tau); }});
  }
  if (f.white > 0) {
    const double n = f.white;
    t.push_back({"N", [n](double tau) { return n * n / tau; }});
  }
  if (f.bias_instability > 0) {
    const double b = f.bias_instability;
    t.push_back({"B", [b](double) { return 2 * std::log(2.0) / kPi * b * b; }});
  }
  if (f.rate_random_walk > 0) {
    const double k = f.rate_random_walk;
    t.push_back({"K", [k](double tau) { return k * k * tau / 3; }});
  }
  if (f.gm_sigma > 0 && f.gm_tc_s > 0) {
    const double s = f.gm_sigma, tc = f.gm_tc_s;
    t.push_back({"1GMP (Tc " + Sci(tc) + " s)",
                 [s, tc](double tau) { return identification::GaussMarkovAvar(s, tc, tau); }});
  }
  return t;
}

struct MeasuredAllan {
  std::vector<double> tau, adev, lo, hi;  // SI
};

// One axis: measured curve (optional), a total model and its terms.
Plot AllanPlot(int axis, const MeasuredAllan& measured, const std::vector<Term>& terms,
               const std::string& total_name, const std::function<double(double)>& total,
               const std::string& extra_name, const std::function<double(double)>& extra,
               double tau_lo, double tau_hi) {
  const double k = DisplayScale(axis);
  Plot p(std::string("Allan deviation: ") + identification::AxisLabel(axis), 500, 340);
  p.x().log = true;
  p.y().log = true;
  p.x().label = "tau [s]";
  p.y().label = std::string("ADEV [") + DisplayUnit(axis) + "]";
  if (!measured.tau.empty()) {
    std::vector<double> a(measured.adev), lo(measured.lo), hi(measured.hi);
    for (size_t i = 0; i < a.size(); ++i) a[i] *= k, lo[i] *= k, hi[i] *= k;
    p.AddBand(measured.tau, lo, hi, kGrey, 0.3, "68% interval");
    p.AddDots(measured.tau, a, kBlack, 2.0, "measured");
  }
  const std::vector<double> grid = LogGrid(tau_lo, tau_hi, 120);
  auto curve = [&](const std::function<double(double)>& f) {
    std::vector<double> y;
    for (double tau : grid) y.push_back(k * std::sqrt(std::max(f(tau), 0.0)));
    return y;
  };
  int c = 1;
  for (const Term& t : terms) {
    LineStyle s;
    s.color = SeriesColor(c++);
    s.dash = "5,3";
    s.width_px = 1.2;
    p.AddLine(grid, curve(t.avar), s, t.name);
  }
  if (total) {
    LineStyle s;
    s.color = kBlue;
    s.width_px = 2.2;
    p.AddLine(grid, curve(total), s, total_name);
  }
  if (extra) {
    LineStyle s;
    s.color = kVermillion;
    s.width_px = 1.8;
    p.AddLine(grid, curve(extra), s, extra_name);
  }
  // Terms far below the curve would stretch the axis over decades.
  double ymax = 0.0;
  for (double v : curve(total ? total : extra)) ymax = std::max(ymax, v);
  for (double v : measured.adev) ymax = std::max(ymax, k * v);
  if (ymax > 0) p.y().min = ymax * 1e-3;
  return p;
}

Status MeasuredFromCsv(const CsvTable& t, int axis, MeasuredAllan* out) {
  BRIDGENAV_RETURN_IF_ERROR(t.Require({"axis", "tau_s", "adev", "avar_lo", "avar_hi"}));
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> tau, t.Numbers("tau_s"));
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> adev, t.Numbers("adev"));
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> lo, t.Numbers("avar_lo"));
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<double> hi, t.Numbers("avar_hi"));
  for (size_t r = 0; r < t.rows(); ++r) {
    if (t.Text(r, "axis") != kAxisKeys[axis]) continue;
    out->tau.push_back(tau[r]);
    out->adev.push_back(adev[r]);
    out->lo.push_back(std::sqrt(std::max(lo[r], 0.0)));
    out->hi.push_back(std::sqrt(std::max(hi[r], 0.0)));
  }
  return Status::Ok();
}

std::vector<std::vector<std::string>> ModelTable(const ImuNoiseModel& m) {
  std::vector<std::vector<std::string>> rows = {
      {"axis", "white (ARW deg/sqrt(h), VRW m/s/sqrt(h))", "1GMP sigma (deg/h, mg)",
       "1GMP Tc [s]", "Tc 95% [s]", "2 beta sigma^2 (the filters' Q): 95% factor", "method",
       "LOD", "B (informative; deg/h, mg)", "K (informative; SI)", "Q (informative; SI)"}};
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisNoiseModel& x = ModelAxis(m, a);
    const bool gyro = identification::IsGyroAxis(a);
    const double white = gyro ? RadPerSqrtSToDegPerSqrtHour(x.white_noise_density)
                              : MpsPerSqrtSToMpsPerSqrtHour(x.white_noise_density);
    const InformativeNoiseTerms& inf = x.informative;
    // The identification's uncertainty (issue 8) where the model has it.
    std::string tc95 = "-", psd95 = "-";
    if (x.gm_beta_per_s > 0 && x.uncertainty) {
      const NoiseTermUncertainty& b = x.uncertainty->gm_beta_per_s;
      if (b.known() && b.lo95 > 0) tc95 = "[" + Sci(1.0 / b.hi95) + ", " + Sci(1.0 / b.lo95) + "]";
      if (x.uncertainty->gm_log_psd_sd > 0) {
        psd95 = "x/ " + Sci(std::exp(kZ975 * x.uncertainty->gm_log_psd_sd));
      }
    }
    rows.push_back({identification::AxisLabel(a), Sci(white), Sci(x.gm_sigma * DisplayScale(a)),
                    x.gm_beta_per_s > 0 ? Sci(1.0 / x.gm_beta_per_s) : "-", tc95, psd95,
                    x.method, std::to_string(x.lod),
                    inf.bias_instability ? Sci(*inf.bias_instability * DisplayScale(a)) : "-",
                    inf.random_walk ? Sci(*inf.random_walk) : "-",
                    inf.quantization ? Sci(*inf.quantization) : "-"});
  }
  return rows;
}

}  // namespace

double GaussMarkovBlockMeanAcov(double sigma2, double beta_per_s, double block_s, int lag) {
  const double x = beta_per_s * block_s;
  // (e^x + e^-x - 2) / x^2 = (2 sinh(x/2) / x)^2, stable for small x.
  const double f = x > 1e-8 ? std::pow(2.0 * std::sinh(0.5 * x) / x, 2) : 1.0;
  return sigma2 * std::exp(-x * lag) * f;
}

Status AppendNoiseModelSections(const ImuNoiseModel& model, const std::string& model_name,
                                const CsvTable* allan_curves, HtmlDocument* doc) {
  doc->Heading(2, "Noise model: " + model_name);
  doc->Paragraph("IMU '" + model.imu_name + "', " + Sci(model.rate_hz) + " Hz, axes " +
                 NoiseModelAxesName(model.axes) +
                 ". The filters use the white noise and the 1GMP; the informative terms "
                 "(B, K, Q) are kept for the record and drawn dashed.");
  doc->Table(ModelTable(model));
  std::vector<std::string> allan, acf;
  const double dt = model.rate_hz > 0 ? 1.0 / model.rate_hz : 0.01;
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisNoiseModel& x = ModelAxis(model, a);
    MeasuredAllan measured;
    if (allan_curves != nullptr) {
      BRIDGENAV_RETURN_IF_ERROR(MeasuredFromCsv(*allan_curves, a, &measured));
    }
    const double tau_lo = measured.tau.empty() ? dt : measured.tau.front();
    const double tau_hi = measured.tau.empty() ? 1e4 : measured.tau.back();
    const Plot p = AllanPlot(a, measured, ModelTerms(x), "model used by the filters",
                             [&x](double tau) { return identification::NoiseModelAvar(x, tau); },
                             "", nullptr, tau_lo, tau_hi);
    allan.push_back(doc->FigureHtml(p));
    if (x.gm_beta_per_s > 0) {
      Plot q(std::string("1GMP autocorrelation: ") + identification::AxisLabel(a), 500, 300);
      q.x().label = "lag [s]";
      q.y().label = "rho";
      q.y().min = 0;
      q.y().max = 1;
      std::vector<double> lag, rho;
      const double tc = 1.0 / x.gm_beta_per_s;
      for (int i = 0; i <= 200; ++i) {
        lag.push_back(5.0 * tc * i / 200);
        rho.push_back(std::exp(-lag.back() / tc));
      }
      LineStyle s;
      s.color = kBlue;
      q.AddLine(lag, rho, s, "exp(-lag / Tc), Tc = " + Sci(tc) + " s");
      acf.push_back(doc->FigureHtml(q));
    }
  }
  doc->Heading(3, "Allan deviation per axis");
  doc->Row(allan);
  if (!acf.empty()) {
    doc->Heading(3, "Autocorrelation of the 1GMP");
    doc->Row(acf);
  }
  return Status::Ok();
}

void AppendIdentificationSections(
    const identification::IdentificationResult& r,
    const std::array<std::vector<double>, identification::kNumAxes>& series,
    const ImuNoiseModel* model, HtmlDocument* doc) {
  doc->Heading(2, "Identification");
  doc->Paragraph(std::to_string(r.n_samples) + " samples at " + Sci(1.0 / r.dt_s) + " Hz (" +
                 Sci(r.n_samples * r.dt_s) + " s).");
  std::vector<std::string> allan, acf;
  const int first_lod = r.options.lods.empty() ? 0 : r.options.lods.front();
  for (int a = 0; a < kNumAxes; ++a) {
    const identification::AxisIdentification& ax = r.axes[a];
    if (ax.has_allan && !ax.allan_curve.empty()) {
      MeasuredAllan m;
      for (const identification::AllanPoint& p : ax.allan_curve) {
        m.tau.push_back(p.tau_s);
        m.adev.push_back(p.adev);
        m.lo.push_back(std::sqrt(std::max(p.avar_lo, 0.0)));
        m.hi.push_back(std::sqrt(std::max(p.avar_hi, 0.0)));
      }
      const identification::AllanNoiseTerms terms = ax.allan_terms;
      std::function<double(double)> ml;
      if (ax.has_ml) {
        AxisNoiseModel x;
        x.white_noise_density = ax.ml.white_density;
        x.gm_sigma = ax.ml.sigma;
        x.gm_beta_per_s = ax.ml.beta_per_s;
        ml = [x](double tau) { return identification::NoiseModelAvar(x, tau); };
      }
      const bool fitted = ax.allan_error.empty();
      const Plot p = AllanPlot(
          a, m, fitted ? FitTerms(terms) : std::vector<Term>{}, "Allan fit",
          fitted ? std::function<double(double)>(
                       [terms](double tau) { return identification::AllanModelAvar(terms, tau); })
                 : nullptr,
          "ML white + 1GMP", ml, m.tau.front(), m.tau.back());
      allan.push_back(doc->FigureHtml(p, fitted ? "" : "Allan fit failed: " + ax.allan_error));
    }
    // Autocovariance of 1 s block means (white noise averaged down, the
    // 1GMP kept) with each method's 1GMP.
    const std::vector<double>& y = series[a];
    const int64_t m = std::max<int64_t>(1, std::llround(1.0 / r.dt_s));
    const int64_t nb = static_cast<int64_t>(y.size()) / m;
    if (nb < 20) continue;
    std::vector<double> blocks(static_cast<size_t>(nb));
    for (int64_t b = 0; b < nb; ++b) {
      double s = 0;
      for (int64_t i = 0; i < m; ++i) s += y[static_cast<size_t>(b * m + i)];
      blocks[static_cast<size_t>(b)] = s / static_cast<double>(m);
    }
    const double tb = static_cast<double>(m) * r.dt_s;
    double tc_max = 0;
    for (const identification::MethodEstimate& e : ax.estimates) {
      if (e.ok && (e.lod == first_lod || e.lod == 0)) tc_max = std::max(tc_max, e.tc_s);
    }
    const int max_lag = static_cast<int>(std::clamp<int64_t>(
        static_cast<int64_t>(std::ceil(4.0 * std::max(tc_max, 10 * tb) / tb)), 10, nb / 4));
    StatusOr<std::vector<double>> acov = identification::Autocovariance(blocks, max_lag);
    if (!acov.ok()) continue;
    const double k2 = DisplayScale(a) * DisplayScale(a);
    Plot q(std::string("Autocovariance of 1 s means: ") + identification::AxisLabel(a), 500, 320);
    q.x().label = "lag [s]";
    q.y().label = std::string("[(") + DisplayUnit(a) + ")^2]";
    std::vector<double> lag, val;
    for (int k = 1; k <= max_lag; ++k) {
      lag.push_back(k * tb);
      val.push_back(k2 * acov.value()[static_cast<size_t>(k)]);
    }
    q.AddDots(lag, val, kBlack, 1.6, "sample (lags >= 1 block)");
    int c = 0;
    for (const identification::MethodEstimate& e : ax.estimates) {
      if (!e.ok || !(e.lod == first_lod || e.lod == 0) || !(e.beta_per_s > 0)) continue;
      std::vector<double> fit;
      for (int k = 1; k <= max_lag; ++k) {
        fit.push_back(k2 * GaussMarkovBlockMeanAcov(e.sigma2, e.beta_per_s, tb, k));
      }
      LineStyle s;
      s.color = SeriesColor(c++);
      s.width_px = 1.4;
      std::string name = identification::IdentMethodName(e.method);
      if (e.lod > 0) name += " LOD " + std::to_string(e.lod);
      q.AddLine(lag, fit, s, name + " (Tc " + Sci(e.tc_s) + " s)");
    }
    acf.push_back(doc->FigureHtml(q));
  }
  if (!allan.empty()) {
    doc->Heading(3, "Allan deviation per axis");
    doc->Row(allan);
  }
  if (!acf.empty()) {
    doc->Heading(3, "Autocovariance with the 1GMP fits");
    doc->Paragraph("Lags of at least one block: the white noise does not enter; a 1GMP "
                   "(sigma^2, beta) gives sigma^2 exp(-beta lag) times the block-averaging "
                   "factor (2 sinh(beta T / 2) / (beta T))^2.");
    doc->Row(acf);
  }
  doc->Heading(3, "Table 2");
  doc->Markdown(identification::Table2Markdown(r));
  if (r.axes[0].has_allan) doc->Markdown(identification::AllanTermsMarkdown(r));
  if (model != nullptr) {
    doc->Heading(3, "Noise model written");
    doc->Table(ModelTable(*model));
  }
}

}  // namespace bridgenav::report
