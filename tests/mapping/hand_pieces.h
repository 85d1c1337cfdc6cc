#pragma once
// What the tests of handwritten exact pieces share.

#include <polyfab/mapping/pieces.h>

namespace polyfab::test {

/// Enclosed volume of piece @a m's triangles over @a p's points (positive when outward).
inline double pieceVolume(const mapping::Pieces& p, const mapping::PieceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += p.points[t[0]].dot(p.points[t[1]].cross(p.points[t[2]])) / 6;
  return v;
}

}  // namespace polyfab::test
