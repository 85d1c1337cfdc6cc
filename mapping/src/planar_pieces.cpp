// Pieces of a bare model by exact planar cuts (planar_pieces.h).
#include <polyfab/io/error.h>
#include <polyfab/mapping/planar_pieces.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "planar_caps.h"
#include "planar_clip.h"
#include "planar_stray.h"

namespace polyfab::mapping {

int SpacePartition::cellAlong(int axis, double x) const {
  const auto& p = planes[axis];
  const int i = int(std::upper_bound(p.begin(), p.end(), x, [](double v, int q) { return v < q; }) -
                    p.begin()) -
                1;
  return std::clamp(i, 0, int(p.size()) - 2);
}

int SpacePartition::pieceAt(const Eigen::Vector3d& p) const {
  return label[cellIndex(cellAlong(0, p[0]), cellAlong(1, p[1]), cellAlong(2, p[2]))];
}

namespace {

std::vector<int> cuboidPieces(const sweep::Decomposition& d,
                              const std::vector<std::vector<int>>& pieceCuboids, int& pieces) {
  std::vector<int> piece(d.cuboids.size(), -1);
  if (pieceCuboids.empty()) {
    for (std::size_t c = 0; c < piece.size(); ++c) piece[c] = int(c);
    pieces = int(piece.size());
    return piece;
  }
  for (std::size_t p = 0; p < pieceCuboids.size(); ++p)
    for (int c : pieceCuboids[p]) {
      if (c < 0 || std::size_t(c) >= piece.size() || piece[c] != -1)
        throw InputError("", 0,
                         "piece " + std::to_string(p) + " lists cuboid " + std::to_string(c) +
                             " out of range or twice");
      piece[c] = int(p);
    }
  for (std::size_t c = 0; c < piece.size(); ++c)
    if (piece[c] < 0) throw InputError("", 0, "cuboid " + std::to_string(c) + " is in no piece");
  pieces = int(pieceCuboids.size());
  return piece;
}

// Breadth-first flood of the unlabelled cells from the labelled ones, in cell order.
void floodOutside(SpacePartition& s) {
  const Eigen::Vector3i d = s.dims();
  std::deque<std::size_t> queue;
  for (std::size_t c = 0; c < s.label.size(); ++c)
    if (s.label[c] >= 0) queue.push_back(c);
  const std::size_t nx = std::size_t(d[0]), ny = std::size_t(d[1]);
  while (!queue.empty()) {
    const std::size_t c = queue.front();
    queue.pop_front();
    const int p[3] = {int(c % nx), int(c / nx % ny), int(c / (nx * ny))};
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        int q[3] = {p[0], p[1], p[2]};
        q[a] += step;
        if (q[a] < 0 || q[a] >= d[a]) continue;
        const std::size_t n = s.cellIndex(q[0], q[1], q[2]);
        if (s.label[n] >= 0) continue;
        s.label[n] = s.label[c];
        queue.push_back(n);
      }
  }
}

}  // namespace

SpacePartition partitionSpace(const sweep::Decomposition& decomposition,
                              const std::vector<std::vector<int>>& pieceCuboids,
                              const Eigen::Vector3d& latticeMin,
                              const Eigen::Vector3d& latticeMax) {
  if (decomposition.cuboids.empty())
    throw InputError("", 0, "the decomposition has no cuboid", "give more --cells");
  SpacePartition s;
  const std::vector<int> piece = cuboidPieces(decomposition, pieceCuboids, s.pieceCount);
  for (int a = 0; a < 3; ++a) {
    auto& p = s.planes[a];
    for (const auto& c : decomposition.cuboids) p.push_back(c.min[a]), p.push_back(c.max[a]);
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    p.insert(p.begin(), std::min(p.front(), int(std::floor(latticeMin[a]))) - 1);
    p.push_back(std::max(p.back(), int(std::ceil(latticeMax[a]))) + 1);
  }
  const Eigen::Vector3i d = s.dims();
  s.label.assign(std::size_t(d[0]) * d[1] * d[2], -1);
  for (const auto& c : decomposition.cuboids) {
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      const auto& p = s.planes[a];
      lo[a] = int(std::lower_bound(p.begin(), p.end(), c.min[a]) - p.begin());
      hi[a] = int(std::lower_bound(p.begin(), p.end(), c.max[a]) - p.begin());
    }
    for (int k = lo[2]; k < hi[2]; ++k)
      for (int j = lo[1]; j < hi[1]; ++j)
        for (int i = lo[0]; i < hi[0]; ++i) s.label[s.cellIndex(i, j, k)] = piece[c.id];
  }
  floodOutside(s);
  return s;
}

namespace {

using detail::CapFace;
using detail::CapPlane;
using detail::ClipResult;

// Skin: each fragment (convex) fanned from its first vertex into its cell's piece; cut edges on
// the low side of their plane collected as that plane's cross-section segments.
void assignFragments(const ClipResult& clip, const SpacePartition& partition,
                     std::vector<PlanarPiece>& pieces, std::array<std::vector<CapPlane>, 3>& caps) {
  for (std::size_t f = 0; f < clip.fragmentCount(); ++f) {
    const std::size_t b = clip.start[f], e = clip.start[f + 1];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (std::size_t k = b; k < e; ++k) centre += clip.points[clip.vertices[k]];
    centre /= double(e - b);
    PlanarPiece& piece = pieces[partition.pieceAt(centre)];
    for (std::size_t k = b + 1; k + 1 < e; ++k) {
      piece.triangles.push_back({clip.vertices[b], clip.vertices[k], clip.vertices[k + 1]});
      piece.source.push_back(clip.triangle[f]);
      piece.neighbour.push_back(-1);
    }
    for (std::size_t k = b; k < e; ++k) {
      const int axis = clip.cutAxis[k];
      if (axis < 0) continue;
      const int plane = clip.cutPlane[k];
      if (!(centre[axis] < partition.planes[axis][plane])) continue;
      const int next = clip.vertices[k + 1 < e ? k + 1 : b];
      caps[axis][plane].segments.push_back({clip.vertices[k], next});
    }
  }
}

// Interface triangles into both pieces (one orientation each); the lattice corners they use
// become points after @a points, in key order.
void addInterfaces(const std::vector<std::vector<CapFace>>& faces, const SpacePartition& partition,
                   std::vector<Eigen::Vector3d>& points, PlanarPieces& result) {
  // Lattice corners used by interfaces become points, in key order.
  std::vector<std::int64_t> corners;
  for (const auto& list : faces)
    for (const auto& f : list)
      for (auto ref : f.v)
        if (ref < 0) corners.push_back(-ref - 1);
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  result.cornerPoints = corners.size();
  const std::int64_t n0 = std::int64_t(partition.planes[0].size()),
                     n1 = std::int64_t(partition.planes[1].size());
  const int firstCorner = int(points.size());
  for (std::int64_t key : corners)
    points.emplace_back(partition.planes[0][key % n0], partition.planes[1][key / n0 % n1],
                        partition.planes[2][key / (n0 * n1)]);
  auto pointId = [&](std::int64_t ref) {
    if (ref >= 0) return int(ref);
    return firstCorner +
           int(std::lower_bound(corners.begin(), corners.end(), -ref - 1) - corners.begin());
  };
  for (const auto& list : faces)
    for (const auto& f : list) {
      const std::array<int, 3> v = {pointId(f.v[0]), pointId(f.v[1]), pointId(f.v[2])};
      PlanarPiece& below = result.pieces[f.below];
      below.triangles.push_back(v);
      below.source.push_back(-1);
      below.neighbour.push_back(f.above);
      PlanarPiece& above = result.pieces[f.above];
      above.triangles.push_back({v[0], v[2], v[1]});
      above.source.push_back(-1);
      above.neighbour.push_back(f.below);
    }
}

}  // namespace

double pieceVolume(const PlanarPieces& pieces, int piece) {
  double volume = 0;
  for (const auto& t : pieces.pieces.at(std::size_t(piece)).triangles)
    volume += pieces.points[t[0]].dot(pieces.points[t[1]].cross(pieces.points[t[2]]));
  return volume / 6;
}

Pieces toPieces(const PlanarPieces& planar, const sweep::Decomposition& decomposition) {
  Pieces out;
  out.points = planar.points;
  out.exactLatticePoints = planar.latticePoints;  // the print plan's lattice frame reads these
  out.skin = SkinMode::Exact;
  out.pieces.resize(planar.pieces.size());
  std::vector<std::uint8_t> onSkin(planar.points.size(), 0);
  for (std::size_t p = 0; p < planar.pieces.size(); ++p) {
    const PlanarPiece& in = planar.pieces[p];
    PieceMesh& piece = out.pieces[p];
    piece.id = in.id;
    piece.cuboids = in.cuboids;
    piece.triangles = in.triangles;
    piece.triangleNeighbours = in.neighbour;
    piece.triangleSources = in.source;
    piece.triangleTags.resize(in.triangles.size());
    for (std::size_t t = 0; t < in.triangles.size(); ++t) {
      piece.triangleTags[t] = in.source[t] >= 0 ? FaceTag::Skin : FaceTag::Interface;
      if (in.source[t] >= 0)
        for (int v : in.triangles[t]) onSkin[v] = 1;
    }
    piece.skinFaces = in.skinTriangles;
    piece.interfaceFaces = in.interfaceTriangles;
    piece.internal = in.skinTriangles == 0;
    piece.volume = in.volume;
    if (!in.cuboids.empty()) {
      piece.latticeMin = decomposition.cuboids[in.cuboids[0]].min;
      piece.latticeMax = decomposition.cuboids[in.cuboids[0]].max;
      for (int c : in.cuboids) {
        piece.latticeMin = piece.latticeMin.cwiseMin(decomposition.cuboids[c].min);
        piece.latticeMax = piece.latticeMax.cwiseMax(decomposition.cuboids[c].max);
      }
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const auto& t : in.triangles)
      for (int v : t) lo = lo.cwiseMin(planar.points[v]), hi = hi.cwiseMax(planar.points[v]);
    if (!in.triangles.empty()) piece.bboxMin = lo, piece.bboxMax = hi;
  }
  out.onSkin = std::move(onSkin);
  for (std::uint8_t s : out.onSkin) (s ? out.skinVertices : out.interfaceVertices) += 1;
  return out;
}

PlanarPieces cutPlanarPieces(const io::TriMesh& model, const vdbcore::VoxelFrame& frame,
                             const sweep::Decomposition& decomposition,
                             const PlanarOptions& options) {
  auto report = [&](double fraction, const char* stage) {
    if (options.progress && !options.progress(fraction, stage)) throw Cancelled();
  };
  report(0, "cut");
  PlanarPieces result;
  std::vector<Eigen::Vector3d> lattice(model.points.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t v = 0; v < lattice.size(); ++v) {
    lattice[v] = frame.toLattice(model.points[v]);
    lo = lo.cwiseMin(lattice[v]);
    hi = hi.cwiseMax(lattice[v]);
  }
  result.partition = partitionSpace(decomposition, options.pieceCuboids, lo, hi);
  const SpacePartition& partition = result.partition;

  ClipResult clip = detail::clipByPlanes(lattice, model.triangles, partition.planes);
  result.clippedTriangles = clip.clippedTriangles;
  result.cutPoints = clip.points.size() - model.points.size();
  report(0.4, "cut");

  result.pieces.resize(std::size_t(partition.pieceCount));
  for (int p = 0; p < partition.pieceCount; ++p) result.pieces[p].id = p;
  std::vector<int> cuboidPiece(decomposition.cuboids.size());
  for (std::size_t c = 0; c < decomposition.cuboids.size(); ++c) {
    const auto& box = decomposition.cuboids[c];
    const int p = partition.pieceAt(((box.min + box.max).cast<double>() / 2).eval());
    result.pieces[p].cuboids.push_back(int(c));
  }
  std::array<std::vector<CapPlane>, 3> caps;
  for (int a = 0; a < 3; ++a) {
    caps[a].resize(partition.planes[a].size());
    for (std::size_t p = 0; p < caps[a].size(); ++p) caps[a][p].axis = a, caps[a][p].plane = int(p);
  }
  assignFragments(clip, partition, result.pieces, caps);

  std::vector<const CapPlane*> planes;
  for (const auto& axis : caps)
    for (const auto& c : axis)
      if (!c.segments.empty()) planes.push_back(&c);
  std::vector<std::vector<CapFace>> faces(planes.size());
  tbb::parallel_for(std::size_t(0), planes.size(), [&](std::size_t i) {
    faces[i] = detail::triangulateCap(*planes[i], clip.points, partition);
  });
  report(0.8, "cut");

  addInterfaces(faces, partition, clip.points, result);

  result.points.resize(clip.points.size());
  tbb::parallel_for(std::size_t(0), clip.points.size(), [&](std::size_t i) {
    result.points[i] = i < model.points.size() ? model.points[i] : frame.toModel(clip.points[i]);
  });
  result.latticePoints = std::move(clip.points);
  for (auto& piece : result.pieces) piece.region.assign(piece.triangles.size(), piece.id);
  const detail::StrayReport stray = detail::joinStrayParts(result);
  result.joinedParts = stray.joined;
  result.isolatedParts = stray.isolated;
  for (std::size_t p = 0; p < result.pieces.size(); ++p) {
    PlanarPiece& piece = result.pieces[p];
    piece.skinTriangles = std::size_t(
        std::count_if(piece.source.begin(), piece.source.end(), [](int s) { return s >= 0; }));
    piece.interfaceTriangles = piece.triangles.size() - piece.skinTriangles;
    piece.volume = pieceVolume(result, int(p));
  }
  report(1, "cut");
  return result;
}

}  // namespace polyfab::mapping
