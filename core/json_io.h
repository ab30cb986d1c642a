#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/input_file.h"

namespace yardstick {

using Json = nlohmann::ordered_json;

// Serialises with keys in insertion order; doubles use the shortest text that reads back to
// the same value (round-trip exact, up to 17 significant digits).
std::string DumpJson(const Json& json, int indent = 2);
void WriteJsonAtomic(const std::filesystem::path& path, const Json& json, int indent = 2);
// Throws InputError naming the file and the parser's byte offset, or when the file is not a
// regular file or is over the cap for `kind` (core/input_file.h).
Json ReadJsonFile(const std::filesystem::path& path, InputKind kind = InputKind::kJson);

}  // namespace yardstick
