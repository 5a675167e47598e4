// Flags shared by several subcommands (defined in common_flags.cc; a
// subcommand lists the ones it accepts in Subcommand::common_flags) and the
// subcommands' common error exit.
#ifndef BRIDGENAV_APPS_COMMON_FLAGS_H_
#define BRIDGENAV_APPS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include "core/io/input_log.h"
#include "core/status.h"

DECLARE_string(out);
DECLARE_string(config);
DECLARE_int32(seed);
DECLARE_string(imu);
DECLARE_string(gnss);
DECLARE_string(reference);
DECLARE_string(format);
DECLARE_int32(kfgins_gnss_columns);
DECLARE_string(solution);
DECLARE_string(lever_arm_m);
DECLARE_bool(strict_input);

namespace bridgenav::apps {

// The log every reader of the subcommand reports skipped input to: strict
// under --strict_input (a skip is an error); otherwise each of the first few
// skips per file and cause is printed to stderr as it happens,
// "warning: file:line: ...", and PrintInputSummary() prints the totals.
io::InputLog* FlagInputLog();
// "warning: <file>: skipped N line(s): ..." per file with skips (stderr);
// main() calls it after the subcommand.
void PrintInputSummary();

// Reports a failed subcommand: prints "bridgenav <subcommand>: <message>"
// to stderr and returns 1, the exit code of a subcommand that failed on its
// input or configuration.
int Fail(const char* subcommand, const Status& status);
// 0 for OK, else Fail(subcommand, status): the exit code of a subcommand
// whose body returns a Status.
inline int ExitCode(const char* subcommand, const Status& status) {
  return status.ok() ? 0 : Fail(subcommand, status);
}

}  // namespace bridgenav::apps

#endif  // BRIDGENAV_APPS_COMMON_FLAGS_H_
