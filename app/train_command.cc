// `yardstick train`: trains the learned segmenter. The training itself is Python (PyTorch,
// train/train.py, run with the interpreter found at configure time); this command checks the
// flags, then runs it and passes its exit code on. Why Python: docs/segmentation.md.
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct TrainFlags {
  std::string dataset;
  std::string arch = "unet";
  std::string out;
  int epochs = 20;
  int steps = 0;
  int width = 16;
  int depth = 4;
  int seed = 0;
  int threads = 2;
  bool resume = false;
  bool export_only = false;
  std::vector<std::string> extras;  // passed to train.py as they are (--crop, --lr, ...)
};

#if YARDSTICK_HAVE_TRAINING
// Runs argv[0] with argv, waits; the child's exit code, or -1 if it did not exit normally.
int Spawn(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (quiet) {
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw std::runtime_error("waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

int RunTrain(const TrainFlags& flags) {
#if !YARDSTICK_HAVE_TRAINING
  (void)flags;
  throw InputError(
      "this yardstick was built without training (-DYARDSTICK_BUILD_TRAINING=OFF); reconfigure with "
      "-DYARDSTICK_BUILD_TRAINING=ON (needs /usr/bin/python3 with python3-torch) or run train/train.py directly");
#else
  const std::string python = YARDSTICK_PYTHON;
  const std::string script = YARDSTICK_TRAIN_SCRIPT;
  std::error_code ec;
  if (!flags.export_only) {
    for (const char* split : {"train"}) {
      const fs::path dir = fs::path(flags.dataset) / split;
      if (!fs::is_directory(dir / "images", ec) || !fs::is_directory(dir / "masks", ec)) {
        throw InputError("--dataset '" + flags.dataset + "': expected " + (dir / "images").string() + " and " +
                         (dir / "masks").string() + " (the output of yardstick generate)");
      }
    }
  }
  if (!fs::is_regular_file(script, ec)) throw InputError("the training script '" + script + "' is missing");
  // find_spec looks the packages up without importing them (importing torch takes seconds).
  if (Spawn(
          {python, "-c",
           "import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ('torch', 'numpy', 'PIL')))"},
          /*quiet=*/true) != 0) {
    throw InputError("yardstick train needs '" + python +
                     "' with torch, numpy and PIL (Debian: apt-get install python3-torch python3-numpy python3-pil)");
  }
  std::vector<std::string> args = {python, script, "--out", flags.out};
  if (!flags.dataset.empty()) args.insert(args.end(), {"--dataset", flags.dataset});
  args.insert(args.end(), {"--arch", flags.arch, "--epochs", std::to_string(flags.epochs), "--width",
                           std::to_string(flags.width), "--depth", std::to_string(flags.depth), "--seed",
                           std::to_string(flags.seed), "--threads", std::to_string(flags.threads)});
  if (flags.steps > 0) args.insert(args.end(), {"--steps", std::to_string(flags.steps)});
  if (flags.resume) args.push_back("--resume");
  if (flags.export_only) args.push_back("--export-only");
  args.insert(args.end(), flags.extras.begin(), flags.extras.end());
  const int rc = Spawn(args, /*quiet=*/false);
  if (rc == 0) return kExitOk;
  if (rc == kExitBadInput) return kExitBadInput;  // train.py printed the message
  throw std::runtime_error("train.py exited with " + std::to_string(rc));
#endif
}

}  // namespace

void RegisterTrainCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<TrainFlags>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train the learned QR segmenter (U-Net / U-Net++, Dice loss, Adam) on `yardstick generate` output and "
      "export MODEL.onnx + MODEL.json for --segmenter model:MODEL.json. Runs train/train.py with PyTorch; "
      "further flags (--crop, --batch, --lr, --lr-final, --steps-per-epoch, --val-images, --max-side, "
      "--train-images, --log-every, --checkpoint-every) go to it unchanged.");
  cmd->allow_extras();
  cmd->add_option("--dataset", flags->dataset, "Output folder of yardstick generate (its train/ and val/ splits)");
  cmd->add_option("--arch", flags->arch, "Network")->check(CLI::IsMember({"unet", "unetpp"}))->capture_default_str();
  cmd->add_option("--out", flags->out, "MODEL: writes MODEL.onnx, MODEL.json and the checkpoint MODEL.ckpt")
      ->required();
  cmd->add_option("--epochs", flags->epochs, "Epochs (an epoch = train images / batch steps)")->capture_default_str();
  cmd->add_option("--steps", flags->steps, "Total steps instead of --epochs (a short run)");
  cmd->add_option("--width", flags->width, "Channels at full resolution, doubling per level")->capture_default_str();
  cmd->add_option("--depth", flags->depth, "Down-sampling levels")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "Seed for initialisation and crops")->capture_default_str();
  cmd->add_option("--threads", flags->threads, "PyTorch CPU threads")->capture_default_str();
  cmd->add_flag("--resume", flags->resume, "Continue from MODEL.ckpt");
  cmd->add_flag("--export-only", flags->export_only, "Export MODEL.onnx/.json from MODEL.ckpt and exit");
  cmd->callback([flags, cmd, &action] {
    flags->extras = cmd->remaining();
    if (!flags->export_only && flags->dataset.empty()) throw CLI::RequiredError("--dataset");
    action = [flags] { return RunTrain(*flags); };
  });
}

}  // namespace yardstick
