// `--site-map`: a yardstick-site-map file or a run folder's markers.json, through ReadSiteMap.
#include "estimator/pose/site_map.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = yardstick::fuzz::ScratchFile(data, size, "site_map.json");
  yardstick::fuzz::OnlyInputError([&] { yardstick::ReadSiteMap(path); });
  return 0;
}
