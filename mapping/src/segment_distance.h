#pragma once
/// @file segment_distance.h
/// @brief Distance from a 2D point to the nearest of a set of segments, by a uniform bucket
///        grid searched in growing rings (private to the mapping module). The size field of
///        graded interface triangulations (cdt.h) asks it once per candidate point.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace polyfab::mapping::detail {

/// Distance from p to the segment ab (exact closest point on the segment, in doubles).
double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);

class SegmentDistance {
 public:
  /// @param cell bucket side (> 0); the grid is capped at about 4 M buckets
  SegmentDistance(const std::vector<Eigen::Vector2d>& points,
                  const std::vector<std::array<int, 2>>& segments, double cell);

  /// min(cap, distance from p to the nearest segment): every segment within that distance is
  /// looked at, so the result equals the brute-force minimum over all segments (or cap).
  double operator()(const Eigen::Vector2d& p, double cap) const;

 private:
  std::array<int, 2> cellOf(const Eigen::Vector2d& p) const;

  const std::vector<Eigen::Vector2d>& mPoints;
  std::vector<std::array<int, 2>> mSegments;
  Eigen::Vector2d mLo = Eigen::Vector2d::Zero();
  double mCell = 1;
  std::array<int, 2> mDims{0, 0};
  std::vector<int> mStart;  ///< per bucket: first index into mItems (CSR), one more at the end
  std::vector<int> mItems;  ///< segment ids per bucket
};

}  // namespace polyfab::mapping::detail
