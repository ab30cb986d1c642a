// ParsePayload on any bytes: it never throws, and what it accepts formats back to the same text
// (core/payload.h: only the canonical form is accepted).
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/payload.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const yardstick::PayloadParseResult parsed = yardstick::ParsePayload(text);
  if (parsed.payload && yardstick::FormatPayload(*parsed.payload) != text) std::abort();
  if (!parsed.payload && parsed.error.empty()) std::abort();
  return 0;
}
