// Front half (frames -> detections) throughput on in-memory frames: segment, fit quads,
// decode, keypoints. Reading PNGs from disk is timed apart.
// Usage: front_half_bench RUN_DIR [FRAMES] [JOBS] [SEGMENTER]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/parallel_for.h"
#include "core/process_settings.h"
#include "detector/frame_sources.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"

int main(int argc, char** argv) {
  using namespace yardstick;
  ApplyProcessSettings();
  if (argc < 2) {
    std::fprintf(stderr, "usage: front_half_bench RUN_DIR [FRAMES=120] [JOBS=2] [SEGMENTER=classical]\n");
    return 2;
  }
  const std::string run = argv[1];
  const int max_frames = argc > 2 ? std::atoi(argv[2]) : 120;
  const int jobs = argc > 3 ? std::atoi(argv[3]) : 2;
  const std::string spec = argc > 4 ? argv[4] : "classical";
  const auto now = [] { return std::chrono::steady_clock::now(); };
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  std::unique_ptr<FrameSource> source = OpenRunFolderFrames(run);
  std::vector<Frame> frames;
  const auto read_start = now();
  Frame frame;
  while (static_cast<int>(frames.size()) < max_frames && source->Next(&frame)) frames.push_back(frame);
  const double read_s = seconds(read_start, now());
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(spec, run);

  std::vector<FrameDetections> detections(frames.size());
  const auto start = now();
  ParallelFor(frames.size(), ParallelOptions{.num_threads = jobs, .min_items_per_thread = 1},
              [&](size_t i) { detections[i] = DetectCodes(frames[i], *segmenter); });
  const double detect_s = seconds(start, now());
  size_t codes = 0;
  for (const auto& d : detections) codes += d.codes.size();
  const CameraModel& camera = source->camera();
  std::printf("front_half_bench: %zu frames %dx%d from %s, segmenter %s, %d threads\n", frames.size(), camera.width,
              camera.height, run.c_str(), spec.c_str(), jobs);
  std::printf("  in memory: %.1f frames/s (%.1f ms/frame wall), %.1f codes decoded per frame\n",
              frames.size() / detect_s, 1000.0 * detect_s / frames.size(), double(codes) / frames.size());
  std::printf("  reading PNG frames from disk (one thread): %.1f ms/frame\n", 1000.0 * read_s / frames.size());
  return 0;
}
