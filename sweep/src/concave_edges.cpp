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
  const openvdb::MaskGrid& grid = *vdbcore::maskGrid(lattice);
  const openvdb::MaskTree& tree = grid.tree();

  // The active regions: every leaf node and every active tile, each owning the voxels inside it.
  std::vector<openvdb::CoordBBox> regions;
  regions.reserve(tree.leafCount() + tree.activeTileCount());
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) regions.push_back(leaf->getNodeBoundingBox());
  for (auto it = tree.cbeginValueOn(); it; ++it)
    if (it.isTileValue()) regions.push_back(it.getBoundingBox());

  // Inside/outside changes only across the polycube's planes, so an edge can only be concave on a
  // line where a plane orthogonal to u meets a plane orthogonal to v: only those lines are
  // visited, over the extent of each region.
  const auto& planes = lattice.planes();
  tbb::enumerable_thread_specific<std::vector<UnitEdge>> found;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, regions.size(), 64), [&](const auto& r) {
    auto& out = found.local();
    openvdb::tree::ValueAccessor<const openvdb::MaskTree> acc(tree);
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const openvdb::CoordBBox& box = regions[n];
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        // Lines at plane coordinates within [min, max + 1] on u and v.
        auto lu0 = std::lower_bound(planes[u].begin(), planes[u].end(), box.min()[u]);
        auto lu1 = std::upper_bound(planes[u].begin(), planes[u].end(), box.max()[u] + 1);
        auto lv0 = std::lower_bound(planes[v].begin(), planes[v].end(), box.min()[v]);
        auto lv1 = std::upper_bound(planes[v].begin(), planes[v].end(), box.max()[v] + 1);
        for (auto pu = lu0; pu != lu1; ++pu)
          for (auto pv = lv0; pv != lv1; ++pv)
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
              // The edge belongs to the region holding its first inside cell, so each edge is
              // reported exactly once across leaves and tiles.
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
