// bridgenav identify: stochastic error identification of a static IMU record
// (paper sections 3.1 and 4.1): Table 2 (sigma_w^2 and beta per axis, method
// and LOD), the Allan curves and the noise-model file read by the filters and
// the smoother. The work is in identification/pipeline.h and the readers
// (core/io/readers.h); this file parses the flags, reads the record, calls the
// library and writes the outputs atomically (all outputs are prepared before
// any is committed).
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/noise_model.h"
#include "identification/heap_tuning.h"
#include "identification/pipeline.h"
#include "report/html_document.h"
#include "report/noise_report.h"
#include "report/progress.h"

DEFINE_string(lod, "2,6,8", "Wavelet levels of decomposition for the denoised methods");
DEFINE_string(methods, "acf,yw,burg,mcov,allan,ml",
              "Identification methods: acf, acf_lsq, yw, burg, mcov (paper's recipe on the "
              "LOD-denoised series), ml (1GMP + white ML on the raw series), allan");
DEFINE_string(table, "", "Write Table 2 (Markdown) to this file");
DEFINE_string(table_csv, "", "Write Table 2 in long CSV form to this file");
DEFINE_string(allan_csv, "",
              "Write the Allan curves (all axes) as CSV to this file; empty: when the allan "
              "method ran, beside --table (or --out) as <stem>_allan.csv; 'none': not written");
DEFINE_string(model_method, "auto",
              "Method whose 1GMP goes into the noise model (--out): auto (ml if it ran and "
              "succeeded, else allan, burg, mcov, yw, acf_lsq, acf) or a method name; white "
              "noise from the Allan fit when it ran; the Allan B, K, Q are written as "
              "informative only (never used by the filters)");
DEFINE_int32(model_lod, 0, "LOD of --model_method when it is a denoised method (0 = first --lod)");
DEFINE_string(imu_name, "imu", "IMU name recorded in the noise model");
DEFINE_string(wavelet, "db4", "Wavelet of the LOD denoising (dbN, symN, haar)");
DEFINE_string(wavelet_mode, "symmetric", "Wavelet boundary mode: symmetric | periodization");
DEFINE_string(allan_convention, "allantools", "Allan convention: allantools | matlab | smac_mo");
DEFINE_int32(allan_per_decade, 10, "Allan tau points per decade (0 = octave spacing)");
DEFINE_int32(identify_threads, 2, "Worker threads (over axes)");
DEFINE_bool(ml_full_rate, false,
            "With ml: polish the block-mean estimate on the exact full-rate likelihood (Kalman "
            "filter); off by default, see docs/identification.md (issue 8)");
DEFINE_bool(ml_two_components, false,
            "With ml: also fit white + two 1GMPs per axis and choose one or two components by "
            "BIC (identification/gm2_white_ml.h); when two win, the noise model's "
            "used_by_filters holds the dominant one and second_gm the other, which the "
            "filters carry as states (filter.second_gm_states)");

namespace bridgenav::apps {
namespace {

using identification::FieldError;

// What the record can tell about each axis' 1GMP in the noise model, as
// warnings ("" entries are not returned). Limits:
//  - at least 10 correlation times in the record (beta T >= 10): the
//    asymptotic standard error of an AR(1) pole phi from n samples is
//    sqrt((1 - phi^2) / n) (Brockwell & Davis 1991, sec. 8.2), which for
//    phi = exp(-beta dt) gives a relative error of beta of sqrt(2 / (beta T));
//    10 correlation times still leave 45 %;
//  - a correlation time longer than one sample (beta dt < 1), else the 1GMP
//    cannot be told from white noise;
//  - the ML maximum inside its search range [0.2 / T, 5 / (m dt)]
//    (gm_white_ml.h) and the Allan Tc above its lower bound (PipelineOptions).
std::vector<std::string> GmWarnings(const identification::IdentificationResult& result,
                                    const ImuNoiseModel& model) {
  std::vector<std::string> out;
  const double T = static_cast<double>(result.n_samples) * result.dt_s;
  for (int a = 0; a < identification::kNumAxes; ++a) {
    const AxisNoiseModel& m =
        (identification::IsGyroAxis(a) ? model.gyro
                                       : model.accel)[identification::SensorComponent(a)];
    const std::string label =
        std::string(identification::AxisLabel(a)) + " 1GMP (" + m.method + ")";
    if (!(m.gm_sigma > 0.0)) {
      out.push_back(label +
                    ": no correlated term found; the model has none on this axis");
      continue;
    }
    const double beta = m.gm_beta_per_s;
    char buf[512];
    if (beta * T < 10.0) {
      std::snprintf(
          buf, sizeof(buf),
          "%s: the %.6g s record holds only %.3g correlation times (Tc %.6g s); "
          "beta is uncertain by about %.0f %% (sqrt(2 / (beta T)), AR(1) "
          "asymptotics); use a record of at least 10 Tc = %.6g s",
          label.c_str(), T, beta * T, 1.0 / beta, 100.0 * std::sqrt(2.0 / (beta * T)),
          10.0 / beta);
      out.push_back(buf);
    }
    // Issue 8: record-length honesty next to the estimate.
    if (m.uncertainty && m.uncertainty->gm_beta_per_s.known() &&
        m.uncertainty->gm_beta_per_s.hi95 > 1.5 * m.uncertainty->gm_beta_per_s.lo95) {
      const AxisNoiseUncertainty& u = *m.uncertainty;
      // The bound is of the one-component fit; a two-component axis has none.
      char crb[80] = "";
      if (u.gm_beta_crb_rel > 0.0) {
        std::snprintf(crb, sizeof(crb), " (Cramer-Rao bound of sd(beta)/beta %.0f %%)",
                      100.0 * u.gm_beta_crb_rel);
      }
      // What the filters take from the 1GMP, Q = 2 beta sigma^2, is better
      // known than beta: its 95% factor.
      char psd[160] = "";
      if (u.gm_log_psd_sd > 0.0) {
        std::snprintf(psd, sizeof(psd),
                      "; its driving PSD 2 beta sigma^2 (the filters' Q) is known to a factor "
                      "%.2f (95%%)",
                      std::exp(kZ975 * u.gm_log_psd_sd));
      }
      std::snprintf(buf, sizeof(buf),
                    "%s: beta %.3g 1/s, 95%% interval [%.3g, %.3g] 1/s: the %.6g s record "
                    "holds %.3g correlation times%s%s",
                    label.c_str(), beta, u.gm_beta_per_s.lo95, u.gm_beta_per_s.hi95, T,
                    u.record_correlation_times, crb, psd);
      out.push_back(buf);
    }
    if (beta * result.dt_s > 1.0) {
      std::snprintf(
          buf, sizeof(buf),
          "%s: Tc %.3g s is shorter than the sample interval %.3g s (beta dt = %.3g): "
          "the process cannot be told from white noise",
          label.c_str(), 1.0 / beta, result.dt_s, beta * result.dt_s);
      out.push_back(buf);
    }
    const identification::AxisIdentification& ax = result.axes[a];
    if (m.method == "gm_white_ml" && ax.has_ml && ax.ml.beta_at_range_edge) {
      std::snprintf(buf, sizeof(buf),
                    "%s: beta %.6g 1/s is at the edge of the ML search range [0.2 / T, "
                    "5 / (m dt)] = [%.3g, %.3g] 1/s: no interior maximum",
                    label.c_str(), beta, 0.2 / T, 5.0 / ax.ml.block_dt_s);
      out.push_back(buf);
    }
    const double tc_min = result.options.allan_fit.gm_tc_min_s;
    if (m.method == "allan" && tc_min > 0.0 &&
        std::abs(1.0 / beta - tc_min) <= 1e-6 * tc_min) {
      std::snprintf(buf, sizeof(buf),
                    "%s: Tc sits at the lower bound %.3g s of the Allan fit: no interior "
                    "optimum",
                    label.c_str(), tc_min);
      out.push_back(buf);
    }
  }
  return out;
}

// Output files are checked before hours of computation: their directory
// must exist.
Status CheckOutputDirectory(const std::string& flag, const std::string& path) {
  if (path.empty() || path == "none") return Status::Ok();
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
    return FieldError(
        flag, "directory '" + dir.string() + "' of '" + path + "' does not exist");
  }
  return Status::Ok();
}

StatusOr<identification::PipelineOptions> PipelineOptionsFromFlags() {
  identification::PipelineOptions options;
  BRIDGENAV_ASSIGN_OR_RETURN(
      options.methods, identification::ParseIdentMethodList(FLAGS_methods, "methods"));
  BRIDGENAV_ASSIGN_OR_RETURN(options.lods,
                             identification::ParseLodList(FLAGS_lod, "lod"));
  BRIDGENAV_ASSIGN_OR_RETURN(
      options.wavelet_mode,
      identification::ParseWaveletMode(FLAGS_wavelet_mode).WithContext("--wavelet_mode"));
  options.wavelet = FLAGS_wavelet;
  BRIDGENAV_ASSIGN_OR_RETURN(
      options.allan.convention,
      identification::ParseAllanConvention(FLAGS_allan_convention).WithContext("--allan_convention"));
  options.allan_per_decade = FLAGS_allan_per_decade;
  options.threads = FLAGS_identify_threads;
  options.ml_two_components = FLAGS_ml_two_components;
  options.ml.full_rate = FLAGS_ml_full_rate;
  return options;
}

Status Identify() {
  // Process-wide allocator setting for the pipeline's large scratch vectors;
  // what it measured: identification/heap_tuning.h.
  identification::KeepFreedMemoryInHeap();
  BRIDGENAV_ASSIGN_OR_RETURN(identification::PipelineOptions options,
                             PipelineOptionsFromFlags());
  identification::NoiseModelChoice choice;
  choice.lod = FLAGS_model_lod > 0 ? FLAGS_model_lod : options.lods.front();
  choice.imu_name = FLAGS_imu_name;
  const bool auto_model = FLAGS_model_method == "auto";
  if (!auto_model) {
    BRIDGENAV_ASSIGN_OR_RETURN(
        choice.gm_method,
        identification::ParseIdentMethod(FLAGS_model_method).WithContext("--model_method"));
  }

  for (const auto& [flag, path] :
       {std::pair<const char*, const std::string&>{"out", FLAGS_out},
        {"table", FLAGS_table},
        {"table_csv", FLAGS_table_csv},
        {"allan_csv", FLAGS_allan_csv},
        {"report", FLAGS_report}}) {
    BRIDGENAV_RETURN_IF_ERROR(CheckOutputDirectory(flag, path));
  }

  BRIDGENAV_ASSIGN_OR_RETURN(const ImuData imu, ReadImuFromFlags());
  if (imu.samples.size() < 2)
    return DataError(FLAGS_imu, 0, "imu", "fewer than two samples");
  const ImuSequenceStats& st = imu.stats;
  // Identification needs one sampling rate: many gaps are a rate change
  // (200 Hz, then 100 Hz), not drop-outs.
  if (st.gaps > std::max<int64_t>(10, static_cast<int64_t>(imu.samples.size()) / 1000)) {
    return DataError(FLAGS_imu, st.first_gap_line, "time",
                     "the sampling interval changes here (" + std::to_string(st.gaps) +
                         " of " + std::to_string(imu.samples.size()) +
                         " intervals longer than 1.5 x the median " +
                         io::FormatDouble(st.nominal_dt) +
                         " s): identification needs a record at one rate");
  }
  // --rate, when given, agrees with the time stamps (ReadImuFromFlags).
  const double rate_hz = FLAGS_rate > 0.0 ? FLAGS_rate : identification::RecordRateHz(imu);
  const double dt_s = 1.0 / rate_hz;
  if (!(dt_s > 0.0)) return DataError(FLAGS_imu, 0, "rate", "no sample interval");
  if (st.gaps > 0) {
    std::cerr << "warning: " << FLAGS_imu << ":" << st.first_gap_line << ": " << st.gaps
              << " gap(s) in the record (first here); the series is treated as uniform\n";
  }
  std::cerr << "bridgenav identify: " << imu.samples.size() << " samples at " << rate_hz
            << " Hz (" << imu.samples.size() * dt_s << " s); " << st.rows_read
            << " rows read, " << st.duplicates_dropped << " duplicate and "
            << st.out_of_order_dropped << " out-of-order rows dropped, "
            << st.partial_lines_skipped << " partial lines skipped\n";
  report::Progress progress("bridgenav identify", 1.0);
  options.progress = [&progress](const std::string& stage, double fraction) {
    progress.Update(fraction, stage);
  };
  BRIDGENAV_ASSIGN_OR_RETURN(
      const identification::IdentificationResult result,
      identification::IdentifyImu(imu, dt_s, options).WithContext(FLAGS_imu));
  progress.Finish();

  const std::string table = identification::Table2Markdown(result);
  const bool has_allan = result.axes[0].has_allan;
  std::string allan_terms;
  if (has_allan) {
    allan_terms = "### Allan noise terms (fit, datasheet units)\n\n" +
                  identification::AllanTermsMarkdown(result);
  }
  std::printf("%s%s", table.c_str(), allan_terms.c_str());

  // Prepare every output, then commit them together.
  std::vector<std::unique_ptr<io::AtomicFileWriter>> writers;
  auto stage = [&](const std::string& path, const std::string& content) -> Status {
    auto w = std::make_unique<io::AtomicFileWriter>();
    BRIDGENAV_RETURN_IF_ERROR(w->Open(path));
    w->stream() << content;
    writers.push_back(std::move(w));
    return Status::Ok();
  };
  std::optional<ImuNoiseModel> written_model;
  if (!FLAGS_out.empty()) {
    if (auto_model) {
      BRIDGENAV_ASSIGN_OR_RETURN(
          choice.gm_method, identification::DefaultNoiseModelMethod(result, choice.lod));
      std::cerr << "bridgenav identify: noise model 1GMP from "
                << identification::IdentMethodName(choice.gm_method) << "\n";
    }
    BRIDGENAV_ASSIGN_OR_RETURN(const ImuNoiseModel model,
                               identification::BuildNoiseModel(result, choice));
    // The warnings go to stderr and, as comments, into the model file.
    std::string marks;
    for (const std::string& w : GmWarnings(result, model)) {
      std::cerr << "warning: identify: " << w << "\n";
      marks += "# warning: " + w + "\n";
    }
    BRIDGENAV_RETURN_IF_ERROR(stage(FLAGS_out, marks + NoiseModelToYaml(model)));
    written_model = model;
  }
  if (!FLAGS_table.empty())
    BRIDGENAV_RETURN_IF_ERROR(stage(FLAGS_table, table + allan_terms));
  if (!FLAGS_table_csv.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(stage(FLAGS_table_csv, identification::Table2Csv(result)));
  }
  const std::string allan_csv = identification::AllanCurvesCsvPath(
      FLAGS_allan_csv, has_allan, FLAGS_table, FLAGS_out);
  if (!allan_csv.empty()) {
    if (!has_allan) return FieldError("allan_csv", "needs the allan method in --methods");
    BRIDGENAV_RETURN_IF_ERROR(stage(allan_csv, identification::AllanCurvesCsv(result)));
  }
  if (!FLAGS_report.empty()) {
    report::HtmlDocument doc("bridgenav identify: " + FLAGS_imu);
    report::AppendIdentificationSections(result, identification::RateSeriesFromImu(imu),
                                         written_model ? &*written_model : nullptr, &doc);
    BRIDGENAV_RETURN_IF_ERROR(stage(FLAGS_report, doc.Html()));
  }
  for (auto& w : writers) {
    BRIDGENAV_RETURN_IF_ERROR(w->Commit());
    std::cerr << "bridgenav identify: wrote " << w->path() << "\n";
  }
  return Status::Ok();
}

int RunIdentify() {
  const Status s = Identify();
  return s.ok() ? 0 : Fail("identify", s);
}

BRIDGENAV_SUBCOMMAND(Subcommand{
    "identify",
    "stochastic error identification of a static IMU record: Table 2, Allan curves, "
    "noise model",
    "bridgenav identify --imu FILE [--format F ...] [--rate HZ] --lod "
    "2,6,8 "
    "--methods acf,yw,burg,mcov,allan,ml --out noise_model.yaml --table table2.md "
    "[--allan_csv allan.csv] [--report identify.html]",
    "cmd_identify.cc",
    &RunIdentify,
    {BRIDGENAV_IMU_INPUT_FLAGS, "out", "report"}});

}  // namespace
}  // namespace bridgenav::apps
