#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/payload.h"
#include "core/qr_symbol.h"

namespace yardstick {

class Rng;

// A random payload inside the schema of at most `max_length` characters (at least 7): mostly
// inventory items (`YS1:I:...`, 1-29 characters), sometimes ground codes with random poses, so a
// segmenter sees both kinds. Below the schema's 35 characters (symbols smaller than 3-H) only
// inventory items short enough, as a ground payload needs about 35.
std::string SampleTrainingPayload(Rng& rng, int max_length = kMaxPayloadLength);

// Payloads from a text file, one per line (blank lines skipped). Throws InputError naming the
// file, line, payload and spec when one does not fit each of `specs`.
std::vector<std::string> ReadPayloadFile(const std::filesystem::path& path,
                                         const std::vector<QrSpec>& specs = {QrSpec{}});

}  // namespace yardstick
