#include <polyfab/fabrication/interlock.h>

#include <algorithm>
#include <cstdint>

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
  // Rows already judged in this call: stamps per row, one scratch array per thread.
  thread_local std::vector<std::uint32_t> stamps;
  thread_local std::uint32_t stamp = 0;
  std::size_t most = 0;
  for (const Rows& rows : mRows) most = std::max(most, rows.runs.size());
  if (stamps.size() < most) stamps.assign(most, 0), stamp = 0;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const Rows& rows = mRows[a];
    const std::uint8_t plus = std::uint8_t(1u << (2 * a)), minus = std::uint8_t(1u << (2 * a + 1));
    if (++stamp == 0) {
      std::fill(stamps.begin(), stamps.end(), 0);
      stamp = 1;
    }
    // Every row a member crosses, once: blocked along +a when a run of the rest starts at or
    // after the end of a member's run (it lies ahead), i.e. when the members' least end there
    // is at most the rest's greatest start; along -a when one ends at or before a member's
    // start.
    for (std::size_t k = 0; k < cuboids.size() && (free & (plus | minus)); ++k) {
      const sweep::Cuboid& q = mD.cuboids[std::size_t(cuboids[k])];
      for (int i = slab(rows.u, q.min[u]); i < slab(rows.u, q.max[u]); ++i)
        for (int j = slab(rows.v, q.min[v]); j < slab(rows.v, q.max[v]); ++j) {
          const std::size_t row = std::size_t(i) * rows.v.size() + std::size_t(j);
          if (stamps[row] == stamp) continue;
          stamps[row] = stamp;
          int memberLeastTo = INT32_MAX, memberMostFrom = INT32_MIN;
          int restMostFrom = INT32_MIN, restLeastTo = INT32_MAX;
          for (const Run& r : rows.runs[row]) {
            if (in[std::size_t(r.cuboid)]) {
              memberLeastTo = std::min(memberLeastTo, r.to);
              memberMostFrom = std::max(memberMostFrom, r.from);
            } else {
              restMostFrom = std::max(restMostFrom, r.from);
              restLeastTo = std::min(restLeastTo, r.to);
            }
          }
          if (restMostFrom >= memberLeastTo) free &= std::uint8_t(~plus);
          if (restLeastTo <= memberMostFrom) free &= std::uint8_t(~minus);
        }
    }
  }
  return free;
}

}  // namespace polyfab::fabrication
