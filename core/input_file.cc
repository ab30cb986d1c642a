#include "core/input_file.h"

#include <fstream>
#include <system_error>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {

uint64_t MaxInputBytes(InputKind kind) {
  switch (kind) {
    case InputKind::kYaml:
      return kMaxYamlBytes;
    case InputKind::kCameraYaml:
      return kMaxCameraYamlBytes;
    case InputKind::kJson:
      return kMaxJsonBytes;
    case InputKind::kCocoJson:
      return kMaxCocoJsonBytes;
    case InputKind::kJsonLines:
      return kMaxJsonLinesBytes;
    case InputKind::kTrajectory:
      return kMaxTrajectoryBytes;
    case InputKind::kModel:
      return kMaxModelBytes;
    case InputKind::kImage:
      return kMaxImageBytes;
  }
  return 0;
}

const char* InputKindName(InputKind kind) {
  switch (kind) {
    case InputKind::kYaml:
      return "YAML file";
    case InputKind::kCameraYaml:
      return "camera file";
    case InputKind::kJson:
      return "JSON file";
    case InputKind::kCocoJson:
      return "COCO annotations file";
    case InputKind::kJsonLines:
      return "JSON-lines file";
    case InputKind::kTrajectory:
      return "trajectory file";
    case InputKind::kModel:
      return "model file";
    case InputKind::kImage:
      return "image file";
  }
  return "file";
}

namespace {

std::string TypeName(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::fifo:
      return "a FIFO";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

}  // namespace

void CheckInputFile(const fs::path& path, uint64_t max_bytes, const std::string& what) {
  const std::string named = what + " '" + path.string() + "'";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows links; stat(), never open()
  if (status.type() == fs::file_type::not_found) throw InputError(named + " does not exist");
  if (ec) throw InputError("cannot read " + named + ": " + ec.message());
  if (status.type() != fs::file_type::regular)
    throw InputError(named + " is " + TypeName(status.type()) + ", not a regular file");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError("cannot read " + named + ": " + ec.message());
  if (size > max_bytes) {
    throw InputError(named + " is " + std::to_string(size) + " bytes, over the cap of " + std::to_string(max_bytes) +
                     " bytes (" + std::to_string(max_bytes / kMiB) + " MiB) for such a file");
  }
}

void CheckInputFile(const fs::path& path, InputKind kind) {
  CheckInputFile(path, MaxInputBytes(kind), InputKindName(kind));
}

std::string ReadInputFile(const fs::path& path, InputKind kind) {
  CheckInputFile(path, kind);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + std::string(InputKindName(kind)) + " '" + path.string() + "'");
  const uint64_t cap = MaxInputBytes(kind);
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(in.gcount()));
    if (text.size() > cap) {
      throw InputError(std::string(InputKindName(kind)) + " '" + path.string() + "' grew past the cap of " +
                       std::to_string(cap) + " bytes while it was read");
    }
  }
  if (in.bad()) throw InputError("cannot read " + std::string(InputKindName(kind)) + " '" + path.string() + "'");
  return text;
}

}  // namespace yardstick
