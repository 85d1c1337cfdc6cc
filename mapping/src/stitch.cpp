#include "stitch.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <utility>

namespace polyfab::mapping::detail {

namespace {

using Edge = std::pair<int, int>;  // directed: from, to

// Edges u -> v on a cut plane of a piece that no triangle of it uses as v -> u (and that it
// uses once); onPlane: per vertex, bit a when its coordinate a is a cut plane.
std::vector<Edge> openEdges(const PieceMesh& mesh, const std::vector<Eigen::Vector3d>& L,
                            const std::vector<std::uint8_t>& onPlane) {
  auto seam = [&](int u, int v) {
    for (int a = 0; a < 3; ++a)
      if ((onPlane[u] >> a & 1) && L[u][a] == L[v][a]) return true;
    return false;
  };
  std::vector<Edge> directed;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (seam(t[k], t[(k + 1) % 3])) directed.push_back({t[k], t[(k + 1) % 3]});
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

}  // namespace

std::size_t stitchSeams(const std::array<std::vector<double>, 3>& planes, Pieces& pieces) {
  const auto& L = pieces.exactLatticePoints;
  std::vector<std::uint8_t> onPlane(L.size(), 0);
  for (std::size_t v = 0; v < L.size(); ++v)
    for (int a = 0; a < 3; ++a)
      if (std::binary_search(planes[a].begin(), planes[a].end(), L[v][a])) onPlane[v] |= 1 << a;
  std::vector<std::pair<Edge, int>> open;  // (edge, piece), sorted by edge
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    for (const Edge& e : openEdges(pieces.pieces[p], L, onPlane)) open.push_back({e, int(p)});
  if (open.empty()) return 0;
  std::sort(open.begin(), open.end());
  // Seams per piece pair (a < b), as a's edges.
  std::map<std::pair<int, int>, std::vector<Edge>> seams;
  auto owners = [&](const Edge& e, int& owner) {
    auto lo = std::lower_bound(open.begin(), open.end(), std::pair<Edge, int>{e, -1});
    int count = 0;
    for (auto it = lo; it != open.end() && it->first == e; ++it) owner = it->second, ++count;
    return count;
  };
  for (const auto& [e, a] : open) {
    int self = -1, b = -1;
    if (owners(e, self) != 1 || owners({e.second, e.first}, b) != 1 || b == a || a > b) continue;
    seams[{a, b}].push_back(e);
  }
  std::size_t closed = 0;
  for (auto& [pair, edges] : seams) {
    std::sort(edges.begin(), edges.end());
    for (const std::vector<int>& loop : loopsOf(edges)) {
      if (loop.size() < 3) continue;
      const int centre = int(pieces.points.size());
      Eigen::Vector3d model = Eigen::Vector3d::Zero(), lattice = Eigen::Vector3d::Zero();
      for (int v : loop) {
        model += pieces.points[v];
        lattice += pieces.exactLatticePoints[v];
      }
      pieces.points.push_back(model / double(loop.size()));
      pieces.exactLatticePoints.push_back(lattice / double(loop.size()));
      pieces.onSkin.push_back(0);
      PieceMesh& a = pieces.pieces[pair.first];
      PieceMesh& b = pieces.pieces[pair.second];
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const int u = loop[k], v = loop[(k + 1) % loop.size()];
        // a has u -> v open: its patch triangle runs v -> u; b's the other way.
        a.triangles.push_back({v, u, centre});
        b.triangles.push_back({u, v, centre});
        for (auto [mesh, other] : {std::pair{&a, pair.second}, std::pair{&b, pair.first}}) {
          mesh->triangleTags.push_back(FaceTag::Interface);
          mesh->triangleNeighbours.push_back(other);
          mesh->triangleSources.push_back(-1);
        }
      }
      ++closed;
    }
  }
  return closed;
}

}  // namespace polyfab::mapping::detail
