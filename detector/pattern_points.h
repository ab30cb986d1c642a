#pragma once

// More correspondences per code than the four data-zone points: the corners of the function
// patterns (finder and alignment squares, timing modules, the symbol's bottom-right corner),
// each located to sub-pixel accuracy as the intersection of the two module-grid lines through
// it, each line fitted to edge points along the module boundaries that carry contrast there.
// See docs/design/estimator.md "More correspondences per code".

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/qr_symbol.h"
#include "estimator/detection.h"

namespace cv {
class Mat;
}

namespace yardstick {

struct QrSymbol;

// What a pattern point is a corner of; the benches report errors per kind.
enum class PatternPointKind {
  kFinderOuter,      // the finder's 7x7 dark square (4 per finder)
  kFinderLight,      // its 5x5 light square
  kFinderCentre,     // its 3x3 dark centre
  kAlignmentOuter,   // the alignment pattern's 5x5 dark square (needs the data modules around it)
  kAlignmentLight,   // its 3x3 light square
  kAlignmentCentre,  // its 1x1 dark centre
  kTiming,           // a corner on a timing pattern (needs the data modules beside it)
  kSymbolCorner,     // the symbol's bottom-right corner, when module (n-1, n-1) is dark
};
inline constexpr int kPatternPointKinds = 8;
const char* PatternPointKindName(PatternPointKind kind);

// Every point the locator tries on a `modules`-module symbol (17 + 4 version; default the
// paper's version 3), in the order it reports them, with its kind: the finders', each alignment
// pattern's (none at version 1; several from version 7, timing corners they share counted
// once), the timing patterns', the bottom-right corner. `module` as in PatternPoint (module
// (c, r) centred at (c, r): corners at half-integers). std::invalid_argument for a size no QR
// version has.
struct PatternPointSite {
  Eigen::Vector2d module;
  PatternPointKind kind;
};
const std::vector<PatternPointSite>& PatternPointSites(int modules = kQrModules);
// The kind of a site, or nothing when `module` is not one.
std::optional<PatternPointKind> PatternPointKindOf(const Eigen::Vector2d& module, int modules = kQrModules);

struct PatternPointOptions {
  int pixels_per_module = 6;           // of the rectified patch the edges are found in
  double max_shift_modules = 0.35;     // a point refined further than this from its prediction is dropped
  double max_line_rms_modules = 0.08;  // a grid line whose edge points scatter more is not used
  double min_contrast = 20.0;          // grey levels between the symbol's dark and light modules
  void Check() const;
};

// `gray` 8UC1; `image_from_sheet` maps sheet coordinates (u right, v down, modules from the
// symbol's top-left corner) to image pixels, accurate to a fraction of a module (the reader's
// data-zone homography). `symbol`, when given (the decoded payload re-encoded), supplies the
// data modules' colours wherever it agrees with the image; without it they are read from the
// image. Returns the points found, in PatternPointSites() order; a point that cannot be
// located reliably (no contrast, a neighbouring module of unsure colour, its support partly
// outside the image, a poor line fit, moved too far) is left out.
// `modules`: the symbol's size (a version's 17 + 4 version).
std::vector<PatternPoint> LocatePatternPoints(const cv::Mat& gray, const Eigen::Matrix3d& image_from_sheet,
                                              const PatternPointOptions& options = {}, const QrSymbol* symbol = nullptr,
                                              int modules = kQrModules);

}  // namespace yardstick
