// OpenFrames (detector/frame_sources.h): exactly one of --run, --video, --images; the last two
// need --camera. Both refusals come before any file is opened.
#include "detector/frame_sources.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace yardstick {
namespace {

std::string ErrorOf(const FrameSourceSpec& spec) {
  try {
    OpenFrames(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

const std::string kMissing = "/nonexistent/yardstick-frame-sources";

TEST(OpenFramesTest, NoSourceIsAnInputErrorNamingTheFlags) {
  const std::string message = ErrorOf(FrameSourceSpec());
  EXPECT_NE(message.find("exactly one of --run, --video, --images"), std::string::npos) << message;
}

TEST(OpenFramesTest, TwoOrThreeSourcesAreAnInputError) {
  FrameSourceSpec spec;
  spec.run = kMissing + "/run";
  spec.video = kMissing + "/video.mp4";
  spec.camera = kMissing + "/camera.yaml";
  EXPECT_NE(ErrorOf(spec).find("exactly one of"), std::string::npos);
  spec = FrameSourceSpec();
  spec.video = kMissing + "/video.mp4";
  spec.images = kMissing + "/images";
  spec.camera = kMissing + "/camera.yaml";
  EXPECT_NE(ErrorOf(spec).find("exactly one of"), std::string::npos);
  spec.run = kMissing + "/run";
  EXPECT_NE(ErrorOf(spec).find("exactly one of"), std::string::npos);
}

TEST(OpenFramesTest, VideoOrImagesWithoutCameraNameCamera) {
  FrameSourceSpec video;
  video.video = kMissing + "/video.mp4";
  const std::string video_message = ErrorOf(video);
  EXPECT_NE(video_message.find("--camera"), std::string::npos) << video_message;
  FrameSourceSpec images;
  images.images = kMissing + "/images";
  const std::string images_message = ErrorOf(images);
  EXPECT_NE(images_message.find("--camera"), std::string::npos) << images_message;
}

// With one source (and a camera), OpenFrames goes on to open it: a missing one is that reader's
// error, not a refusal of the flags.
TEST(OpenFramesTest, OneSourceIsOpened) {
  FrameSourceSpec run;
  run.run = kMissing + "/run";
  const std::string run_message = ErrorOf(run);
  EXPECT_EQ(run_message.find("exactly one of"), std::string::npos) << run_message;
  EXPECT_EQ(run_message.find("--camera"), std::string::npos) << run_message;
  FrameSourceSpec images;
  images.images = kMissing + "/images";
  images.camera = kMissing + "/camera.yaml";
  const std::string images_message = ErrorOf(images);
  EXPECT_EQ(images_message.find("exactly one of"), std::string::npos) << images_message;
  EXPECT_EQ(images_message.find("need --camera"), std::string::npos) << images_message;
}

}  // namespace
}  // namespace yardstick
