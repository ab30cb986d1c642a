// Front half (frames -> detections) throughput on in-memory frames: segment, fit quads,
// decode, keypoints, through DetectInSequence as `estimate` runs it (keyframe intervals in
// parallel, temporal reuse within one). Each --segmenter is timed on the same frames in one run,
// in the order given, and its codes compared with the first's. Reading PNGs is timed apart.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/process_settings.h"
#include "detector/frame_sources.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"

namespace {

constexpr char kUsage[] =
    "usage: front_half_bench RUN_DIR [--frames N=120] [--jobs N=2] [--segmenter SPEC]... [--repeat N=1]\n"
    "  SPEC as `yardstick estimate --segmenter` takes it (classical, oracle, model:FILE); repeat the flag to\n"
    "  time several segmenters on the same frames in one run (default: classical). The older positional form\n"
    "  RUN_DIR FRAMES JOBS SEGMENTER still works.\n";

int ParsePositive(const char* flag, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 1 || value > 1000000) {
    std::fprintf(stderr, "front_half_bench: %s '%s': expected a whole number >= 1\n%s", flag, text, kUsage);
    std::exit(2);
  }
  return static_cast<int>(value);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace yardstick;
  ApplyProcessSettings();
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fprintf(argc < 2 ? stderr : stdout, "%s", kUsage);
    return argc < 2 ? 2 : 0;
  }
  const std::string run = argv[1];
  int max_frames = 120, jobs = 2, repeat = 1;
  std::vector<std::string> specs;
  std::vector<const char*> positional;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if ((arg == "--frames" || arg == "--jobs" || arg == "--segmenter" || arg == "--repeat") && !has_value) {
      std::fprintf(stderr, "front_half_bench: %s needs a value\n%s", arg.c_str(), kUsage);
      return 2;
    }
    if (arg == "--frames") {
      max_frames = ParsePositive("--frames", argv[++i]);
    } else if (arg == "--jobs") {
      jobs = ParsePositive("--jobs", argv[++i]);
    } else if (arg == "--repeat") {
      repeat = ParsePositive("--repeat", argv[++i]);
    } else if (arg == "--segmenter") {
      specs.push_back(argv[++i]);
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "front_half_bench: unknown flag %s\n%s", arg.c_str(), kUsage);
      return 2;
    } else {
      positional.push_back(argv[i]);
    }
  }
  if (positional.size() > 0) max_frames = ParsePositive("FRAMES", positional[0]);
  if (positional.size() > 1) jobs = ParsePositive("JOBS", positional[1]);
  if (positional.size() > 2) specs.push_back(positional[2]);
  if (positional.size() > 3) {
    std::fprintf(stderr, "front_half_bench: too many arguments\n%s", kUsage);
    return 2;
  }
  if (specs.empty()) specs.push_back("classical");
  const auto now = [] { return std::chrono::steady_clock::now(); };
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  std::unique_ptr<FrameSource> source = OpenRunFolderFrames(run);
  std::vector<Frame> frames;
  const auto read_start = now();
  Frame frame;
  while (static_cast<int>(frames.size()) < max_frames && source->Next(&frame)) frames.push_back(frame);
  const double read_s = seconds(read_start, now());
  const CameraModel& camera = source->camera();
  std::printf("front_half_bench: %zu frames %dx%d from %s, %d threads, best of %d\n", frames.size(), camera.width,
              camera.height, run.c_str(), jobs, repeat);
  std::printf("  reading PNG frames from disk (one thread): %.1f ms/frame\n", 1000.0 * read_s / frames.size());
  std::vector<std::vector<std::string>> first_payloads;
  for (const std::string& spec : specs) {
    const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(spec, run);
    double best_s = 0;
    std::vector<FrameDetections> detections;
    for (int r = 0; r < repeat; ++r) {
      const auto start = now();
      detections = DetectInSequence(frames, *segmenter, jobs);
      const double s = seconds(start, now());
      if (r == 0 || s < best_s) best_s = s;
    }
    size_t codes = 0;
    std::vector<std::vector<std::string>> payloads;
    for (const auto& d : detections) {
      codes += d.codes.size();
      payloads.emplace_back();
      for (const auto& c : d.codes) payloads.back().push_back(c.payload);
    }
    std::string versus;
    if (first_payloads.empty()) {
      first_payloads = payloads;
    } else {
      size_t missed = 0, extra = 0;
      for (size_t f = 0; f < payloads.size(); ++f) {
        for (const auto& p : first_payloads[f])
          missed += std::find(payloads[f].begin(), payloads[f].end(), p) == payloads[f].end();
        for (const auto& p : payloads[f])
          extra += std::find(first_payloads[f].begin(), first_payloads[f].end(), p) == first_payloads[f].end();
      }
      versus = ", against the first: " + std::to_string(missed) + " (frame, code) missed, " + std::to_string(extra) +
               " more";
    }
    std::printf("  %s (keyframe interval %d): %.1f frames/s (%.1f ms/frame wall), %.2f codes decoded per frame%s\n",
                spec.c_str(), segmenter->keyframe_interval(), frames.size() / best_s, 1000.0 * best_s / frames.size(),
                double(codes) / frames.size(), versus.c_str());
  }
  return 0;
}
