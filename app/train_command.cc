// `yardstick train`: flags into TrainOptions; train/trainer_launch.h runs the Python trainer.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "app/command.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "train/trainer_launch.h"

namespace yardstick {
namespace {

int RunTrain(const TrainOptions& options) {
#if !YARDSTICK_HAVE_TRAINING
  (void)options;
  throw InputError(
      "this yardstick was built without training (-DYARDSTICK_BUILD_TRAINING=OFF); reconfigure with "
      "-DYARDSTICK_BUILD_TRAINING=ON (needs /usr/bin/python3 with python3-torch) or run train/train.py directly");
#else
  return RunTrainer(YARDSTICK_PYTHON, (DataDir() / "train" / "train.py").string(), options);
#endif
}

}  // namespace

void RegisterTrainCommand(CLI::App& app, CommandAction& action) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train the learned QR segmenter (U-Net / U-Net++, Dice loss, Adam) on `yardstick generate` output and "
      "export MODEL.onnx + MODEL.json for --segmenter model:MODEL.json. Runs train/train.py with PyTorch; "
      "further flags (--crop, --batch, --lr, --lr-final, --steps-per-epoch, --val-images, --max-side, "
      "--train-images, --log-every, --checkpoint-every) go to it unchanged.");
  cmd->allow_extras();
  cmd->add_option("--dataset", options->dataset, "Output folder of yardstick generate (its train/ and val/ splits)");
  cmd->add_option("--arch", options->arch, "Network")->check(CLI::IsMember({"unet", "unetpp"}))->capture_default_str();
  cmd->add_option("--out", options->out, "MODEL: writes MODEL.onnx, MODEL.json and the checkpoint MODEL.ckpt")
      ->required();
  cmd->add_option("--epochs", options->epochs, "Epochs (an epoch = train images / batch steps)")->capture_default_str();
  cmd->add_option("--steps", options->steps, "Total steps instead of --epochs (a short run)");
  cmd->add_option("--width", options->width, "Channels at full resolution, doubling per level")->capture_default_str();
  cmd->add_option("--depth", options->depth, "Down-sampling levels")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Seed for initialisation and crops")->capture_default_str();
  cmd->add_option("--threads", options->threads, "PyTorch CPU threads")->capture_default_str();
  cmd->add_flag("--resume", options->resume, "Continue from MODEL.ckpt");
  cmd->add_flag("--export-only", options->export_only, "Export MODEL.onnx/.json from MODEL.ckpt and exit");
  cmd->callback([options, cmd, &action] {
    options->extras = cmd->remaining();
    if (!options->export_only && options->dataset.empty()) throw CLI::RequiredError("--dataset");
    action = [options] { return RunTrain(*options); };
  });
}

}  // namespace yardstick
