// yardstick: a test bench for drone-based 3D localisation of inventory through QR codes.
#include <CLI/CLI.hpp>

#include <cstdio>

#include <exception>
#include <opencv2/core/utils/logger.hpp>

#include "app/command.h"
#include "core/error.h"
#include "yardstick/version.h"

int main(int argc, char** argv) {
  using namespace yardstick;
  // Our messages name the file and field; OpenCV's own log lines (backend probing for a video
  // it cannot open, say) would only bury them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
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
#endif
#if YARDSTICK_HAVE_GL
  RegisterSweepCommand(app, action);
#endif
  RegisterEstimateCommand(app, action);
  RegisterEvalCommand(app, action);
  RegisterCheckCommand(app, action);
  RegisterTrainCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  try {
    return action ? action() : kExitBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "yardstick: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "yardstick: internal error: %s\n", e.what());
    return kExitInternalError;
  }
}
