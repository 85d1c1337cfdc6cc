// Concave lattice edges, found by a TBB pass over the sparse grid's active leaves and tiles.
#include <polyfab/sweep/decomposition.h>
#include <polyfab/vdbcore/lattice_grid.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace polyfab::sweep {

namespace {

// One unit lattice edge with 3 (concave) or 2 diagonal (non-manifold) incident cells inside.
struct UnitEdge {
  int axis;
  openvdb::Coord p;  // p[axis] = start of the unit edge, p[u], p[v] = the line
  std::uint8_t quadrants;
  bool operator<(const UnitEdge& o) const {
    if (axis != o.axis) return axis < o.axis;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    return std::make_tuple(p[u], p[v], p[axis]) < std::make_tuple(o.p[u], o.p[v], o.p[axis]);
  }
};

bool interesting(std::uint8_t q) {
  // 3 of 4 inside (concave) or exactly the two diagonal cells (non-manifold).
  return q == 0x7 || q == 0xB || q == 0xD || q == 0xE || q == 0x9 || q == 0x6;
}

}  // namespace

std::vector<ConcaveEdge> findConcaveEdges(const vdbcore::Lattice& lattice) {
  using Tree = openvdb::MaskTree;
  using Lower = Tree::RootNodeType::ChildNodeType::ChildNodeType;  // 128^3 nodes over 8^3 leaves
  const Tree& tree = vdbcore::maskGrid(lattice)->tree();
  const auto& planes = lattice.planes();

  // Inside/outside changes only across the polycube's planes, so an edge can only be concave on a
  // line where a plane orthogonal to u meets a plane orthogonal to v. A region (leaf or tile) is
  // scanned along the lines within [min, max + 1] of it; a unit edge belongs to the region that
  // holds its first inside cell, so each edge is reported exactly once across leaves and tiles.
  auto linesThrough = [&](int axis, const openvdb::CoordBBox& box) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    auto range = [&](int a) {
      return std::make_pair(std::lower_bound(planes[a].begin(), planes[a].end(), box.min()[a]),
                            std::upper_bound(planes[a].begin(), planes[a].end(), box.max()[a] + 1));
    };
    return std::make_pair(range(u), range(v));
  };
  auto anyLine = [&](const openvdb::CoordBBox& box) {
    for (int axis = 0; axis < 3; ++axis) {
      auto [ru, rv] = linesThrough(axis, box);
      if (ru.first != ru.second && rv.first != rv.second) return true;
    }
    return false;
  };
  using Accessor = openvdb::tree::ValueAccessor<const Tree>;
  auto scan = [&](const openvdb::CoordBBox& box, Accessor& acc, std::vector<UnitEdge>& out) {
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto [ru, rv] = linesThrough(axis, box);
      for (auto pu = ru.first; pu != ru.second; ++pu)
        for (auto pv = rv.first; pv != rv.second; ++pv)
          for (int t = box.min()[axis]; t <= box.max()[axis]; ++t) {
            std::uint8_t q = 0;
            int owner = -1;
            for (int b = 0; b < 4; ++b) {
              openvdb::Coord c;
              c[axis] = t;
              c[u] = *pu - 1 + (b & 1);
              c[v] = *pv - 1 + (b >> 1);
              if (acc.isValueOn(c)) {
                q |= std::uint8_t(1 << b);
                if (owner < 0) owner = b;
              }
            }
            if (!interesting(q)) continue;
            openvdb::Coord first;
            first[axis] = t;
            first[u] = *pu - 1 + (owner & 1);
            first[v] = *pv - 1 + (owner >> 1);
            if (!box.isInside(first)) continue;
            openvdb::Coord p;
            p[axis] = t;
            p[u] = *pu;
            p[v] = *pv;
            out.push_back({axis, p, q});
          }
    }
  };

  // Regions: the leaves and 8^3 tiles of every 128^3 node (a node that no line reaches is skipped
  // whole), plus the 128^3 and 4096^3 tiles above them.
  std::vector<const Lower*> lowers;
  tree.getNodes(lowers);
  std::vector<openvdb::CoordBBox> bigTiles;
  {
    auto it = tree.cbeginValueOn();
    it.setMaxDepth(Tree::ValueOnCIter::LEAF_DEPTH - 2);
    for (; it; ++it)
      if (anyLine(it.getBoundingBox())) bigTiles.push_back(it.getBoundingBox());
  }
  tbb::enumerable_thread_specific<std::vector<UnitEdge>> found;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, lowers.size() + bigTiles.size(), 1), [&](const auto& r) {
        auto& out = found.local();
        Accessor acc(tree);
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
          if (n >= lowers.size()) {
            scan(bigTiles[n - lowers.size()], acc, out);
            continue;
          }
          const Lower& node = *lowers[n];
          if (!anyLine(node.getNodeBoundingBox())) continue;
          for (auto leaf = node.cbeginChildOn(); leaf; ++leaf) {
            const openvdb::CoordBBox box = leaf->getNodeBoundingBox();
            if (anyLine(box)) scan(box, acc, out);
          }
          for (auto tile = node.cbeginValueOn(); tile; ++tile) {
            const openvdb::CoordBBox box =
                openvdb::CoordBBox::createCube(tile.getCoord(), Lower::ChildNodeType::DIM);
            if (anyLine(box)) scan(box, acc, out);
          }
        }
      });

  std::vector<UnitEdge> all;
  for (auto& v : found) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  // Merge consecutive unit edges on one line with one pattern into runs.
  std::vector<ConcaveEdge> runs;
  for (const auto& e : all) {
    if (!runs.empty()) {
      ConcaveEdge& last = runs.back();
      const int u = (e.axis + 1) % 3, v = (e.axis + 2) % 3;
      if (last.axis == e.axis && last.quadrants == e.quadrants && last.position[u] == e.p[u] &&
          last.position[v] == e.p[v] && last.position[e.axis] + last.length == e.p[e.axis]) {
        ++last.length;
        continue;
      }
    }
    ConcaveEdge run;
    run.axis = e.axis;
    run.position = Eigen::Vector3i(e.p[0], e.p[1], e.p[2]);
    run.length = 1;
    run.quadrants = e.quadrants;
    runs.push_back(run);
  }
  return runs;
}

}  // namespace polyfab::sweep
