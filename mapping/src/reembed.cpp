#include "reembed.h"

#include <polyfab/detail/rows.h>
#include <polyfab/detail/union_find.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>

namespace polyfab::mapping::detail {

namespace {

using Eigen::Vector3d;

// The snapped surface's connectivity: triangles per vertex, the (at most two) triangles of each
// edge, which coordinates of each vertex its planes fix, and which way each charted triangle
// must face.
class Surface {
 public:
  explicit Surface(const vdbcore::SnappedPolycube& polycube)
      : mPolycube(polycube),
        mAxis(polycube.triangles.size(), -1),
        mFixed(polycube.points.size(), {{false, false, false}}) {
    for (std::size_t t = 0; t < polycube.triangles.size(); ++t) {
      if (polycube.trianglePlane[t] < 0) continue;
      const int a = vdbcore::facePlaneAxis(polycube.trianglePlane[t]);
      mAxis[t] = a;
      for (int v : polycube.triangles[t]) mFixed[v][a] = true;
    }
  }

  /// Charted and not facing its chart's way at @a P (flat counts as turned).
  bool turned(int t, const std::vector<Vector3d>& P) const {
    if (mAxis[t] < 0) return false;
    const auto& tri = mPolycube.triangles[t];
    const double n = (P[tri[1]] - P[tri[0]]).cross(P[tri[2]] - P[tri[0]])[mAxis[t]];
    return !(mPolycube.triangleSide[t] * n > 0);
  }

  /// The incidence tables (built only once some triangle is turned).
  void connect() {
    const auto& T = mPolycube.triangles;
    mAround.build(mPolycube.points.size(), [&](auto&& put) {
      for (std::size_t t = 0; t < T.size(); ++t)
        for (int v : T[t]) put(v, int(t));
    });
    // Each edge once, from its lower-numbered triangle; only edges of exactly two triangles.
    // Blocks of triangles in parallel, joined in triangle order.
    constexpr std::size_t kBlock = 16384;
    std::vector<std::vector<Edge>> blocks((T.size() + kBlock - 1) / kBlock);
    tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
      for (std::size_t t = b * kBlock; t < std::min(T.size(), (b + 1) * kBlock); ++t)
        for (int k = 0; k < 3; ++k) {
          const int u = T[t][k], v = T[t][(k + 1) % 3];
          int other = -1, count = 0;
          for (int s : mAround[u])
            if (s != int(t) && (T[s][0] == v || T[s][1] == v || T[s][2] == v)) other = s, ++count;
          if (count == 1 && other > int(t)) blocks[b].push_back({key(u, v), int(t), other});
        }
    });
    for (const auto& block : blocks) mEdges.insert(mEdges.end(), block.begin(), block.end());
  }

  struct Edge {
    std::uint64_t key;
    int t0, t1;
    int u() const { return int(key >> 32); }
    int v() const { return int(key & 0xffffffffu); }
  };

  static std::uint64_t key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
  }

  const vdbcore::SnappedPolycube& mPolycube;
  std::vector<int> mAxis;  // per triangle: its plane's axis, -1 when in no chart
  std::vector<std::array<bool, 3>> mFixed;
  polyfab::detail::Rows<int> mAround;  // triangles of each vertex
  std::vector<Edge> mEdges;            // edges of exactly two triangles
};

int freeAxes(const std::array<bool, 3>& fixed) { return !fixed[0] + !fixed[1] + !fixed[2]; }

// The polycube edges: chains of crease edges (between charts of different axes) from corner to
// corner, each re-spaced along its line where its vertices are out of order.
std::size_t respaceChains(const Surface& s, const std::vector<Vector3d>& model,
                          std::vector<Vector3d>& P) {
  const std::size_t n = P.size();
  polyfab::detail::Rows<int> crease;  // per vertex, its neighbours across crease edges, sorted
  crease.build(n, [&](auto&& put) {
    for (const auto& e : s.mEdges) {
      const int a0 = s.mAxis[e.t0], a1 = s.mAxis[e.t1];
      if (a0 < 0 || a1 < 0 || a0 == a1) continue;
      put(e.u(), e.v());
      put(e.v(), e.u());
    }
  });
  crease.makeUnique();
  auto degree = [&](int v) { return int(crease[v].size()); };
  auto creaseAt = [&](int v, int i) { return crease[v].begin()[i]; };
  auto end = [&](int v) { return degree(v) != 2 || freeAxes(s.mFixed[v]) != 1; };
  std::vector<std::uint8_t> walked(n, 0);
  std::size_t respaced = 0;
  std::vector<int> chain;
  for (std::size_t start = 0; start < n; ++start) {
    if (degree(int(start)) == 0 || !end(int(start))) continue;
    for (int i = 0; i < degree(int(start)); ++i) {
      const int next = creaseAt(int(start), i);
      if (end(next) || walked[next]) continue;
      chain.assign({int(start), next});
      while (!end(chain.back())) {
        walked[chain.back()] = 1;
        const int at = chain.back(), a = creaseAt(at, 0), b = creaseAt(at, 1);
        chain.push_back(a == chain[chain.size() - 2] ? b : a);
      }
      int axis = 0;
      while (s.mFixed[chain[1]][axis]) ++axis;
      const double from = P[chain.front()][axis], to = P[chain.back()][axis];
      if (from == to || chain.back() == int(start)) continue;
      const double dir = to > from ? 1 : -1;
      const int last = int(chain.size()) - 1;
      bool changed = false;
      for (int i = 0; i < last; ++i) {
        if ((P[chain[i + 1]][axis] - P[chain[i]][axis]) * dir > 0) continue;
        // Widen the window around the disorder until its ends are in order, then re-space its
        // inside by the model's arc length.
        int lo = i, hi = i + 1, grow = 1;
        while (!((P[chain[hi]][axis] - P[chain[lo]][axis]) * dir > 0)) {
          lo = std::max(0, lo - grow);
          hi = std::min(last, hi + grow);
          grow *= 2;
        }
        std::vector<double> arc(hi - lo + 1, 0);
        for (int k = lo; k < hi; ++k)
          arc[k - lo + 1] = arc[k - lo] + (model[chain[k + 1]] - model[chain[k]]).norm();
        const double a = P[chain[lo]][axis], b = P[chain[hi]][axis];
        for (int k = lo + 1; k < hi; ++k) {
          const double f = arc.back() > 0 ? arc[k - lo] / arc.back() : double(k - lo) / (hi - lo);
          P[chain[k]][axis] = a + (b - a) * f;
        }
        changed = true;
        i = hi - 1;
      }
      respaced += changed;
    }
  }
  return respaced;
}

// Tutte's barycentric map on the free vertices @a free of one chart (axis @a axis): each goes
// to the average of its neighbours, the others held.
void tutte(const Surface& s, int axis, const std::vector<int>& free, std::vector<int>& slot,
           std::vector<Vector3d>& P) {
  const auto& T = s.mPolycube.triangles;
  for (std::size_t i = 0; i < free.size(); ++i) slot[free[i]] = int(i);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(free.size()), 2);
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  std::vector<int> nb;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const int v = free[i];
    nb.clear();
    for (int t : s.mAround[v])
      for (int u : T[t])
        if (u != v) nb.push_back(u);
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    entries.emplace_back(int(i), int(i), double(nb.size()));
    for (int u : nb) {
      if (slot[u] >= 0) {
        entries.emplace_back(int(i), slot[u], -1.0);
      } else {
        rhs(Eigen::Index(i), 0) += P[u][b];
        rhs(Eigen::Index(i), 1) += P[u][c];
      }
    }
  }
  Eigen::SparseMatrix<double> A(Eigen::Index(free.size()), Eigen::Index(free.size()));
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() == Eigen::Success) {
    const Eigen::MatrixXd x = solver.solve(rhs);
    if (solver.info() == Eigen::Success && x.allFinite())
      for (std::size_t i = 0; i < free.size(); ++i) {
        P[free[i]][b] = x(Eigen::Index(i), 0);
        P[free[i]][c] = x(Eigen::Index(i), 1);
      }
  }
  for (int v : free) slot[v] = -1;
}

// Charts with turned triangles, re-embedded in growing patches around them.
std::size_t reembedCharts(const Surface& s, std::vector<Vector3d>& P) {
  const auto& T = s.mPolycube.triangles;
  const auto& code = s.mPolycube.trianglePlane;
  polyfab::detail::UnionFind charts(T.size());
  for (const auto& e : s.mEdges)
    if (code[e.t0] >= 0 && code[e.t0] == code[e.t1]) charts.unite(e.t0, e.t1);
  std::map<int, std::vector<int>> turnedOf;  // chart root -> its turned triangles
  for (std::size_t t = 0; t < T.size(); ++t)
    if (s.turned(int(t), P)) turnedOf[charts.find(int(t))].push_back(int(t));
  // A vertex the chart may move: on its plane only, every triangle of it in the chart.
  auto movable = [&](int v, int root) {
    if (freeAxes(s.mFixed[v]) != 2) return false;
    for (int t : s.mAround[v])
      if (code[t] < 0 || charts.find(t) != root) return false;
    return true;
  };
  // Turned triangles among those the free vertices touch.
  std::vector<std::uint8_t> seen(T.size(), 0);
  auto turnedAround = [&](const std::vector<int>& free) {
    std::size_t count = 0;
    std::vector<int> touched;
    for (int v : free)
      for (int t : s.mAround[v]) {
        if (seen[t]) continue;
        seen[t] = 1;
        touched.push_back(t);
        count += s.turned(t, P);
      }
    for (int t : touched) seen[t] = 0;
    return count;
  };
  std::vector<int> slot(P.size(), -1);
  std::vector<std::uint8_t> inPatch(P.size(), 0);
  std::size_t patches = 0;
  for (const auto& [root, turned] : turnedOf) {
    const int axis = s.mAxis[root];
    std::vector<int> ring;  // patch vertices, grown ring by ring
    for (int t : turned)
      for (int v : T[t])
        if (!inPatch[v]) inPatch[v] = 1, ring.push_back(v);
    std::vector<int> free, bestFree;
    std::vector<Vector3d> start, best;  // positions of free (then bestFree) vertices
    std::size_t gain = 0;               // turned triangles the best patch turns back
    for (int rings = 1;; rings *= 2) {
      for (int r = 0; r < rings; ++r) {
        const std::size_t size = ring.size();
        for (std::size_t i = 0; i < size; ++i)
          for (int t : s.mAround[ring[i]]) {
            if (code[t] < 0 || charts.find(t) != root) continue;
            for (int u : T[t])
              if (!inPatch[u]) inPatch[u] = 1, ring.push_back(u);
          }
      }
      const std::size_t lastFree = free.size();
      free.clear();
      for (int v : ring)
        if (movable(v, root)) free.push_back(v);
      if (free.size() == lastFree) break;  // the whole chart's free vertices are in
      std::sort(free.begin(), free.end());
      start.clear();
      for (int v : free) start.push_back(P[v]);
      const std::size_t before = turnedAround(free);
      tutte(s, axis, free, slot, P);
      const std::size_t after = turnedAround(free);
      if (after < before && before - after > gain) {
        gain = before - after;
        bestFree = free;
        best.clear();
        for (int v : free) best.push_back(P[v]);
      }
      for (std::size_t i = 0; i < free.size(); ++i) P[free[i]] = start[i];
      if (after == 0) break;
    }
    for (int v : ring) inPatch[v] = 0;
    if (!bestFree.empty()) {
      for (std::size_t i = 0; i < bestFree.size(); ++i) P[bestFree[i]] = best[i];
      ++patches;
    }
  }
  return patches;
}

}  // namespace

ReembedStats reembedFolds(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                          std::vector<Vector3d>& points) {
  ReembedStats stats;
  Surface surface(polycube);
  bool any = false;
  for (std::size_t t = 0; t < polycube.triangles.size() && !any; ++t)
    any = surface.turned(int(t), points);
  if (!any) return stats;
  surface.connect();
  stats.chains = respaceChains(surface, pair.modelPoints, points);
  stats.patches = reembedCharts(surface, points);
  return stats;
}

}  // namespace polyfab::mapping::detail
