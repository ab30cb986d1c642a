#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace yardstick {

using Json = nlohmann::ordered_json;

// Serialises with keys in insertion order; doubles use the shortest text that reads back to
// the same value (round-trip exact, up to 17 significant digits).
std::string DumpJson(const Json& json, int indent = 2);
void WriteJsonAtomic(const std::filesystem::path& path, const Json& json, int indent = 2);
// Throws InputError naming the file and the parser's byte offset.
Json ReadJsonFile(const std::filesystem::path& path);

}  // namespace yardstick
