// The "not interlocked" rule of free merges: a hand-made dovetail, and the row scan against a
// cell-by-cell brute force on random decompositions.
#include <gtest/gtest.h>
#include <polyfab/fabrication/interlock.h>

#include <map>
#include <random>
#include <set>

namespace {

namespace fab = polyfab::fabrication;
using polyfab::sweep::Cuboid;
using polyfab::sweep::Decomposition;

// One unit cuboid per cell (ids in the given order).
Decomposition unitCells(const std::vector<Eigen::Vector3i>& cells) {
  Decomposition d;
  for (const auto& c : cells) {
    Cuboid q;
    q.id = int(d.cuboids.size());
    q.min = c;
    q.max = c + Eigen::Vector3i::Ones();
    d.cuboids.push_back(q);
  }
  return d;
}

// Brute force: direction bit 2a (+a) or 2a + 1 (-a) is free when no cell of the rest lies
// ahead of a cell of the set in the same row.
std::uint8_t bruteForce(const Decomposition& d, const std::vector<int>& set) {
  const std::set<int> in(set.begin(), set.end());
  std::uint8_t free = 0x3f;
  for (const auto& q : d.cuboids) {
    if (!in.count(q.id)) continue;
    for (const auto& r : d.cuboids) {
      if (in.count(r.id)) continue;
      for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        // Some cell of q and some cell of r share a row along a.
        const bool shareRow = std::max(q.min[u], r.min[u]) < std::min(q.max[u], r.max[u]) &&
                              std::max(q.min[v], r.min[v]) < std::min(q.max[v], r.max[v]);
        if (!shareRow) continue;
        if (r.max[a] - 1 > q.min[a]) free &= std::uint8_t(~(1u << (2 * a)));  // a cell beyond
        if (r.min[a] < q.max[a] - 1) free &= std::uint8_t(~(1u << (2 * a + 1)));
      }
    }
  }
  return free;
}

// A dovetail in the middle layer of a 5 x 4 x 3 block, locked in z by the layers above and
// below (y up in the drawing, x to the right):
//   y=3  A A A A A
//   y=2  A B B B A
//   y=1  A A B A A      A's lips (1,1) and (3,1) catch B's head
//   y=0  . . B . .
TEST(Removability, DovetailIsInterlockedAndTheOpenUIsNot) {
  const char* layer[4] = {"..B..", "AABAA", "ABBBA", "AAAAA"};  // rows y = 0..3
  std::vector<Eigen::Vector3i> cells;
  std::vector<int> a, open;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 5; ++x) {
        const char c = z == 1 ? layer[y][x] : 'R';
        if (c == '.') continue;
        if (c == 'A') {
          a.push_back(int(cells.size()));
          if (!(y == 1 && (x == 1 || x == 3))) open.push_back(int(cells.size()));
        }
        cells.emplace_back(x, y, z);
      }
  const Decomposition d = unitCells(cells);
  const fab::Removability removability(d);
  EXPECT_EQ(removability.freeDirections(a), 0) << "the dovetail's tail holder came out";
  EXPECT_FALSE(removability.removable(a));
  // Without the lips, the U lifts off B's head along +y (and only there).
  EXPECT_EQ(removability.freeDirections(open), 1u << 2);
  EXPECT_EQ(bruteForce(d, a), 0);
  EXPECT_EQ(bruteForce(d, open), 1u << 2);
}

TEST(Removability, MatchesCellBruteForceOnRandomDecompositions) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    // Cells of a 5^3 block kept with probability 0.8, runs along x joined into boxes.
    Decomposition d;
    for (int z = 0; z < 5; ++z)
      for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5;) {
          if (rng() % 5 == 0) {
            ++x;
            continue;
          }
          const int length = 1 + int(rng() % std::uint32_t(5 - x));
          Cuboid q;
          q.id = int(d.cuboids.size());
          q.min = Eigen::Vector3i(x, y, z);
          q.max = Eigen::Vector3i(x + length, y + 1, z + 1);
          d.cuboids.push_back(q);
          x += length;
        }
    const fab::Removability removability(d);
    for (int s = 0; s < 20; ++s) {
      std::vector<int> set;
      const std::uint32_t keep = 1 + rng() % 6;
      for (const auto& q : d.cuboids)
        if (rng() % 16 < keep) set.push_back(q.id);
      if (set.empty()) set.push_back(0);
      EXPECT_EQ(int(removability.freeDirections(set)), int(bruteForce(d, set)))
          << "trial " << trial << " set " << s;
    }
  }
}

}  // namespace
