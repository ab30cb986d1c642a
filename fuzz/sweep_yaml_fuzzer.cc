// A sweep file through LoadSweepConfig, and when it loads, its first trial's scene text (the
// overrides and the grid assignment applied to the scene file it names, if that exists).
#include "eval/sweep_config.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = yardstick::fuzz::ScratchFile(data, size, "sweep.yaml");
  yardstick::fuzz::OnlyInputError([&] {
    const yardstick::SweepConfig config = yardstick::LoadSweepConfig(path);
    if (config.trials() > 0) yardstick::MakeTrial(config, config.trials() - 1);
  });
  return 0;
}
