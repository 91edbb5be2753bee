#include <fmt/core.h>

#include "commands.hpp"

namespace orthoset::cli {

void add_version_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the version and the libraries Orthoset was built with");
  cmd->callback([] {
    fmt::print("orthoset {}\n", ORTHOSET_VERSION);
    fmt::print("licence: GPL-3.0-or-later\n");
  });
}

}  // namespace orthoset::cli
