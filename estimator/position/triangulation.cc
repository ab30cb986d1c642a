#include "estimator/position/triangulation.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/option_error.h"
#include "core/parallel_for.h"

namespace yardstick {

void TriangulationOptions::Check() const {
  if (!(min_sin_angle >= 0.0 && min_sin_angle < 1.0)) {
    throw OptionError("min_sin_angle", "= " + std::to_string(min_sin_angle) + ": must lie in [0, 1)");
  }
  if (!(min_baseline_m >= 0.0) || !std::isfinite(min_baseline_m)) {
    throw OptionError("min_baseline_m", "= " + std::to_string(min_baseline_m) + ": must be >= 0");
  }
  if (num_threads < 0) throw OptionError("num_threads", "= " + std::to_string(num_threads) + ": must be >= 0");
}

namespace {

// Structure-of-arrays copy of the rays: the inner loop streams six contiguous arrays.
struct RayArrays {
  std::vector<double> ox, oy, oz, dx, dy, dz;
};

struct PartialSum {
  double w = 0.0, x = 0.0, y = 0.0, z = 0.0;
  int64_t pairs = 0;
};

// One pair, written so that RayPairMidpoint and the loop share every operation (the test
// compares them bit for bit). Returns validity; fills midpoint and sin^2.
inline bool PairKernel(double oxi, double oyi, double ozi, double dxi, double dyi, double dzi, double oxj, double oyj,
                       double ozj, double dxj, double dyj, double dzj, double min_sin2, double min_base2, double& mx,
                       double& my, double& mz, double& sin2) {
  // |d_i x d_j|^2 = sin^2(theta) for unit directions; also the closest-point denominator
  // (Lagrange: |a|^2 |b|^2 - (a.b)^2), computed without the cancellation of 1 - cos^2.
  const double cx = dyi * dzj - dzi * dyj;
  const double cy = dzi * dxj - dxi * dzj;
  const double cz = dxi * dyj - dyi * dxj;
  sin2 = cx * cx + cy * cy + cz * cz;
  const double wx = oxi - oxj, wy = oyi - oyj, wz = ozi - ozj;
  const double base2 = wx * wx + wy * wy + wz * wz;
  const bool valid = (sin2 > min_sin2) & (base2 > min_base2);
  const double b = dxi * dxj + dyi * dyj + dzi * dzj;
  const double d = dxi * wx + dyi * wy + dzi * wz;
  const double e = dxj * wx + dyj * wy + dzj * wz;
  const double inv = 1.0 / (valid ? sin2 : 1.0);
  const double s = (b * e - d) * inv;  // along ray i
  const double t = (e - b * d) * inv;  // along ray j
  mx = 0.5 * ((oxi + s * dxi) + (oxj + t * dxj));
  my = 0.5 * ((oyi + s * dyi) + (oyj + t * dyj));
  mz = 0.5 * ((ozi + s * dzi) + (ozj + t * dzj));
  return valid;
}

// Rows [begin, end) of the upper triangle, summed in a fixed order.
PartialSum SumRows(const RayArrays& r, int begin, int end, bool weighted, double min_sin2, double min_base2) {
  PartialSum total;
  const int n = static_cast<int>(r.ox.size());
  const double* ox = r.ox.data();
  const double* oy = r.oy.data();
  const double* oz = r.oz.data();
  const double* dx = r.dx.data();
  const double* dy = r.dy.data();
  const double* dz = r.dz.data();
  for (int i = begin; i < end; ++i) {
    const double oxi = ox[i], oyi = oy[i], ozi = oz[i], dxi = dx[i], dyi = dy[i], dzi = dz[i];
    double sw = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
    int64_t pairs = 0;
    for (int j = i + 1; j < n; ++j) {
      double mx, my, mz, sin2;
      const bool valid = PairKernel(oxi, oyi, ozi, dxi, dyi, dzi, ox[j], oy[j], oz[j], dx[j], dy[j], dz[j], min_sin2,
                                    min_base2, mx, my, mz, sin2);
      const double w = valid ? (weighted ? std::sqrt(sin2) : 1.0) : 0.0;
      // Select rather than multiply: an invalid pair's midpoint may be huge, and 0 * inf = NaN.
      sw += w;
      sx += valid ? w * mx : 0.0;
      sy += valid ? w * my : 0.0;
      sz += valid ? w * mz : 0.0;
      pairs += valid;
    }
    total.w += sw;
    total.x += sx;
    total.y += sy;
    total.z += sz;
    total.pairs += pairs;
  }
  return total;
}

// Fixed row blocks holding roughly equal numbers of pairs, independent of the thread count.
std::vector<int> RowBlocks(int n) {
  constexpr int64_t kPairsPerBlock = 1 << 18;
  std::vector<int> starts{0};
  int64_t in_block = 0;
  for (int i = 0; i + 1 < n; ++i) {
    in_block += n - 1 - i;
    if (in_block >= kPairsPerBlock) {
      starts.push_back(i + 1);
      in_block = 0;
    }
  }
  if (starts.back() != n) starts.push_back(n);
  return starts;
}

}  // namespace

PairMidpoint RayPairMidpoint(const Ray& a, const Ray& b, const TriangulationOptions& options) {
  PairMidpoint out;
  double mx, my, mz, sin2;
  out.valid = PairKernel(a.origin.x(), a.origin.y(), a.origin.z(), a.direction.x(), a.direction.y(), a.direction.z(),
                         b.origin.x(), b.origin.y(), b.origin.z(), b.direction.x(), b.direction.y(), b.direction.z(),
                         options.min_sin_angle * options.min_sin_angle, options.min_baseline_m * options.min_baseline_m,
                         mx, my, mz, sin2);
  out.sin_angle = std::sqrt(sin2);
  if (out.valid) out.midpoint = Eigen::Vector3d(mx, my, mz);
  return out;
}

TriangulationResult TriangulateRays(const std::vector<Ray>& rays, const TriangulationOptions& options) {
  options.Check();
  TriangulationResult result;
  const int n = static_cast<int>(rays.size());
  if (n < 2) return result;
  RayArrays r;
  for (auto* v : {&r.ox, &r.oy, &r.oz, &r.dx, &r.dy, &r.dz}) v->reserve(n);
  for (const Ray& ray : rays) {
    r.ox.push_back(ray.origin.x());
    r.oy.push_back(ray.origin.y());
    r.oz.push_back(ray.origin.z());
    r.dx.push_back(ray.direction.x());
    r.dy.push_back(ray.direction.y());
    r.dz.push_back(ray.direction.z());
  }
  const double min_sin2 = options.min_sin_angle * options.min_sin_angle;
  const double min_base2 = options.min_baseline_m * options.min_baseline_m;

  const std::vector<int> starts = RowBlocks(n);
  const int blocks = static_cast<int>(starts.size()) - 1;
  std::vector<PartialSum> partial(blocks);
  // A block is 2^18 pairs, worth a thread of its own.
  ParallelFor(
      partial.size(), ParallelOptions{.num_threads = options.num_threads, .min_items_per_thread = 1},
      [&](size_t b) { partial[b] = SumRows(r, starts[b], starts[b + 1], options.weighted, min_sin2, min_base2); });
  PartialSum total;
  for (const PartialSum& p : partial) {  // fixed order: the bytes do not depend on the thread count
    total.w += p.w;
    total.x += p.x;
    total.y += p.y;
    total.z += p.z;
    total.pairs += p.pairs;
  }
  result.pairs_used = total.pairs;
  result.weight_sum = total.w;
  if (total.pairs == 0 || !(total.w > 0.0)) return result;
  // Equations 6-8: weights sin(theta_k) / sum sin(theta) sum to 1; dividing the weighted sum
  // once by the total is the same mean with one rounding instead of one per pair.
  result.position = Eigen::Vector3d(total.x, total.y, total.z) / total.w;
  result.valid = result.position.allFinite();
  if (!result.valid) result.position.setZero();
  return result;
}

}  // namespace yardstick
