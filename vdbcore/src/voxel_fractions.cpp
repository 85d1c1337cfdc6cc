// Inside fractions of unit cells by exact column crossings (voxel_fractions.h).
#include "voxel_fractions.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace polyfab::vdbcore::detail {

namespace {

using Int = std::int64_t;
__extension__ typedef __int128 Wide;  // exact 2D orientations of 2^41-step coordinates

// Fixed-point grid of the 2D tests: 2^20 steps per lattice unit (a column at (a + 0.5) / 8 is
// exactly (2a + 1) * 2^16 steps).
constexpr double kScale = 1048576.0;
constexpr Int kColumnStep = Int(kScale) / kColumnsPerCell;

struct Point2 {
  Int x, y;
};

Wide orient(const Point2& a, const Point2& b, const Point2& c) {
  return Wide(b.x - a.x) * Wide(c.y - a.y) - Wide(b.y - a.y) * Wide(c.x - a.x);
}

// Side of column point q + (e, e^2) of the directed edge a -> b: the sign of orient(a, b, q),
// or where that is 0 the sign of its derivative along the perturbation.
int side(const Point2& a, const Point2& b, const Point2& q) {
  const Wide o = orient(a, b, q);
  if (o != 0) return o > 0 ? 1 : -1;
  if (b.y != a.y) return b.y < a.y ? 1 : -1;  // -(b.y - a.y) e
  if (b.x != a.x) return b.x > a.x ? 1 : -1;  // (b.x - a.x) e^2
  return 0;                                   // a degenerate edge
}

struct Crossing {
  std::uint64_t column;
  float z;  // only used for order and lengths; the counts are exact
  int delta;
  bool operator<(const Crossing& o) const {
    if (column != o.column) return column < o.column;
    if (z != o.z) return z < o.z;
    return delta < o.delta;
  }
};

// Every crossing of triangle @a t with a column, appended to @a out.
void crossings(const std::vector<Point2>& p, const std::vector<double>& z,
               const std::array<int, 3>& t, const Eigen::Vector2i& columns,
               std::vector<Crossing>& out) {
  const Point2 a = p[t[0]], b = p[t[1]], c = p[t[2]];
  const Wide area = orient(a, b, c);
  if (area == 0) return;  // seen edge-on: no column passes through its inside
  const int sign = area > 0 ? 1 : -1;
  const Int minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
  const Int minY = std::min({a.y, b.y, c.y}), maxY = std::max({a.y, b.y, c.y});
  // Column u sits at (2u + 1) * kColumnStep / 2; take every column whose position is in range.
  auto first = [](Int lo) { return Int(std::floor((double(lo) / kColumnStep - 0.5))); };
  auto last = [](Int hi) { return Int(std::ceil((double(hi) / kColumnStep - 0.5))); };
  const Int u0 = std::max<Int>(0, first(minX)), u1 = std::min<Int>(columns[0] - 1, last(maxX));
  const Int v0 = std::max<Int>(0, first(minY)), v1 = std::min<Int>(columns[1] - 1, last(maxY));
  for (Int v = v0; v <= v1; ++v)
    for (Int u = u0; u <= u1; ++u) {
      const Point2 q{(2 * u + 1) * kColumnStep / 2, (2 * v + 1) * kColumnStep / 2};
      if (side(a, b, q) != sign || side(b, c, q) != sign || side(c, a, q) != sign) continue;
      // Height at q by barycentrics (the sub-areas opposite each corner).
      const double wa = double(orient(b, c, q)), wb = double(orient(c, a, q)),
                   wc = double(orient(a, b, q));
      const double h = (wa * z[t[0]] + wb * z[t[1]] + wc * z[t[2]]) / double(area);
      // Seen from above, a counter-clockwise triangle faces up: the column leaves the inside.
      out.push_back({std::uint64_t(v) * std::uint64_t(columns[0]) + std::uint64_t(u), float(h),
                     sign > 0 ? -1 : 1});
    }
}

}  // namespace

std::vector<float> columnFractions(const std::vector<Eigen::Vector3d>& lattice,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const Eigen::Vector3i& dims) {
  const Eigen::Vector2i columns(dims[0] * kColumnsPerCell, dims[1] * kColumnsPerCell);
  std::vector<Point2> p(lattice.size());
  std::vector<double> z(lattice.size());
  for (std::size_t v = 0; v < lattice.size(); ++v) {
    p[v] = {Int(std::llround(lattice[v][0] * kScale)), Int(std::llround(lattice[v][1] * kScale))};
    z[v] = lattice[v][2];
  }
  // Fixed blocks of triangles, each with its own list, joined in block order: the same crossings
  // in the same order for any thread count (and sorted below anyway).
  constexpr std::size_t kBlock = 16384;
  const std::size_t blocks = (triangles.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<Crossing>> found(blocks);
  tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
    const std::size_t end = std::min(triangles.size(), (b + 1) * kBlock);
    for (std::size_t t = b * kBlock; t < end; ++t) crossings(p, z, triangles[t], columns, found[b]);
  });
  std::vector<Crossing> all;
  for (auto& list : found) all.insert(all.end(), list.begin(), list.end());
  std::sort(all.begin(), all.end());

  // Per column: the inside intervals (winding > 0), added to the cells they pass.
  std::vector<std::size_t> start(static_cast<std::size_t>(columns[0]) * columns[1] + 1, 0);
  for (const Crossing& c : all) ++start[c.column + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<float> fraction(std::size_t(dims.prod()), 0.f);
  const double perColumn = 1.0 / (kColumnsPerCell * kColumnsPerCell);
  // Rows of cells (j) are independent: each cell's columns all lie in its row.
  tbb::parallel_for(0, dims[1], [&](int j) {
    std::vector<double> length(static_cast<std::size_t>(dims[2]));
    for (int i = 0; i < dims[0]; ++i) {
      std::fill(length.begin(), length.end(), 0.0);
      for (int b = 0; b < kColumnsPerCell; ++b)
        for (int a = 0; a < kColumnsPerCell; ++a) {
          const std::size_t col = std::size_t(j * kColumnsPerCell + b) * columns[0] +
                                  std::size_t(i * kColumnsPerCell + a);
          int winding = 0;
          double enter = 0;
          for (std::size_t k = start[col]; k < start[col + 1]; ++k) {
            const int before = winding;
            winding += all[k].delta;
            if (before <= 0 && winding > 0) enter = all[k].z;
            if (before > 0 && winding <= 0) {
              const double lo = std::max(enter, 0.0),
                           hi = std::min(double(all[k].z), double(dims[2]));
              for (int c = std::max(0, int(std::floor(lo))); c < dims[2] && c < hi; ++c)
                length[c] += std::min(hi, c + 1.0) - std::max(lo, double(c));
            }
          }
        }
      for (int k = 0; k < dims[2]; ++k)
        fraction[(std::size_t(k) * dims[1] + j) * dims[0] + i] =
            float(std::clamp(length[k] * perColumn, 0.0, 1.0));
    }
  });
  return fraction;
}

}  // namespace polyfab::vdbcore::detail
