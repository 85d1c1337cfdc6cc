// Inside fractions of voxel-polycube cells: exact column crossings against hand-computed boxes
// (columns through edges and vertices included) and against the OpenVDB level-set twin.
#include <gtest/gtest.h>
#include <polyfab/examples/bare_examples.h>
#include <polyfab/vdbcore/voxel_polycube.h>

#include <cmath>

#include "voxel_fractions.h"

namespace {

using namespace polyfab;
using vdbcore::detail::columnFractions;
using vdbcore::detail::levelSetFractions;

// The box [lo, hi], outward, two triangles per face (diagonal from the face's first corner).
io::TriMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  io::TriMesh m;
  for (int k = 0; k < 8; ++k)
    m.points.emplace_back(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// A column at x = (a + 1/2) / 8 counts as inside a face from x0 to x1 when x0 <= x < x1 (the
// symbolic shift moves it right and up): the box's sides lie exactly on columns here, and its
// top and bottom diagonals run through columns, yet every column is counted once.
TEST(VoxelFractions, ColumnsOnEdgesAndVerticesCountOnce) {
  const double s = 1.0 / 16;  // the first column's position
  const io::TriMesh m = box({s, s, 0.25}, {1 + s, 1 + s, 0.75});
  const std::vector<float> f = columnFractions(m.points, m.triangles, Eigen::Vector3i(2, 2, 1));
  // Cell (0,0): all 64 columns, each inside for 0.5; the others: none (x = 1 + 1/16 is out).
  EXPECT_EQ(f[0], 0.5f);
  EXPECT_EQ(f[1], 0.f);
  EXPECT_EQ(f[2], 0.f);
  EXPECT_EQ(f[3], 0.f);
}

TEST(VoxelFractions, BoxesAcrossCellsByHand) {
  // x in [0.5, 2.5): columns 4..19 of 24 -> cell 0: 4 of 8, cell 1: 8, cell 2: 4 (x-wise);
  // y in [0, 1): all 8 columns of cell row 0; z from 0.25 to 1.75: 0.75 in each layer.
  const io::TriMesh m = box({0.5, 0.0, 0.25}, {2.5, 1.0, 1.75});
  const Eigen::Vector3i dims(3, 2, 2);
  const std::vector<float> f = columnFractions(m.points, m.triangles, dims);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) {
        const double columns = j == 0 ? (i == 1 ? 8 : 4) * 8 : 0;
        EXPECT_EQ(f[(k * 2 + j) * 3 + i], float(columns * 0.75 / 64)) << i << j << k;
      }
}

TEST(VoxelFractions, InwardAndNestedShellsByWinding) {
  // A box with a box-shaped cavity (the inner shell inward): the cavity is outside.
  io::TriMesh m = box({0, 0, 0}, {2, 2, 2});
  const io::TriMesh hole = box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5});
  const int offset = int(m.points.size());
  m.points.insert(m.points.end(), hole.points.begin(), hole.points.end());
  for (const auto& t : hole.triangles) m.triangles.push_back({offset + t[0], offset + t[2], offset + t[1]});
  const std::vector<float> f = columnFractions(m.points, m.triangles, Eigen::Vector3i(2, 2, 2));
  // Each cell loses the cavity's eighth: 0.5^3 of its unit volume.
  for (float x : f) EXPECT_EQ(x, 1.f - 0.125f);
}

// The OpenVDB level set samples 8^3 points per cell, the columns 8^2 columns with exact lengths:
// the same fraction up to sampling error, on random blobs in their aligned frames.
TEST(VoxelFractions, AgreeWithTheLevelSetTwin) {
  for (const std::string name : {"blob", "torus", "blob:3", "blob:7", "blob:11"})
    for (int cells : {5, 12}) {
      SCOPED_TRACE(name + " cells " + std::to_string(cells));
      const io::TriMesh m = examples::makeBareExample(name);
      vdbcore::VoxelOptions options;
      options.cells = cells;
      Eigen::Vector3i dims;
      const vdbcore::VoxelFrame frame = vdbcore::voxelFrame(m, options, &dims);
      std::vector<Eigen::Vector3d> lattice;
      for (const auto& p : m.points) lattice.push_back(frame.toLattice(p));
      const auto fast = columnFractions(lattice, m.triangles, dims);
      const auto twin = levelSetFractions(lattice, m.triangles, dims);
      ASSERT_EQ(fast.size(), twin.size());
      double worst = 0, mean = 0, total = 0, twinTotal = 0;
      for (std::size_t c = 0; c < fast.size(); ++c) {
        worst = std::max(worst, double(std::abs(fast[c] - twin[c])));
        mean += std::abs(fast[c] - twin[c]) / double(fast.size());
        total += fast[c], twinTotal += twin[c];
      }
      EXPECT_LT(worst, 0.1);
      EXPECT_LT(mean, 0.01);
      EXPECT_NEAR(total, twinTotal, 0.01 * twinTotal);
    }
}

}  // namespace
