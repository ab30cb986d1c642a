#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace yardstick {

class Rng;

// A random payload inside the schema: mostly inventory items (`YS1:I:...`, 1-29 characters),
// sometimes ground codes with random poses, so a segmenter sees both kinds.
std::string SampleTrainingPayload(Rng& rng);

// Payloads from a text file, one per line (blank lines skipped). Throws InputError naming the
// file, line and payload when one does not fit version 3-H.
std::vector<std::string> ReadPayloadFile(const std::filesystem::path& path);

}  // namespace yardstick
