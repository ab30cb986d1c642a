#include "generator/background_cache.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_io.h"
#include "core/image_list.h"
#include "core/rng.h"
#include "generator/background_library.h"
#include "generator/background_photo.h"
#include "generator/image_header.h"
#include "generator/png_decode.h"
#include "tests/support/test_skip.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

constexpr int kShortSide = BackgroundLibrary::kCachedShortSide;

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// A photo-like image (smooth gradients, noise and edges) so that JPEG and the reduction both
// have work to do.
cv::Mat TestPhoto(int width, int height, int channels, uint64_t seed) {
  Rng rng(seed);
  cv::Mat image(height, width, CV_8UC(channels));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const double v = 128 + 90 * std::sin(x * 0.013 * (c + 1) + y * 0.007) + rng.Uniform(-20, 20);
        image.ptr<uint8_t>(y)[x * channels + c] = cv::saturate_cast<uint8_t>(v);
      }
    }
  }
  cv::circle(image, {width / 3, height / 2}, height / 4, cv::Scalar::all(250), 9);
  if (channels == 4) {  // partly transparent: OpenImageIO premultiplies, so this takes its route
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) image.at<cv::Vec4b>(y, x)[3] = static_cast<uint8_t>((x * 255) / width);
  }

  return image;
}

// RGBA with every alpha 255, as most RGBA wallpapers are.
cv::Mat OpaqueRgba(int width, int height, uint64_t seed) {
  cv::Mat opaque;
  cv::cvtColor(TestPhoto(width, height, 3, seed), opaque, cv::COLOR_BGR2BGRA);
  return opaque;
}

class BackgroundCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_background_cache_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(photos());
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path photos() const { return root_ / "photos"; }
  fs::path cache_dir() const { return root_ / "cache"; }

  // Photos larger than the kept size in each route: JPEG baseline, progressive and grey
  // (OpenCV's decoder), PNG RGB, opaque RGBA and grey (png_decode), translucent RGBA
  // (OpenImageIO).
  std::vector<fs::path> WritePhotos() const {
    std::vector<fs::path> paths;
    auto write = [&](const std::string& name, const cv::Mat& image, std::vector<int> params) {
      paths.push_back(photos() / name);
      EXPECT_TRUE(cv::imwrite(paths.back().string(), image, params)) << name;
    };
    write("a_baseline.jpg", TestPhoto(1700, 1000, 3, 1), {cv::IMWRITE_JPEG_QUALITY, 90});
    write("b_progressive.jpg", TestPhoto(1200, 1500, 3, 2), {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
    write("c_grey.jpg", TestPhoto(1100, 1000, 1, 3), {});
    write("d_rgb.png", TestPhoto(1300, 1000, 3, 4), {});
    write("e_rgba.png", TestPhoto(1000, 1100, 4, 5), {});
    write("g_opaque_rgba.png", OpaqueRgba(1200, 1000, 7), {});
    write("h_grey.png", TestPhoto(1000, 1300, 1, 8), {cv::IMWRITE_PNG_COMPRESSION, 9});
    write("f_small.jpg", TestPhoto(500, 400, 3, 6), {});  // not reduced: never cached
    return paths;
  }

  fs::path root_;
};

TEST_F(BackgroundCacheTest, HeadersGiveOpenImageIosSizesAndRoutes) {
  const std::vector<fs::path> paths = WritePhotos();
  for (const fs::path& path : paths) {
    const std::optional<ImageHeader> header = ReadImageHeader(path);
    ASSERT_TRUE(header) << path;
    const cv::Mat decoded = ReadImageBgr8(path);
    EXPECT_EQ(header->width, decoded.cols) << path;
    EXPECT_EQ(header->height, decoded.rows) << path;
    EXPECT_EQ(header->opencv_decodes_same, path.extension() == ".jpg") << path;
  }
  std::ofstream(photos() / "text.jpg") << "not an image";
  EXPECT_FALSE(ReadImageHeader(photos() / "text.jpg"));
  std::ofstream(photos() / "cut.jpg", std::ios::binary) << std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF", 10);
  EXPECT_FALSE(ReadImageHeader(photos() / "cut.jpg"));
  EXPECT_FALSE(ReadImageHeader(photos() / "missing.png"));
}

TEST_F(BackgroundCacheTest, EveryRouteGivesTheReferenceBytes) {
  const BackgroundCache cache(cache_dir());
  for (const fs::path& path : WritePhotos()) {
    const cv::Mat reference = ReducedPhotoReference(path, kShortSide);
    const BackgroundPhoto uncached = LoadBackgroundPhoto(path, kShortSide, nullptr);
    const BackgroundPhoto cold = LoadBackgroundPhoto(path, kShortSide, &cache);
    const BackgroundPhoto warm = LoadBackgroundPhoto(path, kShortSide, &cache);
    EXPECT_TRUE(SameBytes(uncached.image, reference)) << path;
    EXPECT_TRUE(SameBytes(cold.image, reference)) << path;
    EXPECT_TRUE(SameBytes(warm.image, reference)) << path;
    EXPECT_FALSE(cold.from_cache) << path;
    const bool reduced = std::min(reference.cols, reference.rows) == kShortSide;
    EXPECT_EQ(warm.from_cache, reduced) << path;
  }
  // One entry per reduced photo, no temporary file left.
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(cache_dir())) {
    EXPECT_EQ(entry.path().extension(), ".zlib") << entry.path();
    ++entries;
  }
  EXPECT_EQ(entries, 7);
}

TEST_F(BackgroundCacheTest, SimplePngsDecodeToOpenImageIosBytes) {
  const std::vector<fs::path> paths = WritePhotos();
  // Our own writer's PNGs (Up filter only) beside libpng's (cv::imwrite: every filter type).
  const fs::path up = photos() / "up_filter.png";
  WriteImageAtomic(up, TestPhoto(301, 203, 3, 11));
  int fast = 0;
  for (const fs::path& path : {up, photos() / "d_rgb.png", photos() / "g_opaque_rgba.png", photos() / "h_grey.png"}) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes(std::istreambuf_iterator<char>(in), {});
    const std::optional<cv::Mat> decoded = DecodeSimplePngBgr8(bytes);
    ASSERT_TRUE(decoded) << path;
    EXPECT_TRUE(SameBytes(*decoded, ReadImageBgr8(path))) << path;
    ++fast;
    // Cut short or a bit flipped in the pixels: refused, never wrong pixels.
    EXPECT_FALSE(DecodeSimplePngBgr8(bytes.substr(0, bytes.size() * 2 / 3))) << path;
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x04;
    EXPECT_FALSE(DecodeSimplePngBgr8(flipped)) << path;
  }
  EXPECT_EQ(fast, 4);
  std::ifstream in(photos() / "e_rgba.png", std::ios::binary);
  EXPECT_FALSE(DecodeSimplePngBgr8(std::string(std::istreambuf_iterator<char>(in), {})));  // translucent
  EXPECT_FALSE(DecodeSimplePngBgr8("not a png"));
}

TEST_F(BackgroundCacheTest, InstalledWallpapersTakeTheFastRoutesToTheSameBytes) {
  std::vector<fs::path> installed;
  for (const fs::path root : {"/usr/share/backgrounds/mate/nature", "/usr/share/wallpapers/Flow/contents/images"}) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) continue;
    for (const fs::path& path : ListImageFiles(root))
      if (const auto header = ReadImageHeader(path); header && header->opencv_decodes_same && installed.size() < 4)
        installed.push_back(path);
  }
  std::error_code ec;
  if (fs::is_directory("/usr/share/backgrounds/mate/desktop", ec)) {
    int pngs = 0;
    for (const fs::path& path : ListImageFiles("/usr/share/backgrounds/mate/desktop"))
      if (path.extension() == ".png" && pngs++ < 3) installed.push_back(path);
  }
  if (installed.empty()) YARDSTICK_SKIP() << "no Debian wallpapers installed (scripts/install-deps.sh)";
  for (const fs::path& path : installed) {
    EXPECT_TRUE(
        SameBytes(LoadBackgroundPhoto(path, kShortSide, nullptr).image, ReducedPhotoReference(path, kShortSide)))
        << path;
  }
}

TEST_F(BackgroundCacheTest, DamagedEntriesAreMissesAndRewritten) {
  const BackgroundCache cache(cache_dir());
  const fs::path path = WritePhotos().front();
  const cv::Mat reference = ReducedPhotoReference(path, kShortSide);
  ASSERT_FALSE(LoadBackgroundPhoto(path, kShortSide, &cache).from_cache);
  std::ifstream in(path, std::ios::binary);
  const std::string key = BackgroundCache::Key(std::string(std::istreambuf_iterator<char>(in), {}));
  const fs::path entry = cache.EntryPath(key);
  ASSERT_TRUE(fs::exists(entry));
  std::string bytes;
  {
    std::ifstream e(entry, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(e), {});
  }
  auto rewrite = [&](const std::string& content) {
    std::ofstream(entry, std::ios::binary | std::ios::trunc) << content;
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;  // inside the zlib stream: its Adler-32 fails
  for (const std::string& damaged : {flipped, bytes.substr(0, bytes.size() - 7), bytes + "x", std::string("junk\n")}) {
    rewrite(damaged);
    EXPECT_FALSE(cache.Load(key));
    const BackgroundPhoto again = LoadBackgroundPhoto(path, kShortSide, &cache);
    EXPECT_FALSE(again.from_cache);
    EXPECT_TRUE(SameBytes(again.image, reference));
    ASSERT_TRUE(cache.Load(key));  // written again, whole
    EXPECT_TRUE(SameBytes(*cache.Load(key), reference));
  }
}

TEST_F(BackgroundCacheTest, KeysFollowTheBytes) {
  const std::string a = BackgroundCache::Key("photo bytes");
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(a, BackgroundCache::Key("photo bytes"));
  EXPECT_NE(a, BackgroundCache::Key("photo bytez"));
  EXPECT_NE(a, BackgroundCache::Key(""));
}

TEST_F(BackgroundCacheTest, ConcurrentWritersOfOneEntryLeaveItWhole) {
  const BackgroundCache cache(cache_dir());
  const cv::Mat image = TestPhoto(640, 480, 3, 9);
  std::vector<std::thread> threads;
  std::atomic<int> bad{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 15; ++i) {
        cache.Store("same", image);
        const std::optional<cv::Mat> loaded = cache.Load("same");
        if (!loaded || !SameBytes(*loaded, image)) ++bad;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(cache_dir()), fs::directory_iterator()), 1);
}

TEST_F(BackgroundCacheTest, LibraryDrawsTheSameBytesEagerCachedAndLazy) {
  WritePhotos();
  auto draw = [](const BackgroundLibrary& library) {
    std::vector<cv::Mat> samples;
    for (uint64_t i = 0; i < 24; ++i) {
      Rng rng = MakeItemRng(7, "train", i);
      samples.push_back(library.Sample(rng, 256));
    }
    return samples;
  };
  const auto eager = BackgroundLibrary::FromFolder(photos(), nullptr);
  const auto cache = std::make_shared<const BackgroundCache>(cache_dir());
  const auto cold = BackgroundLibrary::FromFolder(photos(), cache);
  const auto warm = BackgroundLibrary::FromFolder(photos(), cache);
  const std::vector<cv::Mat> a = draw(*eager), b = draw(*cold), c = draw(*warm);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(SameBytes(a[i], b[i])) << i;
    EXPECT_TRUE(SameBytes(a[i], c[i])) << i;
  }
  EXPECT_EQ(cold->photos_from_cache(), 0);
  EXPECT_EQ(warm->photos_from_cache() + warm->photos_decoded(), cold->photos_decoded());
  EXPECT_GE(warm->photos_from_cache(), 1);
  EXPECT_LE(warm->photos_decoded(), 1);  // f_small.jpg is not reduced, so never cached
  // Lazy: one image reads one photo.
  const auto lazy = BackgroundLibrary::FromFolder(photos(), nullptr);
  Rng rng = MakeItemRng(7, "train", 0);
  lazy->Sample(rng, 256);
  EXPECT_EQ(lazy->photos_decoded(), 1);
}

TEST(BackgroundCacheEnvironmentTest, FolderFromTheEnvironment) {
  const char* old = std::getenv("YARDSTICK_CACHE_DIR");
  const std::string saved = old ? old : "";
  ::setenv("YARDSTICK_CACHE_DIR", "off", 1);
  EXPECT_EQ(BackgroundCache::FromEnvironment(), nullptr);
  ::setenv("YARDSTICK_CACHE_DIR", "/tmp/somewhere", 1);
  ASSERT_NE(BackgroundCache::FromEnvironment(), nullptr);
  EXPECT_EQ(BackgroundCache::FromEnvironment()->folder(), fs::path("/tmp/somewhere/backgrounds"));
  if (old)
    ::setenv("YARDSTICK_CACHE_DIR", saved.c_str(), 1);
  else
    ::unsetenv("YARDSTICK_CACHE_DIR");
}

}  // namespace
}  // namespace yardstick
