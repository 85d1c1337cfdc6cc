#include <polyfab/detail/rows.h>
#include <polyfab/detail/union_find.h>
#include <polyfab/io/enum_names.h>
#include <polyfab/io/error.h>
#include <polyfab/mapping/checks.h>
#include <polyfab/mapping/exact.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <set>

#include "clip.h"
#include "exact_interfaces.h"
#include "orphans.h"
#include "piece_common.h"
#include "stitch.h"
#include "untangle.h"

namespace polyfab::mapping {

namespace {

using detail::ClipFragment;
using detail::ClipVertex;
using Eigen::Vector3d;

void report(const ExactOptions& options, double fraction, const char* stage) {
  if (options.progress && !options.progress(fraction, stage)) throw Cancelled();
}

// Piece of compressed cells, looked up at lattice points.
class CellPieces {
 public:
  CellPieces(const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
             const std::vector<int>& pieceOf)
      : mLattice(lattice), mDecomposition(decomposition), mPieceOf(pieceOf) {
    const Eigen::Vector3i d = lattice.cellDims();
    const std::size_t cells =
        std::size_t(std::max(0, d[0])) * std::max(0, d[1]) * std::max(0, d[2]);
    if (decomposition.cellLabel.size() != cells)
      throw InputError("", 0,
                       "the decomposition labels " +
                           std::to_string(decomposition.cellLabel.size()) +
                           " cells but the lattice has " + std::to_string(cells),
                       "decompose this lattice again");
  }

  /// Cell index along @a axis of the cell containing coordinate x (the upper one on a plane).
  int cellAt(int axis, double x) const {
    const auto& p = mLattice.planes()[axis];
    return int(std::upper_bound(p.begin(), p.end(), x) - p.begin()) - 1;
  }
  /// Cell index just below (side < 0) or above plane value c along @a axis.
  int cellBeside(int axis, double c, int side) const {
    const auto& p = mLattice.planes()[axis];
    const int i = int(std::lower_bound(p.begin(), p.end(), c) - p.begin());
    return side < 0 ? i - 1 : (i < int(p.size()) && p[i] == c ? i : i - 1);
  }
  /// cellAt(), kept within the cells of the fragment's slab between the cut planes @a cuts
  /// (the slab comes from exact signs; a centroid within rounding of a cut plane does not).
  int cellIn(int axis, double x, int slab, const std::vector<double>& cuts) const {
    int cell = cellAt(axis, x);
    if (slab > 0) cell = std::max(cell, cellBeside(axis, cuts[slab - 1], 1));
    if (slab < int(cuts.size())) cell = std::min(cell, cellBeside(axis, cuts[slab], -1));
    return cell;
  }
  int piece(const Eigen::Vector3i& cell) const {
    if (!mLattice.inside(cell[0], cell[1], cell[2])) return -1;
    const int label = mDecomposition.cellLabel[mLattice.cellIndex(cell[0], cell[1], cell[2])];
    return label >= 0 && label < int(mPieceOf.size()) ? mPieceOf[label] : -1;
  }
  /// Piece of the inside cell nearest to @a p among the 27 around its cell (ties in a fixed
  /// order), -1 when none is inside.
  int pieceNear(const Vector3d& p) const {
    Eigen::Vector3i cell;
    for (int a = 0; a < 3; ++a) cell[a] = cellAt(a, p[a]);
    std::array<std::pair<double, int>, 27> order;  // (squared distance, neighbour number)
    auto offset = [](int n) { return Eigen::Vector3i(n % 3 - 1, n / 3 % 3 - 1, n / 9 - 1); };
    for (int n = 0; n < 27; ++n) {
      const Eigen::Vector3i c = cell + offset(n);
      double d = 0;
      for (int a = 0; a < 3; ++a) {
        const auto& planes = mLattice.planes()[a];
        if (c[a] < 0 || c[a] + 1 >= int(planes.size())) continue;
        const double gap = std::max({planes[c[a]] - p[a], p[a] - planes[c[a] + 1], 0.0});
        d += gap * gap;
      }
      order[n] = {d, n};
    }
    std::sort(order.begin(), order.end());
    for (const auto& [d, n] : order)
      if (const int q = piece(cell + offset(n)); q >= 0) return q;
    return -1;
  }

 private:
  const vdbcore::Lattice& mLattice;
  const sweep::Decomposition& mDecomposition;
  const std::vector<int>& mPieceOf;
};

Vector3d centroid(const std::vector<int>& polygon, const std::vector<ClipVertex>& vertices) {
  Vector3d c = Vector3d::Zero();
  for (int v : polygon) c += vertices[v].point;
  return c / double(polygon.size());
}

// Inward direction of a boundary triangle: axis and sign of its outward normal (sign 0 when
// the triangle has no area). A charted triangle faces its sheet's way (the sign of its plane's
// signed area around it in the pair's own polycube), also where snapping turned it over or
// flattened it, or the input folded it: the model triangle it maps to is real surface, inside
// on that side.
std::pair<int, int> outwardAxis(const vdbcore::SnappedPolycube& polycube,
                                const std::vector<Vector3d>& points, int t) {
  if (polycube.trianglePlane[t] >= 0)  // its sheet's side, also where the input is folded
    return {vdbcore::facePlaneAxis(polycube.trianglePlane[t]), polycube.triangleSide[t]};
  const auto& tri = polycube.triangles[t];
  const Vector3d n = (points[tri[1]] - points[tri[0]]).cross(points[tri[2]] - points[tri[0]]);
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return {axis, (n[axis] > 0) - (n[axis] < 0)};
}

// The piece of the cell just inside the surface at a skin fragment (-1 when it is outside).
int skinPiece(const ClipFragment& f, const std::vector<ClipVertex>& vertices,
              const vdbcore::SnappedPolycube& polycube, const std::vector<Vector3d>& points,
              const CellPieces& cells) {
  const auto [axis, side] = outwardAxis(polycube, points, f.element);
  const Vector3d c = centroid(f.polygon, vertices);
  Eigen::Vector3i cell;
  for (int a = 0; a < 3; ++a) cell[a] = cells.cellAt(a, c[a]);
  // On its plane: the cell beside it; a triangle in no chart (a sliver along a polycube edge,
  // off every plane): the cell a quarter cell inward along its dominant normal.
  if (side != 0)
    cell[axis] = polycube.trianglePlane[f.element] >= 0
                     ? cells.cellBeside(axis, std::round(c[axis]), -side)
                     : cells.cellAt(axis, c[axis] - 0.25 * side);
  return side != 0 ? cells.piece(cell) : -1;
}

// Each piece's skin triangles: its fragments in order (a counting sort), then every piece
// fanned on its own in parallel, so the same triangles in the same order as one pass over the
// fragments. Its arrays are sized once (with room for the interfaces, untouched until used).
void addSkinFaces(const std::vector<ClipFragment>& frags, const std::vector<int>& skinPieces,
                  const std::vector<ClipVertex>& vertices, Pieces& pieces) {
  polyfab::detail::Rows<int> pieceFragments;
  pieceFragments.build(pieces.pieces.size(), [&](auto&& put) {
    for (std::size_t f = 0; f < frags.size(); ++f)
      if (skinPieces[f] >= 0) put(std::size_t(skinPieces[f]), int(f));
  });
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    std::size_t count = 0;
    for (int f : pieceFragments[p])
      count += std::max<std::size_t>(frags[std::size_t(f)].polygon.size(), 2) - 2;
    PieceMesh& mesh = pieces.pieces[p];
    const std::size_t room = count + count / 4 + 256;
    mesh.triangles.reserve(room);
    mesh.triangleTags.reserve(room);
    mesh.triangleNeighbours.reserve(room);
    mesh.triangleSources.reserve(room);
    std::vector<std::array<int, 3>> fan;
    for (int f : pieceFragments[p]) {
      const ClipFragment& frag = frags[std::size_t(f)];
      fan.clear();
      detail::fanFragment(frag.polygon, vertices, fan);
      for (const auto& t : fan) detail::addTriangle(mesh, t, FaceTag::Skin, -1, frag.element);
    }
  });
}

// The clip vertices the pieces use become Pieces::points (mapped to the model) in order of first
// use, piece by piece, face by face: the order found serially, the points and the faces' ids
// filled in parallel. Room is left for the interfaces' vertices (untouched until used).
void numberUsedVertices(const std::vector<ClipVertex>& vertices,
                        const std::vector<Vector3d>& modelPoints, Pieces& pieces) {
  std::vector<int> remap(vertices.size(), -1);
  const std::size_t room = vertices.size() + vertices.size() / 8 + 256;
  std::vector<int> used;  // clip vertex of each new id
  used.reserve(room);
  for (const PieceMesh& mesh : pieces.pieces)
    for (const auto& t : mesh.triangles)
      for (int v : t)
        if (remap[v] < 0) {
          remap[v] = int(used.size());
          used.push_back(v);
        }
  pieces.points.reserve(room);
  pieces.exactLatticePoints.reserve(room);
  pieces.onSkin.reserve(room);
  pieces.points.resize(used.size());
  pieces.exactLatticePoints.resize(used.size());
  pieces.onSkin.assign(used.size(), 1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, used.size(), 16384), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      pieces.points[i] = detail::mapVertex(vertices[std::size_t(used[i])], modelPoints);
      pieces.exactLatticePoints[i] = vertices[std::size_t(used[i])].point;
    }
  });
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    for (auto& t : pieces.pieces[p].triangles)
      for (int& v : t) v = remap[v];
  });
}

/// mapExact() on @a untangled, the snapped polycube with its turned elements turned back (same
/// planes and cells): it does not depend on the pieces, so merge rounds reuse it.
Pieces mapUntangled(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                    const detail::Untangled& untangled, const vdbcore::Lattice& lattice,
                    const sweep::Decomposition& decomposition,
                    const std::vector<std::vector<int>>& pieceCuboids,
                    const ExactOptions& options) {
  report(options, 0.1, "exact skin");
  const int cuboidCount = int(decomposition.cuboids.size());
  const auto groups = detail::pieceGroups(pieceCuboids, cuboidCount);
  const auto pieceOf = detail::pieceOfCuboid(groups, cuboidCount);
  const CellPieces cells(lattice, decomposition, pieceOf);

  std::array<std::vector<double>, 3> planes;
  for (int a = 0; a < 3; ++a)
    planes[a].assign(decomposition.cutPlanes[a].begin(), decomposition.cutPlanes[a].end());
  detail::PlaneClipper clipper(untangled.points, planes);

  Pieces pieces;
  pieces.mirrored = pair.report.modelMirrored;
  pieces.skin = SkinMode::Exact;
  pieces.exact.turnedElements = untangled.turnedBefore;
  pieces.exact.turnedAfterUntangling = untangled.turnedAfter;
  pieces.exact.untangledVertices = untangled.movedVertices;
  pieces.pieces.resize(groups.size());
  for (std::size_t p = 0; p < groups.size(); ++p) {
    pieces.pieces[p].id = int(p);
    pieces.pieces[p].cuboids = groups[p];
    std::sort(pieces.pieces[p].cuboids.begin(), pieces.pieces[p].cuboids.end());
  }

  // Faces in clip-vertex ids first; renumbered to the used vertices at the end.
  std::vector<std::array<int, 3>> fan;
  auto addFaces = [&](int piece, const std::vector<int>& polygon, bool reverse, FaceTag tag,
                      int neighbour, int source) {
    if (piece < 0) return;
    fan.clear();
    detail::fanFragment(polygon, clipper.vertices(), fan);
    PieceMesh& mesh = pieces.pieces[piece];
    for (auto t : fan) {
      if (reverse) std::swap(t[1], t[2]);
      detail::addTriangle(mesh, t, tag, neighbour, source);
    }
  };

  std::vector<ClipFragment> frags;
  clipper.clipSurface(polycube.triangles, frags);
  std::vector<int> skinPieces(frags.size());
  tbb::parallel_for(std::size_t(0), frags.size(), [&](std::size_t f) {
    skinPieces[f] = skinPiece(frags[f], clipper.vertices(), polycube, untangled.points, cells);
  });
  const detail::OrphanCounts orphans = detail::labelOrphans(
      frags, clipper.vertices(), planes,
      [&](const ClipFragment& f) {
        return cells.pieceNear(centroid(f.polygon, clipper.vertices()));
      },
      skinPieces);
  pieces.exact.unlabelled = orphans.orphans;
  pieces.exact.dropped = orphans.dropped;
  addSkinFaces(frags, skinPieces, clipper.vertices(), pieces);
  pieces.exact.cutTriangles = clipper.stats().cutElements;

  report(options, 0.4, "exact interfaces");
  if (pair.isVolume()) {
    std::set<std::array<int, 3>> boundaryFaces;
    for (auto f : polycube.triangles) {
      std::sort(f.begin(), f.end());
      boundaryFaces.insert(f);
    }
    for (std::size_t t = 0; t < pair.tets.size(); ++t) {
      frags.clear();
      clipper.sectionTet(int(t), pair.tets[t], frags);
      for (const ClipFragment& f : frags) {
        if (f.faceInPlane && boundaryFaces.count(f.face)) continue;
        const Vector3d c = centroid(f.polygon, clipper.vertices());
        const double value = planes[f.sectionAxis][f.sectionPlane];
        Eigen::Vector3i low, high;
        // Within the fragment's slab: a sliver along a cut line has its centroid within
        // rounding of the other plane (cherchi2016 bunny at R = 1024).
        for (int a = 0; a < 3; ++a) low[a] = high[a] = cells.cellIn(a, c[a], f.slab[a], planes[a]);
        low[f.sectionAxis] = cells.cellBeside(f.sectionAxis, value, -1);
        high[f.sectionAxis] = cells.cellBeside(f.sectionAxis, value, 1);
        const int a = cells.piece(low), b = cells.piece(high);
        if (a < 0 || b < 0) ++pieces.exact.unlabelled;
        if (a == b || a < 0 || b < 0) continue;
        addFaces(a, f.polygon, false, FaceTag::Interface, b, -1);
        addFaces(b, f.polygon, true, FaceTag::Interface, a, -1);
      }
    }
    pieces.exact.invertedTets = clipper.stats().invertedTets;
  }
  pieces.exact.unsplitPolygons = clipper.stats().unsplit;
  pieces.exact.singularCrossings = clipper.stats().singular;

  // Number the used vertices in order of first use (piece by piece, face by face).
  numberUsedVertices(clipper.takeVertices(), pair.modelPoints, pieces);
  if (!pair.isVolume()) {
    report(options, 0.6, "surface interfaces");
    const detail::PieceAt pieceAt = [&](const Vector3d& p) {
      Eigen::Vector3i cell;
      for (int a = 0; a < 3; ++a) cell[a] = cells.cellAt(a, p[a]);
      return cells.piece(cell);
    };
    detail::addSurfaceInterfaces(planes, pieceAt, options, pieces);
  }
  // Seams the planes could not see (degenerate folds of the snapped polycube), closed by
  // shared patches.
  pieces.exact.stitchedLoops = detail::stitchSeams(planes, pieces);
  // Interface-only vertices (tet interiors) are not on the skin.
  std::vector<std::uint8_t> skinUse(pieces.points.size(), 0);
  for (const PieceMesh& mesh : pieces.pieces)
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      if (mesh.triangleTags[f] == FaceTag::Skin)
        for (int v : mesh.triangles[f]) skinUse[v] = 1;
  pieces.onSkin = skinUse;
  pieces.skinVertices = std::size_t(std::count(skinUse.begin(), skinUse.end(), 1));
  pieces.interfaceVertices = skinUse.size() - pieces.skinVertices;
  detail::pieceStatistics(decomposition, pieces);
  report(options, 1.0, "mapped");
  return pieces;
}

detail::Untangled untangled(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                            const ExactOptions& options) {
  if (polycube.points.size() != pair.modelPoints.size())
    throw InputError("", 0, "the snapped polycube does not belong to this pair",
                     "snap this pair's polycube");
  report(options, 0.0, "untangle");
  return detail::untangle(pair, polycube);
}

}  // namespace

Pieces mapExact(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
                const std::vector<std::vector<int>>& pieceCuboids, const ExactOptions& options) {
  return mapUntangled(pair, polycube, untangled(pair, polycube, options), lattice, decomposition,
                      pieceCuboids, options);
}

namespace {

std::size_t openPieces(const std::vector<PieceCheck>& checks) {
  return std::size_t(
      std::count_if(checks.begin(), checks.end(), [](const PieceCheck& c) { return !c.isBall(); }));
}

/// The first piece that is not a ball (-1: none).
int firstOpen(const std::vector<PieceCheck>& checks) {
  const auto it =
      std::find_if(checks.begin(), checks.end(), [](const PieceCheck& c) { return !c.isBall(); });
  return it == checks.end() ? -1 : int(it - checks.begin());
}

/// Shell (connected component through shared vertices) of each triangle of @a mesh, numbered
/// from 0 in order of first triangle.
std::vector<int> shells(const PieceMesh& mesh) {
  std::vector<int> ids;
  for (const auto& t : mesh.triangles) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  auto local = [&](int v) {
    return int(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
  };
  polyfab::detail::UnionFind joined(ids.size());
  for (const auto& t : mesh.triangles)
    joined.unite(local(t[0]), local(t[1])), joined.unite(local(t[0]), local(t[2]));
  std::vector<int> number(ids.size(), -1), shell(mesh.triangles.size());
  int count = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    int& n = number[std::size_t(joined.find(local(mesh.triangles[f][0])))];
    if (n < 0) n = count++;
    shell[f] = n;
  }
  return shell;
}

/// Cuboid groups after each piece that is not a ball is merged with every piece using one of its
/// defect vertices (PieceCheck::defectVertices: where its open or pinched surface meets its
/// neighbours'), or with every piece across its interfaces where it has none, in order of each
/// group's first piece.
std::vector<std::vector<int>> mergedGroups(const Pieces& pieces,
                                           const std::vector<PieceCheck>& checks) {
  std::vector<std::uint8_t> defect(pieces.points.size(), 0);
  for (const PieceCheck& check : checks)
    for (int v : check.defectVertices) defect[std::size_t(v)] = 1;
  std::vector<int> firstPiece(pieces.points.size(), -1);
  polyfab::detail::UnionFind merged(pieces.pieces.size());
  // A closed manifold that is still not a ball has no defect vertex. In several shells (a small
  // one where the polycube folds) it goes with the pieces across its smaller shells'
  // interfaces; in one (turned inside out, a ring) with those across all its interfaces.
  for (std::size_t p = 0; p < checks.size(); ++p) {
    if (checks[p].isBall() || !checks[p].defectVertices.empty()) continue;
    const PieceMesh& mesh = pieces.pieces[p];
    const std::vector<int> shell = shells(mesh);
    std::vector<std::size_t> size(
        shell.empty() ? 0 : std::size_t(*std::max_element(shell.begin(), shell.end())) + 1, 0);
    for (int s : shell) ++size[std::size_t(s)];
    const int largest = int(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      if (mesh.triangleTags[f] == FaceTag::Interface && mesh.triangleNeighbours[f] >= 0 &&
          (size.size() == 1 || shell[f] != largest))
        merged.unite(int(p), mesh.triangleNeighbours[f]);
  }
  auto use = [&](int v, int p) {
    if (!defect[std::size_t(v)]) return;
    int& first = firstPiece[std::size_t(v)];
    if (first < 0) first = p;
    merged.unite(first, p);
  };
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    for (const auto& t : pieces.pieces[p].triangles)
      for (int v : t) use(v, int(p));
    for (const auto& q : pieces.pieces[p].quads)
      for (int v : q) use(v, int(p));
  }
  std::vector<int> slot(pieces.pieces.size(), -1);
  std::vector<std::vector<int>> groups;
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    int& g = slot[std::size_t(merged.find(int(p)))];
    if (g < 0) {
      g = int(groups.size());
      groups.emplace_back();
    }
    const auto& cuboids = pieces.pieces[p].cuboids;
    groups[std::size_t(g)].insert(groups[std::size_t(g)].end(), cuboids.begin(), cuboids.end());
  }
  for (auto& g : groups) std::sort(g.begin(), g.end());
  return groups;
}

/// Where the input polycube folds (huang2014 kitty and rockerArm: a strip folded over a
/// polycube edge, a floor triangle poking out of a reflex corner), the cut curve has no
/// consistent interface and the pieces meeting there do not close. Each such piece is merged
/// with the pieces that share its defect vertices and the merged pieces are mapped again, until
/// every piece closes, nothing more merges or kMaxMergeRounds. Kept only if every piece then
/// closes (else the cut pieces stay as they are). The skin stays the model's surface.
constexpr int kMaxMergeRounds = 8;
void mergeOpenPieces(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                     const detail::Untangled& untangled, const vdbcore::Lattice& lattice,
                     const sweep::Decomposition& decomposition, const ExactOptions& options,
                     Pieces& pieces, std::vector<PieceCheck>& checks) {
  const std::size_t cut = pieces.pieces.size(), open = openPieces(checks);
  if (open == 0) return;
  const int first = firstOpen(checks);
  const std::string what = std::to_string(open) + " of " + std::to_string(cut) +
                           " cut pieces did not close (first: piece " +
                           std::to_string(pieces.pieces[std::size_t(first)].id) + ": " +
                           checks[std::size_t(first)].describe() + ")";
  Pieces current;  // the last merged mapping (none yet: the cut pieces)
  std::vector<PieceCheck> currentChecks;
  std::size_t rounds = 0;
  for (int round = 0; round < kMaxMergeRounds; ++round) {
    const Pieces& last = rounds > 0 ? current : pieces;
    const auto groups = mergedGroups(last, rounds > 0 ? currentChecks : checks);
    if (groups.size() == last.pieces.size()) break;  // no open piece meets another
    try {
      current = mapUntangled(pair, polycube, untangled, lattice, decomposition, groups, options);
    } catch (const GeometryError&) {
      break;  // these merged pieces cannot be mapped
    }
    currentChecks = checkPieces(current);
    ++rounds;
    if (openPieces(currentChecks) == 0) break;
  }
  const bool closed = rounds > 0 && openPieces(currentChecks) == 0;
  if (closed) {  // all or nothing: merges that leave a piece open are not kept
    pieces = std::move(current);
    checks = std::move(currentChecks);
  }
  pieces.exact.openCutPieces = open;
  pieces.exact.mergeRounds = rounds;
  pieces.exact.mergedPieces = cut - pieces.pieces.size();
  pieces.skinMerge =
      what + (closed ? "; merged with the pieces they meet there: " +
                           std::to_string(pieces.pieces.size()) + " closed pieces"
                     : "; merging them with the pieces they meet there (" + std::to_string(rounds) +
                           " rounds) did not close them all, so none were merged");
}

const io::EnumName<SkinMode> kSkinModes[] = {
    {SkinMode::Auto, "auto"}, {SkinMode::Exact, "exact"}, {SkinMode::Lattice, "lattice"}};

/// Why exact pieces cannot stand (empty when they can): pieces that are not closed balls, or
/// skin fragments the exact mapping could not give to any piece (those with no inside cell at
/// their place that went to a neighbour's piece are fine once every piece closes).
std::string exactDefects(const Pieces& pieces, const std::vector<PieceCheck>& checks) {
  const std::size_t open = openPieces(checks);
  std::string why;
  if (open > 0)
    why = std::to_string(open) + " of " + std::to_string(checks.size()) +
          " exact pieces are not closed balls (first: piece " +
          std::to_string(pieces.pieces[std::size_t(firstOpen(checks))].id) + ")";
  if (pieces.exact.dropped > 0)
    why += std::string(why.empty() ? "" : ", ") + std::to_string(pieces.exact.dropped) +
           " skin fragments have no piece";
  return why;
}
}  // namespace

const char* toString(SkinMode mode) { return io::enumToString(mode, kSkinModes); }

SkinMode skinModeFromString(const std::string& name) {
  return io::enumFromString(name, kSkinModes, "skin");
}

Pieces mapSkin(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
               const vdbcore::Lattice& lattice, const sweep::Decomposition& decomposition,
               const std::vector<std::vector<int>>& pieceCuboids, const MappingOptions& options,
               std::vector<PieceCheck>* checks) {
  if (checks) checks->clear();
  if (options.skin == SkinMode::Lattice)
    return mapPieces(pair, polycube, lattice, decomposition, pieceCuboids, options);
  ExactOptions exact;
  exact.interfaces = options.interfaces;
  exact.quadSize = options.quadSize;
  exact.progress = options.progress;
  Pieces pieces;
  detail::Untangled repaired;
  try {
    repaired = untangled(pair, polycube, exact);
    pieces = mapUntangled(pair, polycube, repaired, lattice, decomposition, pieceCuboids, exact);
  } catch (const GeometryError& e) {
    if (options.skin == SkinMode::Exact) throw;
    Pieces resampled = mapPieces(pair, polycube, lattice, decomposition, pieceCuboids, options);
    resampled.skinFallback = std::string("the exact mapping failed: ") + e.what();
    return resampled;
  }
  if (options.skin == SkinMode::Exact && !options.mergeOpenPieces) return pieces;
  std::vector<PieceCheck> found = checkPieces(pieces);
  if (options.mergeOpenPieces)
    mergeOpenPieces(pair, polycube, repaired, lattice, decomposition, exact, pieces, found);
  if (options.skin == SkinMode::Exact) {
    if (checks) *checks = std::move(found);
    return pieces;
  }
  const std::string why = exactDefects(pieces, found);
  if (why.empty()) {
    if (checks) *checks = std::move(found);
    return pieces;
  }
  Pieces resampled = mapPieces(pair, polycube, lattice, decomposition, pieceCuboids, options);
  resampled.skinFallback = why;
  if (!pieces.skinMerge.empty()) resampled.skinFallback += " (" + pieces.skinMerge + ")";
  return resampled;
}

}  // namespace polyfab::mapping
