// A scene file's text through ParseSceneYaml (YAML, sections, layout, trajectory). The source
// path sits in scenes/ so the shipped assets resolve as they do for the shipped scenes.
#include <string>

#include "fuzz/fuzz_input.h"
#include "renderer/scene_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  yardstick::fuzz::OnlyInputError(
      [&] { yardstick::ParseSceneYaml(text, YARDSTICK_SOURCE_DIR "/scenes/fuzz_input.yaml", 0); });
  return 0;
}
