// bridgenav identify: stochastic error identification of a static IMU record
// (paper sections 3.1 and 4.1): Table 2 (sigma_w^2 and beta per axis, method
// and LOD), the Allan curves and the noise-model file read by the filters and
// the smoother. The work is in identification/pipeline.h and the readers
// (core/io/readers.h); this file parses the flags, reads the record, calls the
// library and writes the outputs atomically (all outputs are prepared before
// any is committed).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/noise_model.h"
#include "identification/heap_tuning.h"
#include "identification/pipeline.h"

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
              "noise and Allan terms come from the Allan fit when it ran");
DEFINE_int32(model_lod, 0, "LOD of --model_method when it is a denoised method (0 = first --lod)");
DEFINE_string(imu_name, "imu", "IMU name recorded in the noise model");
DEFINE_string(wavelet, "db4", "Wavelet of the LOD denoising (dbN, symN, haar)");
DEFINE_string(wavelet_mode, "symmetric", "Wavelet boundary mode: symmetric | periodization");
DEFINE_string(allan_convention, "allantools", "Allan convention: allantools | matlab | smac_mo");
DEFINE_int32(allan_per_decade, 10, "Allan tau points per decade (0 = octave spacing)");
DEFINE_int32(identify_threads, 2, "Worker threads (over axes)");

namespace bridgenav::apps {
namespace {

using identification::FieldError;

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

  BRIDGENAV_ASSIGN_OR_RETURN(const ImuData imu, ReadImuFromFlags());
  if (imu.samples.size() < 2)
    return DataError(FLAGS_imu, 0, "imu", "fewer than two samples");
  // --rate, when given, agrees with the time stamps (ReadImuFromFlags).
  double dt_s = FLAGS_rate > 0.0 ? 1.0 / FLAGS_rate : imu.stats.nominal_dt;
  if (!(dt_s > 0.0)) return DataError(FLAGS_imu, 0, "rate", "no sample interval");
  if (imu.stats.gaps > 0) {
    std::cerr << "bridgenav identify: warning: " << imu.stats.gaps
              << " gaps in the record; the series is treated as uniform\n";
  }
  std::cerr << "bridgenav identify: " << imu.samples.size() << " samples at "
            << 1.0 / dt_s << " Hz (" << imu.samples.size() * dt_s << " s)\n";
  options.progress = [](const std::string& stage, double fraction) {
    std::fprintf(stderr, "bridgenav identify: [%3.0f%%] %s\n", 100.0 * fraction, stage.c_str());
  };
  BRIDGENAV_ASSIGN_OR_RETURN(
      const identification::IdentificationResult result,
      identification::IdentifyImu(imu, dt_s, options).WithContext(FLAGS_imu));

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
  if (!FLAGS_out.empty()) {
    if (auto_model) {
      BRIDGENAV_ASSIGN_OR_RETURN(
          choice.gm_method, identification::DefaultNoiseModelMethod(result, choice.lod));
      std::cerr << "bridgenav identify: noise model 1GMP from "
                << identification::IdentMethodName(choice.gm_method) << "\n";
    }
    BRIDGENAV_ASSIGN_OR_RETURN(const ImuNoiseModel model,
                               identification::BuildNoiseModel(result, choice));
    BRIDGENAV_RETURN_IF_ERROR(stage(FLAGS_out, NoiseModelToYaml(model)));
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
    "stochastic error identification of a static IMU record: Table 2, Allan curves, noise model",
    "bridgenav identify --imu FILE [--format csv|columns|adis16405] --rate HZ --lod 2,6,8 "
    "--methods acf,yw,burg,mcov,allan,ml --out noise_model.yaml --table table2.md "
    "[--allan_csv allan.csv]",
    "cmd_identify.cc", &RunIdentify, {BRIDGENAV_IMU_INPUT_FLAGS, "out"}});

}  // namespace
}  // namespace bridgenav::apps
