#pragma once

// `yardstick train`: the training itself is Python (PyTorch, train/train.py, run with the
// interpreter found at configure time; why: docs/design/segmentation.md). This launches it with
// checked options and passes its exit code on.

#include <string>
#include <vector>

namespace yardstick {

struct TrainOptions {
  std::string dataset;  // output of `yardstick generate` (its train/ and val/); unused with export_only
  std::string out;      // MODEL: writes MODEL.onnx, MODEL.json, MODEL.ckpt
  std::string arch = "unet";
  int epochs = 20;
  int steps = 0;  // > 0: total steps instead of epochs
  int width = 16;
  int depth = 4;
  int seed = 0;
  int threads = 2;
  bool resume = false;
  bool export_only = false;
  std::vector<std::string> extras;  // passed to train.py as they are (--crop, --lr, ...)
  // OptionError naming the field; InputError when the dataset lacks train/images, train/masks.
  void Check() const;
};

// train.py's command line for `options`, run by `python`.
std::vector<std::string> TrainerCommand(const std::string& python, const std::string& script,
                                        const TrainOptions& options);

// Checks the options, the script and that `python` has torch, numpy and PIL, then runs the
// trainer: 0 on success, 2 when train.py refused its input (it printed why). Throws
// std::runtime_error for any other exit.
int RunTrainer(const std::string& python, const std::string& script, const TrainOptions& options);

}  // namespace yardstick
