// An estimate.json through ReadEstimatedPositions (what `eval score --estimate` reads).
#include "estimator/estimate_io.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = yardstick::fuzz::ScratchFile(data, size, "estimate.json");
  yardstick::fuzz::OnlyInputError([&] { yardstick::ReadEstimatedPositions(path); });
  return 0;
}
