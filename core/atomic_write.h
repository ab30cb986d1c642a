#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace yardstick {

// `path` made absolute and normalised, without a trailing slash ("run/" is the folder run).
std::filesystem::path AbsoluteOutputPath(const std::filesystem::path& path);

// Refuses (InputError naming `flag` and the path) an output file path that exists and is not
// a regular file, after following symlinks: a device, FIFO, socket or folder is never replaced.
// An empty path passes (an output not asked for).
void CheckOutputFile(const std::filesystem::path& path, std::string_view flag);

// Writes `bytes` to a temporary sibling and renames it onto `path`, so readers never see a
// half-written file. A symlink is written through: its final target is replaced, the link kept.
// Throws InputError when the folder cannot be written or `path` is not a regular file
// (CheckOutputFile).
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

// An output folder built under a temporary sibling ".NAME.partial-HOST-PID" and renamed into
// place by Commit(): a failed or interrupted command (SIGINT, SIGTERM: core/signal_cleanup.h)
// leaves nothing at `final_path`, and staging folders of dead processes of this host are
// cleared at the next start. An exclusive lock on ".NAME.lock" is held from construction to
// destruction, so a second writer to the same folder is refused (InputError). Without
// `overwrite`, an existing non-empty folder is refused, at construction and again right before
// the final rename; with it, the old folder is replaced only on Commit.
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
  struct Lock {
    int fd = -1;
    std::filesystem::path path;
    ~Lock();
  };
  void AcquireLock();

  std::filesystem::path final_path_;
  std::filesystem::path absolute_;
  bool overwrite_ = false;
  Lock lock_;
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
