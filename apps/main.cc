// bridgenav: GPS/INS navigation toolkit. `bridgenav <subcommand> [flags]`.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/text_util.h"
#include "core/io/yaml_util.h"
#include "core/status.h"

namespace bridgenav::apps {
namespace {

std::vector<Subcommand>& Registry() {
  static std::vector<Subcommand> registry;
  return registry;
}

bool FlagBelongsTo(const gflags::CommandLineFlagInfo& f, const Subcommand& cmd) {
  if (io::EndsWith(f.filename, "/" + cmd.flag_file) || f.filename == cmd.flag_file) {
    return true;
  }
  if (io::EndsWith(f.filename, "common_flags.cc")) {
    if (f.name == "config") return true;  // every subcommand takes a config file
    return std::find(cmd.common_flags.begin(), cmd.common_flags.end(), f.name) !=
           cmd.common_flags.end();
  }
  // glog's own flags (--v, --logtostderr, ...) are accepted everywhere.
  return f.filename.find("apps/") == std::string::npos;
}

void PrintTopLevelHelp() {
  std::cout << "bridgenav: low-cost GPS/INS navigation through GNSS outages\n\n"
               "usage: bridgenav <subcommand> [--flags]\n"
               "       bridgenav <subcommand> --help\n\nsubcommands:\n";
  for (const Subcommand& c : Registry()) {
    std::cout << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ')
              << c.summary << "\n";
  }
}

void PrintSubcommandHelp(const Subcommand& cmd) {
  std::cout << "bridgenav " << cmd.name << ": " << cmd.summary << "\n\nusage: " << cmd.usage
            << "\n\nflags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& f : flags) {
    if (f.filename.find("apps/") == std::string::npos || !FlagBelongsTo(f, cmd)) continue;
    std::cout << "  --" << f.name << " (" << f.description << ")\n      type: " << f.type
              << "  default: \"" << f.default_value << "\"\n";
  }
  std::cout << "\nLogging: glog flags such as --v=1 and --logtostderr are accepted.\n";
}

// --config FILE: a YAML mapping whose keys are the subcommand's flag names
// (which carry their units, e.g. duration_s: 7200) and whose values are
// scalars or sequences (joined with commas: lod: [2, 6, 8]). Flags given on
// the command line win over the file. Unknown keys, keys of other
// subcommands and invalid values are errors naming file, line and key.
bridgenav::Status ApplyConfigFile(const std::string& path, const Subcommand& cmd) {
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<bridgenav::io::FlatYamlSetting> settings,
                             bridgenav::io::ReadFlatYamlSettings(path));
  for (const bridgenav::io::FlatYamlSetting& s : settings) {
    const std::string& key = s.key;
    const int line = s.line;
    const std::string& value = s.value;
    gflags::CommandLineFlagInfo info;
    if (key == "config" || !gflags::GetCommandLineFlagInfo(key.c_str(), &info) ||
        info.filename.find("apps/") == std::string::npos || !FlagBelongsTo(info, cmd)) {
      return bridgenav::DataError(path, line, key,
                                  "unknown key (not a flag of 'bridgenav " + cmd.name +
                                      "'; see bridgenav " + cmd.name + " --help)");
    }
    if (!info.is_default) continue;  // the command line wins
    if (gflags::SetCommandLineOption(key.c_str(), value.c_str()).empty()) {
      return bridgenav::DataError(path, line, key,
                                  "invalid value '" + value + "' for a " + info.type + " flag");
    }
  }
  return bridgenav::Status::Ok();
}

}  // namespace

bool RegisterSubcommand(const Subcommand& cmd) {
  Registry().push_back(cmd);
  return true;
}

const std::vector<Subcommand>& Subcommands() { return Registry(); }

}  // namespace bridgenav::apps

int main(int argc, char** argv) {
  using bridgenav::apps::Subcommand;
  auto& registry = bridgenav::apps::Registry();
  std::sort(registry.begin(), registry.end(),
            [](const Subcommand& a, const Subcommand& b) { return a.name < b.name; });
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    bridgenav::apps::PrintTopLevelHelp();
    return argc < 2 ? 1 : 0;
  }
  const std::string name = argv[1];
  auto it = std::find_if(registry.begin(), registry.end(),
                         [&](const Subcommand& c) { return c.name == name; });
  if (it == registry.end()) {
    std::cerr << "bridgenav: unknown subcommand '" << name << "'\n\n";
    bridgenav::apps::PrintTopLevelHelp();
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h") ||
        !std::strcmp(argv[i], "-help")) {
      bridgenav::apps::PrintSubcommandHelp(*it);
      return 0;
    }
  }
  // Shift argv so gflags sees "bridgenav-<name> --flags...".
  std::string prog = std::string("bridgenav ") + name;
  std::vector<char*> args;
  args.push_back(prog.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  int new_argc = static_cast<int>(args.size());
  char** new_argv = args.data();
  gflags::SetUsageMessage(it->usage);
  FLAGS_logtostderr = true;
  gflags::ParseCommandLineFlags(&new_argc, &new_argv, /*remove_flags=*/true);
  if (new_argc > 1) {
    std::cerr << "bridgenav " << name << ": unexpected argument '" << new_argv[1]
              << "' (see bridgenav " << name << " --help)\n";
    return 2;
  }
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const auto& f : flags) {
    if (!f.is_default && !bridgenav::apps::FlagBelongsTo(f, *it)) {
      std::cerr << "bridgenav " << name << ": flag --" << f.name
                << " does not apply to this subcommand (see bridgenav " << name
                << " --help)\n";
      return 2;
    }
  }
  if (!FLAGS_config.empty()) {
    const bridgenav::Status st = bridgenav::apps::ApplyConfigFile(FLAGS_config, *it);
    if (!st.ok()) {
      std::cerr << "bridgenav " << name << ": " << st.message() << "\n";
      return 2;
    }
  }
  google::InitGoogleLogging(argv[0]);
  const int rc = it->run();
  bridgenav::apps::PrintInputSummary();
  return rc;
}
