#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "core/json_io.h"
#include "eval/regression_check.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct CheckFlags {
  std::string report, baseline;
  bool update = false;
};

int RunCheck(const CheckFlags& flags) {
  const fs::path ablation_path = fs::path(flags.report) / "ablation.json";
  std::error_code ec;
  if (!fs::is_regular_file(ablation_path, ec)) throw InputError("--report '" + flags.report + "' has no ablation.json");
  const Json ablation = ReadJsonFile(ablation_path);
  if (flags.update) {
    WriteJsonAtomic(flags.baseline, MakeBaseline(ablation));
    std::printf("baseline %s rewritten from %s\n", flags.baseline.c_str(), ablation_path.c_str());
    return kExitOk;
  }
  if (!fs::is_regular_file(flags.baseline, ec)) throw InputError("--baseline '" + flags.baseline + "' does not exist");
  const std::vector<FigureCheck> checks = CompareWithBaseline(ablation, ReadJsonFile(flags.baseline), flags.baseline);
  int regressed = 0;
  for (const FigureCheck& c : checks) regressed += c.regressed();
  std::fputs(FormatChecks(checks).c_str(), stdout);
  std::printf("%d of %zu figures regressed\n", regressed, checks.size());
  return regressed > 0 ? kExitCheckFailed : kExitOk;
}

}  // namespace

void RegisterCheckCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<CheckFlags>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Nightly regression: compare an ablation report's figures with a stored baseline; exit 1 on regression");
  cmd->add_option("--report", flags->report, "Report folder from `eval ablation`")->required();
  cmd->add_option("--baseline", flags->baseline, "Baseline JSON (figures with values and tolerances)")->required();
  cmd->add_flag("--update-baseline", flags->update,
                "Rewrite the baseline from this report (on purpose), keeping tolerances");
  cmd->callback([flags, &action] { action = [flags] { return RunCheck(*flags); }; });
}

}  // namespace yardstick
