#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "hull_points.h"

namespace polyfab::fabrication::detail {

namespace {

struct Plane {
  Eigen::Vector3d normal;  // unit, outward
  double offset = 0;       // normal . p <= offset inside
};

// Supporting planes through every non-degenerate triple of @a corners (every face of their hull
// has three corners, so the planes' half-spaces meet exactly in the hull).
std::vector<Plane> supportingPlanes(const std::vector<Eigen::Vector3d>& corners, double eps,
                                    double extent) {
  std::vector<Plane> planes;
  const std::size_t m = corners.size();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k) {
        Eigen::Vector3d n = (corners[j] - corners[i]).cross(corners[k] - corners[i]);
        const double length = n.norm();
        if (!(length > 1e-12 * extent * extent)) continue;
        n /= length;
        const double d = n.dot(corners[i]);
        bool above = false, below = false;
        for (const auto& c : corners) {
          const double s = n.dot(c) - d;
          above = above || s > eps;
          below = below || s < -eps;
        }
        if (above && below) continue;
        const Plane plane = above ? Plane{-n, -d} : Plane{n, d};
        // Coplanar corners give one plane many times: keep it once.
        const bool known = std::any_of(planes.begin(), planes.end(), [&](const Plane& q) {
          return (q.normal - plane.normal).lpNorm<Eigen::Infinity>() < 1e-9 &&
                 std::abs(q.offset - plane.offset) < eps;
        });
        if (!known) planes.push_back(plane);
      }
  return planes;
}

}  // namespace

std::vector<Eigen::Vector3d> hullCandidates(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 32) return points;
  // One pass: the lowest and highest point along each of the 7 directions (first on ties).
  const std::array<Eigen::Vector3d, 7> directions = {
      Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),  Eigen::Vector3d(0, 0, 1),
      Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, -1), Eigen::Vector3d(1, -1, 1),
      Eigen::Vector3d(-1, 1, 1)};
  std::array<double, 7> lowest, highest;
  std::array<std::size_t, 7> low{}, high{};
  for (int j = 0; j < 7; ++j) lowest[j] = highest[j] = points[0].dot(directions[j]);
  for (std::size_t i = 1; i < points.size(); ++i)
    for (int j = 0; j < 7; ++j) {
      const double key = points[i].dot(directions[j]);
      if (key < lowest[j]) {
        lowest[j] = key;
        low[j] = i;
      }
      if (key > highest[j]) {
        highest[j] = key;
        high[j] = i;
      }
    }
  std::vector<std::size_t> extreme(low.begin(), low.end());
  extreme.insert(extreme.end(), high.begin(), high.end());
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  const double extent =
      std::max({highest[0] - lowest[0], highest[1] - lowest[1], highest[2] - lowest[2]});
  const double eps = 1e-9 * extent;
  std::vector<Eigen::Vector3d> corners;
  for (std::size_t i : extreme) corners.push_back(points[i]);
  const std::vector<Plane> planes = supportingPlanes(corners, eps, extent);
  if (planes.size() < 4) return points;
  // A ball inside every plane by the margin: the points in it go without the plane tests.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : corners) centre += c;
  centre /= double(corners.size());
  double radius = INFINITY;
  for (const auto& h : planes) radius = std::min(radius, h.offset - eps - h.normal.dot(centre));
  const double inner = radius > 0 ? radius * radius * (1 - 1e-9) : -1;
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) {
    if ((p - centre).squaredNorm() < inner) continue;
    const bool inside = std::all_of(planes.begin(), planes.end(), [&](const Plane& h) {
      return h.normal.dot(p) < h.offset - eps;
    });
    if (!inside) out.push_back(p);
  }
  return out;
}

}  // namespace polyfab::fabrication::detail
