// One function per subcommand, each in its own cmd_<name>.cpp: it adds the subcommand to the app and
// sets its callback. Callbacks throw orthoset::Error subclasses; main() maps them to exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace orthoset::cli {

// Exit codes of every subcommand (documented in README.md and docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,        ///< any other failure
  kExitUsage = 2,        ///< bad command line
  kExitBadInput = 3,     ///< a file could not be read or is malformed (IoError, FormatError, InvalidInput)
  kExitCase = 4,         ///< an Orthoset case is broken or of a newer schema (CaseError)
  kExitQualityFail = 5,  ///< the command ran but its check failed (e.g. a label file of another mesh)
};

/// Thrown by a subcommand that ran but whose check failed; main() prints it and exits kExitQualityFail.
class CheckFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Registration functions: add one line here and one in main.cpp per new subcommand.
void add_version_command(CLI::App& app);
void add_segment_command(CLI::App& app);
void add_eval_seg_command(CLI::App& app);
void add_deform_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_repair_command(CLI::App& app);
void add_curvature_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_collide_command(CLI::App& app);

}  // namespace orthoset::cli
