// The stochastic-error part of the reports (docs/report.md): for a noise
// model (`bridgenav report --noise_model`) the Allan deviation of the model
// per axis with each of its terms (white, 1GMP, and the informative bias
// instability, random walk and quantisation), the 1GMP autocorrelation and
// the terms as a table, with the measured Allan curves when identify's
// Allan CSV is given; for an `identify` run (`identify --report`) the
// measured Allan deviation with its confidence band, the fitted Allan model
// and its terms and the ML model, the sample autocovariance of 1 s block
// means with each method's 1GMP, and Table 2.
#ifndef BRIDGENAV_REPORT_NOISE_REPORT_H_
#define BRIDGENAV_REPORT_NOISE_REPORT_H_

#include <array>
#include <string>
#include <vector>

#include "core/noise_model.h"
#include "core/status.h"
#include "identification/pipeline.h"
#include "report/csv_table.h"
#include "report/html_document.h"

namespace bridgenav::report {

// `allan_curves`: identify's Allan CSV (AllanCurvesCsv columns axis, tau_s,
// adev, avar_lo, avar_hi), or null. Errors: a malformed Allan CSV.
Status AppendNoiseModelSections(const ImuNoiseModel& model, const std::string& model_name,
                                const CsvTable* allan_curves, HtmlDocument* doc);

// `series`: the rate series the identification ran on (axis order of
// identification/pipeline.h, SI), for the autocovariance. `model`: the
// noise model written (null: none).
void AppendIdentificationSections(const identification::IdentificationResult& result,
                                  const std::array<std::vector<double>, identification::kNumAxes>& series,
                                  const ImuNoiseModel* model, HtmlDocument* doc);

// Autocovariance at lag k >= 1 of the means of blocks of length block_s of
// a 1GMP (sigma^2, beta) (continuous-time approximation):
//   sigma^2 e^{-beta k T} (e^{beta T} + e^{-beta T} - 2) / (beta T)^2.
double GaussMarkovBlockMeanAcov(double sigma2, double beta_per_s, double block_s, int lag);

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_NOISE_REPORT_H_
