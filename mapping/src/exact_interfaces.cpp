#include "exact_interfaces.h"

#include <polyfab/io/error.h>
#include <polyfab/mapping/interfaces.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include "cdt.h"
#include "piece_common.h"

namespace polyfab::mapping::detail {

namespace {

using Eigen::Vector3d;
using PlaneKey = std::pair<int, int>;  // (axis, plane index)

// Interface spacing away from the skin: max(h, kGrading x the distance to its cut curve).
constexpr double kGrading = 1.0;

// Plane index of x on axis a, or -1 when x is not exactly a plane.
int planeOf(const std::array<std::vector<double>, 3>& planes, int a, double x) {
  auto it = std::lower_bound(planes[a].begin(), planes[a].end(), x);
  return it != planes[a].end() && *it == x ? int(it - planes[a].begin()) : -1;
}

// Boundary edges of every piece's skin, per cut plane they lie on (undirected, sorted). Each
// piece's are found in parallel; the sets do not depend on the order they are gathered in.
std::map<PlaneKey, std::set<std::array<int, 2>>> skinCutEdges(
    const std::array<std::vector<double>, 3>& planes, const Pieces& pieces) {
  const auto& L = pieces.exactLatticePoints;
  const CutPlaneVertices cut(planes, L);
  using Found = std::vector<std::pair<PlaneKey, std::array<int, 2>>>;
  std::vector<Found> found(pieces.pieces.size());
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    // Directed edges on some cut plane (the reverse of one is on it too), sorted and distinct.
    std::vector<std::array<int, 2>> directed;
    for (const auto& t : pieces.pieces[p].triangles) {
      if (!cut.mayHaveEdgeOnPlane(t)) continue;
      for (int k = 0; k < 3; ++k)
        if (cut.edgeOnPlane(t[k], t[(k + 1) % 3])) directed.push_back({t[k], t[(k + 1) % 3]});
    }
    std::sort(directed.begin(), directed.end());
    directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
    for (const auto& e : directed) {
      if (std::binary_search(directed.begin(), directed.end(), std::array<int, 2>{e[1], e[0]}))
        continue;
      for (int a = 0; a < 3; ++a) {
        if (L[e[0]][a] != L[e[1]][a]) continue;
        const int j = planeOf(planes, a, L[e[0]][a]);
        if (j >= 0) found[p].push_back({{a, j}, {std::min(e[0], e[1]), std::max(e[0], e[1])}});
      }
    }
  });
  std::map<PlaneKey, std::set<std::array<int, 2>>> out;
  for (const Found& piece : found)
    for (const auto& [key, edge] : piece) out[key].insert(edge);
  return out;
}

class SurfaceInterfaces {
 public:
  SurfaceInterfaces(const std::array<std::vector<double>, 3>& planes, const PieceAt& pieceAt,
                    const ExactOptions& options, Pieces& pieces)
      : mPlanes(planes), mPieceAt(pieceAt), mOptions(options), mPieces(pieces) {}

  void run() {
    mSegments = skinCutEdges(mPlanes, mPieces);
    findGapSheets();
    setSpacings();
    addLines();
    // Each plane's triangulation on its own (in parallel), merged in plane order.
    std::vector<const std::pair<const PlaneKey, std::set<std::array<int, 2>>>*> planes;
    for (const auto& entry : mSegments) planes.push_back(&entry);
    std::vector<PlaneTriangulation> done(planes.size());
    tbb::parallel_for(std::size_t(0), planes.size(), [&](std::size_t i) {
      done[i] = triangulatePlane(planes[i]->first, planes[i]->second);
    });
    for (std::size_t i = 0; i < planes.size(); ++i) mergePlane(planes[i]->first, done[i]);
    placeVertices();
  }

 private:
  // Skin lying in a cut plane, facing the piece across it (inside cells on both sides): the wall
  // of a notch thinner than a cell (rockerArm: an unaligned sliver and a wall on the plane), or
  // the two walls of a thin gap that snapping closed. The cells do not see it, but the pieces
  // meet skin there, not each other: an interface over it would cover the wall twice.
  using GapSheet = std::array<Eigen::Vector2d, 3>;  ///< a wall triangle in the plane's coordinates
  /// Per plane, per (piece, outward side along the plane's axis), its walls.
  using GapSheets = std::map<std::pair<int, int>, std::vector<GapSheet>>;
  void findGapSheets() {
    const auto& L = mPieces.exactLatticePoints;
    for (std::size_t p = 0; p < mPieces.pieces.size(); ++p) {
      const PieceMesh& mesh = mPieces.pieces[p];
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        if (mesh.triangleTags[f] != FaceTag::Skin) continue;
        const auto& t = mesh.triangles[f];
        for (int a = 0; a < 3; ++a) {
          if (L[t[0]][a] != L[t[1]][a] || L[t[0]][a] != L[t[2]][a]) continue;
          const int j = planeOf(mPlanes, a, L[t[0]][a]);
          if (j < 0) continue;
          const int u = (a + 1) % 3, v = (a + 2) % 3;
          const Vector3d& p0 = L[t[0]];
          const double area = (L[t[1]][u] - p0[u]) * (L[t[2]][v] - p0[v]) -
                              (L[t[1]][v] - p0[v]) * (L[t[2]][u] - p0[u]);
          const int side = (area > 0) - (area < 0);
          if (side == 0) continue;
          Vector3d lo = (p0 + L[t[1]] + L[t[2]]) / 3, hi = lo;
          lo[a] -= 0.25, hi[a] += 0.25;
          const int below = mPieceAt(lo), above = mPieceAt(hi);
          if (below < 0 || above < 0 || below == above) continue;
          if (int(p) != (side > 0 ? below : above)) continue;  // facing the other piece
          GapSheet g;
          for (int k = 0; k < 3; ++k) g[k] = Eigen::Vector2d(L[t[k]][u], L[t[k]][v]);
          mGapSheets[{a, j}][{int(p), side}].push_back(g);
        }
      }
    }
  }
  // Whether @a c (in the plane's coordinates) lies on a gap sheet of @a piece facing @a side.
  static bool onGapSheet(const GapSheets& sheets, int piece, int side, const Eigen::Vector2d& c) {
    const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                          const Eigen::Vector2d& b) {
      return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    const auto walls = sheets.find({piece, side});
    if (walls == sheets.end()) return false;
    for (const GapSheet& g : walls->second) {
      const double d0 = cross(g[0], g[1], c), d1 = cross(g[1], g[2], c), d2 = cross(g[2], g[0], c);
      // On an edge counts: a triangle of the plane's triangulation lies inside the sheets'
      // outline or outside it, so its centroid may meet only an edge between two sheets.
      if ((d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0)) return true;
    }
    return false;
  }

  int newVertex(const Vector3d& lattice) {
    mPieces.points.push_back(Vector3d::Zero());
    mPieces.exactLatticePoints.push_back(lattice);
    mPieces.onSkin.push_back(0);
    return int(mPieces.points.size()) - 1;
  }

  // Finest interface spacing per plane: quadSize x the median length of its cut curve's
  // segments (lattice units), so the interfaces follow the model's resolution, not the
  // lattice's; the median over every plane where a plane has no skin segment.
  void setSpacings() {
    const auto& L = mPieces.exactLatticePoints;
    std::vector<double> all, lengths;
    for (const auto& [key, segments] : mSegments) {
      lengths.clear();
      for (const auto& e : segments) lengths.push_back((L[e[0]] - L[e[1]]).norm());
      all.insert(all.end(), lengths.begin(), lengths.end());
      mSpacing[key] = median(lengths);
    }
    mDefaultSpacing = median(all);
    const double q = std::max(1, mOptions.quadSize);
    for (auto& [key, h] : mSpacing) h *= q;
    mDefaultSpacing *= q;
  }
  static double median(std::vector<double>& values) {
    if (values.empty()) return 1;
    auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    return *mid > 0 ? *mid : 1;
  }
  double spacing(const PlaneKey& key) const {
    const auto it = mSpacing.find(key);
    return it != mSpacing.end() ? it->second : mDefaultSpacing;
  }

  bool insideAround(const Vector3d& p, int a, int b) const {
    for (double da : {-0.25, 0.25})
      for (double db : {-0.25, 0.25}) {
        Vector3d q = p;
        q[a] += da;
        q[b] += db;
        if (mPieceAt(q) < 0) return false;
      }
    return true;
  }

  // Lines x[a] = planes[a][j], x[b] = planes[b][k] inside the polycube, as constraint segments
  // of both planes, with shared vertices.
  void addLines() {
    const auto& L = mPieces.exactLatticePoints;
    std::map<std::array<int, 4>, std::vector<std::pair<double, int>>> lines;  // (a, j, b, k)
    for (std::size_t v = 0; v < L.size(); ++v) {
      std::array<int, 3> on;
      for (int a = 0; a < 3; ++a) on[a] = planeOf(mPlanes, a, L[v][a]);
      for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
          if (on[a] >= 0 && on[b] >= 0)
            lines[{a, on[a], b, on[b]}].push_back({L[v][3 - a - b], int(v)});
    }
    std::map<std::array<double, 3>, int> triple;
    for (auto& [key, points] : lines) {
      const int a = key[0], b = key[2], f = 3 - a - b;
      const double h = std::min(spacing({a, key[1]}), spacing({b, key[3]}));
      std::sort(points.begin(), points.end());
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const double z0 = points[i].first, z1 = points[i + 1].first;
        if (!(z1 > z0)) continue;
        Vector3d mid = L[points[i].second];
        mid[f] = 0.5 * (z0 + z1);
        if (!insideAround(mid, a, b)) continue;
        std::vector<int> chain{points[i].second};
        std::vector<double> stops;
        for (double c : mPlanes[f])
          if (c > z0 && c < z1) stops.push_back(c);
        std::sort(stops.begin(), stops.end());
        gradedStops(z0, z1, h, stops);
        for (double z : stops) {
          Vector3d p = mid;
          p[f] = z;
          if (planeOf(mPlanes, f, z) >= 0) {
            auto [it, inserted] = triple.try_emplace({p[0], p[1], p[2]}, -1);
            if (inserted) it->second = newVertex(p);
            chain.push_back(it->second);
          } else {
            chain.push_back(newVertex(p));
          }
        }
        chain.push_back(points[i + 1].second);
        for (std::size_t s = 0; s + 1 < chain.size(); ++s) {
          const std::array<int, 2> e{std::min(chain[s], chain[s + 1]),
                                     std::max(chain[s], chain[s + 1])};
          mSegments[{a, key[1]}].insert(e);
          mSegments[{b, key[3]}].insert(e);
          mLineSegments.insert(e);
        }
      }
    }
  }

  // Points along a cut line from z0 to z1 between the plane crossings @a stops (sorted), spaced
  // as the planes' triangulations are: h near the ends (on the cut curve), growing by
  // kGrading of the distance to the nearer end; none within a quarter spacing of a stop.
  static void gradedStops(double z0, double z1, double h, std::vector<double>& stops) {
    std::vector<double> out;
    const double half = 0.5 * (z1 - z0);
    double t = h, last = 0;
    while (t < half - 0.5 * std::max(h, kGrading * t)) {
      out.push_back(z0 + t), out.push_back(z1 - t);
      last = t;
      t += std::max(h, kGrading * t);
    }
    if (half - last > 0.75 * std::max(h, kGrading * last)) out.push_back(z0 + half);
    std::sort(out.begin(), out.end());
    std::vector<double> merged;
    for (double z : out) {
      const double w = 0.25 * std::max(h, kGrading * std::min(z - z0, z1 - z));
      const auto near = std::lower_bound(stops.begin(), stops.end(), z - w);
      if (near == stops.end() || *near > z + w) merged.push_back(z);
    }
    merged.insert(merged.end(), stops.begin(), stops.end());
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    stops = std::move(merged);
  }

  // One plane's triangulation, its local point ids (CdtResult's first points) and how often it
  // failed. Reads only shared state, so planes run in parallel.
  struct PlaneTriangulation {
    std::vector<int> ids;
    CdtResult cdt;
    std::size_t failed = 0;
    bool empty = false;
  };

  PlaneTriangulation triangulatePlane(const PlaneKey& key,
                                      const std::set<std::array<int, 2>>& segments,
                                      bool retry = true) const {
    const int a = key.first, u = (a + 1) % 3, v = (a + 2) % 3;
    PlaneTriangulation out;
    std::vector<int>& ids = out.ids;
    for (const auto& e : segments) ids.insert(ids.end(), e.begin(), e.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    CdtInput in;
    const auto& L = mPieces.exactLatticePoints;
    for (int id : ids) in.points.emplace_back(L[id][u], L[id][v]);
    auto local = [&](int id) {
      return int(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
    };
    for (const auto& e : segments) {
      in.segments.push_back({local(e[0]), local(e[1])});
      in.sizing.push_back(!mLineSegments.count(e));  // the size field grows from the skin
    }
    in.steinerSpacing = spacing(key);
    in.grading = kGrading;
    in.allFaces = true;
    // Where the skin's cut curve crosses itself or a cut line (a fold of the snapped surface
    // near the plane), those segments are left out and the rest of the plane triangulated: the
    // pieces there do not close (mapSkin() merges them), the others on the plane do.
    in.skipCrossings = true;
    try {
      out.cdt = triangulateRegion(in);
      out.failed = !out.cdt.crossingSegments.empty();
    } catch (const GeometryError&) {
      // CGAL refused the plane even without its crossing segments (no such input is known): once
      // more without the cut lines, which then crack; without a retry left, no interface.
      if (!retry) return PlaneTriangulation{{}, {}, 1, true};
      std::set<std::array<int, 2>> skinOnly;
      for (const auto& e : segments)
        if (!mLineSegments.count(e)) skinOnly.insert(e);
      PlaneTriangulation again = triangulatePlane(key, skinOnly, false);
      ++again.failed;
      return again;
    }
    return out;
  }

  // Steiner points become vertices and each triangle goes to the pieces on its two sides.
  void mergePlane(const PlaneKey& key, const PlaneTriangulation& plane) {
    mPieces.exact.failedPlanes += plane.failed;
    mPieces.exact.crossingSegments += plane.cdt.crossingSegments.size();
    if (plane.empty) return;
    const int a = key.first, u = (a + 1) % 3, v = (a + 2) % 3;
    const double value = mPlanes[a][key.second];
    const CdtResult& r = plane.cdt;
    const auto& ids = plane.ids;
    const auto& L = mPieces.exactLatticePoints;
    mPieces.exact.steinerPoints += r.steinerPoints;
    std::vector<int> global(r.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      if (i < ids.size()) {
        global[i] = ids[r.mergedInto[i]];
      } else {
        Vector3d p;
        p[a] = value, p[u] = r.points[i].x(), p[v] = r.points[i].y();
        global[i] = newVertex(p);
      }
    }
    const auto gaps = mGapSheets.find(key);
    for (std::size_t t = 0; t < r.triangles.size(); ++t) {
      if (r.levels[t] <= 0) continue;
      const auto& tri = r.triangles[t];
      Vector3d c = Vector3d::Zero();
      for (int k : tri) c += L[global[k]];
      c /= 3;
      Vector3d lo = c, hi = c;
      lo[a] = value - 0.25, hi[a] = value + 0.25;
      const int pa = mPieceAt(lo), pb = mPieceAt(hi);
      if (pa < 0 || pb < 0 || pa == pb) continue;
      if (gaps != mGapSheets.end()) {  // on a wall in the plane: no interface there
        const Eigen::Vector2d flat(c[u], c[v]);
        if (onGapSheet(gaps->second, pa, 1, flat) || onGapSheet(gaps->second, pb, -1, flat))
          continue;
      }
      const std::array<int, 3> g{global[tri[0]], global[tri[1]], global[tri[2]]};
      add(pa, g, pb);
      add(pb, {g[0], g[2], g[1]}, pa);
      mPatches[{std::min(pa, pb), std::max(pa, pb), a, key.second}].insert(g.begin(), g.end());
    }
  }

  void add(int piece, const std::array<int, 3>& t, int neighbour) {
    addTriangle(mPieces.pieces[piece], t, FaceTag::Interface, neighbour, -1);
  }

  // Harmonic extension over the interface edges, skin vertices fixed; warm start = the
  // least-squares affine map lattice -> model of the skin vertices.
  void placeVertices() {
    const auto& L = mPieces.exactLatticePoints;
    Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> atb = Eigen::Matrix<double, 4, 3>::Zero();
    for (std::size_t i = 0; i < L.size(); ++i)
      if (mPieces.onSkin[i]) {
        const Eigen::Vector4d x(L[i].x(), L[i].y(), L[i].z(), 1.0);
        ata += x * x.transpose();
        atb += x * mPieces.points[i].transpose();
      }
    const Eigen::Matrix<double, 4, 3> affine = ata.ldlt().solve(atb);
    std::vector<std::array<int, 2>> edges;
    for (const PieceMesh& mesh : mPieces.pieces)
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        if (mesh.triangleTags[f] == FaceTag::Interface)
          for (int k = 0; k < 3; ++k)
            edges.push_back({mesh.triangles[f][k], mesh.triangles[f][(k + 1) % 3]});
    for (std::size_t i = 0; i < L.size(); ++i)
      if (!mPieces.onSkin[i])
        mPieces.points[i] =
            (Eigen::Vector4d(L[i].x(), L[i].y(), L[i].z(), 1.0).transpose() * affine).transpose();
    harmonicExtension(edges, mPieces.onSkin, mPieces.points);
    if (mOptions.interfaces == InterfaceMode::Planar) {
      std::vector<std::vector<int>> patches;
      for (const auto& [key, vertices] : mPatches)
        patches.emplace_back(vertices.begin(), vertices.end());
      planarizePatches(patches, mPieces.onSkin, mPieces.points);
    }
  }

  const std::array<std::vector<double>, 3>& mPlanes;
  const PieceAt& mPieceAt;
  const ExactOptions& mOptions;
  Pieces& mPieces;
  std::map<PlaneKey, std::set<std::array<int, 2>>> mSegments;
  std::map<PlaneKey, double> mSpacing;  ///< finest interface spacing per plane (lattice units)
  double mDefaultSpacing = 1;
  std::set<std::array<int, 2>> mLineSegments;  ///< segments on cut lines (shared by two planes)
  std::map<std::array<int, 4>, std::set<int>> mPatches;
  std::map<PlaneKey, GapSheets> mGapSheets;  ///< see findGapSheets()
};

}  // namespace

void addSurfaceInterfaces(const std::array<std::vector<double>, 3>& planes, const PieceAt& pieceAt,
                          const ExactOptions& options, Pieces& pieces) {
  SurfaceInterfaces(planes, pieceAt, options, pieces).run();
}

CutPlaneVertices::CutPlaneVertices(const std::array<std::vector<double>, 3>& planes,
                                   const std::vector<Vector3d>& lattice)
    : mLattice(lattice), mBits(lattice.size(), 0) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lattice.size(), 16384),
                    [&](const auto& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v)
                        for (int a = 0; a < 3; ++a)
                          if (planeOf(planes, a, lattice[v][a]) >= 0)
                            mBits[v] |= std::uint8_t(1 << a);
                    });
}

}  // namespace polyfab::mapping::detail
