// yardstick: a test bench for drone-based 3D localisation of inventory through QR codes.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "app/command.h"
#include "app/option_flags.h"
#include "core/error.h"
#include "core/option_error.h"
#include "core/process_settings.h"
#include "yardstick/version.h"

namespace {

// "eval ablation" for `yardstick eval ablation ...`: the parsed subcommand chain.
std::string CommandPath(const CLI::App& app) {
  std::string path;
  for (const CLI::App* command = &app; !command->get_subcommands().empty();) {
    command = command->get_subcommands().front();
    path += (path.empty() ? "" : " ") + command->get_name();
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace yardstick;
  ApplyProcessSettings();  // before any thread: OpenCV silent, images reuse heap pages
  CLI::App app{
      "yardstick: a test bench for drone-based 3D localisation of inventory through QR codes\n"
      "(Yoon, Kim, Youn and Rhee, Appl. Sci. 2023, 13, 10830).",
      "yardstick"};
  app.set_version_flag("--version", std::string(kVersion));
  app.require_subcommand(1);
  CommandAction action;
  RegisterGenerateCommand(app, action);
#if YARDSTICK_HAVE_RENDER
  RegisterRenderCommand(app, action);
  RegisterSweepCommand(app, action);
#endif
  RegisterEstimateCommand(app, action);
  RegisterEvalCommand(app, action);
  RegisterCheckCommand(app, action);
  RegisterTrainCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" that exit 0; every other parse error is bad usage.
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  try {
    return action ? action() : kExitBadInput;
  } catch (const OptionError& e) {
    const std::optional<std::string> flag = FlagOfField(CommandPath(app), e.field());
    std::fprintf(stderr, "yardstick: error: %s %s\n", flag ? flag->c_str() : e.field().c_str(), e.problem().c_str());
    return kExitBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "yardstick: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "yardstick: internal error: %s\n", e.what());
    return kExitInternalError;
  }
}
