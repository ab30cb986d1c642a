// Prints the training-set generator's throughput: images/s at 640x640 including PNG writing,
// and milliseconds per image for each stage. Usage: generate_bench [IMAGES] [JOBS]
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/process_settings.h"
#include "generator/dataset_writer.h"

int main(int argc, char** argv) {
  using namespace yardstick;
  ApplyProcessSettings();
  const int images = argc > 1 ? std::atoi(argv[1]) : 600;
  const int jobs = argc > 2 ? std::atoi(argv[2]) : 2;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("yardstick_generate_bench_" + std::to_string(::getpid()));
  auto run = [&](int count) {
    DatasetOptions options;
    options.out = out;
    options.split_counts = {count, 0, 0};
    options.seed = 1;
    options.jobs = jobs;
    options.quiet = true;
    options.overwrite = true;
    return GenerateDataset(options);
  };
  // The first run pays for decoding the background photos once; measure a second, warm run.
  const DatasetSummary cold = run(images);
  const DatasetSummary warm = run(images);
  std::filesystem::remove_all(out);
  const double n = warm.images[0];
  const StageTimes& t = warm.stage_times;
  const double cpu_total = t.background_ms + t.negatives_ms + t.encode_symbol_ms + t.warp_ms + t.composite_ms +
                           t.photometric_ms + warm.png_ms;
  std::printf("generate_bench: %d images 640x640, --jobs %d\n", static_cast<int>(n), jobs);
  std::printf("  cold run (%d images, decodes the background photos on the way): %.2f s\n", cold.images[0],
              cold.seconds);
  std::printf("  throughput: %.1f images/s (%.2f s wall, PNG files written)\n", n / warm.seconds, warm.seconds);
  std::printf(
      "  per image (thread ms): background %.2f | negatives %.2f | encode symbols %.2f | warp %.2f | "
      "composite %.2f | photometric %.2f | PNG %.2f | total %.2f\n",
      t.background_ms / n, t.negatives_ms / n, t.encode_symbol_ms / n, t.warp_ms / n, t.composite_ms / n,
      t.photometric_ms / n, warm.png_ms / n, cpu_total / n);
  std::printf("  PNG encoding alone would allow %.1f images/s on %d threads (the floor)\n",
              jobs * 1000.0 / (warm.png_ms / n), jobs);
  return 0;
}
