#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "eval/regression_check.h"

namespace yardstick {
namespace {

struct CheckFlags {
  std::string report, baseline;
  bool update = false;
};

int RunCheck(const CheckFlags& flags) {
  const RegressionCheckOutcome outcome = RunRegressionCheck(flags.report, flags.baseline, flags.update);
  std::fputs(outcome.text.c_str(), stdout);
  return outcome.regressed > 0 ? kExitCheckFailed : kExitOk;
}

}  // namespace

void RegisterCheckCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<CheckFlags>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Nightly regression: compare an ablation report's figures with a stored baseline; exit 1 on regression");
  cmd->add_option("--report", flags->report, "Report folder from `eval ablation`")->required();
  cmd->add_option("--baseline", flags->baseline, "Baseline JSON (figures with values and tolerances)")->required();
  cmd->add_flag("--update-baseline", flags->update, "Rewrite the baseline from this report, on purpose");
  cmd->callback([flags, &action] { action = [flags] { return RunCheck(*flags); }; });
}

}  // namespace yardstick
