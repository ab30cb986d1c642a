#include "detector/code_reader.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/geometry.h"
#include "core/marker_geometry.h"
#include "core/qr_decode.h"
#include "core/qr_rectify.h"
#include "core/qr_symbol.h"
#include "detector/pattern_points.h"

namespace yardstick {
namespace {

constexpr int kDecodePpm = 6;
constexpr int kRefinePpm = 8;

cv::Matx33d SheetToImage(const std::array<cv::Point2f, 4>& sheet, const std::array<cv::Point2f, 4>& image) {
  return cv::getPerspectiveTransform(sheet.data(), image.data());
}

// Templates in sheet units at kRefinePpm: a finder with its light separator (9 x 9 modules,
// centred on the finder centre) and the bare alignment pattern (5 x 5).
cv::Mat PatternTemplate(bool finder) {
  const int modules = finder ? 9 : 5;
  cv::Mat grid(modules, modules, CV_8UC1, cv::Scalar(255));
  const int c = modules / 2;
  for (int r = 0; r < modules; ++r) {
    for (int k = 0; k < modules; ++k) {
      const int ring = std::max(std::abs(r - c), std::abs(k - c));
      const bool dark = finder ? (ring <= 1 || ring == 3) : (ring == 0 || ring == 2);
      if (dark) grid.at<uint8_t>(r, k) = 0;
    }
  }
  cv::Mat out;
  cv::resize(grid, out, cv::Size(), kRefinePpm, kRefinePpm, cv::INTER_NEAREST);
  out.convertTo(out, CV_32F);
  return out;
}

const cv::Mat& FinderTemplate() {
  static const cv::Mat t = PatternTemplate(true);
  return t;
}
const cv::Mat& AlignmentTemplate() {
  static const cv::Mat t = PatternTemplate(false);
  return t;
}

// Sub-pixel peak of a correlation map by a parabola through the neighbours on each axis.
cv::Point2d SubPixelPeak(const cv::Mat& response) {
  cv::Point best;
  cv::minMaxLoc(response, nullptr, nullptr, nullptr, &best);
  cv::Point2d peak(best);
  const auto offset = [](float m, float c0, float p) {
    const float denominator = m - 2 * c0 + p;
    return std::abs(denominator) < 1e-9f ? 0.0 : 0.5 * (m - p) / denominator;
  };
  if (best.x > 0 && best.x + 1 < response.cols) {
    peak.x += offset(response.at<float>(best.y, best.x - 1), response.at<float>(best),
                     response.at<float>(best.y, best.x + 1));
  }
  if (best.y > 0 && best.y + 1 < response.rows) {
    peak.y += offset(response.at<float>(best.y - 1, best.x), response.at<float>(best),
                     response.at<float>(best.y + 1, best.x));
  }
  return peak;
}

// Refines one data-zone point (sheet coordinates `sheet_point`) given the current
// sheet-to-image homography; returns its image position.
cv::Point2d RefinePoint(const cv::Mat& gray, const cv::Matx33d& image_from_sheet, const cv::Point2d& sheet_point,
                        bool finder) {
  const cv::Mat& templ = finder ? FinderTemplate() : AlignmentTemplate();
  const double search_modules = 2.0;
  const double half = templ.cols / (2.0 * kRefinePpm) + search_modules;  // window half-size, modules
  const int size = static_cast<int>(std::lround(2 * half * kRefinePpm));
  // Patch pixel (x, y) has its centre at sheet point + ((x + 0.5) / ppm - half, ...).
  const cv::Matx33d sheet_from_patch(1.0 / kRefinePpm, 0, sheet_point.x - half + 0.5 / kRefinePpm,  //
                                     0, 1.0 / kRefinePpm, sheet_point.y - half + 0.5 / kRefinePpm,  //
                                     0, 0, 1);
  cv::Mat patch;
  cv::warpPerspective(gray, patch, image_from_sheet * sheet_from_patch, cv::Size(size, size),
                      cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  patch.convertTo(patch, CV_32F);
  cv::Mat response;
  cv::matchTemplate(patch, templ, response, cv::TM_CCOEFF_NORMED);
  const cv::Point2d peak = SubPixelPeak(response);
  // Template top-left at `peak`; its centre is (cols - 1) / 2 further.
  const cv::Point2d centre_patch = peak + cv::Point2d((templ.cols - 1) / 2.0, (templ.rows - 1) / 2.0);
  const cv::Point2d refined_sheet = ApplyHomography(sheet_from_patch, centre_patch);
  return ApplyHomography(image_from_sheet, refined_sheet);
}

// The payload re-encoded at the decoded version and level, or null when it does not encode
// there (the locator then reads the data modules from the image). Encoding tries all eight masks
// (0.15 ms, half the locator's cost), and the same codes are read frame after frame, so
// symbols are kept; the cache is emptied when it grows past a few thousand payloads.
std::shared_ptr<const QrSymbol> EncodedSymbol(const std::string& payload, const QrSpec& spec) {
  static std::mutex mutex;
  static std::unordered_map<std::string, std::shared_ptr<const QrSymbol>> cache;
  const std::string key = spec.Name() + "\n" + payload;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  std::shared_ptr<const QrSymbol> symbol;
  try {
    symbol = std::make_shared<const QrSymbol>(EncodeQrSymbol(payload, spec));
  } catch (const InputError&) {
  }
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 4096) cache.clear();
  cache.emplace(key, symbol);
  return symbol;
}

// The largest symbol: version 40.
constexpr int kMaxModules = 177;

// RectifySymbol (core/qr_rectify.h) for a symbol of `modules` per side: sheet coordinate u maps
// to crop pixel (u + quiet) * ppm - 0.5. With `light_border`, what lies outside the image is
// white instead of the image's edge pixels replicated: a code printed or cropped without its
// quiet zone at the image's edge gets one.
cv::Mat RectifyAtSize(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners, int modules,
                      bool light_border = false) {
  const float lo = kQuietZoneModules * kDecodePpm - 0.5f;
  const float hi = (kQuietZoneModules + modules) * kDecodePpm - 0.5f;
  const std::vector<cv::Point2f> crop_pts = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  const int side = (modules + 2 * kQuietZoneModules) * kDecodePpm;
  cv::Mat crop;
  cv::warpPerspective(gray, crop, cv::getPerspectiveTransform(image_pts, crop_pts), cv::Size(side, side),
                      cv::INTER_LINEAR, light_border ? cv::BORDER_CONSTANT : cv::BORDER_REPLICATE, cv::Scalar(255));
  return crop;
}

// Whether the quiet zone of the symbol with these corners (read as 29 modules) reaches out of
// the image.
bool QuietZoneLeavesImage(const cv::Size& image, const std::array<Eigen::Vector2d, 4>& corners) {
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  const float n = kQrModules, q = kQuietZoneModules;
  const std::vector<cv::Point2f> sheet_pts = {{0.f, 0.f}, {n, 0.f}, {n, n}, {0.f, n}};
  const std::vector<cv::Point2f> margin = {{-q, -q}, {n + q, -q}, {n + q, n + q}, {-q, n + q}};
  std::vector<cv::Point2f> out;
  cv::perspectiveTransform(margin, out, cv::getPerspectiveTransform(sheet_pts, image_pts));
  for (const auto& p : out) {
    if (!(p.x >= 0 && p.y >= 0 && p.x <= image.width - 1 && p.y <= image.height - 1)) return true;
  }
  return false;
}

// Modules per side of the symbol with these corners (TL, TR, BR, BL in any rotation: the
// timing patterns are symmetric under it), by its timing patterns: the size from 21 to 177
// that scores best above chance, 0 when none does (CountQrModules for every version).
int CountModules(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners) {
  std::vector<cv::Point2f> image_pts;
  for (const auto& c : corners) image_pts.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  int best_n = 0;
  double best_score = 3.0;  // a wrong size scores about 0
  for (int n = 21; n <= kMaxModules; n += 4) {
    const std::vector<cv::Point2f> sheet_pts = {{0.f, 0.f}, {float(n), 0.f}, {float(n), float(n)}, {0.f, float(n)}};
    const cv::Matx33d h = cv::getPerspectiveTransform(sheet_pts, image_pts);
    Eigen::Matrix3d image_from_sheet;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) image_from_sheet(r, c) = h(r, c);
    }
    const double score = QrTimingScore(gray, image_from_sheet, n);
    if (score > best_score) {
      best_score = score;
      best_n = n;
    }
  }
  return best_n;
}

}  // namespace

void CodeReaderOptions::Check() const { pattern_points.Check(); }

std::optional<CodeDetection> ReadCode(const cv::Mat& gray, const ImageQuad& quad, const CodeReaderOptions& options) {
  std::array<Eigen::Vector2d, 4> corners;
  for (int i = 0; i < 4; ++i) corners[i] = Eigen::Vector2d(quad[i].x, quad[i].y);
  // The paper's version 3 first: the quad rectified as a 29-module symbol. A symbol of
  // another size that decodes there keeps that crop; one that does not is rectified again at
  // the size its timing patterns give, and when its quiet zone leaves the image, with a light
  // border at 29 modules and at that size.
  cv::Mat crop = RectifySymbol(gray, corners, kDecodePpm, kQuietZoneModules);
  int crop_modules = kQrModules;  // modules the crop's quad spans
  QrDecodeOptions decode_options;
  decode_options.max_symbols = 1;
  std::vector<DecodedQr> decoded = DecodeQrCodes(crop, decode_options);
  int modules = decoded.size() == 1 ? decoded[0].modules : 0;
  if (decoded.size() == 1 && modules == 0) modules = CountModules(crop, decoded[0].corners);
  if (decoded.size() != 1 || modules == 0) {
    const int estimate = CountModules(gray, corners);
    std::vector<std::pair<int, bool>> attempts;  // modules, light border
    if (estimate != 0 && estimate != kQrModules) attempts.emplace_back(estimate, false);
    if (QuietZoneLeavesImage(gray.size(), corners)) {
      attempts.emplace_back(kQrModules, true);
      if (estimate != 0 && estimate != kQrModules) attempts.emplace_back(estimate, true);
    }
    modules = 0;
    for (const auto& [size, light_border] : attempts) {
      crop = RectifyAtSize(gray, corners, size, light_border);
      decoded = DecodeQrCodes(crop, decode_options);
      if (decoded.size() != 1) continue;
      modules = decoded[0].modules != 0 ? decoded[0].modules : CountModules(crop, decoded[0].corners);
      if (modules != 0) {
        crop_modules = size;
        break;
      }
    }
    if (modules == 0) return std::nullopt;
  }

  // Which quad vertex is the symbol's top-left: the crop corner nearest ZXing's.
  const double lo = kQuietZoneModules * kDecodePpm - 0.5;
  const double hi = (kQuietZoneModules + crop_modules) * kDecodePpm - 0.5;
  const std::array<Eigen::Vector2d, 4> crop_corners = {Eigen::Vector2d(lo, lo), Eigen::Vector2d(hi, lo),
                                                       Eigen::Vector2d(hi, hi), Eigen::Vector2d(lo, hi)};
  const auto nearest = [&](const Eigen::Vector2d& p) {
    int best = 0;
    for (int i = 1; i < 4; ++i) {
      if ((crop_corners[i] - p).norm() < (crop_corners[best] - p).norm()) best = i;
    }
    return best;
  };
  const int k = nearest(decoded[0].corners[0]);
  if (nearest(decoded[0].corners[1]) != (k + 1) % 4) return std::nullopt;  // mirrored: not a printed code

  CodeDetection detection;
  detection.payload = decoded[0].text;
  detection.version = (modules - 17) / 4;
  detection.ec_level = decoded[0].ec_level;
  detection.mirrored = decoded[0].mirrored;
  std::array<cv::Point2f, 4> image_quad, sheet_quad;
  const std::array<Eigen::Vector2d, 4> sheet_corners = QuadCornersInSheet(modules);
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d p = quad[(k + i) % 4];
    detection.quad[i] = Eigen::Vector2d(p.x, p.y);
    image_quad[i] = cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y));
    sheet_quad[i] = cv::Point2f(static_cast<float>(sheet_corners[i].x()), static_cast<float>(sheet_corners[i].y()));
  }
  cv::Matx33d image_from_sheet = SheetToImage(sheet_quad, image_quad);
  // Version 1 has no alignment pattern: its fourth point is the quad's corner, not refined.
  const auto zone_sheet = DataZoneInSheet(modules);
  std::array<cv::Point2f, 4> zone_sheet_f, zone_image_f;
  for (int i = 0; i < 4; ++i)
    zone_sheet_f[i] = cv::Point2f(static_cast<float>(zone_sheet[i].x()), static_cast<float>(zone_sheet[i].y()));
  // Two rounds: the second starts from the homography of the refined points, which is far
  // better than the contour quad's.
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d refined =
          i == 3 && modules == 21
              ? cv::Point2d(detection.quad[2].x(), detection.quad[2].y())
              : RefinePoint(gray, image_from_sheet, cv::Point2d(zone_sheet[i].x(), zone_sheet[i].y()), i < 3);
      if (!std::isfinite(refined.x) || !std::isfinite(refined.y)) return std::nullopt;
      zone_image_f[i] = cv::Point2f(static_cast<float>(refined.x), static_cast<float>(refined.y));
      detection.datazone[i] = Eigen::Vector2d(refined.x, refined.y);
    }
    image_from_sheet = SheetToImage(zone_sheet_f, zone_image_f);
  }
  const cv::Point2d centre = ApplyHomography(image_from_sheet, cv::Point2d(modules / 2.0, modules / 2.0));
  detection.centre = Eigen::Vector2d(centre.x, centre.y);
  // A mirrored symbol's modules lie transposed under this homography: its re-encoded colours
  // would not match, and the back half uses none of its points anyway.
  if (options.locate_pattern_points && !detection.mirrored) {
    Eigen::Matrix3d h;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) h(r, c) = image_from_sheet(r, c);
    }
    const QrSpec spec{detection.version, ParseQrEcLevel(detection.ec_level).value_or(QrEcLevel::kH)};
    const std::shared_ptr<const QrSymbol> symbol = EncodedSymbol(detection.payload, spec);
    detection.pattern_points = LocatePatternPoints(gray, h, options.pattern_points, symbol.get(), modules);
  }
  return detection;
}

}  // namespace yardstick
