#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace yardstick {

// Writes `bytes` to a temporary sibling and renames it onto `path`, so readers never see a
// half-written file. Throws InputError when the folder cannot be written.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

// An output folder built under a temporary sibling name and renamed into place by Commit():
// a failed or interrupted command leaves nothing at `final_path`. Without `overwrite`, an
// existing non-empty folder is refused; with it, the old folder is replaced only on Commit.
class StagedDirectory {
 public:
  StagedDirectory(std::filesystem::path final_path, bool overwrite);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write while the command runs.
  const std::filesystem::path& staging() const { return staging_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }
  void Commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path staging_path_;
  bool committed_ = false;
};

// One file of an output folder: its name inside the folder and its bytes.
struct OutputFile {
  std::string name;
  std::string bytes;
};

// Writes `files` as the folder `path`, built under a temporary sibling and renamed into place
// whole (StagedDirectory), refusing an existing non-empty folder unless `overwrite`.
void WriteFolderAtomic(const std::filesystem::path& path, bool overwrite, const std::vector<OutputFile>& files);

// Writes each of `files` into the existing folder `folder`, each atomically (WriteFileAtomic).
void WriteFilesAtomic(const std::filesystem::path& folder, const std::vector<OutputFile>& files);

// "a, b, c": the files' names, for a closing message.
std::string FileNames(const std::vector<OutputFile>& files);

// Refuses (InputError) an output path that names an existing file or a non-empty folder
// (unless overwrite), or whose parent cannot be created. Called before any work starts.
void CheckOutputDirectory(const std::filesystem::path& path, bool overwrite, std::string_view flag);

}  // namespace yardstick
