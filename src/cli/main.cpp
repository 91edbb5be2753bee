// orthoset: the command-line program. Each subcommand lives in cmd_<name>.cpp.
#include <fmt/core.h>

#include <cstdio>

#include "commands.hpp"
#include "orthoset/mesh/error.hpp"

int main(int argc, char** argv) {
  using namespace orthoset;
  CLI::App app{"Orthoset: digital orthodontic set-up, from a scanned arch to every aligner step"};
  app.set_version_flag("--version", std::string("orthoset ") + ORTHOSET_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  cli::add_version_command(app);
  cli::add_segment_command(app);
  cli::add_eval_seg_command(app);
  cli::add_deform_command(app);
  cli::add_info_command(app);
  cli::add_convert_command(app);
  cli::add_repair_command(app);
  cli::add_curvature_command(app);
  cli::add_render_command(app);
  cli::add_synth_command(app);
  cli::add_collide_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitUsage;
  } catch (const CaseError& e) {
    fmt::print(stderr, "orthoset: error: {}\n", e.what());
    return cli::kExitCase;
  } catch (const IoError& e) {
    fmt::print(stderr, "orthoset: error: {}\n", e.what());
    return cli::kExitBadInput;
  } catch (const InvalidInput& e) {
    fmt::print(stderr, "orthoset: error: {}\n", e.what());
    return cli::kExitBadInput;
  } catch (const cli::CheckFailed& e) {
    fmt::print(stderr, "orthoset: check failed: {}\n", e.what());
    return cli::kExitQualityFail;
  } catch (const std::exception& e) {
    fmt::print(stderr, "orthoset: error: {}\n", e.what());
    return cli::kExitError;
  }
  return cli::kExitOk;
}
