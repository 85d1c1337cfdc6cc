#include "segment_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace polyfab::mapping::detail {

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - a - t * d).norm();
}

SegmentDistance::SegmentDistance(const std::vector<Eigen::Vector2d>& points,
                                 const std::vector<std::array<int, 2>>& segments, double cell)
    : mPoints(points), mSegments(segments) {
  if (mSegments.empty()) return;
  Eigen::Vector2d lo = mPoints[mSegments[0][0]], hi = lo;
  for (const auto& s : mSegments)
    for (int v : s) lo = lo.cwiseMin(mPoints[v]), hi = hi.cwiseMax(mPoints[v]);
  const Eigen::Vector2d extent = hi - lo;
  constexpr double kMaxBuckets = 4.0 * (1 << 20);
  mCell = std::max(
      {cell, std::sqrt(extent.x() * extent.y() / kMaxBuckets), extent.maxCoeff() / 4096, 1e-300});
  mLo = lo;
  for (int a = 0; a < 2; ++a) mDims[a] = std::max(1, int(std::floor(extent[a] / mCell)) + 1);
  // Counting sort of (bucket, segment) over the buckets each segment's box overlaps.
  std::vector<std::array<int, 4>> boxes(mSegments.size());
  mStart.assign(std::size_t(mDims[0]) * mDims[1] + 1, 0);
  for (std::size_t s = 0; s < mSegments.size(); ++s) {
    const Eigen::Vector2d &a = mPoints[mSegments[s][0]], &b = mPoints[mSegments[s][1]];
    const auto c0 = cellOf(a.cwiseMin(b)), c1 = cellOf(a.cwiseMax(b));
    boxes[s] = {c0[0], c0[1], c1[0], c1[1]};
    for (int y = c0[1]; y <= c1[1]; ++y)
      for (int x = c0[0]; x <= c1[0]; ++x) ++mStart[std::size_t(y) * mDims[0] + x + 1];
  }
  for (std::size_t i = 1; i < mStart.size(); ++i) mStart[i] += mStart[i - 1];
  mItems.resize(std::size_t(mStart.back()));
  std::vector<int> fill(mStart.begin(), mStart.end() - 1);
  for (std::size_t s = 0; s < mSegments.size(); ++s)
    for (int y = boxes[s][1]; y <= boxes[s][3]; ++y)
      for (int x = boxes[s][0]; x <= boxes[s][2]; ++x)
        mItems[std::size_t(fill[std::size_t(y) * mDims[0] + x]++)] = int(s);
}

std::array<int, 2> SegmentDistance::cellOf(const Eigen::Vector2d& p) const {
  std::array<int, 2> c;
  for (int a = 0; a < 2; ++a)
    c[a] = int(std::clamp(std::floor((p[a] - mLo[a]) / mCell), 0.0, double(mDims[a] - 1)));
  return c;
}

double SegmentDistance::operator()(const Eigen::Vector2d& p, double cap) const {
  double best = cap;
  if (mSegments.empty()) return best;
  const auto c = cellOf(p);
  const int rings = std::max(mDims[0], mDims[1]);
  for (int r = 0; r <= rings; ++r) {
    for (int y = c[1] - r; y <= c[1] + r; ++y) {
      if (y < 0 || y >= mDims[1]) continue;
      const bool edgeRow = y == c[1] - r || y == c[1] + r;
      for (int x = c[0] - r; x <= c[0] + r; x += edgeRow ? 1 : 2 * std::max(r, 1)) {
        if (x < 0 || x >= mDims[0]) continue;
        const std::size_t bucket = std::size_t(y) * mDims[0] + x;
        for (int i = mStart[bucket]; i < mStart[bucket + 1]; ++i) {
          const auto& s = mSegments[std::size_t(mItems[std::size_t(i)])];
          best = std::min(best, pointSegmentDistance(p, mPoints[s[0]], mPoints[s[1]]));
        }
      }
    }
    // Buckets beyond ring r are at least r cells from p's bucket (p outside the grid: farther).
    if (best <= r * mCell) break;
  }
  return best;
}

}  // namespace polyfab::mapping::detail
