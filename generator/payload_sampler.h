#pragma once

#include <string>

namespace yardstick {

class Rng;

// A random payload inside the schema: mostly inventory items (`YS1:I:...`, 1-29 characters),
// sometimes ground codes with random poses, so a segmenter sees both kinds.
std::string SampleTrainingPayload(Rng& rng);

}  // namespace yardstick
