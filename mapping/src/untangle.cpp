// CGAL's exact linear programming solver is included here only (slow headers).
#include "untangle.h"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <polyfab/detail/rows.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "reembed.h"

namespace polyfab::mapping::detail {

namespace {

using Eigen::Vector3d;

// A charted boundary triangle (n = 3: its normal's component along axis must have sign want)
// or a tet (n = 4: positive volume).
struct Element {
  std::array<int, 4> v{{-1, -1, -1, -1}};
  int n = 0;
  int axis = -1;
  int want = 1;
};

// The element's measure as an affine function of the position of its vertex in @a slot:
// value f at the current points and gradient g (want-adjusted: positive = facing its way).
void linearize(const Element& e, int slot, const std::vector<Vector3d>& P, double& f, Vector3d& g) {
  if (e.n == 3) {
    const Vector3d& p = P[e.v[slot]];
    const Vector3d& q1 = P[e.v[(slot + 1) % 3]];
    const Vector3d& q2 = P[e.v[(slot + 2) % 3]];
    // n = (q1 - p) x (q2 - p) = q1 x q2 + p x (q1 - q2)
    const int a = e.axis, b = (a + 1) % 3, c = (a + 2) % 3;
    const Vector3d d = q1 - q2;
    f = e.want * (q1.cross(q2)[a] + p.cross(d)[a]);
    g = Vector3d::Zero();
    g[b] = e.want * d[c];
    g[c] = -e.want * d[b];
    return;
  }
  // Even permutations putting the slot first keep the orientation.
  static const int kOrder[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
  const Vector3d& p = P[e.v[kOrder[slot][0]]];
  const Vector3d& q1 = P[e.v[kOrder[slot][1]]];
  const Vector3d& q2 = P[e.v[kOrder[slot][2]]];
  const Vector3d& q3 = P[e.v[kOrder[slot][3]]];
  const Vector3d N = (q2 - q1).cross(q3 - q1);  // volume = (q1 - p) . N
  f = (q1 - p).dot(N);
  g = -N;
}

double measure(const Element& e, const std::vector<Vector3d>& P) {
  double f;
  Vector3d g;
  linearize(e, 0, P, f, g);
  return f;
}

// At most this many linear programs per untangling (and 4 per turned element): a lattice far
// coarser than the polycube's own cells (cherchi2016 asm at R = 64: 20 k turned tets) would
// otherwise take a minute; the relaxation and the centroid moves still run.
constexpr std::size_t kMaxPrograms = 4096;

class Untangler {
 public:
  explicit Untangler(const vdbcore::SnappedPolycube& polycube) : mPoints(polycube.points) {}

  /// The charted triangles and the tets as elements.
  void addElements(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube) {
    mFree.assign(polycube.points.size(), {{true, true, true}});
    mElements.reserve(polycube.triangles.size() + pair.tets.size());
    for (std::size_t t = 0; t < polycube.triangles.size(); ++t) {
      const auto& tri = polycube.triangles[t];
      if (polycube.trianglePlane[t] < 0) continue;
      Element e;
      e.n = 3;
      e.axis = vdbcore::facePlaneAxis(polycube.trianglePlane[t]);
      e.want = polycube.triangleSide[t];  // its sheet's way: folds in the input count as turned
      e.v = {tri[0], tri[1], tri[2], -1};
      mElements.push_back(e);
    }
    // Boundary vertices move within their planes only (those of unaligned triangles only, on
    // no plane, count in no cell and move freely).
    for (const Element& e : mElements)
      for (int k = 0; k < 3; ++k) mFree[e.v[k]][e.axis] = false;
    for (const auto& tet : pair.tets) {
      Element e;
      e.n = 4;
      e.v = tet;
      mElements.push_back(e);
    }
  }

  /// The incidence rows (only once some element is turned).
  void connect(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube) {
    const std::size_t n = mPoints.size();
    tbb::parallel_invoke([&] { buildIncidence(n); }, [&] { buildNeighbours(n, pair, polycube); });
  }
  void buildIncidence(std::size_t n) {
    mIncident.build(n, [&](auto&& put) {
      for (std::size_t id = 0; id < mElements.size(); ++id)
        for (int k = 0; k < mElements[id].n; ++k) put(mElements[id].v[k], {int(id), k});
    });
  }
  void buildNeighbours(std::size_t n, const vdbcore::MeshPair& pair,
                       const vdbcore::SnappedPolycube& polycube) {
    mNeighbours.build(n, [&](auto&& put) {
      for (const auto& tri : polycube.triangles)
        for (int k = 0; k < 3; ++k) {
          put(tri[k], tri[(k + 1) % 3]);
          put(tri[(k + 1) % 3], tri[k]);
        }
      for (const auto& tet : pair.tets)
        for (int i = 0; i < 4; ++i)
          for (int k = 0; k < 4; ++k)
            if (i != k) put(tet[i], tet[k]);
    });
    mNeighbours.makeUnique();
  }

  /// The folded chains and charts re-embedded (reembed.h), then the linear programs, with and
  /// without a relaxation first; the variant leaving fewer turned elements wins (the one
  /// without relaxation on a tie).
  Untangled run(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube) {
    const std::vector<Vector3d>& snapped = polycube.points;
    // The re-embedding reads only the polycube and moves nothing when nothing is turned (it
    // tests the charted triangles as measure() does), so it runs on mPoints beside the
    // elements, their measures at the snapped points and the incidence rows.
    std::size_t before = 0;
    tbb::parallel_invoke([&] { reembedFolds(pair, polycube, mPoints); },
                         [&] {
                           addElements(pair, polycube);
                           remeasure(snapped);
                           before = countTurned();
                           if (before > 0) connect(pair, polycube);
                         });
    if (before == 0) return result(snapped, before);
    const std::vector<Vector3d> start = mPoints;
    remeasure();
    mPrograms = std::min<std::size_t>(kMaxPrograms, 4 * before + 64);
    sweep();
    Untangled best = result(snapped, before);
    if (best.turnedAfter == 0) return best;
    mPoints = start;
    remeasure();
    relax();
    sweep();
    Untangled relaxed = result(snapped, before);
    return relaxed.turnedAfter < best.turnedAfter ? relaxed : best;
  }

 private:
  Untangled result(const std::vector<Vector3d>& snapped, std::size_t before) const {
    Untangled out;
    out.turnedBefore = before;
    out.turnedAfter = countTurned();
    for (std::size_t v = 0; v < mPoints.size(); ++v) out.movedVertices += mPoints[v] != snapped[v];
    out.points = mPoints;
    return out;
  }

  // Linear programs in vertex order over the vertices of turned elements, until none moves.
  // A vertex whose program failed is tried again only once a neighbour has moved.
  void sweep() {
    std::vector<int> changed(mPoints.size(), 0), failed(mPoints.size(), -1);
    std::size_t lastTurned = countTurned();
    for (int pass = 0; pass < 32; ++pass) {
      std::size_t moved = 0;
      for (int v : turnedVertices()) {
        if (allFacing(v) || failed[v] >= changed[v]) continue;
        if (!relocate(v)) {
          failed[v] = changed[v];
          continue;
        }
        ++moved;
        refresh(v);
        for (int u : mNeighbours[v]) ++changed[u];
      }
      // Vertices can trade a fold back and forth: stop when a pass turns nothing back.
      const std::size_t turned = countTurned();
      if (moved == 0 || turned >= lastTurned) break;
      lastTurned = turned;
    }
  }

  void remeasure() { remeasure(mPoints); }
  void remeasure(const std::vector<Vector3d>& P) {
    mTurned.assign(mElements.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mElements.size(), 16384),
                      [&](const auto& range) {
                        for (std::size_t e = range.begin(); e != range.end(); ++e)
                          mTurned[e] = !(measure(mElements[e], P) > 0);
                      });
  }

  void refresh(int v) {
    for (const auto& [id, slot] : mIncident[v])
      mTurned[id] = !(measure(mElements[id], mPoints) > 0);
  }

  std::vector<int> turnedVertices() const {
    std::vector<int> out;
    for (std::size_t e = 0; e < mElements.size(); ++e)
      if (mTurned[e])
        for (int k = 0; k < mElements[e].n; ++k) out.push_back(mElements[e].v[k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Jacobi smoothing of the free coordinates of the vertices of turned elements and their
  // neighbours (the folds along polycube edges of real data are many vertices wide), 200
  // rounds or until nothing is turned.
  void relax() {
    for (int round = 0; round < 200; ++round) {
      std::vector<std::uint8_t> region(mPoints.size(), 0);
      const std::vector<int> turned = turnedVertices();
      if (turned.empty()) break;
      for (int v : turned) {
        region[v] = 1;
        for (int u : mNeighbours[v]) region[u] = 1;
      }
      std::vector<std::pair<int, Vector3d>> next;
      for (std::size_t v = 0; v < mPoints.size(); ++v) {
        if (!region[v] || mNeighbours[v].empty()) continue;
        Vector3d sum = Vector3d::Zero();
        for (int u : mNeighbours[v]) sum += mPoints[u];
        Vector3d p = mPoints[v];
        for (int a = 0; a < 3; ++a)
          if (mFree[v][a]) p[a] = sum[a] / double(mNeighbours[v].size());
        if (p != mPoints[v]) next.emplace_back(int(v), p);
      }
      if (next.empty()) break;
      for (const auto& [v, p] : next) mPoints[v] = p;
      for (const auto& [v, p] : next) refresh(v);
    }
  }

  std::size_t countTurned() const {
    return std::size_t(std::count(mTurned.begin(), mTurned.end(), 1));
  }

  bool allFacing(int v) const {
    for (const auto& [id, slot] : mIncident[v])
      if (!(measure(mElements[id], mPoints) > 0)) return false;
    return true;
  }

  bool tryCentroid(int v);
  // Maximise the smallest margin f_e / |g_e| over v's elements, v in its neighbours' box.
  bool relocate(int v);

  std::vector<Vector3d> mPoints;
  std::vector<std::array<bool, 3>> mFree;
  polyfab::detail::Rows<std::pair<int, int>> mIncident;  // (element, slot)
  std::vector<Element> mElements;
  std::size_t mPrograms = 0;               // linear programs left to solve (about 1 ms each)
  std::vector<std::uint8_t> mTurned;       // per element: not facing its way at mPoints
  polyfab::detail::Rows<int> mNeighbours;  // through edges of triangles and tets
};

// The centroid of v's neighbours (free coordinates only): taken when it turns more of v's
// elements back than it turns over. Most folds of tet pairs go this way, without a program.
bool Untangler::tryCentroid(int v) {
  Vector3d sum = Vector3d::Zero();
  for (int u : mNeighbours[v]) sum += mPoints[u];
  const Vector3d before = mPoints[v];
  int turnedBefore = 0, turnedAfter = 0;
  for (const auto& [id, slot] : mIncident[v]) turnedBefore += mTurned[id];
  for (int a = 0; a < 3; ++a)
    if (mFree[v][a]) mPoints[v][a] = sum[a] / double(mNeighbours[v].size());
  bool good = true;
  for (const auto& [id, slot] : mIncident[v]) {
    const bool turned = !(measure(mElements[id], mPoints) > 0);
    turnedAfter += turned;
    good &= !turned || mTurned[id];  // no good element turned over
  }
  if (good && turnedAfter < turnedBefore) return true;
  mPoints[v] = before;
  return false;
}

bool Untangler::relocate(int v) {
  std::array<int, 3> axes{};
  int d = 0;
  for (int a = 0; a < 3; ++a)
    if (mFree[v][a]) axes[d++] = a;
  if (d == 0 || mIncident[v].empty()) return false;
  if (tryCentroid(v)) return true;
  if (mPrograms == 0) return false;
  --mPrograms;
  Vector3d lo = mPoints[v], hi = lo;
  for (const auto& [id, slot] : mIncident[v])
    for (int k = 0; k < mElements[id].n; ++k) {
      lo = lo.cwiseMin(mPoints[mElements[id].v[k]]);
      hi = hi.cwiseMax(mPoints[mElements[id].v[k]]);
    }
  // Variables: y_i = x[axes[i]] - lo (in [0, hi - lo]), then the margin t (at most the box).
  using Program = CGAL::Quadratic_program<double>;
  Program lp(CGAL::LARGER, true, 0, true, 0);
  double extent = 0;
  for (int i = 0; i < d; ++i) {
    lp.set_u(i, true, hi[axes[i]] - lo[axes[i]]);
    extent = std::max(extent, hi[axes[i]] - lo[axes[i]]);
  }
  if (!(extent > 0)) return false;
  lp.set_l(d, false);
  lp.set_u(d, true, extent);
  lp.set_c(d, -1);
  int row = 0, turned = 0;
  double worst = extent;                     // smallest margin of the turned elements now
  std::vector<std::pair<int, double>> keep;  // good elements and the value they must keep
  for (const auto& [id, slot] : mIncident[v]) {
    double f;
    Vector3d g;
    linearize(mElements[id], slot, mPoints, f, g);
    double norm = 0, shift = f;
    for (int i = 0; i < d; ++i) {
      norm += g[axes[i]] * g[axes[i]];
      shift += g[axes[i]] * (lo[axes[i]] - mPoints[v][axes[i]]);
    }
    if (!(norm > 0)) continue;  // not v's to turn
    for (int i = 0; i < d; ++i) lp.set_a(i, row, g[axes[i]]);
    if (f > 0) {
      // A good element keeps at least half its value.
      lp.set_b(row, 0.5 * f - shift);
      keep.push_back({id, 0});
    } else {
      lp.set_a(d, row, -std::sqrt(norm));
      lp.set_b(row, -shift);
      worst = std::min(worst, f / std::sqrt(norm));
      ++turned;
    }
    ++row;
  }
  if (turned == 0) return false;
  const auto solution = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if (!solution.is_optimal()) return false;
  std::vector<double> y;
  for (auto it = solution.variable_values_begin(); it != solution.variable_values_end(); ++it)
    y.push_back(CGAL::to_double(*it));
  if (!(y[d] > worst)) return false;
  const Vector3d before = mPoints[v];
  for (int i = 0; i < d; ++i) mPoints[v][axes[i]] = lo[axes[i]] + y[i];
  bool ok = true;
  for (const auto& [id, unused] : keep) ok &= measure(mElements[id], mPoints) > 0;
  if (ok) return true;
  mPoints[v] = before;
  return false;
}

}  // namespace

Untangled untangle(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube) {
  return Untangler(polycube).run(pair, polycube);
}

}  // namespace polyfab::mapping::detail
