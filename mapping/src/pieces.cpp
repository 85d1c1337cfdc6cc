#include <polyfab/mapping/interfaces.h>
#include <polyfab/mapping/locate.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/vdbcore/error.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <string>

#include "quadding.h"

namespace polyfab::mapping {

namespace detail {

std::vector<int> sampleCoordinates(const std::vector<int>& planes, int quadSize) {
  std::vector<int> s = planes;
  if (planes.size() >= 2 && quadSize > 0) {
    const long long lo = planes.front(), hi = planes.back();
    // First multiple of quadSize >= lo (floor division for negative coordinates).
    long long first = lo / quadSize * quadSize;
    if (first < lo) first += quadSize;
    for (long long x = first; x <= hi; x += quadSize) s.push_back(int(x));
  }
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

namespace {

using Key = std::uint64_t;

struct RawPiece {
  std::vector<std::array<Key, 4>> quads;
  std::vector<FaceTag> tags;
  std::vector<int> neighbours;
};

}  // namespace

void buildBoundaryQuads(const CellGrid& grid, int quadSize, Pieces& pieces) {
  if (quadSize < 1)
    throw InputError("", 0, "quad size " + std::to_string(quadSize) + " is not positive",
                     "use a quad size of at least 1 lattice cell");
  std::array<std::vector<int>, 3> samples;
  std::array<std::vector<int>, 3> planeSample;  // sample index of each plane
  for (int a = 0; a < 3; ++a) {
    if (grid.planes[a].size() != std::size_t(grid.dims[a]) + 1)
      throw GeometryError("mapping: lattice planes and cell counts disagree");
    samples[a] = sampleCoordinates(grid.planes[a], quadSize);
    for (int c : grid.planes[a])
      planeSample[a].push_back(
          int(std::lower_bound(samples[a].begin(), samples[a].end(), c) - samples[a].begin()));
  }
  const Key nx = samples[0].size(), ny = samples[1].size();
  auto key = [&](const std::array<int, 3>& s) { return Key(s[0]) + nx * (Key(s[1]) + ny * s[2]); };

  const int pieceCount = int(pieces.pieces.size());
  std::vector<RawPiece> raw(pieceCount);
  auto cellAt = [&](int a, int along, int cu, int cv, int& piece, bool& inside) {
    piece = -1;
    inside = false;
    if (along < 0 || along >= grid.dims[a]) return;
    std::array<int, 3> c{};
    c[a] = along;
    c[(a + 1) % 3] = cu;
    c[(a + 2) % 3] = cv;
    const std::size_t idx = grid.index(c[0], c[1], c[2]);
    piece = grid.piece[idx];
    inside = grid.inside[idx] != 0;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int p = 0; p <= grid.dims[a]; ++p) {
      const int sa = planeSample[a][p];
      for (int cv = 0; cv < grid.dims[v]; ++cv) {
        for (int cu = 0; cu < grid.dims[u]; ++cu) {
          int lo, hi;
          bool insideLo, insideHi;
          cellAt(a, p - 1, cu, cv, lo, insideLo);
          cellAt(a, p, cu, cv, hi, insideHi);
          if (lo == hi) continue;  // same piece, or neither side in a piece
          for (int sv = planeSample[v][cv]; sv < planeSample[v][cv + 1]; ++sv) {
            for (int su = planeSample[u][cu]; su < planeSample[u][cu + 1]; ++su) {
              std::array<Key, 4> q;
              const int cornerU[4] = {su, su + 1, su + 1, su};
              const int cornerV[4] = {sv, sv, sv + 1, sv + 1};
              for (int k = 0; k < 4; ++k) {
                std::array<int, 3> s{};
                s[a] = sa;
                s[u] = cornerU[k];
                s[v] = cornerV[k];
                q[k] = key(s);
              }
              // Low-side piece: outward normal +a (u x v = a), order 0-1-2-3.
              if (lo >= 0) {
                raw[lo].quads.push_back(q);
                raw[lo].tags.push_back(insideHi ? FaceTag::Interface : FaceTag::Skin);
                raw[lo].neighbours.push_back(hi);
              }
              // High-side piece: normal -a, reversed order keeping the 0-2 diagonal.
              if (hi >= 0) {
                raw[hi].quads.push_back({q[0], q[3], q[2], q[1]});
                raw[hi].tags.push_back(insideLo ? FaceTag::Interface : FaceTag::Skin);
                raw[hi].neighbours.push_back(lo);
              }
            }
          }
        }
      }
    }
  }

  // One global vertex per distinct lattice point: sort + unique of the sample keys.
  std::size_t total = 0;
  for (const auto& r : raw) total += r.quads.size();
  std::vector<Key> keys;
  keys.reserve(4 * total);
  for (const auto& r : raw)
    for (const auto& q : r.quads) keys.insert(keys.end(), q.begin(), q.end());
  tbb::parallel_sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  pieces.latticePoints.resize(keys.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keys.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Key k = keys[i];
                        pieces.latticePoints[i] = Eigen::Vector3i(
                            samples[0][k % nx], samples[1][(k / nx) % ny], samples[2][k / nx / ny]);
                      }
                    });
  pieces.onSkin.assign(keys.size(), 0);
  tbb::parallel_for(0, pieceCount, [&](int p) {
    PieceMesh& piece = pieces.pieces[p];
    RawPiece& r = raw[p];
    piece.quads.resize(r.quads.size());
    for (std::size_t f = 0; f < r.quads.size(); ++f)
      for (int k = 0; k < 4; ++k)
        piece.quads[f][k] =
            int(std::lower_bound(keys.begin(), keys.end(), r.quads[f][k]) - keys.begin());
    piece.tags = std::move(r.tags);
    piece.neighbours = std::move(r.neighbours);
    r.quads = {};
  });
  // Skin flags: corners of skin quads (serial: distinct pieces share vertices).
  for (const auto& piece : pieces.pieces)
    for (std::size_t f = 0; f < piece.quads.size(); ++f)
      if (piece.tags[f] == FaceTag::Skin)
        for (int v : piece.quads[f]) pieces.onSkin[v] = 1;
}

}  // namespace detail

namespace {

using Eigen::Vector3d;

void report(const MappingOptions& options, double fraction, const char* stage) {
  if (options.progress && !options.progress(fraction, stage)) throw Cancelled();
}

// Least-squares affine map lattice -> model over the skin vertices (the harmonic warm start).
std::vector<Vector3d> affineGuess(const Pieces& pieces) {
  const std::size_t n = pieces.points.size();
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> atb = Eigen::Matrix<double, 4, 3>::Zero();
  Vector3d mean = Vector3d::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!pieces.onSkin[i]) continue;
    const Eigen::Vector4d x(pieces.latticePoints[i].x(), pieces.latticePoints[i].y(),
                            pieces.latticePoints[i].z(), 1.0);
    ata += x * x.transpose();
    atb += x * pieces.points[i].transpose();
    mean += pieces.points[i];
    ++count;
  }
  std::vector<Vector3d> guess(n, count ? Vector3d(mean / double(count)) : Vector3d::Zero());
  Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);
  if (count < 4 || ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return guess;
  const Eigen::Matrix<double, 4, 3> affine = ldlt.solve(atb);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4d x(pieces.latticePoints[i].x(), pieces.latticePoints[i].y(),
                            pieces.latticePoints[i].z(), 1.0);
    guess[i] = affine.transpose() * x;
  }
  return guess;
}

void placeSkinVertices(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                       const std::vector<int>& ids, Pieces& pieces) {
  if (ids.empty()) return;
  if (polycube.triangles.empty())
    throw GeometryError(
        "mapping: the snapped polycube has no triangles to locate skin vertices on");
  SurfaceLocator locator(polycube.points, polycube.triangles);
  std::vector<Vector3d> query(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    query[i] = pieces.latticePoints[ids[i]].cast<double>();
  const std::vector<SurfaceHit> hits = locator.locate(query, 1e-2);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const SurfaceHit& h = hits[i];
    if (h.triangle < 0)
      throw GeometryError("mapping: skin vertex at lattice point (" +
                          std::to_string(pieces.latticePoints[ids[i]].x()) + ", " +
                          std::to_string(pieces.latticePoints[ids[i]].y()) + ", " +
                          std::to_string(pieces.latticePoints[ids[i]].z()) +
                          ") has no polycube triangle near it");
    const auto& t = polycube.triangles[h.triangle];
    pieces.points[ids[i]] = h.barycentric[0] * pair.modelPoints[t[0]] +
                            h.barycentric[1] * pair.modelPoints[t[1]] +
                            h.barycentric[2] * pair.modelPoints[t[2]];
  }
}

void placeVolumeInterior(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                         const std::vector<int>& ids, Pieces& pieces) {
  if (ids.empty()) return;
  VolumeLocator locator(polycube.points, pair.tets);
  std::vector<Vector3d> query(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    query[i] = pieces.latticePoints[ids[i]].cast<double>();
  const std::vector<TetHit> hits = locator.locate(query);
  std::size_t fallbacks = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const TetHit& h = hits[i];
    if (h.tet < 0) throw GeometryError("mapping: an interface vertex found no polycube tet");
    if (!h.contained) ++fallbacks;
    const auto& t = pair.tets[h.tet];
    Vector3d p = Vector3d::Zero();
    for (int k = 0; k < 4; ++k) p += h.barycentric[k] * pair.modelPoints[t[k]];
    pieces.points[ids[i]] = p;
  }
  pieces.fallbacks += fallbacks;
}

void placeHarmonicInterior(Pieces& pieces) {
  std::vector<std::array<int, 2>> edges;
  for (const auto& piece : pieces.pieces)
    for (std::size_t f = 0; f < piece.quads.size(); ++f) {
      // Each shared interface quad appears in both pieces: take it from the lower id only.
      if (piece.tags[f] != FaceTag::Interface) continue;
      if (piece.neighbours[f] >= 0 && piece.neighbours[f] < piece.id) continue;
      const auto& q = piece.quads[f];
      for (int k = 0; k < 4; ++k) edges.push_back({q[k], q[(k + 1) % 4]});
    }
  std::vector<Vector3d> values = affineGuess(pieces);
  for (std::size_t i = 0; i < values.size(); ++i)
    if (pieces.onSkin[i]) values[i] = pieces.points[i];
  harmonicExtension(edges, pieces.onSkin, values);
  pieces.points.swap(values);
}

void planarize(Pieces& pieces) {
  // Patch = the interface quads between one pair of pieces (taken from the lower id's side).
  std::vector<std::vector<int>> patchVertices;
  std::vector<std::pair<std::pair<int, int>, std::size_t>> keyed;
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const auto& piece = pieces.pieces[p];
    for (std::size_t f = 0; f < piece.quads.size(); ++f)
      if (piece.tags[f] == FaceTag::Interface && piece.neighbours[f] > piece.id)
        keyed.push_back({{int(p), piece.neighbours[f]}, f});
  }
  std::sort(keyed.begin(), keyed.end());
  std::pair<int, int> current{-1, -1};
  for (const auto& [pair, f] : keyed) {
    if (pair != current) {
      patchVertices.emplace_back();
      current = pair;
    }
    const auto& q = pieces.pieces[pair.first].quads[f];
    patchVertices.back().insert(patchVertices.back().end(), q.begin(), q.end());
  }
  planarizePatches(patchVertices, pieces.onSkin, pieces.points);
}

void pieceStatistics(const sweep::Decomposition& decomposition, Pieces& pieces) {
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    PieceMesh& piece = pieces.pieces[p];
    const double inf = std::numeric_limits<double>::infinity();
    Vector3d lo = Vector3d::Constant(inf), hi = Vector3d::Constant(-inf);
    double volume = 0;
    piece.skinFaces = piece.interfaceFaces = 0;
    for (std::size_t f = 0; f < piece.quads.size(); ++f) {
      const auto& q = piece.quads[f];
      const Vector3d& a = pieces.points[q[0]];
      const Vector3d& b = pieces.points[q[1]];
      const Vector3d& c = pieces.points[q[2]];
      const Vector3d& d = pieces.points[q[3]];
      volume += a.dot(b.cross(c)) + a.dot(c.cross(d));
      for (int k = 0; k < 4; ++k) {
        lo = lo.cwiseMin(pieces.points[q[k]]);
        hi = hi.cwiseMax(pieces.points[q[k]]);
      }
      (piece.tags[f] == FaceTag::Skin ? piece.skinFaces : piece.interfaceFaces)++;
    }
    piece.volume = (pieces.mirrored ? -volume : volume) / 6.0;
    piece.bboxMin = piece.quads.empty() ? Vector3d::Zero() : lo;
    piece.bboxMax = piece.quads.empty() ? Vector3d::Zero() : hi;
    piece.internal = piece.skinFaces == 0;
    Eigen::Vector3i cmin = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
    Eigen::Vector3i cmax = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
    for (int c : piece.cuboids) {
      cmin = cmin.cwiseMin(decomposition.cuboids[c].min);
      cmax = cmax.cwiseMax(decomposition.cuboids[c].max);
    }
    piece.latticeMin = piece.cuboids.empty() ? Eigen::Vector3i::Zero() : cmin;
    piece.latticeMax = piece.cuboids.empty() ? Eigen::Vector3i::Zero() : cmax;
  });
}

}  // namespace

Pieces mapPieces(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                 const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
                 const std::vector<std::vector<int>>& pieceCuboids, const MappingOptions& options) {
  report(options, 0.0, "quadding");
  const int cuboidCount = int(decomposition.cuboids.size());
  std::vector<std::vector<int>> groups = pieceCuboids;
  if (groups.empty())
    for (int c = 0; c < cuboidCount; ++c) groups.push_back({c});
  std::vector<int> pieceOf(cuboidCount, -1);
  for (std::size_t p = 0; p < groups.size(); ++p)
    for (int c : groups[p]) {
      if (c < 0 || c >= cuboidCount)
        throw InputError("", 0,
                         "piece " + std::to_string(p) + " lists cuboid " + std::to_string(c) +
                             " but there are " + std::to_string(cuboidCount) + " cuboids");
      if (pieceOf[c] >= 0)
        throw InputError("", 0,
                         "cuboid " + std::to_string(c) + " is in pieces " +
                             std::to_string(pieceOf[c]) + " and " + std::to_string(p),
                         "give every cuboid to at most one piece");
      pieceOf[c] = int(p);
    }

  detail::CellGrid grid;
  grid.planes = lattice.planes();
  grid.dims = lattice.cellDims();
  const std::size_t cells = std::size_t(std::max(0, grid.dims[0])) * std::max(0, grid.dims[1]) *
                            std::max(0, grid.dims[2]);
  if (decomposition.cellLabel.size() != cells)
    throw InputError("", 0,
                     "the decomposition labels " + std::to_string(decomposition.cellLabel.size()) +
                         " cells but the lattice has " + std::to_string(cells),
                     "decompose this lattice again");
  grid.piece.assign(cells, -1);
  grid.inside.assign(cells, 0);
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) {
        const std::size_t mine = grid.index(i, j, k);
        const int label = decomposition.cellLabel[lattice.cellIndex(i, j, k)];
        grid.inside[mine] = lattice.inside(i, j, k) ? 1 : 0;
        if (label >= 0 && label < cuboidCount && grid.inside[mine])
          grid.piece[mine] = pieceOf[label];
      }

  Pieces pieces;
  pieces.mirrored = pair.report.modelMirrored;
  pieces.pieces.resize(groups.size());
  for (std::size_t p = 0; p < groups.size(); ++p) {
    pieces.pieces[p].id = int(p);
    pieces.pieces[p].cuboids = groups[p];
    std::sort(pieces.pieces[p].cuboids.begin(), pieces.pieces[p].cuboids.end());
  }
  detail::buildBoundaryQuads(grid, options.quadSize, pieces);
  pieces.points.assign(pieces.latticePoints.size(), Vector3d::Zero());

  std::vector<int> skin, interior;
  for (std::size_t i = 0; i < pieces.onSkin.size(); ++i)
    (pieces.onSkin[i] ? skin : interior).push_back(int(i));
  pieces.skinVertices = skin.size();
  pieces.interfaceVertices = interior.size();

  report(options, 0.2, "skin vertices");
  placeSkinVertices(pair, polycube, skin, pieces);
  report(options, 0.6, "interface vertices");
  if (pair.isVolume())
    placeVolumeInterior(pair, polycube, interior, pieces);
  else if (!interior.empty())
    placeHarmonicInterior(pieces);
  if (options.interfaces == InterfaceMode::Planar) {
    report(options, 0.9, "planar interfaces");
    planarize(pieces);
  }
  pieceStatistics(decomposition, pieces);
  report(options, 1.0, "mapped");
  return pieces;
}

}  // namespace polyfab::mapping
