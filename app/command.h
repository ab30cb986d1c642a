#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace yardstick {

// A subcommand registers its flags on `app` and returns the action to run once parsing
// succeeded. The action returns an exit code; InputError maps to 2, anything else to 3.
using CommandAction = std::function<int()>;

void RegisterGenerateCommand(CLI::App& app, CommandAction& action);
void RegisterEstimateCommand(CLI::App& app, CommandAction& action);
void RegisterEvalCommand(CLI::App& app, CommandAction& action);
void RegisterCheckCommand(CLI::App& app, CommandAction& action);
void RegisterTrainCommand(CLI::App& app, CommandAction& action);
#if YARDSTICK_HAVE_RENDER
void RegisterRenderCommand(CLI::App& app, CommandAction& action);
void RegisterSweepCommand(CLI::App& app, CommandAction& action);
#endif

}  // namespace yardstick
