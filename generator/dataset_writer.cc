#include "generator/dataset_writer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <opencv2/core.hpp>

#include "core/atomic_write.h"
#include "core/coco.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/json_io.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "core/qr_symbol.h"
#include "core/rng.h"
#include "generator/background_library.h"
#include "generator/payload_sampler.h"
#include "yardstick/version.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

std::string IndexedName(int index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d%s", index, extension);
  return name;
}

void WriteBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw InputError("cannot write '" + path.string() + "' (disk full?)");
}

// The symbols the set draws from: the paper's single 3-H as before, else every spec by name.
Json QrManifest(const std::vector<QrSpec>& specs) {
  Json qr = {{"quiet_zone_modules", kQuietZoneModules}};
  if (specs.size() == 1) {
    qr["version"] = specs[0].version;
    qr["ec_level"] = QrEcLevelName(specs[0].ec_level);
    qr["modules"] = specs[0].modules();
  } else {
    qr["specs"] = Json::array();
    for (const QrSpec& spec : specs) qr["specs"].push_back(spec.Name());
  }
  return qr;
}

Json OptionsJson(const DatasetOptions& options, const std::string& backgrounds) {
  const GeneratorOptions& g = options.generator;
  return {{"seed", options.seed},
          {"split",
           {{"train", options.split_counts[0]}, {"val", options.split_counts[1]}, {"test", options.split_counts[2]}}},
          {"size", g.image_size},
          {"codes_per_image", {g.codes_min, g.codes_max}},
          {"min_side_px", g.min_side_px},
          {"max_side_fraction", g.max_side_fraction},
          {"max_corner_jitter", g.max_corner_jitter},
          {"max_foreshortening", g.max_foreshortening},
          {"hard_negative_rate", g.hard_negative_rate},
          {"occlusion_rate", g.occlusion_rate},
          {"dirt_rate", g.dirt_rate},
          {"photometric_strength", g.photometric_strength},
          {"backgrounds", backgrounds},
          {"payloads", options.payloads.empty() ? std::string("random (schema YS1)") : options.payloads.string()},
          {"qr", QrManifest(g.specs)}};
}

}  // namespace

DatasetSummary GenerateDataset(const DatasetOptions& options) {
  options.Check();
  CheckOutputDirectory(options.out, options.overwrite, "--out");
  const std::shared_ptr<BackgroundLibrary> backgrounds =
      options.backgrounds.empty() ? BackgroundLibrary::BuiltIn() : BackgroundLibrary::FromFolder(options.backgrounds);

  // The built-in library lives for the process: count this run's photos as differences.
  const int decoded_before = backgrounds->photos_decoded();
  const int from_cache_before = backgrounds->photos_from_cache();
  const std::vector<std::string> payloads = options.payloads.empty()
                                                ? std::vector<std::string>()
                                                : ReadPayloadFile(options.payloads, options.generator.specs);

  const auto start = std::chrono::steady_clock::now();
  StagedDirectory staged(options.out, options.overwrite);
  DatasetSummary summary;
  int total = 0;
  for (int count : options.split_counts) total += count;
  Progress progress("generate", total, options.quiet);
  std::mutex times_mutex;

  // Our own parallel loop owns the cores: OpenCV's inner threads would only oversubscribe.
  const int previous_cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const ParallelOptions parallel{.num_threads = options.jobs, .min_items_per_thread = 1};
  try {
    for (size_t split = 0; split < kSplitNames.size(); ++split) {
      const int count = options.split_counts[split];
      const fs::path split_dir = staged.staging() / kSplitNames[split];
      fs::create_directories(split_dir / "images");
      fs::create_directories(split_dir / "masks");
      std::vector<CocoImage> images(static_cast<size_t>(count));
      ParallelFor(images.size(), parallel, [&](size_t item) {
        const int i = static_cast<int>(item);
        StageTimes times;
        Rng rng = MakeItemRng(options.seed, kSplitNames[split], static_cast<uint64_t>(i));
        TrainingSample sample = GenerateTrainingSample(rng, options.generator, *backgrounds, &times, &payloads);
        const auto png_start = std::chrono::steady_clock::now();
        WriteBytes(split_dir / "images" / IndexedName(i, ".png"), EncodePng(sample.image));
        WriteBytes(split_dir / "masks" / IndexedName(i, ".png"), EncodePng(sample.mask));
        const double png_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - png_start).count();
        CocoImage& image = images[item];
        image.file_name = IndexedName(i, ".png");
        image.width = sample.image.cols;
        image.height = sample.image.rows;
        image.codes = std::move(sample.codes);
        progress.Advance();
        std::lock_guard lock(times_mutex);
        summary.stage_times.background_ms += times.background_ms;
        summary.stage_times.negatives_ms += times.negatives_ms;
        summary.stage_times.encode_symbol_ms += times.encode_symbol_ms;
        summary.stage_times.warp_ms += times.warp_ms;
        summary.stage_times.composite_ms += times.composite_ms;
        summary.stage_times.photometric_ms += times.photometric_ms;
        summary.png_ms += png_ms;
      });
      summary.images[split] = count;
      for (const CocoImage& image : images) summary.codes[split] += static_cast<int>(image.codes.size());
      WriteJsonAtomic(split_dir / "annotations.json",
                      MakeCocoAnnotations(images, std::string("yardstick ") + kSplitNames[split] + " split"), 1);
    }
  } catch (...) {
    cv::setNumThreads(previous_cv_threads);
    throw;
  }
  cv::setNumThreads(previous_cv_threads);
  progress.Finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json counts;
  for (size_t split = 0; split < kSplitNames.size(); ++split) {
    counts[kSplitNames[split]] = {{"images", summary.images[split]}, {"codes", summary.codes[split]}};
  }
  Json manifest = {{"tool", "yardstick"},
                   {"version", kVersion},
                   {"command", "generate"},
                   {"parameters", OptionsJson(options, backgrounds->description())},
                   {"counts", counts},
                   {"timings",
                    {{"seconds", summary.seconds},
                     {"images_per_second", total / std::max(1e-9, summary.seconds)},
                     {"jobs", options.jobs},
                     {"background_photos_decoded", backgrounds->photos_decoded() - decoded_before},
                     {"background_photos_from_cache", backgrounds->photos_from_cache() - from_cache_before}}}};
  WriteJsonAtomic(staged.staging() / "manifest.json", manifest);
  staged.Commit();
  return summary;
}

}  // namespace yardstick
