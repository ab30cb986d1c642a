#include "core/atomic_write.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

fs::path TemporarySibling(const fs::path& path, std::string_view tag) {
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return parent / ("." + path.filename().string() + "." + std::string(tag) + "-" + std::to_string(::getpid()));
}

}  // namespace

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  const fs::path tmp = TemporarySibling(path, "tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + tmp.string() + "'");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw InputError("failed writing '" + path.string() + "' (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("cannot move '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

void CheckOutputDirectory(const fs::path& path, bool overwrite, std::string_view flag) {
  if (path.empty()) throw InputError(std::string(flag) + " is empty");
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) {
      throw InputError(std::string(flag) + " '" + path.string() + "' names an existing file, not a folder");
    }
    if (!overwrite && !fs::is_empty(path, ec)) {
      throw InputError(std::string(flag) + " '" + path.string() +
                       "' already exists and is not empty (pass --overwrite to replace it)");
    }
  }
  const fs::path parent = fs::absolute(path).parent_path();
  if (fs::exists(parent, ec) && !fs::is_directory(parent, ec)) {
    throw InputError(std::string(flag) + " '" + path.string() + "': '" + parent.string() + "' is a file");
  }
}

StagedDirectory::StagedDirectory(fs::path final_path, bool overwrite) : final_path_(std::move(final_path)) {
  CheckOutputDirectory(final_path_, overwrite, "output folder");
  std::error_code ec;
  const fs::path absolute = fs::absolute(final_path_);
  fs::create_directories(absolute.parent_path(), ec);
  if (ec) throw InputError("cannot create '" + absolute.parent_path().string() + "': " + ec.message());
  staging_path_ = TemporarySibling(absolute, "partial");
  fs::remove_all(staging_path_, ec);
  fs::create_directories(staging_path_, ec);
  if (ec) throw InputError("cannot create '" + staging_path_.string() + "': " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_path_, ignored);
  }
}

void StagedDirectory::Commit() {
  std::error_code ec;
  const fs::path absolute = fs::absolute(final_path_);
  if (fs::exists(absolute, ec)) {
    // Move the old folder aside first so a failed rename still leaves one complete copy.
    const fs::path old = TemporarySibling(absolute, "old");
    fs::remove_all(old, ec);
    fs::rename(absolute, old, ec);
    if (ec) throw InputError("cannot replace '" + absolute.string() + "': " + ec.message());
    fs::rename(staging_path_, absolute, ec);
    if (ec) {
      fs::rename(old, absolute, ec);
      throw InputError("cannot move the new output into '" + absolute.string() + "'");
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_path_, absolute, ec);
    if (ec) throw InputError("cannot move the new output into '" + absolute.string() + "': " + ec.message());
  }
  committed_ = true;
}

void WriteFolderAtomic(const fs::path& path, bool overwrite, const std::vector<OutputFile>& files) {
  StagedDirectory staged(path, overwrite);
  WriteFilesAtomic(staged.staging(), files);
  staged.Commit();
}

void WriteFilesAtomic(const fs::path& folder, const std::vector<OutputFile>& files) {
  for (const OutputFile& file : files) WriteFileAtomic(folder / file.name, file.bytes);
}

std::string FileNames(const std::vector<OutputFile>& files) {
  std::string names;
  for (const OutputFile& file : files) names += (names.empty() ? "" : ", ") + file.name;
  return names;
}

}  // namespace yardstick
