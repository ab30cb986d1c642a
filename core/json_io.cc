#include "core/json_io.h"

#include "core/atomic_write.h"
#include "core/error.h"

namespace yardstick {

std::string DumpJson(const Json& json, int indent) {
  std::string text = json.dump(indent, ' ', false, nlohmann::json::error_handler_t::strict);
  text.push_back('\n');
  return text;
}

void WriteJsonAtomic(const std::filesystem::path& path, const Json& json, int indent) {
  WriteFileAtomic(path, DumpJson(json, indent));
}

Json ReadJsonFile(const std::filesystem::path& path, InputKind kind) {
  const std::string text = ReadInputFile(path, kind);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("'" + path.string() + "' is not valid JSON (byte " + std::to_string(e.byte) + "): " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // out_of_range for numbers beyond a double, among others.
    throw InputError("'" + path.string() + "' cannot be read as JSON: " + e.what());
  }
}

}  // namespace yardstick
