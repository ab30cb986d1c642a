// A detections file (JSONL: header line, one line per frame) through ReadDetectionsFile.
#include "estimator/detections_io.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = yardstick::fuzz::ScratchFile(data, size, "detections.jsonl");
  yardstick::fuzz::OnlyInputError([&] { yardstick::ReadDetectionsFile(path); });
  return 0;
}
