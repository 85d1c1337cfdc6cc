// Stray parts of bare-model pieces join a neighbouring piece (planar_stray.h).
#include "planar_stray.h"

#include <polyfab/detail/union_find.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>
#include <set>
#include <type_traits>

namespace polyfab::mapping::detail {

namespace {

// Connected parts of one piece's triangles over shared vertices: a part id per triangle, parts
// numbered by their first triangle. @a owner (one slot per point, all -1) is scratch space, left
// all -1 again.
std::vector<int> surfaceParts(const PlanarPiece& piece, std::vector<int>& owner, int& count) {
  const std::size_t n = piece.triangles.size();
  polyfab::detail::UnionFind parts(n);
  for (std::size_t t = 0; t < n; ++t)
    for (int v : piece.triangles[t]) {
      if (owner[v] < 0)
        owner[v] = int(t);
      else
        parts.unite(int(t), owner[v]);
    }
  for (const auto& t : piece.triangles)
    for (int v : t) owner[v] = -1;
  std::vector<int> part(n), number(n, -1);
  count = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const int root = parts.find(int(t));
    if (number[root] < 0) number[root] = count++;
    part[t] = number[root];
  }
  return part;
}

std::array<int, 3> sortedTriple(std::array<int, 3> v) {
  std::sort(v.begin(), v.end());
  return v;
}

double triangleArea(const std::vector<Eigen::Vector3d>& x, const std::array<int, 3>& t) {
  return 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
}

// Keep the triangles of @a piece listed in @a order, in that order (with their tags).
void keepTriangles(PlanarPiece& piece, const std::vector<std::size_t>& order) {
  auto pick = [&](auto& values) {
    std::remove_reference_t<decltype(values)> kept;
    kept.reserve(order.size());
    for (std::size_t t : order) kept.push_back(values[t]);
    values = std::move(kept);
  };
  pick(piece.triangles), pick(piece.source), pick(piece.neighbour), pick(piece.region);
}

// The triangles of @a piece for which @a keep holds, in their order.
template <class Keep>
std::vector<std::size_t> trianglesWhere(const PlanarPiece& piece, Keep keep) {
  std::vector<std::size_t> order;
  for (std::size_t t = 0; t < piece.triangles.size(); ++t)
    if (keep(t)) order.push_back(t);
  return order;
}

// Skin triangles first, each group in its order.
void skinFirst(PlanarPiece& piece) {
  std::vector<std::size_t> order =
      trianglesWhere(piece, [&](std::size_t t) { return piece.source[t] >= 0; });
  for (std::size_t t : trianglesWhere(piece, [&](std::size_t t) { return piece.source[t] < 0; }))
    order.push_back(t);
  keepTriangles(piece, order);
}

class StrayJoiner {
 public:
  explicit StrayJoiner(PlanarPieces& pieces) : mP(pieces), mParts(pieces.pieces.size()) {}

  StrayReport run() {
    tbb::parallel_for(std::size_t(0), mP.pieces.size(),
                      [&](std::size_t p) { refresh(int(p), mOwners.local()); });
    std::set<int> pending;
    for (std::size_t p = 0; p < mP.pieces.size(); ++p)
      if (mParts[p].second > 1) pending.insert(int(p));
    while (!pending.empty()) {
      const int p = *pending.begin();
      pending.erase(pending.begin());
      const int q = moveOnePart(p);
      if (q < 0) continue;  // every other part of p is isolated
      refresh(p, mOwners.local()), refresh(q, mOwners.local());
      for (int r : {p, q})
        if (mParts[r].second > 1) pending.insert(r);
    }
    // Every part still apart from its piece's largest is isolated (it would have moved).
    for (const auto& parts : mParts) mReport.isolated += std::size_t(std::max(parts.second - 1, 0));
    // Filtering keeps the order, so only the pieces that received triangles need sorting.
    for (int q : mReceivers) skinFirst(mP.pieces[q]);
    return mReport;
  }

 private:
  void refresh(int p, std::vector<int>& owner) {
    if (owner.size() != mP.points.size()) owner.assign(mP.points.size(), -1);
    int count = 0;
    mParts[p].first = surfaceParts(mP.pieces[p], owner, count);
    mParts[p].second = count;
  }

  // Move the first movable non-largest part of @a p; return the receiving piece or -1.
  int moveOnePart(int p) {
    PlanarPiece& piece = mP.pieces[p];
    const auto& part = mParts[p].first;
    const int count = mParts[p].second;
    std::vector<double> volume(count, 0);
    std::vector<std::map<int, double>> shared(count);
    for (std::size_t t = 0; t < piece.triangles.size(); ++t) {
      const auto& v = piece.triangles[t];
      volume[part[t]] += mP.points[v[0]].dot(mP.points[v[1]].cross(mP.points[v[2]]));
      if (piece.neighbour[t] >= 0)
        shared[part[t]][piece.neighbour[t]] += triangleArea(mP.points, v);
    }
    const int largest = int(std::max_element(volume.begin(), volume.end()) - volume.begin());
    for (int c = 0; c < count; ++c) {
      if (c == largest) continue;
      if (shared[c].empty()) continue;
      int q = -1;
      double best = -1;
      for (const auto& [n, a] : shared[c])
        if (a > best) best = a, q = n;  // map order: ties go to the lowest piece
      movePart(p, c, q);
      ++mReport.joined;
      return q;
    }
    return -1;
  }

  // Part @a c of piece @a p joins piece @a q: their common interface goes from both; the part's
  // other interfaces now face q from their neighbours' side.
  void movePart(int p, int c, int q) {
    PlanarPiece& from = mP.pieces[p];
    PlanarPiece& to = mP.pieces[q];
    const std::vector<int>& part = mParts[p].first;  // refreshed only after the move
    mReceivers.insert(q);
    std::set<std::array<int, 3>> glued;
    std::map<int, std::set<std::array<int, 3>>> retarget;
    for (std::size_t t = 0; t < from.triangles.size(); ++t) {
      if (part[t] != c) continue;
      const int n = from.neighbour[t];
      if (n == q) {
        glued.insert(sortedTriple(from.triangles[t]));
        continue;
      }
      if (n >= 0) retarget[n].insert(sortedTriple(from.triangles[t]));
      to.triangles.push_back(from.triangles[t]);
      to.source.push_back(from.source[t]);
      to.neighbour.push_back(n);
      to.region.push_back(from.region[t]);
    }
    keepTriangles(to, trianglesWhere(to, [&](std::size_t t) {
                    return !(to.neighbour[t] == p && glued.count(sortedTriple(to.triangles[t])));
                  }));
    keepTriangles(from, trianglesWhere(from, [&](std::size_t t) { return part[t] != c; }));
    for (const auto& [n, faces] : retarget) {
      PlanarPiece& other = mP.pieces[n];
      for (std::size_t t = 0; t < other.triangles.size(); ++t)
        if (other.neighbour[t] == p && faces.count(sortedTriple(other.triangles[t])))
          other.neighbour[t] = q;
    }
  }

  PlanarPieces& mP;
  std::vector<std::pair<std::vector<int>, int>> mParts;  // part per triangle, part count
  StrayReport mReport;
  tbb::enumerable_thread_specific<std::vector<int>> mOwners;  // surfaceParts() scratch
  std::set<int> mReceivers;                                   // pieces a part moved into
};

}  // namespace

StrayReport joinStrayParts(PlanarPieces& pieces) { return StrayJoiner(pieces).run(); }

}  // namespace polyfab::mapping::detail
