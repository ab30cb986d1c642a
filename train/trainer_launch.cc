#include "train/trainer_launch.h"

#include <filesystem>
#include <stdexcept>

#include "core/error.h"
#include "core/option_error.h"
#include "core/subprocess.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

void CheckPositive(const char* field, int value, int minimum) {
  if (value < minimum) {
    throw OptionError(field, "= " + std::to_string(value) + ": must be at least " + std::to_string(minimum));
  }
}

}  // namespace

void TrainOptions::Check() const {
  if (out.empty()) throw OptionError("out", "is required");
  if (arch != "unet" && arch != "unetpp") throw OptionError("arch", "= '" + arch + "': expected unet or unetpp");
  CheckPositive("epochs", epochs, 1);
  CheckPositive("steps", steps, 0);
  CheckPositive("width", width, 1);
  CheckPositive("depth", depth, 1);
  CheckPositive("seed", seed, 0);
  CheckPositive("threads", threads, 1);
  if (export_only) return;
  if (dataset.empty()) throw OptionError("dataset", "is required (unless exporting only)");
  std::error_code ec;
  const fs::path train = fs::path(dataset) / "train";
  if (!fs::is_directory(train / "images", ec) || !fs::is_directory(train / "masks", ec)) {
    throw InputError("--dataset '" + dataset + "': expected " + (train / "images").string() + " and " +
                     (train / "masks").string() + " (the output of yardstick generate)");
  }
}

std::vector<std::string> TrainerCommand(const std::string& python, const std::string& script,
                                        const TrainOptions& options) {
  std::vector<std::string> args = {python, script, "--out", options.out};
  if (!options.dataset.empty()) args.insert(args.end(), {"--dataset", options.dataset});
  args.insert(args.end(), {"--arch", options.arch, "--epochs", std::to_string(options.epochs), "--width",
                           std::to_string(options.width), "--depth", std::to_string(options.depth), "--seed",
                           std::to_string(options.seed), "--threads", std::to_string(options.threads)});
  if (options.steps > 0) args.insert(args.end(), {"--steps", std::to_string(options.steps)});
  if (options.resume) args.push_back("--resume");
  if (options.export_only) args.push_back("--export-only");
  args.insert(args.end(), options.extras.begin(), options.extras.end());
  return args;
}

int RunTrainer(const std::string& python, const std::string& script, const TrainOptions& options) {
  options.Check();
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) throw InputError("the training script '" + script + "' is missing");
  // find_spec looks the packages up without importing them (importing torch takes seconds).
  const std::string probe =
      "import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ('torch', 'numpy', 'PIL')))";
  if (RunProcess({python, "-c", probe}, /*quiet=*/true) != 0) {
    throw InputError("yardstick train needs '" + python +
                     "' with torch, numpy and PIL (Debian: apt-get install python3-torch python3-numpy python3-pil)");
  }
  const int rc = RunProcess(TrainerCommand(python, script, options), /*quiet=*/false);
  if (rc == 0 || rc == kExitBadInput) return rc;  // on 2, train.py printed the message
  throw std::runtime_error("train.py exited with " + std::to_string(rc));
}

}  // namespace yardstick
