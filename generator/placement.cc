#include "generator/placement.h"

#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "core/qr_symbol.h"
#include "core/rng.h"
#include "generator/generator_options.h"

namespace yardstick {
namespace {

double Cross(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  return (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
}

cv::Matx33d HomographyFromSheet(const Quad& symbol_corners, int modules) {
  const double n = modules;
  const std::vector<cv::Point2f> sheet = {{0.f, 0.f}, {float(n), 0.f}, {float(n), float(n)}, {0.f, float(n)}};
  std::vector<cv::Point2f> image;
  for (const auto& p : symbol_corners) image.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  return cv::getPerspectiveTransform(sheet, image);
}

bool InsideImage(const Quad& quad, int size) {
  for (const auto& p : quad) {
    if (p.x < 1.0 || p.y < 1.0 || p.x > size - 2.0 || p.y > size - 2.0) return false;
  }
  return true;
}

bool AnglesReasonable(const Quad& quad) {
  // Keep every interior angle within [35, 145] degrees: sharper quads are not what a
  // camera produces from a flat square within the viewing angles that still decode.
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = quad[(i + 3) % 4] - quad[i];
    const cv::Point2d b = quad[(i + 1) % 4] - quad[i];
    const double cosine = a.dot(b) / (std::hypot(a.x, a.y) * std::hypot(b.x, b.y));
    if (std::abs(cosine) > std::cos(35.0 * std::numbers::pi / 180.0)) return false;
  }
  return true;
}

}  // namespace

bool IsConvexClockwise(const Quad& quad) {
  for (int i = 0; i < 4; ++i) {
    if (Cross(quad[i], quad[(i + 1) % 4], quad[(i + 2) % 4]) <= 0.0) return false;
  }
  return true;
}

bool QuadsOverlap(const Quad& a, const Quad& b) {
  std::vector<cv::Point2f> pa, pb, inter;
  for (const auto& p : a) pa.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  for (const auto& p : b) pb.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  return cv::intersectConvexConvex(pa, pb, inter, true) > 0.0f;
}

CodePlacement SampleCodePlacement(Rng& rng, const GeneratorOptions& options, double max_side_px, const QrSpec& spec) {
  const double min_side = options.MinSidePx(spec);
  const int modules = spec.modules();
  const double max_side = std::max(min_side, max_side_px);
  while (true) {
    const double side = std::exp(rng.Uniform(std::log(min_side), std::log(max_side)));
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double squeeze_angle = rng.Uniform(0.0, std::numbers::pi);
    const double squeeze = 1.0 - rng.Uniform(0.0, options.max_foreshortening);
    // Unit square (TL, TR, BR, BL in y-down image axes) around the origin.
    Quad corners = {cv::Point2d(-0.5, -0.5), cv::Point2d(0.5, -0.5), cv::Point2d(0.5, 0.5), cv::Point2d(-0.5, 0.5)};
    const double ca = std::cos(squeeze_angle), sa = std::sin(squeeze_angle);
    const double cr = std::cos(angle), sr = std::sin(angle);
    for (auto& p : corners) {
      // Squeeze along the axis at squeeze_angle, then rotate and scale.
      const double along = p.x * ca + p.y * sa;
      const double across = -p.x * sa + p.y * ca;
      const cv::Point2d q(along * squeeze * ca - across * sa, along * squeeze * sa + across * ca);
      p = cv::Point2d(cr * q.x - sr * q.y, sr * q.x + cr * q.y) * side;
      p += cv::Point2d(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0)) * (options.max_corner_jitter * side);
    }
    if (!IsConvexClockwise(corners) || !AnglesReasonable(corners)) continue;
    // The shortest edge keeps at least min_side: foreshortening must not push a code below
    // the resolution at which it still decodes.
    double shortest = 1e300;
    for (int i = 0; i < 4; ++i) shortest = std::min(shortest, cv::norm(corners[(i + 1) % 4] - corners[i]));
    if (shortest < min_side) continue;
    // Centre so that the quiet zone fits, then check it really does after perspective.
    const double margin = side * (0.5 + double(kQuietZoneModules) / modules) * 1.5;
    const double size = options.image_size;
    if (size - 2.0 * margin <= 2.0) continue;
    const cv::Point2d centre(rng.Uniform(margin, size - margin), rng.Uniform(margin, size - margin));
    CodePlacement placement;
    placement.spec = spec;
    placement.side_px = side;
    for (int i = 0; i < 4; ++i) placement.symbol_corners[i] = corners[i] + centre;
    placement.image_from_sheet = HomographyFromSheet(placement.symbol_corners, modules);
    const double lo = -kQuietZoneModules;
    const double hi = modules + kQuietZoneModules;
    const Quad outer_sheet = {cv::Point2d(lo, lo), cv::Point2d(hi, lo), cv::Point2d(hi, hi), cv::Point2d(lo, hi)};
    for (int i = 0; i < 4; ++i)
      placement.outer_corners[i] = ApplyHomography(placement.image_from_sheet, outer_sheet[i]);
    if (!IsConvexClockwise(placement.outer_corners) || !InsideImage(placement.outer_corners, options.image_size))
      continue;
    return placement;
  }
}

std::vector<CodePlacement> SampleLayout(Rng& rng, const GeneratorOptions& options) {
  const int target = static_cast<int>(rng.UniformInt(options.codes_min, options.codes_max));
  const double max_side = options.max_side_fraction * options.image_size;
  while (true) {
    std::vector<CodePlacement> layout;
    int failures = 0;
    while (static_cast<int>(layout.size()) < target && failures < 400) {
      // Shrink the side range as the image fills, so crowded layouts still finish.
      const double shrink = std::pow(0.85, failures / 40);
      const QrSpec& spec =
          options.specs.size() == 1
              ? options.specs.front()
              : options.specs[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(options.specs.size()) - 1))];
      CodePlacement candidate = SampleCodePlacement(rng, options, max_side * shrink, spec);
      bool overlaps = false;
      for (const auto& placed : layout) {
        if (QuadsOverlap(placed.outer_corners, candidate.outer_corners)) {
          overlaps = true;
          break;
        }
      }
      if (overlaps) {
        ++failures;
        continue;
      }
      layout.push_back(candidate);
    }
    if (static_cast<int>(layout.size()) >= options.codes_min) return layout;
  }
}

}  // namespace yardstick
