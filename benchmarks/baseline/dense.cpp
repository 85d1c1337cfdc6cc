// The paper's decomposition on a dense voxel array: voxelize, sweep every lattice edge, cut whole
// planes, BFS-label. Deliberately literal (every voxel is touched), but not pessimised.
#include <algorithm>
#include <cmath>
#include <deque>

#include "baseline.h"

namespace polyfab::baseline {

namespace {

using Vec3i = Eigen::Vector3i;

Vec3i latticeMin(const vdbcore::SnappedPolycube& p) {
  Vec3i m;
  for (int a = 0; a < 3; ++a) m[a] = p.planes[a].front().lattice;
  return m;
}

Vec3i latticeDims(const vdbcore::SnappedPolycube& p) {
  Vec3i d;
  for (int a = 0; a < 3; ++a) d[a] = p.planes[a].back().lattice - p.planes[a].front().lattice;
  return d;
}

// Orientation of q against the line s -> t, evaluated with the endpoints in a canonical order (by
// vertex id) so that the two triangles sharing an edge see bitwise-opposite values.
double edgeSide(const std::vector<Eigen::Vector3d>& P, int s, int t, double qx, double qy) {
  const bool flip = s > t;
  if (flip) std::swap(s, t);
  const double w =
      (P[t].x() - P[s].x()) * (qy - P[s].y()) - (P[t].y() - P[s].y()) * (qx - P[s].x());
  return flip ? -w : w;
}

// Column centre (qx, qy) inside triangle tri (projected on xy)? A centre on a shared edge belongs
// to the one triangle that traverses the edge from its lower to its higher vertex id.
bool coversColumn(const std::vector<Eigen::Vector3d>& P, const std::array<int, 3>& tri,
                  double sigma, double qx, double qy) {
  for (int e = 0; e < 3; ++e) {
    const int s = tri[e], t = tri[(e + 1) % 3];
    const double w = sigma * edgeSide(P, s, t, qx, qy);
    if (w < 0 || (w == 0 && s > t)) return false;
  }
  return true;
}

}  // namespace

std::uint64_t denseBytes(const vdbcore::SnappedPolycube& polycube) {
  const Vec3i n = latticeDims(polycube) + Vec3i::Constant(2);
  return std::uint64_t(n[0]) * std::uint64_t(n[1]) * std::uint64_t(n[2]);
}

DenseLattice voxelize(const vdbcore::SnappedPolycube& polycube) {
  DenseLattice out;
  out.min = latticeMin(polycube);
  out.dims = latticeDims(polycube);
  out.cells.assign(denseBytes(polycube), 0);
  const auto& P = polycube.points;
  // Every +-z triangle toggles the parity of the cells above it in each column it covers.
  for (std::size_t t = 0; t < polycube.triangles.size(); ++t) {
    const int code = polycube.trianglePlane[t];
    if (code < 0 || vdbcore::facePlaneAxis(code) != 2) continue;
    const auto& tri = polycube.triangles[t];
    const Eigen::Vector3d &a = P[tri[0]], &b = P[tri[1]], &c = P[tri[2]];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area == 0) continue;
    const double sigma = area > 0 ? 1.0 : -1.0;
    const int k = polycube.planes[2][vdbcore::facePlaneIndex(code)].lattice - out.min[2];
    const double lox = std::min({a.x(), b.x(), c.x()}) - out.min[0] - 0.5;
    const double hix = std::max({a.x(), b.x(), c.x()}) - out.min[0] - 0.5;
    const double loy = std::min({a.y(), b.y(), c.y()}) - out.min[1] - 0.5;
    const double hiy = std::max({a.y(), b.y(), c.y()}) - out.min[1] - 0.5;
    const int i0 = std::max(0, int(std::ceil(lox))), i1 = std::min(out.dims[0] - 1, int(hix));
    const int j0 = std::max(0, int(std::ceil(loy))), j1 = std::min(out.dims[1] - 1, int(hiy));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (coversColumn(P, tri, sigma, out.min[0] + i + 0.5, out.min[1] + j + 0.5))
          out.cells[out.index(i, j, k)] ^= 1;
  }
  // Running parity up every column, swept plane by plane so that memory is read in order; the
  // toggles on the top plane land in the padding and are cleared.
  const std::size_t plane = std::size_t(out.padded()[0]) * std::size_t(out.padded()[1]);
  for (int k = 0; k <= out.dims[2]; ++k) {
    std::uint8_t* cell = out.cells.data() + std::size_t(k + 1) * plane;
    const std::uint8_t* below = cell - plane;
    for (std::size_t n = 0; n < plane; ++n) {
      cell[n] ^= below[n];
      if (k == out.dims[2]) cell[n] = 0;
      out.insideCount += cell[n];
    }
  }
  return out;
}

std::size_t EdgeSweep::planeCount() const {
  std::size_t n = 0;
  for (const auto& c : cut) n += std::size_t(std::count(c.begin(), c.end(), 1));
  return n;
}

EdgeSweep findConcaveEdges(const DenseLattice& lattice) {
  EdgeSweep out;
  for (int a = 0; a < 3; ++a) out.cut[a].assign(std::size_t(lattice.dims[a]) + 1, 0);
  // kind[q]: 1 concave (3 of 4 inside), 2 non-manifold (the diagonal pairs 0x9, 0x6), else 0.
  std::array<std::uint8_t, 16> kind{};
  for (int q : {0x7, 0xB, 0xD, 0xE}) kind[q] = 1;
  kind[0x9] = kind[0x6] = 2;
  const Vec3i n = lattice.padded();
  const std::ptrdiff_t s[3] = {1, n[0], std::ptrdiff_t(n[0]) * n[1]};
  const std::uint8_t* cells = lattice.cells.data();
  // Voxel p (padded coordinates >= 1) is the high-high cell of the three edges whose lines pass
  // through its low corner: the edge along axis a at lines (x[u], x[v]) = p's corner.
  for (int z = 1; z < n[2]; ++z)
    for (int y = 1; y < n[1]; ++y) {
      const std::uint8_t* p = cells + z * s[2] + y * s[1] + 1;
      for (int x = 1; x < n[0]; ++x, ++p) {
        const int pos[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          const int u = (a + 1) % 3, v = (a + 2) % 3;
          const int q =
              (p[-s[u] - s[v]] != 0) | (p[-s[v]] != 0) << 1 | (p[-s[u]] != 0) << 2 | (*p != 0) << 3;
          const int k = kind[q];
          if (k == 0) continue;
          (k == 1 ? out.concaveEdges : out.nonManifoldEdges)++;
          // Line x[u] = pos[u] - 1 relative to min (padded coordinates are shifted by one).
          out.cut[u][std::size_t(pos[u] - 1)] = 1;
          out.cut[v][std::size_t(pos[v] - 1)] = 1;
        }
      }
    }
  return out;
}

bool Piece::isBox() const {
  const Vec3i d = max - min;
  return std::uint64_t(d[0]) * std::uint64_t(d[1]) * std::uint64_t(d[2]) == cells;
}

Labelling labelPieces(DenseLattice& lattice, const EdgeSweep& edges) {
  Labelling out;
  const Vec3i n = lattice.padded();
  const std::size_t s[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * std::size_t(n[1])};
  std::uint8_t* cells = lattice.cells.data();
  auto pack = [](int x, int y, int z) {
    return std::uint64_t(x) | std::uint64_t(y) << 21 | std::uint64_t(z) << 42;
  };
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  std::deque<std::uint64_t> queue;
  for (int z = 1; z + 1 < n[2]; ++z)
    for (int y = 1; y + 1 < n[1]; ++y)
      for (int x = 1; x + 1 < n[0]; ++x) {
        const std::size_t start = z * s[2] + y * s[1] + x;
        if (cells[start] != 1) continue;
        Piece piece;
        piece.min = piece.max = Vec3i(x, y, z);
        cells[start] = 2;
        queue.push_back(pack(x, y, z));
        while (!queue.empty()) {
          out.peakQueueBytes = std::max(out.peakQueueBytes, queue.size() * sizeof(std::uint64_t));
          const std::uint64_t w = queue.front();
          queue.pop_front();
          const int c[3] = {int(w & kMask), int(w >> 21 & kMask), int(w >> 42)};
          const std::size_t index = c[2] * s[2] + c[1] * s[1] + c[0];
          ++piece.cells;
          for (int a = 0; a < 3; ++a) {
            piece.min[a] = std::min(piece.min[a], c[a]);
            piece.max[a] = std::max(piece.max[a], c[a]);
            // The face below cell c along a lies on plane c[a] - 1 (relative to min), the face
            // above on plane c[a].
            for (int up = 0; up < 2; ++up) {
              const std::size_t m = up ? index + s[a] : index - s[a];
              if (cells[m] == 0) {
                piece.internal = false;
                continue;
              }
              if (cells[m] == 2 || edges.cut[a][std::size_t(c[a] - 1 + up)]) continue;
              cells[m] = 2;
              int d[3] = {c[0], c[1], c[2]};
              d[a] += up ? 1 : -1;
              queue.push_back(pack(d[0], d[1], d[2]));
            }
          }
        }
        // Padded -> lattice: min + (c - 1), exclusive max = min + c.
        piece.min = lattice.min + piece.min - Vec3i::Ones();
        piece.max = lattice.min + piece.max;
        out.pieces.push_back(piece);
      }
  return out;
}

Labelling decompose(const vdbcore::SnappedPolycube& polycube) {
  DenseLattice lattice = voxelize(polycube);
  const EdgeSweep edges = findConcaveEdges(lattice);
  return labelPieces(lattice, edges);
}

}  // namespace polyfab::baseline
