// Orientation and support on shapes computed by hand: a box, a wedge, an overhanging L, a bridge.
#include <gtest/gtest.h>
#include <polyfab/fabrication/orient.h>

#include <map>
#include <tuple>

namespace {

using Eigen::Vector3d;
namespace fab = polyfab::fabrication;

// The closed outward surface of a union of cubes of side @a h, one quad per exposed face.
fab::PieceSoup cubes(const std::vector<Eigen::Vector3i>& cells, double h) {
  fab::PieceSoup soup;
  std::map<std::tuple<int, int, int>, int> index;
  const auto vertex = [&](const Eigen::Vector3i& p) {
    auto [it, added] = index.emplace(std::make_tuple(p.x(), p.y(), p.z()), int(soup.points.size()));
    if (added) {
      soup.points.push_back(p.cast<double>() * h);
      soup.latticePoints.push_back(p.cast<double>());
    }
    return it->second;
  };
  const auto inside = [&](const Eigen::Vector3i& c) {
    return std::find(cells.begin(), cells.end(), c) != cells.end();
  };
  for (const auto& c : cells)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3i n = Eigen::Vector3i::Zero();
        n[axis] = side ? 1 : -1;
        if (inside(c + n)) continue;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        Eigen::Vector3i o = c;
        o[axis] += side;
        Eigen::Vector3i du = Eigen::Vector3i::Zero(), dv = Eigen::Vector3i::Zero();
        du[u] = 1;
        dv[v] = 1;
        // (u, v, axis) is right-handed: counter-clockwise about +axis seen from outside.
        int q[4] = {vertex(o), vertex(o + du), vertex(o + du + dv), vertex(o + dv)};
        if (!side) std::swap(q[1], q[3]);
        soup.triangles.push_back({q[0], q[1], q[2]});
        soup.triangles.push_back({q[0], q[2], q[3]});
        soup.neighbours.push_back(-1);
        soup.neighbours.push_back(-1);
      }
  return soup;
}

const fab::Orientation& candidate(const std::vector<fab::Orientation>& all,
                                  const std::string& base) {
  for (const auto& o : all)
    if (o.base == base) return o;
  throw std::runtime_error("no candidate " + base);
}

double volume(const fab::PieceSoup& s) { return fab::soupVolume(s); }

TEST(Orient, CubeSoupIsClosedAndOutward) {
  EXPECT_NEAR(volume(cubes({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, 10)), 3000, 1e-9);
}

TEST(Orient, BoxLiesFlatWithoutSupport) {
  const fab::PieceSoup box = cubes(
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {3, 1, 0}},
      10);  // 40 x 20 x 10
  const fab::SupportEstimator est;
  std::vector<fab::Orientation> all;
  fab::OrientOptions options;
  options.clearance = 1;
  const fab::Orientation o = fab::chooseOrientation(
      box, Eigen::Matrix3d::Identity(), Vector3d(100, 80, 60), est, options, nullptr, &all);
  EXPECT_EQ(all.size(), 7u);  // six frame axes and the assembled pose
  for (const auto& c : all) EXPECT_EQ(c.support.area, 0) << c.base;
  EXPECT_TRUE(o.fits);
  EXPECT_NEAR(o.size.x(), 40, 1e-9);  // long side along the bed's long side
  EXPECT_NEAR(o.size.y(), 20, 1e-9);
  EXPECT_NEAR(o.size.z(), 10, 1e-9);  // lowest pose among equal supports
  EXPECT_EQ(o.base, "+z");
  Vector3d lo = Vector3d::Constant(1e9);
  for (const auto& p : box.points) lo = lo.cwiseMin(o.pose.apply(p));
  EXPECT_NEAR(lo.x(), 1, 1e-9);
  EXPECT_NEAR(lo.y(), 1, 1e-9);
  EXPECT_NEAR(lo.z(), 0, 1e-9);
  // In a 30 mm high printer the +x pose (40 high) does not fit, the +z pose still does.
  fab::chooseOrientation(box, Eigen::Matrix3d::Identity(), Vector3d(100, 80, 30), est, options,
                         nullptr, &all);
  EXPECT_FALSE(candidate(all, "+x").fits);
  EXPECT_TRUE(candidate(all, "+z").fits);
}

TEST(Orient, OverhangingLNeedsSupportUnderItsArmUnlessLaidDown) {
  // Column 10 x 10 x 30 and an arm 20 long at the top: the arm's underside (200 mm^2) is 20 mm
  // above the bed in the assembled pose.
  const fab::PieceSoup l = cubes({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}}, 10);
  const fab::SupportEstimator est;
  std::vector<fab::Orientation> all;
  const fab::Orientation o = fab::chooseOrientation(
      l, Eigen::Matrix3d::Identity(), Vector3d(100, 100, 100), est, {}, nullptr, &all);
  const fab::Orientation& assembled = candidate(all, "-z");
  EXPECT_NEAR(assembled.support.area, 200, 1e-9);
  EXPECT_NEAR(assembled.support.volume, 4000, 1e-3);
  EXPECT_EQ(assembled.support.faces, 4u);
  // +x down: the column's lower 20 mm sticks out sideways 20 mm above the bed.
  EXPECT_NEAR(candidate(all, "+x").support.area, 200, 1e-9);
  EXPECT_NEAR(candidate(all, "+x").support.volume, 4000, 1e-3);
  EXPECT_EQ(o.support.area, 0);
  EXPECT_NEAR(o.size.z(), 10, 1e-9);  // laid flat (+-y down) is the lowest support-free pose
}

TEST(Orient, BridgeRaysStopAtTheLowerBar) {
  // A "]": bars at z 0..10 and 20..30 joined at x = 0; the upper bar's underside over x 10..30
  // is 10 mm above the lower bar, not 20 above the bed.
  const fab::PieceSoup b =
      cubes({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}}, 10);
  const fab::SupportEstimator est;
  std::vector<fab::Orientation> all;
  fab::chooseOrientation(b, Eigen::Matrix3d::Identity(), Vector3d(100, 100, 100), est, {}, nullptr,
                         &all);
  EXPECT_NEAR(candidate(all, "-z").support.area, 200, 1e-9);
  EXPECT_NEAR(candidate(all, "-z").support.volume, 2000, 1e-3);
}

TEST(Orient, WedgeSlopeNeedsSupportOnlyWhenItFacesDown) {
  // Right triangle (x, z) = (0,0), (30,0), (0,40) extruded 10 along y.
  fab::PieceSoup w;
  for (double y : {0.0, 10.0})
    for (const Vector3d& p : {Vector3d(0, y, 0), Vector3d(30, y, 0), Vector3d(0, y, 40)})
      w.points.push_back(p);
  w.latticePoints.assign(6, Eigen::Vector3d::Zero());
  // 0,1,2 at y=0 and 3,4,5 at y=10; outward faces.
  w.triangles = {{0, 1, 2}, {3, 5, 4},   // caps (-y, +y)
                 {0, 4, 1}, {0, 3, 4},   // bottom z = 0
                 {0, 5, 3}, {0, 2, 5},   // back x = 0
                 {1, 5, 2}, {1, 4, 5}};  // slope, normal (0.8, 0, 0.6)
  w.neighbours.assign(8, -1);
  ASSERT_NEAR(volume(w), 0.5 * 30 * 40 * 10, 1e-9);
  const fab::SupportEstimator est;
  std::vector<fab::Orientation> all;
  const fab::Orientation o = fab::chooseOrientation(
      w, Eigen::Matrix3d::Identity(), Vector3d(100, 100, 100), est, {}, nullptr, &all);
  EXPECT_EQ(candidate(all, "-z").support.area, 0);
  // +x down: the slope faces down at 53 degrees from vertical (-n.z = 0.8 > sin 45): area 500,
  // projected 400, mean height 15 above the bed: 6000 mm^3.
  EXPECT_NEAR(candidate(all, "+x").support.area, 500, 1e-9);
  EXPECT_NEAR(candidate(all, "+x").support.volume, 6000, 1e-2);
  // At a 60 degree limit the same slope (53 degrees) needs nothing.
  fab::OrientOptions steep;
  steep.support.overhangDegrees = 60;
  fab::chooseOrientation(w, Eigen::Matrix3d::Identity(), Vector3d(100, 100, 100), est, steep,
                         nullptr, &all);
  EXPECT_EQ(candidate(all, "+x").support.area, 0);
  EXPECT_EQ(o.support.area, 0);
}

}  // namespace
