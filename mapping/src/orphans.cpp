#include "orphans.h"

#include <polyfab/detail/rows.h>

#include <algorithm>
#include <map>

namespace polyfab::mapping::detail {

namespace {

// The fragments around each vertex (only the vertices of the fragments asked about).
class FragmentsAround {
 public:
  FragmentsAround(const std::vector<ClipFragment>& frags, std::size_t vertexCount) : mFrags(frags) {
    mAround.build(vertexCount, [&](auto&& put) {
      for (std::size_t f = 0; f < frags.size(); ++f)
        for (int v : frags[f].polygon) put(v, int(f));
    });
  }

  /// Calls visit(g, u, v) for every other fragment g with the edge u-v of fragment f.
  template <class Visit>
  void acrossEdges(int f, Visit&& visit) const {
    const auto& poly = mFrags[f].polygon;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const int u = poly[k], v = poly[(k + 1) % poly.size()];
      for (int g : mAround[u])
        if (g != f && hasEdge(mFrags[g].polygon, u, v)) visit(g, u, v);
    }
  }

 private:
  static bool hasEdge(const std::vector<int>& poly, int u, int v) {
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const int a = poly[k], b = poly[(k + 1) % poly.size()];
      if ((a == u && b == v) || (a == v && b == u)) return true;
    }
    return false;
  }

  const std::vector<ClipFragment>& mFrags;
  polyfab::detail::Rows<int> mAround;
};

// The piece with most votes (piece -> votes; ties go to the smaller piece), -1 for none.
int mostVoted(const std::map<int, int>& votes) {
  int best = -1, most = 0;
  for (const auto& [p, n] : votes)
    if (n > most) best = p, most = n;
  return best;
}

}  // namespace

OrphanCounts labelOrphans(const std::vector<ClipFragment>& frags,
                          const std::vector<ClipVertex>& vertices,
                          const std::array<std::vector<double>, 3>& planes,
                          const std::function<int(const ClipFragment&)>& fallback,
                          std::vector<int>& piece) {
  OrphanCounts counts;
  std::vector<int> orphans;
  for (std::size_t f = 0; f < frags.size(); ++f)
    if (piece[f] < 0) orphans.push_back(int(f));
  counts.orphans = orphans.size();
  if (orphans.empty()) return counts;
  auto onCutPlane = [&](int u, int v) {
    for (int a = 0; a < 3; ++a) {
      const double x = vertices[u].point[a];
      if (x == vertices[v].point[a] && std::binary_search(planes[a].begin(), planes[a].end(), x))
        return true;
    }
    return false;
  };
  const FragmentsAround around(frags, vertices.size());
  // Groups: orphans joined across edges on no cut plane, numbered from their first member.
  std::map<int, int> group;  // orphan -> group
  std::vector<std::vector<int>> members;
  for (int start : orphans) {
    if (group.count(start)) continue;
    const int id = int(members.size());
    members.push_back({start});
    group[start] = id;
    for (std::size_t i = 0; i < members[id].size(); ++i)
      around.acrossEdges(members[id][i], [&](int g, int u, int v) {
        if (piece[g] < 0 && !onCutPlane(u, v) && group.emplace(g, id).second)
          members[id].push_back(g);
      });
  }
  // Rounds: every group with labelled neighbours across edges on no cut plane takes the piece
  // of most of them, all at once (a fold inside its piece's skin, reached from its rim).
  std::vector<int> groupPiece(members.size(), -1);
  for (bool progress = true; progress;) {
    std::vector<std::pair<int, int>> decided;
    for (std::size_t id = 0; id < members.size(); ++id) {
      if (groupPiece[id] >= 0) continue;
      std::map<int, int> votes;  // piece -> edges shared
      for (int f : members[id])
        around.acrossEdges(f, [&](int g, int u, int v) {
          if (onCutPlane(u, v)) return;
          const auto it = group.find(g);
          const int p = it == group.end() ? piece[g] : groupPiece[it->second];
          if (p >= 0 && (it == group.end() || it->second != int(id))) ++votes[p];
        });
      if (const int best = mostVoted(votes); best >= 0) decided.push_back({int(id), best});
    }
    for (const auto& [id, p] : decided) groupPiece[id] = p;
    progress = !decided.empty();
  }
  std::vector<int> left;
  for (int f : orphans) {
    piece[f] = groupPiece[group[f]];
    if (piece[f] < 0) piece[f] = fallback(frags[f]);
    if (piece[f] < 0) left.push_back(f);
  }
  // Still none (no inside cell near, neighbours only across cut-plane edges): the piece of most
  // labelled neighbours across any edge, in rounds, so the skin keeps no hole.
  while (!left.empty()) {
    std::vector<std::pair<int, int>> decided;
    for (int f : left) {
      std::map<int, int> votes;
      around.acrossEdges(f, [&](int g, int, int) {
        if (piece[g] >= 0) ++votes[piece[g]];
      });
      if (const int best = mostVoted(votes); best >= 0) decided.push_back({f, best});
    }
    if (decided.empty()) break;
    for (const auto& [f, p] : decided) piece[f] = p;
    left.erase(std::remove_if(left.begin(), left.end(), [&](int f) { return piece[f] >= 0; }),
               left.end());
  }
  counts.dropped = left.size();
  return counts;
}

}  // namespace polyfab::mapping::detail
