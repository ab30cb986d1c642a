#include "generator/background_library.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

TEST(BackgroundLibraryTest, RejectsMissingEmptyAndUnreadableFolders) {
  EXPECT_THROW(BackgroundLibrary::FromFolder("/nonexistent/backgrounds"), InputError);
  const fs::path empty = fs::temp_directory_path() / "yardstick_empty_backgrounds";
  fs::create_directories(empty);
  EXPECT_THROW(BackgroundLibrary::FromFolder(empty), InputError);
  const fs::path broken = fs::temp_directory_path() / "yardstick_broken_backgrounds";
  fs::create_directories(broken);
  std::FILE* f = std::fopen((broken / "bad.png").c_str(), "wb");
  std::fputs("not a png", f);
  std::fclose(f);
  EXPECT_THROW(BackgroundLibrary::FromFolder(broken), InputError);
}

}  // namespace
}  // namespace yardstick
