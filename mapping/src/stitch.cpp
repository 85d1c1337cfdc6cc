#include "stitch.h"

#include <polyfab/detail/union_find.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <utility>

#include "piece_common.h"

namespace polyfab::mapping::detail {

namespace {

using Edge = std::pair<int, int>;  // directed: from, to

// The edges u -> v among those @a keep accepts (a predicate that accepts v -> u too) that
// piece @a mesh uses once and never as v -> u, sorted. Triangles @a reach rejects have no edge
// @a keep accepts and are skipped.
template <class Keep, class Reach>
std::vector<Edge> openEdges(const PieceMesh& mesh, Keep&& keep, Reach&& reach) {
  std::vector<Edge> directed;
  for (const auto& t : mesh.triangles) {
    if (!reach(t)) continue;
    for (int k = 0; k < 3; ++k)
      if (keep(t[k], t[(k + 1) % 3])) directed.push_back({t[k], t[(k + 1) % 3]});
  }
  std::sort(directed.begin(), directed.end());
  std::vector<Edge> open;
  for (std::size_t i = 0; i < directed.size(); ++i) {
    const Edge& e = directed[i];
    const bool repeated =
        (i > 0 && directed[i - 1] == e) || (i + 1 < directed.size() && directed[i + 1] == e);
    if (!repeated && !std::binary_search(directed.begin(), directed.end(), Edge{e.second, e.first}))
      open.push_back(e);
  }
  return open;
}

// The only piece of @a open (sorted (edge, piece) pairs) with @a e open, else -1.
int soleOwner(const std::vector<std::pair<Edge, int>>& open, const Edge& e) {
  auto it = std::lower_bound(open.begin(), open.end(), std::pair<Edge, int>{e, -1});
  if (it == open.end() || it->first != e) return -1;
  return (it + 1 != open.end() && (it + 1)->first == e) ? -1 : it->second;
}

// Closed directed loops covering @a edges, walked from the smallest unused edge taking the
// smallest unused outgoing edge; empty when the edges do not split into loops.
std::vector<std::vector<int>> loopsOf(const std::vector<Edge>& edges) {
  std::map<int, std::vector<int>> out;  // vertex -> targets (sorted: edges are sorted)
  std::map<int, int> balance;
  for (const auto& [u, v] : edges) {
    out[u].push_back(v);
    ++balance[u];
    --balance[v];
  }
  for (const auto& [v, b] : balance)
    if (b != 0) return {};
  std::map<int, std::size_t> next;  // first unused target per vertex
  std::vector<std::vector<int>> loops;
  for (const auto& [u, v] : edges) {
    if (next[u] >= out[u].size() || out[u][next[u]] != v) continue;  // used already
    std::vector<int> loop{u};
    int at = u;
    while (true) {
      const int to = out[at][next[at]++];
      if (to == u) break;
      // Split at a vertex met twice (a pinch): the part since then is a loop of its own.
      const auto again = std::find(loop.begin(), loop.end(), to);
      if (again != loop.end()) {
        loops.emplace_back(again, loop.end());
        loop.erase(again + 1, loop.end());
        at = to;
      } else {
        loop.push_back(to);
        at = to;
      }
      if (next[at] >= out[at].size()) return {};
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// One shared patch over the loop @a loop of piece @a a's open edges (u -> v for consecutive
// vertices, the last back to the first): a fan around the loop's mean (in model and lattice
// space), added to a with triangles v -> u and, the other way round, to b.
void addPatch(Pieces& pieces, int a, int b, const std::vector<int>& loop) {
  const int centre = int(pieces.points.size());
  Eigen::Vector3d model = Eigen::Vector3d::Zero(), lattice = Eigen::Vector3d::Zero();
  for (int v : loop) {
    model += pieces.points[v];
    lattice += pieces.exactLatticePoints[v];
  }
  pieces.points.push_back(model / double(loop.size()));
  pieces.exactLatticePoints.push_back(lattice / double(loop.size()));
  pieces.onSkin.push_back(0);
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int u = loop[k], v = loop[(k + 1) % loop.size()];
    addTriangle(pieces.pieces[a], {v, u, centre}, FaceTag::Interface, b, -1);
    addTriangle(pieces.pieces[b], {u, v, centre}, FaceTag::Interface, a, -1);
  }
}

// One shared patch over each closed loop of piece @a a's open edges @a edges (sorted) whose
// reverses are @a b's; returns the loops closed.
std::size_t closeLoops(Pieces& pieces, int a, int b, const std::vector<Edge>& edges) {
  std::size_t closed = 0;
  for (const std::vector<int>& loop : loopsOf(edges))
    if (loop.size() >= 3) {
      addPatch(pieces, a, b, loop);
      ++closed;
    }
  return closed;
}

// A hole of several pieces: per piece, its open edges (sorted) and each one's partner piece.
using Hole = std::map<int, std::vector<std::pair<Edge, int>>>;

// Close a hole of three or more pieces along a junction (stitch.h); false, with nothing added,
// when it is not of that form.
bool closeJunction(const Hole& hole, Pieces& pieces) {
  // Per piece: its one loop, and the runs of it beside one partner each.
  struct Run {
    int partner;
    std::vector<int> vertices;  // from one junction vertex to the other
  };
  std::map<int, std::vector<Run>> runs;
  std::vector<int> junction;
  for (const auto& [piece, list] : hole) {
    std::vector<Edge> edges;
    std::map<Edge, int> partner;
    for (const auto& [e, q] : list) edges.push_back(e), partner[e] = q;
    const std::vector<std::vector<int>> loops = loopsOf(edges);
    if (loops.size() != 1 || loops[0].size() != edges.size()) return false;  // or pinched
    const std::vector<int>& loop = loops[0];
    const std::size_t n = loop.size();
    const auto beside = [&](std::size_t k) { return partner.at({loop[k], loop[(k + 1) % n]}); };
    std::vector<std::size_t> changes;  // loop positions where the partner changes
    for (std::size_t k = 0; k < n; ++k)
      if (beside(k) != beside((k + n - 1) % n)) changes.push_back(k);
    if (changes.size() != 2) return false;
    std::vector<int> ends{loop[changes[0]], loop[changes[1]]};
    std::sort(ends.begin(), ends.end());
    if (ends[0] == ends[1] || (!junction.empty() && junction != ends)) return false;
    junction = ends;
    for (int r = 0; r < 2; ++r) {
      Run run{beside(changes[r]), {}};
      for (std::size_t k = changes[r]; k != changes[1 - r]; k = (k + 1) % n)
        run.vertices.push_back(loop[k]);
      run.vertices.push_back(loop[changes[1 - r]]);
      runs[piece].push_back(std::move(run));
    }
  }
  // Each pair's runs must be each other's reverse.
  for (const auto& [a, mine] : runs)
    for (const Run& run : mine) {
      const auto it = runs.find(run.partner);
      if (it == runs.end()) return false;
      const auto back = std::find_if(it->second.begin(), it->second.end(),
                                     [&](const Run& r) { return r.partner == a; });
      if (back == it->second.end() || !std::equal(run.vertices.begin(), run.vertices.end(),
                                                  back->vertices.rbegin(), back->vertices.rend()))
        return false;
    }
  // One fan per pair, over a's run closed by the chord back to its start (none where the run is
  // the chord itself: the pair's own faces meet there, and the others' fans close it).
  for (const auto& [a, mine] : runs)
    for (const Run& run : mine)
      if (a < run.partner && run.vertices.size() >= 3)
        addPatch(pieces, a, run.partner, run.vertices);
  return true;
}

// The holes whose every open edge has its reverse open in exactly one other piece, each
// closed when it is between two pieces or along a junction of more; returns the holes closed.
std::size_t closeHoles(const std::vector<std::pair<Edge, int>>& open, Pieces& pieces) {
  // Holes: open edges joined through their vertices.
  polyfab::detail::UnionFind joined(pieces.points.size());
  for (const auto& [e, p] : open) joined.unite(e.first, e.second);
  std::map<int, Hole> holes;
  std::set<int> unmatched;
  for (const auto& [e, p] : open) {
    const int root = joined.find(e.first);
    const int partner = soleOwner(open, {e.second, e.first});
    if (soleOwner(open, e) != p || partner < 0 || partner == p) unmatched.insert(root);
    holes[root][p].push_back({e, partner});
  }
  std::size_t closed = 0;
  for (const auto& [root, hole] : holes) {
    if (unmatched.count(root)) continue;
    if (hole.size() == 2) {
      std::vector<Edge> edges;
      for (const auto& [e, q] : hole.begin()->second) edges.push_back(e);
      closed += closeLoops(pieces, hole.begin()->first, std::next(hole.begin())->first, edges);
    } else if (hole.size() >= 3 && closeJunction(hole, pieces)) {
      ++closed;
    }
  }
  return closed;
}

}  // namespace

std::size_t stitchSeams(const std::array<std::vector<double>, 3>& planes, Pieces& pieces) {
  // Seam edges: both ends on one cut plane (the vertices before any patch).
  const CutPlaneVertices cut(planes, pieces.exactLatticePoints);
  const auto seam = [&](int u, int v) { return cut.edgeOnPlane(u, v); };
  const auto reach = [&](const std::array<int, 3>& t) { return cut.mayHaveEdgeOnPlane(t); };
  // Each piece's open seam edges in parallel, gathered in piece order.
  std::vector<std::vector<Edge>> pieceOpen(pieces.pieces.size());
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    pieceOpen[p] = openEdges(pieces.pieces[p], seam, reach);
  });
  std::vector<std::pair<Edge, int>> open;  // (edge, piece), sorted by edge
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    for (const Edge& e : pieceOpen[p]) open.push_back({e, int(p)});
  if (open.empty()) return 0;
  std::sort(open.begin(), open.end());
  // Seams per piece pair (a < b), as a's edges.
  std::map<std::pair<int, int>, std::vector<Edge>> seams;
  for (const auto& [e, a] : open) {
    const int b = soleOwner(open, {e.second, e.first});
    if (soleOwner(open, e) != a || b < 0 || b == a || a > b) continue;
    seams[{a, b}].push_back(e);
  }
  std::size_t closed = 0, closedEdges = 0;
  for (auto& [pair, edges] : seams) {
    std::sort(edges.begin(), edges.end());
    const std::size_t edgesBefore = pieces.pieces[pair.first].triangles.size();
    closed += closeLoops(pieces, pair.first, pair.second, edges);
    // Each patch triangle closes one of a's open edges and its reverse, one of b's.
    closedEdges += 2 * (pieces.pieces[pair.first].triangles.size() - edgesBefore);
  }
  if (closedEdges == open.size()) return closed;
  // Seam edges are left open: the holes there, whatever planes their edges lie on, from every
  // piece's open edges now (with the seam patches).
  std::vector<std::pair<Edge, int>> rest;
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    for (const Edge& e : openEdges(
             pieces.pieces[p], [](int, int) { return true; },
             [](const std::array<int, 3>&) { return true; }))
      rest.push_back({e, int(p)});
  std::sort(rest.begin(), rest.end());
  return closed + closeHoles(rest, pieces);
}

}  // namespace polyfab::mapping::detail
