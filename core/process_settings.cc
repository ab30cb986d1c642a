#include "core/process_settings.h"

#include <malloc.h>

#include <opencv2/core/utils/logger.hpp>

namespace yardstick {

void ApplyProcessSettings() {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
#ifdef __GLIBC__
  // A fixed mmap threshold at glibc's 64-bit maximum (32 MB) also stops glibc from moving it, so
  // every image up to that size comes from the heap; a trim threshold of 1 GB and a top pad of
  // 64 MB keep those heap pages mapped between frames. Peak memory grows by at most the pad.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  mallopt(M_TOP_PAD, 64 * 1024 * 1024);
#endif
}

}  // namespace yardstick
