#include <polyfab/fabrication/interlock.h>

#include <algorithm>

namespace polyfab::fabrication {

namespace {

int slab(const std::vector<int>& bounds, int coordinate) {
  return int(std::lower_bound(bounds.begin(), bounds.end(), coordinate) - bounds.begin());
}

}  // namespace

Removability::Removability(const sweep::Decomposition& d) : mD(d) {
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    Rows& rows = mRows[a];
    for (const auto& c : d.cuboids) {
      rows.u.insert(rows.u.end(), {c.min[u], c.max[u]});
      rows.v.insert(rows.v.end(), {c.min[v], c.max[v]});
    }
    for (auto* b : {&rows.u, &rows.v}) {
      std::sort(b->begin(), b->end());
      b->erase(std::unique(b->begin(), b->end()), b->end());
    }
    const std::size_t width = rows.v.size();
    rows.runs.resize(rows.u.size() * width);
    for (const auto& c : d.cuboids)
      for (int i = slab(rows.u, c.min[u]); i < slab(rows.u, c.max[u]); ++i)
        for (int j = slab(rows.v, c.min[v]); j < slab(rows.v, c.max[v]); ++j)
          rows.runs[std::size_t(i) * width + std::size_t(j)].push_back({c.min[a], c.max[a], c.id});
    for (auto& row : rows.runs)
      std::sort(row.begin(), row.end(), [](const Run& x, const Run& y) { return x.from < y.from; });
  }
}

std::uint8_t Removability::freeDirections(const std::vector<int>& cuboids) const {
  std::vector<std::uint8_t> in(mD.cuboids.size(), 0);
  for (int c : cuboids) in[std::size_t(c)] = 1;
  std::uint8_t free = 0x3f;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const Rows& rows = mRows[a];
    const std::uint8_t plus = std::uint8_t(1u << (2 * a)), minus = std::uint8_t(1u << (2 * a + 1));
    // Every row a member crosses: blocked along +a when a run of the rest starts at or after the
    // end of the member's run (it lies ahead), along -a when one ends at or before its start.
    for (std::size_t k = 0; k < cuboids.size() && (free & (plus | minus)); ++k) {
      const sweep::Cuboid& q = mD.cuboids[std::size_t(cuboids[k])];
      for (int i = slab(rows.u, q.min[u]); i < slab(rows.u, q.max[u]); ++i)
        for (int j = slab(rows.v, q.min[v]); j < slab(rows.v, q.max[v]); ++j)
          for (const Run& r : rows.runs[std::size_t(i) * rows.v.size() + std::size_t(j)]) {
            if (in[std::size_t(r.cuboid)]) continue;
            if (r.from >= q.max[a]) free &= std::uint8_t(~plus);
            if (r.to <= q.min[a]) free &= std::uint8_t(~minus);
          }
    }
  }
  return free;
}

}  // namespace polyfab::fabrication
