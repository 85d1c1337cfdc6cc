#include <polyfab/detail/rows.h>
#include <polyfab/detail/union_find.h>
#include <polyfab/io/error.h>
#include <polyfab/mapping/checks.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

namespace polyfab::mapping {

std::string PieceCheck::describe() const {
  if (isBall()) return "ok";
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : "; ") + part; };
  if (!closed) add("open: " + std::to_string(boundaryEdges) + " boundary edges");
  if (nonManifoldEdges) add(std::to_string(nonManifoldEdges) + " non-manifold edges");
  if (nonManifoldVertices) add(std::to_string(nonManifoldVertices) + " non-manifold vertices");
  if (misorientedEdges) add(std::to_string(misorientedEdges) + " misoriented edges");
  if (!outward) add("not outward (volume " + std::to_string(volume) + ")");
  if (euler != 2) add("euler " + std::to_string(euler));
  return s;
}

PieceCheck checkPiece(const Pieces& pieces, int pieceId) {
  if (pieceId < 0 || std::size_t(pieceId) >= pieces.pieces.size())
    throw InputError("", 0, "piece " + std::to_string(pieceId) + " does not exist");
  const PieceMesh& piece = pieces.pieces[pieceId];
  PieceCheck check;
  check.faces = piece.faceCount();
  check.volume = piece.volume;

  // Corners of all faces (quads, then triangles): corner c of face f is begin[f] + k.
  std::vector<int> begin{0}, cornerVertex;
  cornerVertex.reserve(4 * piece.quads.size() + 3 * piece.triangles.size());
  for (const auto& q : piece.quads) {
    cornerVertex.insert(cornerVertex.end(), q.begin(), q.end());
    begin.push_back(int(cornerVertex.size()));
  }
  for (const auto& t : piece.triangles) {
    cornerVertex.insert(cornerVertex.end(), t.begin(), t.end());
    begin.push_back(int(cornerVertex.size()));
  }
  std::vector<int> faceOf(cornerVertex.size());
  for (std::size_t f = 0; f + 1 < begin.size(); ++f)
    for (int c = begin[f]; c < begin[f + 1]; ++c) faceOf[c] = int(f);
  auto next = [&](int c) { return c + 1 < begin[faceOf[c] + 1] ? c + 1 : begin[faceOf[c]]; };

  // Local vertex ids (a piece's vertices are mostly one range of the shared numbering).
  int lo = std::numeric_limits<int>::max(), hi = -1;
  for (int v : cornerVertex) lo = std::min(lo, v), hi = std::max(hi, v);
  std::vector<int> local(cornerVertex.empty() ? 0 : std::size_t(hi - lo) + 1, -1);
  std::vector<int> global;
  for (int v : cornerVertex)
    if (local[std::size_t(v - lo)] < 0) {
      local[std::size_t(v - lo)] = int(global.size());
      global.push_back(v);
    }
  check.vertices = global.size();
  const int n = int(global.size());
  auto localOf = [&](int corner) { return local[std::size_t(cornerVertex[corner] - lo)]; };

  // Corners bucketed by a local vertex (counting sort), each bucket sorted: key(c) in [0, n),
  // value(c).
  polyfab::detail::Rows<std::pair<int, int>> items;
  auto bucket = [&](auto&& key, auto&& value) {
    items.build(std::size_t(n), [&](auto&& put) {
      for (int c = 0; c < int(cornerVertex.size()); ++c) put(key(c), value(c));
    });
    for (int v = 0; v < n; ++v) items.sortRow(v);
  };

  // Edges: the half-edge of each corner (to the next corner's vertex) under its smaller local
  // vertex, as (larger local vertex, corner). Corners of one vertex are joined across each
  // manifold edge; a vertex is manifold when its corners form one group.
  polyfab::detail::UnionFind corners(cornerVertex.size());
  auto cornerOf = [&](int corner, int vertex) {
    // Corner of the face of `corner` that sits at `vertex` (either end of that edge).
    return cornerVertex[corner] == vertex ? corner : next(corner);
  };
  bucket([&](int c) { return std::min(localOf(c), localOf(next(c))); },
         [&](int c) {
           return std::pair{std::max(localOf(c), localOf(next(c))), c};
         });
  for (int u = 0; u < n; ++u) {
    const auto row = items[u];
    for (auto i = row.begin(); i != row.end();) {
      auto j = i;
      while (j != row.end() && j->first == i->first) ++j;
      ++check.edges;
      const auto count = j - i;
      if (count == 1) ++check.boundaryEdges;
      if (count > 2) ++check.nonManifoldEdges;
      if (count != 2)
        check.defectVertices.insert(check.defectVertices.end(), {global[u], global[i->first]});
      if (count == 2) {
        const int c0 = i->second, c1 = (i + 1)->second;
        if (cornerVertex[c0] == cornerVertex[c1]) {
          ++check.misorientedEdges;
          check.defectVertices.insert(check.defectVertices.end(), {global[u], global[i->first]});
        }
        for (int vertex : {global[u], global[i->first]})
          corners.unite(cornerOf(c0, vertex), cornerOf(c1, vertex));
      }
      i = j;
    }
  }
  // Non-manifold vertices: corners of one vertex in more than one group.
  bucket(localOf, [&](int c) { return std::pair{corners.find(c), 0}; });
  for (int v = 0; v < n; ++v) {
    const auto row = items[v];
    for (const auto& item : row)
      if (item.first != row.begin()->first) {
        ++check.nonManifoldVertices;
        check.defectVertices.push_back(global[v]);
        break;
      }
  }

  std::sort(check.defectVertices.begin(), check.defectVertices.end());
  check.defectVertices.erase(std::unique(check.defectVertices.begin(), check.defectVertices.end()),
                             check.defectVertices.end());
  check.closed = check.boundaryEdges == 0 && check.nonManifoldEdges == 0;
  check.manifold = check.closed && check.nonManifoldVertices == 0;
  check.oriented = check.misorientedEdges == 0 && check.nonManifoldEdges == 0;
  check.outward = piece.volume > 0;
  check.euler = int(check.vertices) - int(check.edges) + int(check.faces);
  return check;
}

std::vector<PieceCheck> checkPieces(const Pieces& pieces) {
  std::vector<PieceCheck> checks(pieces.pieces.size());
  tbb::parallel_for(std::size_t(0), checks.size(),
                    [&](std::size_t i) { checks[i] = checkPiece(pieces, int(i)); });
  return checks;
}

}  // namespace polyfab::mapping
