// The EGL backend against the OSMesa one: same scene, same poses. Where EGL draws on llvmpipe (this
// machine, CI) the pixels must be the same bytes; on a GPU, the same codes in the same places.
// Also: contexts on worker threads that exit, and both backends on one thread.

#include <cstring>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "renderer/frame_renderer.h"
#include "renderer/gl/gl_api.h"
#include "renderer/gl/gl_context.h"
#include "renderer/scene.h"
#include "renderer/scene_yaml.h"
#include "renderer/trajectory.h"

namespace yardstick {
namespace {

const std::string kPaperYard = std::string(YARDSTICK_SOURCE_DIR) + "/scenes/paper_yard.yaml";

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// Share of pixels whose instance id differs.
double MaskDisagreement(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat differ;
  cv::compare(a, b, differ, cv::CMP_NE);
  return static_cast<double>(cv::countNonZero(differ)) / static_cast<double>(a.total());
}

std::string EglRendererName() {
  const std::unique_ptr<GlContext> context = MakeEglContext();
  context->MakeCurrent();
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

TEST(EglBackendTest, MakesAnOpenGl45CoreContext) {
  const std::unique_ptr<GlContext> context = MakeEglContext();
  context->MakeCurrent();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 45) << glGetString(GL_VERSION);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_STREQ(context->backend(), "EGL");
}

TEST(EglBackendTest, DrawsWhatOsmesaDraws) {
  const Scene scene = LoadSceneFile(kPaperYard, 3);
  const Trajectory trajectory(scene.trajectory);
  auto osmesa = MakeGlRenderer(scene, RenderBackend::kOsmesa);
  auto egl = MakeGlRenderer(scene, RenderBackend::kEgl);
  const bool llvmpipe = EglRendererName().find("llvmpipe") != std::string::npos;
  for (double t : {0.0, 2.5, 5.0, 7.5}) {
    const Pose pose = trajectory.PoseAt(t);
    // Interleaved on one thread: each Render makes its own context current.
    const RenderedView a = osmesa->Render(pose, true);
    const RenderedView b = egl->Render(pose, true);
    ASSERT_EQ(a.image.size(), b.image.size());
    if (llvmpipe) {
      EXPECT_TRUE(SameBytes(a.image, b.image)) << "t = " << t;
      EXPECT_TRUE(SameBytes(a.instance_mask, b.instance_mask)) << "t = " << t;
      EXPECT_TRUE(SameBytes(a.depth, b.depth)) << "t = " << t;
    } else {
      // Another rasteriser: edge pixels may fall either way, nothing more.
      EXPECT_LT(MaskDisagreement(a.instance_mask, b.instance_mask), 1e-3) << "t = " << t;
    }
  }
}

TEST(EglBackendTest, ContextsOnThreadsThatExit) {
  // Contexts made, used and destroyed on threads of their own draw what the main thread's does.
  const Scene scene = LoadSceneFile(kPaperYard, 3);
  const Pose pose = Trajectory(scene.trajectory).PoseAt(1.0);
  const RenderedView reference = MakeGlRenderer(scene, RenderBackend::kEgl)->Render(pose, false);
  for (int round = 0; round < 3; ++round) {
    std::vector<cv::Mat> images(2);
    std::vector<std::thread> threads;
    for (int k = 0; k < 2; ++k) {
      threads.emplace_back(
          [&, k] { images[k] = MakeGlRenderer(scene, RenderBackend::kEgl)->Render(pose, false).image; });
    }
    for (std::thread& thread : threads) thread.join();
    for (const cv::Mat& image : images) EXPECT_TRUE(SameBytes(image, reference.image)) << "round " << round;
  }
}

// The render pipeline destroys on the main thread the backends its release pass misses, while
// their worker threads live on: a renderer must draw and go on any thread after drawing on
// another (an EGL context left current on the worker refused the main thread, EGL_BAD_ACCESS,
// and was freed at the worker's exit: a corrupted heap).
TEST(EglBackendTest, DrawsOnOneThreadThenAnotherAndGoesOnAThird) {
  const Scene scene = LoadSceneFile(kPaperYard, 3);
  const Pose pose = Trajectory(scene.trajectory).PoseAt(1.0);
  std::unique_ptr<FrameRenderer> renderer;
  cv::Mat on_worker;
  std::promise<void> drawn, destroyed;
  std::thread worker([&] {
    renderer = MakeGlRenderer(scene, RenderBackend::kEgl);
    on_worker = renderer->Render(pose, false).image;
    drawn.set_value();
    destroyed.get_future().wait();  // alive until the renderer is gone, as oneTBB's workers
  });
  drawn.get_future().wait();
  cv::Mat on_main;
  EXPECT_NO_THROW(on_main = renderer->Render(pose, false).image);
  EXPECT_TRUE(SameBytes(on_main, on_worker));
  std::thread([&] { renderer.reset(); }).join();
  destroyed.set_value();
  worker.join();
}

TEST(EglBackendTest, NoGlCallWithoutAContext) {
  SetCurrentGl(nullptr);
  EXPECT_THROW(CurrentGl(), std::logic_error);
}

}  // namespace
}  // namespace yardstick
