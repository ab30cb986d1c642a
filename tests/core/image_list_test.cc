#include "core/image_list.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class ImageListTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_image_list_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "sub");
    // Created out of name order: the listing must not follow creation or directory order.
    for (const char* name : {"c.png", "a.JPG", "b.tiff", "notes.txt", "sub/d.png", "sub/e.webp"})
      std::ofstream(root_ / name) << "x";
    fs::create_directories(root_ / "folder.png");  // a folder named like an image is not one
    fs::create_symlink(root_ / "missing.png", root_ / "dangling.png");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(ImageListTest, TopLevelImagesInNameOrder) {
  EXPECT_EQ(ListImageFiles(root_), (std::vector<fs::path>{root_ / "a.JPG", root_ / "b.tiff", root_ / "c.png"}));
}

TEST_F(ImageListTest, RecursiveDescendsIntoSubfolders) {
  EXPECT_EQ(ListImageFiles(root_, ImageListing::kRecursive),
            (std::vector<fs::path>{root_ / "a.JPG", root_ / "b.tiff", root_ / "c.png", root_ / "sub" / "d.png",
                                   root_ / "sub" / "e.webp"}));
}

TEST_F(ImageListTest, AFolderThatCannotBeListedIsBadInputNamingIt) {
  try {
    ListImageFiles(root_ / "absent");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((root_ / "absent").string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(ListImageFiles(root_ / "absent", ImageListing::kRecursive), InputError);
}

}  // namespace
}  // namespace yardstick
