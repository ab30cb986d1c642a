// A run folder's camera.yaml (OpenCV FileStorage YAML) through ReadCameraYaml.
#include "core/camera.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = yardstick::fuzz::ScratchFile(data, size, "camera.yaml");
  yardstick::fuzz::OnlyInputError([&] { yardstick::ReadCameraYaml(path); });
  return 0;
}
