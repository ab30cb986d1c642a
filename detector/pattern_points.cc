#include "detector/pattern_points.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/geometry.h"
#include "core/qr_symbol.h"
#include "detector/symbol_layout.h"

namespace yardstick {
namespace {

constexpr int kMargin = 1;                  // quiet-zone modules kept around the symbol in the patch
constexpr int kMaxRun = 7;                  // a grid line is fitted over at most this many modules each way
constexpr int kMinSlopedRun = 3;            // shorter runs keep the homography's direction
constexpr double kMaxNeighbourBias = 0.15;  // modules; a larger estimate means a bad fit, not blur

using Colour = ModuleColour;
using enum ModuleColour;

std::vector<PatternPointSite> MakeSites(int modules) {
  const SymbolLayout layout(modules);
  const int n = modules;
  // Built in sheet coordinates (grid lines at integers), reported in module coordinates.
  std::vector<std::pair<Eigen::Vector2d, PatternPointKind>> sheet;
  const auto square = [&](double u0, double v0, double side, PatternPointKind kind) {
    sheet.push_back({{u0, v0}, kind});
    sheet.push_back({{u0 + side, v0}, kind});
    sheet.push_back({{u0 + side, v0 + side}, kind});
    sheet.push_back({{u0, v0 + side}, kind});
  };
  for (const auto& [u, v] : std::array<std::pair<double, double>, 3>{{{0, 0}, {n - 7, 0}, {0, n - 7}}}) {
    square(u, v, 7, PatternPointKind::kFinderOuter);
    square(u + 1, v + 1, 5, PatternPointKind::kFinderLight);
    square(u + 2, v + 2, 3, PatternPointKind::kFinderCentre);
  }
  for (const auto& [c, r] : layout.alignments) {
    square(c - 2, r - 2, 5, PatternPointKind::kAlignmentOuter);
    square(c - 1, r - 1, 3, PatternPointKind::kAlignmentLight);
    square(c, r, 1, PatternPointKind::kAlignmentCentre);
  }
  // Timing corners, but not those an alignment pattern on a timing line (version 7 on) has.
  const size_t alignment_end = sheet.size();
  const auto add_timing = [&](double u, double v) {
    for (size_t k = 0; k < alignment_end; ++k) {
      if (sheet[k].first == Eigen::Vector2d(u, v)) return;
    }
    sheet.push_back({{u, v}, PatternPointKind::kTiming});
  };
  for (int v = 6; v <= 7; ++v) {
    for (int u = 8; u <= n - 8; ++u) add_timing(u, v);
  }
  for (int u = 6; u <= 7; ++u) {
    for (int v = 8; v <= n - 8; ++v) add_timing(u, v);
  }
  sheet.push_back({{double(n), double(n)}, PatternPointKind::kSymbolCorner});
  std::vector<PatternPointSite> sites;
  for (const auto& [p, kind] : sheet) sites.push_back({p - Eigen::Vector2d(0.5, 0.5), kind});
  return sites;
}

// dst(x, y) = gray at image_from_dst (x, y), bilinear, the border replicated. cv::warpPerspective
// does the same but costs several times more on these small patches (per-call set-up).
void Resample(const cv::Mat& gray, const Eigen::Matrix3d& image_from_dst, cv::Mat dst) {
  const double max_x = gray.cols - 1.0, max_y = gray.rows - 1.0;
  const int last_x = gray.cols - 2, last_y = gray.rows - 2;
  const size_t stride = gray.step[0];
  const uint8_t* base = gray.ptr<uint8_t>(0);
  const Eigen::Matrix3d& h = image_from_dst;
  // Clamped into the image; NaN (a degenerate homography) lands on the first pixel.
  const auto clamp = [](double v, double hi) { return v >= 0.0 ? (v <= hi ? v : hi) : 0.0; };
  for (int y = 0; y < dst.rows; ++y) {
    float* out = dst.ptr<float>(y);
    const double sx = h(0, 1) * y + h(0, 2), sy = h(1, 1) * y + h(1, 2), sz = h(2, 1) * y + h(2, 2);
    for (int x = 0; x < dst.cols; ++x) {
      const double w = 1.0 / (sz + h(2, 0) * x);
      const double ix = clamp((sx + h(0, 0) * x) * w, max_x), iy = clamp((sy + h(1, 0) * x) * w, max_y);
      const int x0 = std::min(static_cast<int>(ix), last_x), y0 = std::min(static_cast<int>(iy), last_y);
      const float fx = static_cast<float>(ix - x0), fy = static_cast<float>(iy - y0);
      const uint8_t* p = base + y0 * stride + x0;
      const float top = p[0] + fx * (p[1] - p[0]);
      const float bottom = p[stride] + fx * (p[stride + 1] - p[stride]);
      out[x] = top + fy * (bottom - top);
    }
  }
}

// A square of per-module values, row-major.
template <typename T>
class ModuleGrid {
 public:
  ModuleGrid(int size, T fill) : size_(size), cells_(static_cast<size_t>(size) * size, fill) {}
  T& at(int j, int i) { return cells_[static_cast<size_t>(j) * size_ + i]; }
  const T& at(int j, int i) const { return cells_[static_cast<size_t>(j) * size_ + i]; }

 private:
  int size_;
  std::vector<T> cells_;
};

// The symbol resampled at `ppm` pixels per module into a patch with a kMargin-module border
// (patch pixel x has its centre at sheet u = (x + 0.5) / ppm - kMargin), and every module's colour.
class SymbolPatch {
 public:
  SymbolPatch(const cv::Mat& gray, const Eigen::Matrix3d& image_from_sheet, const PatternPointOptions& options,
              const QrSymbol* symbol, const SymbolLayout& layout)
      : ppm_(options.pixels_per_module),
        layout_(layout),
        n_(layout.n),
        grid_(layout.n + 2 * kMargin),
        sampled_(grid_, 0),
        inside_(grid_, 0),
        colour_(grid_, kUnknown) {
    // Only the modules the sites' grid lines run through and the neighbours that tell their
    // bias are resampled: the finders with their separators and a module beyond, the alignment
    // patterns with two rings of data around each, the timing strips with two rows either side,
    // the bottom-right corner. Module ranges [c0, c1] x [r0, r1], inclusive.
    struct Region {
      int c0, c1, r0, r1;
    };
    const int e = n_ - 1;
    std::vector<Region> regions = {{-1, 8, -1, 8}, {e - 8, e + 1, -1, 8}, {-1, 8, e - 8, e + 1}};
    for (const auto& [c, r] : layout.alignments) regions.push_back({c - 4, c + 4, r - 4, r + 4});
    regions.insert(regions.end(), {{6, e - 6, 4, 8}, {4, 8, 6, e - 6}, {e - 2, e + 1, e - 2, e + 1}});
    const int side = grid_ * ppm_;
    patch_ = cv::Mat::zeros(side, side, CV_32FC1);
    for (const Region& region : regions) {
      // Patch pixel (x, y) of the region has its centre at sheet ((x + 0.5) / ppm + c0, ...).
      Eigen::Matrix3d sheet_from_region;
      sheet_from_region << 1.0 / ppm_, 0, 0.5 / ppm_ + region.c0, 0, 1.0 / ppm_, 0.5 / ppm_ + region.r0, 0, 0, 1;
      const cv::Rect rect((region.c0 + kMargin) * ppm_, (region.r0 + kMargin) * ppm_,
                          (region.c1 - region.c0 + 1) * ppm_, (region.r1 - region.r0 + 1) * ppm_);
      Resample(gray, image_from_sheet * sheet_from_region, patch_(rect));
      for (int r = region.r0; r <= region.r1; ++r) {
        for (int c = region.c0; c <= region.c1; ++c) sampled_.at(r + kMargin, c + kMargin) = 1;
      }
    }
    // A module is usable when its four corners lie inside the image, a pixel in from the edge
    // (bilinear sampling needs its neighbours).
    ModuleGrid<uint8_t> corner_inside(grid_ + 1, 0);
    for (int j = 0; j <= grid_; ++j) {
      for (int i = 0; i <= grid_; ++i) {
        const Eigen::Vector2d p = ApplyHomography(image_from_sheet, Eigen::Vector2d(i - kMargin, j - kMargin));
        corner_inside.at(j, i) =
            p.allFinite() && p.x() >= 1.0 && p.y() >= 1.0 && p.x() <= gray.cols - 2.0 && p.y() <= gray.rows - 2.0;
      }
    }
    for (int j = 0; j < grid_; ++j) {
      for (int i = 0; i < grid_; ++i) {
        inside_.at(j, i) = sampled_.at(j, i) && corner_inside.at(j, i) && corner_inside.at(j, i + 1) &&
                           corner_inside.at(j + 1, i) && corner_inside.at(j + 1, i + 1);
      }
    }
    ClassifyModules(options.min_contrast, symbol);
  }

  bool ok() const { return ok_; }
  int ppm() const { return ppm_; }

  // Colour of module (c, r): symbol modules 0..n-1 and the border at -1 and n, kUnknown when
  // unsure or outside the image.
  Colour colour(int c, int r) const {
    if (c < -kMargin || r < -kMargin || c >= n_ + kMargin || r >= n_ + kMargin) return kUnknown;
    return colour_.at(r + kMargin, c + kMargin);
  }
  // As colour(), but the quiet zone beyond the patch is light: only for telling whether an edge
  // has a neighbouring edge, never for measuring one.
  Colour neighbour_colour(int c, int r) const {
    const int q = kQuietZoneModules;
    if (c < -q || r < -q || c >= n_ + q || r >= n_ + q) return kUnknown;
    if (c < -kMargin || r < -kMargin || c >= n_ + kMargin || r >= n_ + kMargin) return kLight;
    return colour(c, r);
  }

  // Sub-pixel position (sheet units, across the line) of the edge on grid line `line` (u = line
  // for a vertical line, v = line for a horizontal one) at patch row (column) `along`; `rising`
  // when the intensity rises in +u (+v). The centroid of the gradient within half a module,
  // which an edge of the opposite polarity a module away biases: GridLines corrects that.
  bool Edge(bool vertical, int line, int along, bool rising, double* position) const {
    const double predicted = (line + kMargin) * ppm_ - 0.5;  // patch coordinate of the grid line
    const int half = ppm_ / 2;
    const int lo = static_cast<int>(std::floor(predicted)) - half - 2;
    const int hi = static_cast<int>(std::ceil(predicted)) + half + 2;
    const int n = hi - lo;
    if (lo < 0 || hi >= patch_.cols || n > kMaxWindow) return false;
    std::array<float, kMaxWindow + 1> f;
    if (vertical) {
      const float* row = patch_.ptr<float>(along);
      for (int k = 0; k <= n; ++k) f[k] = row[lo + k];
    } else {
      for (int k = 0; k <= n; ++k) f[k] = patch_.ptr<float>(lo + k)[along];
    }
    // Differences f[k + 1] - f[k], at lo + k + 0.5, signed so that the edge is positive.
    std::array<float, kMaxWindow> d;
    for (int k = 0; k < n; ++k) d[k] = std::max(0.0f, rising ? f[k + 1] - f[k] : f[k] - f[k + 1]);
    // The centroid about the prediction, then once more about the first estimate.
    double centre = predicted, step = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      double sum = 0.0, moment = 0.0;
      for (int k = 0; k < n; ++k) {
        // Half a module either side, the outermost sample weighted by how much of it lies
        // inside, so that the estimate does not jump as the window slides over samples.
        const double x = lo + k + 0.5;
        const double weight = std::clamp(0.5 * ppm_ + 0.5 - std::abs(x - centre), 0.0, 1.0) * d[k];
        sum += weight;
        moment += weight * x;
      }
      if (sum <= 0.0) return false;
      centre = moment / sum;
      step = sum;
    }
    if (step < 0.5 * (light_ - dark_)) return false;  // not an edge between a dark and a light module
    *position = (centre + 0.5) / ppm_ - kMargin;
    return true;
  }

 private:
  static constexpr int kMaxWindow = 80;

  void ClassifyModules(double min_contrast, const QrSymbol* symbol) {
    // Mean grey level of the central half of each module.
    ModuleGrid<float> mean(grid_, 0.0f);
    const int w = std::max(1, ppm_ / 2), offset = ppm_ / 4;
    double dark_sum = 0.0, light_sum = 0.0;
    int darks = 0, lights = 0;
    for (int j = 0; j < grid_; ++j) {
      for (int i = 0; i < grid_; ++i) {
        colour_.at(j, i) = kUnknown;
        if (!inside_.at(j, i)) continue;
        float sum = 0.0f;
        for (int y = 0; y < w; ++y) {
          const float* row = patch_.ptr<float>(j * ppm_ + offset + y) + i * ppm_ + offset;
          for (int x = 0; x < w; ++x) sum += row[x];
        }
        mean.at(j, i) = sum / (w * w);
        const Colour fixed = FunctionColour(layout_, i - kMargin, j - kMargin);
        if (fixed == kDark) dark_sum += mean.at(j, i), ++darks;
        if (fixed == kLight) light_sum += mean.at(j, i), ++lights;
      }
    }
    if (darks < 20 || lights < 20) return;
    dark_ = dark_sum / darks;
    light_ = light_sum / lights;
    if (light_ - dark_ < min_contrast) return;
    // Data modules are classified with a margin. A fixed module that blurs to grey (a one-module
    // ring at two pixels per module) is still what the standard says; but when many read as
    // the opposite colour, the grid is not where the homography says (occlusion, a wrong
    // decode) and nothing is trusted.
    const double mid = 0.5 * (dark_ + light_), margin = 0.2 * (light_ - dark_);
    int known = 0, contradicted = 0, data_seen = 0, data_contradicted = 0;
    for (int j = 0; j < grid_; ++j) {
      for (int i = 0; i < grid_; ++i) {
        if (!inside_.at(j, i)) continue;
        const float m = mean.at(j, i);
        const Colour seen = m < mid - margin ? kDark : m > mid + margin ? kLight : kUnknown;
        const int c = i - kMargin, r = j - kMargin;
        const Colour fixed = FunctionColour(layout_, c, r);
        if (fixed == kUnknown) {
          colour_.at(j, i) = seen;
          if (symbol && seen != kUnknown) {
            ++data_seen;
            if (seen != (symbol->IsDark(c, r) ? kDark : kLight)) ++data_contradicted;
          }
        } else {
          ++known;
          if (seen != kUnknown && seen != fixed) ++contradicted;
          colour_.at(j, i) = fixed;
        }
      }
    }
    // The decoded payload re-encoded gives every data module without the doubt of sampling
    // (a lone module blurred to grey, a light one between dark ones read dark), when it is the
    // symbol in the image: another encoder may have chosen another mask.
    if (symbol && data_seen >= 20 && data_contradicted <= data_seen / 50) {
      for (int j = 0; j < grid_; ++j) {
        for (int i = 0; i < grid_; ++i) {
          const int c = i - kMargin, r = j - kMargin;
          if (!inside_.at(j, i) || FunctionColour(layout_, c, r) != kUnknown) continue;
          colour_.at(j, i) = symbol->IsDark(c, r) ? kDark : kLight;
        }
      }
    }
    ok_ = contradicted <= known / 20;
  }

  int ppm_;
  const SymbolLayout& layout_;
  int n_;     // modules per side
  int grid_;  // modules across the patch, border included
  cv::Mat patch_;
  ModuleGrid<uint8_t> sampled_, inside_;
  ModuleGrid<Colour> colour_;
  double dark_ = 0.0, light_ = 0.0;
  bool ok_ = false;
};

// A run of module boundaries along one grid line that all carry an edge: u = line between
// modules line - 1 and line (vertical) or v = line (horizontal), module indices [first, last]
// along it.
struct Run {
  bool vertical = true;
  int line = 0, first = 0, last = 0;
  bool operator==(const Run&) const = default;
};

// One edge point: `along` and `across` the line in sheet units; `neighbours` = +1 when only
// the boundary a module before it (in -across) is also an edge, -1 when only the one after it
// is, 0 when both or neither: the gradient centroid moves away from a lone neighbour.
struct EdgeSample {
  double along, across;
  int neighbours;
};

// across = a + b * along, along and across in sheet units.
struct Line {
  double a = 0.0, b = 0.0;
  double At(double along) const { return a + b * along; }
};

// Least-squares line through samples, `across` reduced by `bias` per unit of `neighbours`.
// Without `slope`, the line keeps the direction of the homography (b = 0): over a run of a
// module or two a fitted slope is mostly noise, and the corner lies at the run's end.
Line FitLine(const std::vector<EdgeSample>& samples, double bias, bool slope = true) {
  double s1 = 0, st = 0, sx = 0, stt = 0, stx = 0;
  for (const EdgeSample& e : samples) {
    const double x = e.across - bias * e.neighbours;
    s1 += 1, st += e.along, sx += x, stt += e.along * e.along, stx += e.along * x;
  }
  const double mt = st / s1, mx = sx / s1, var = stt / s1 - mt * mt;
  Line l;
  l.b = slope && var > 1e-9 ? (stx / s1 - mt * mx) / var : 0.0;
  l.a = mx - l.b * mt;
  return l;
}

double Rms(const std::vector<EdgeSample>& samples, const Line& l, double bias) {
  double ss = 0.0;
  for (const EdgeSample& e : samples) ss += std::pow(e.across - bias * e.neighbours - l.At(e.along), 2);
  return std::sqrt(ss / samples.size());
}

// The grid lines the sites need, measured once each.
class GridLines {
 public:
  GridLines(const SymbolPatch& patch, const PatternPointOptions& options) : patch_(patch), options_(options) {}

  // The run along the grid line through grid point (u, v) (u = const for `vertical`) that
  // touches the point, as an index for line(), or -1 when neither boundary next to it is an edge.
  int RunThrough(bool vertical, int u, int v) {
    const int line = vertical ? u : v;
    const int at = vertical ? v : u;  // the point lies between modules at - 1 and at along the line
    int first = at, last = at - 1;
    if (IsEdge(vertical, line, at - 1)) first = last = at - 1;
    if (IsEdge(vertical, line, at)) {
      if (last < first) first = at;
      last = at;
    }
    if (last < first) return -1;
    while (first - 1 >= at - kMaxRun && IsEdge(vertical, line, first - 1)) --first;
    while (last + 1 < at + kMaxRun && IsEdge(vertical, line, last + 1)) ++last;
    const Run run{vertical, line, first, last};
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (runs_[i] == run) return static_cast<int>(i);
    }
    runs_.push_back(run);
    return static_cast<int>(runs_.size()) - 1;
  }

  // Measures every run's edge points, estimates the neighbour bias from all of them, and fits
  // the lines.
  void Fit() {
    samples_.assign(runs_.size(), {});
    lines_.assign(runs_.size(), std::nullopt);
    std::vector<bool> usable(runs_.size(), false);
    const size_t min_samples = 3;
    for (size_t i = 0; i < runs_.size(); ++i) {
      Measure(runs_[i], &samples_[i]);
      std::vector<EdgeSample>& s = samples_[i];
      if (s.size() < min_samples) continue;
      // One round of outlier removal (a misread module colour, a speck), without the bias: it
      // moves points by a few hundredths of a module, the outliers are far larger.
      const Line l = FitLine(s, 0.0, Sloped(runs_[i]));
      const double limit = 3.0 * std::max(Rms(s, l, 0.0), 0.02);
      std::erase_if(s, [&](const EdgeSample& e) { return std::abs(e.across - l.At(e.along)) > limit; });
      if (s.size() < min_samples) continue;
      usable[i] = true;
    }
    bias_ = NeighbourBias(usable);
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (!usable[i]) continue;
      const Line l = FitLine(samples_[i], bias_, Sloped(runs_[i]));
      if (Rms(samples_[i], l, bias_) <= options_.max_line_rms_modules) lines_[i] = l;
    }
  }

  const std::optional<Line>& line(int index) const { return lines_[index]; }

 private:
  static bool Sloped(const Run& run) { return run.last - run.first + 1 >= kMinSlopedRun; }

  bool IsEdge(bool vertical, int line, int index, bool* rising = nullptr) const {
    const Colour before = vertical ? patch_.colour(line - 1, index) : patch_.colour(index, line - 1);
    const Colour after = vertical ? patch_.colour(line, index) : patch_.colour(index, line);
    if (before == kUnknown || after == kUnknown || before == after) return false;
    if (rising) *rising = after == kLight;
    return true;
  }

  // Whether the boundary at `line` (across), module `index` along, is an edge, reading the quiet
  // zone as light; nothing when a module there is of unknown colour.
  std::optional<bool> NeighbourEdge(bool vertical, int line, int index) const {
    const Colour before =
        vertical ? patch_.neighbour_colour(line - 1, index) : patch_.neighbour_colour(index, line - 1);
    const Colour after = vertical ? patch_.neighbour_colour(line, index) : patch_.neighbour_colour(index, line);
    if (before == kUnknown || after == kUnknown) return std::nullopt;
    return before != after;
  }

  void Measure(const Run& run, std::vector<EdgeSample>* out) const {
    const int ppm = patch_.ppm();
    for (int index = run.first; index <= run.last; ++index) {
      bool rising = false;
      IsEdge(run.vertical, run.line, index, &rising);
      const std::optional<bool> before = NeighbourEdge(run.vertical, run.line - 1, index);
      const std::optional<bool> after = NeighbourEdge(run.vertical, run.line + 1, index);
      if (!before || !after) continue;  // the bias of these points is unknown
      const int neighbours = int(*before) - int(*after);
      // The middle of each module along the line: the perpendicular edges at its ends blur into it.
      for (int k = 0; k < ppm; ++k) {
        const double frac = (k + 0.5) / ppm;
        if (frac < 0.2 || frac > 0.8) continue;
        double across;
        if (patch_.Edge(run.vertical, run.line, (index + kMargin) * ppm + k, rising, &across)) {
          out->push_back({index + frac, across, neighbours});
        }
      }
    }
  }

  // One bias for the whole code: regress each line's points on (1, along, neighbours) and pool
  // the neighbours coefficient over the lines (blur is the same across a code).
  double NeighbourBias(const std::vector<bool>& usable) const {
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (!usable[i]) continue;
      const std::vector<EdgeSample>& s = samples_[i];
      // Residuals of `neighbours` and `across` after their own line fits in `along`.
      std::vector<EdgeSample> as_across(s.size());
      for (size_t k = 0; k < s.size(); ++k) as_across[k] = {s[k].along, double(s[k].neighbours), 0};
      const Line ln = FitLine(as_across, 0.0, Sloped(runs_[i])), lx = FitLine(s, 0.0, Sloped(runs_[i]));
      for (const EdgeSample& e : s) {
        const double rn = e.neighbours - ln.At(e.along), rx = e.across - lx.At(e.along);
        num += rn * rx;
        den += rn * rn;
      }
    }
    if (den < 4.0) return 0.0;
    return std::clamp(num / den, -kMaxNeighbourBias, kMaxNeighbourBias);
  }

  const SymbolPatch& patch_;
  const PatternPointOptions& options_;
  std::vector<Run> runs_;
  std::vector<std::vector<EdgeSample>> samples_;
  std::vector<std::optional<Line>> lines_;
  double bias_ = 0.0;
};

}  // namespace

const char* PatternPointKindName(PatternPointKind kind) {
  switch (kind) {
    case PatternPointKind::kFinderOuter:
      return "finder 7x7";
    case PatternPointKind::kFinderLight:
      return "finder 5x5";
    case PatternPointKind::kFinderCentre:
      return "finder 3x3";
    case PatternPointKind::kAlignmentOuter:
      return "alignment 5x5";
    case PatternPointKind::kAlignmentLight:
      return "alignment 3x3";
    case PatternPointKind::kAlignmentCentre:
      return "alignment 1x1";
    case PatternPointKind::kTiming:
      return "timing";
    case PatternPointKind::kSymbolCorner:
      return "symbol corner";
  }
  return "?";
}

const std::vector<PatternPointSite>& PatternPointSites(int modules) {
  static const std::array<std::vector<PatternPointSite>, kQrMaxVersion> sites = [] {
    std::array<std::vector<PatternPointSite>, kQrMaxVersion> all;
    for (int version = kQrMinVersion; version <= kQrMaxVersion; ++version)
      all[version - 1] = MakeSites(17 + 4 * version);
    return all;
  }();
  const int version = (modules - 17) / 4;
  if (modules != 17 + 4 * version || version < kQrMinVersion || version > kQrMaxVersion) {
    throw std::invalid_argument("PatternPointSites: " + std::to_string(modules) + " modules is no QR symbol");
  }
  return sites[version - 1];
}

std::optional<PatternPointKind> PatternPointKindOf(const Eigen::Vector2d& module, int modules) {
  for (const PatternPointSite& site : PatternPointSites(modules)) {
    if ((site.module - module).squaredNorm() < 1e-12) return site.kind;
  }
  return std::nullopt;
}

void PatternPointOptions::Check() const {
  if (pixels_per_module < 4 || pixels_per_module > 32) {
    throw InputError("pattern points: pixels_per_module = " + std::to_string(pixels_per_module) +
                     " is outside [4, 32]");
  }
  if (!(max_shift_modules > 0.0 && max_shift_modules <= 0.5)) {
    throw InputError("pattern points: max_shift_modules = " + std::to_string(max_shift_modules) +
                     " is outside (0, 0.5]");
  }
  if (!(max_line_rms_modules > 0.0)) {
    throw InputError("pattern points: max_line_rms_modules = " + std::to_string(max_line_rms_modules) + " must be > 0");
  }
  if (!(min_contrast >= 0.0)) {
    throw InputError("pattern points: min_contrast = " + std::to_string(min_contrast) + " must be >= 0");
  }
}

std::vector<PatternPoint> LocatePatternPoints(const cv::Mat& gray, const Eigen::Matrix3d& image_from_sheet,
                                              const PatternPointOptions& options, const QrSymbol* symbol, int modules) {
  options.Check();
  std::vector<PatternPoint> out;
  if (gray.empty() || gray.type() != CV_8UC1 || !image_from_sheet.allFinite()) return out;
  const std::vector<PatternPointSite>& sites = PatternPointSites(modules);
  if (symbol && symbol->modules != modules) symbol = nullptr;
  const SymbolLayout layout(modules);
  const SymbolPatch patch(gray, image_from_sheet, options, symbol, layout);
  if (!patch.ok()) return out;
  GridLines lines(patch, options);
  std::vector<std::array<int, 2>> site_runs(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) {
    const int u = static_cast<int>(std::lround(sites[i].module.x() + 0.5));
    const int v = static_cast<int>(std::lround(sites[i].module.y() + 0.5));
    site_runs[i] = {lines.RunThrough(true, u, v), lines.RunThrough(false, u, v)};
  }
  lines.Fit();
  for (size_t i = 0; i < sites.size(); ++i) {
    const PatternPointSite& site = sites[i];
    if (site_runs[i][0] < 0 || site_runs[i][1] < 0) continue;
    const std::optional<Line>& vertical = lines.line(site_runs[i][0]);    // u = a + b v
    const std::optional<Line>& horizontal = lines.line(site_runs[i][1]);  // v = a + b u
    if (!vertical || !horizontal) continue;
    const double det = 1.0 - vertical->b * horizontal->b;
    if (std::abs(det) < 0.5) continue;  // grid lines far from perpendicular: a bad fit
    const double u = (vertical->a + vertical->b * horizontal->a) / det;
    const double v = horizontal->At(u);
    const Eigen::Vector2d predicted = site.module + Eigen::Vector2d(0.5, 0.5);
    if ((Eigen::Vector2d(u, v) - predicted).norm() > options.max_shift_modules) continue;
    const Eigen::Vector2d pixel = ApplyHomography(image_from_sheet, Eigen::Vector2d(u, v));
    if (!pixel.allFinite() || pixel.x() < 0.0 || pixel.y() < 0.0 || pixel.x() > gray.cols - 1.0 ||
        pixel.y() > gray.rows - 1.0) {
      continue;
    }
    out.push_back({site.module, pixel});
  }
  return out;
}

}  // namespace yardstick
