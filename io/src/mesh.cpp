#include <polyfab/io/enum_names.h>
#include <polyfab/io/mesh.h>

#include <Eigen/Geometry>
#include <limits>
#include <stdexcept>

namespace polyfab::io {

FaceList::FaceList(std::vector<int> corners, std::vector<std::size_t> ends)
    : mCorners(std::move(corners)), mEnds(std::move(ends)) {
  std::size_t previous = 0;
  for (std::size_t e : mEnds) {
    if (e < previous) throw std::invalid_argument("FaceList: face ends must not decrease");
    previous = e;
  }
  if (previous != mCorners.size())
    throw std::invalid_argument("FaceList: the last face must end at the last corner");
}

namespace {
const EnumName<ElementKind> kElementKinds[] = {{ElementKind::Surface, "surface"},
                                               {ElementKind::Tetrahedra, "tetrahedra"},
                                               {ElementKind::Hexahedra, "hexahedra"}};
}  // namespace

const char* toString(ElementKind kind) { return enumToString(kind, kElementKinds); }

double signedVolume(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<std::array<int, 3>>& triangles) {
  // Sum of signed tetrahedra against the centroid-free origin; exact enough for orientation tests.
  double volume = 0;
  for (const auto& t : triangles) volume += points[t[0]].dot(points[t[1]].cross(points[t[2]]));
  return volume / 6.0;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> boundingBox(
    const std::vector<Eigen::Vector3d>& points) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

}  // namespace polyfab::io
