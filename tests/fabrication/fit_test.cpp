// Fit, boxes and printers on shapes whose answer is known by hand.
#include <gtest/gtest.h>
#include <polyfab/fabrication/fit.h>
#include <polyfab/fabrication/printer.h>
#include <polyfab/io/error.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace {

using Eigen::Vector3d;
namespace fab = polyfab::fabrication;

std::vector<Vector3d> boxCorners(const Vector3d& size) {
  std::vector<Vector3d> p;
  for (int v = 0; v < 8; ++v)
    p.emplace_back((v & 1) * size.x(), ((v >> 1) & 1) * size.y(), ((v >> 2) & 1) * size.z());
  return p;
}

std::vector<Vector3d> transformed(std::vector<Vector3d> p, const Eigen::Matrix3d& r,
                                  const Vector3d& t) {
  for (auto& q : p) q = r * q + t;
  return p;
}

TEST(Printer, PresetsAndSizes) {
  EXPECT_EQ(fab::parsePrinter("prusa-mk4").size, Vector3d(250, 210, 220));
  EXPECT_EQ(fab::parsePrinter("prusa-mini").size, Vector3d(180, 180, 180));
  EXPECT_EQ(fab::parsePrinter("bambu-x1").size, Vector3d(256, 256, 256));
  EXPECT_EQ(fab::parsePrinter("ender3").size, Vector3d(220, 220, 250));
  EXPECT_EQ(fab::parsePrinter("voron-350").size, Vector3d(350, 350, 340));
  EXPECT_EQ(fab::parsePrinter("250x210.5X220").size, Vector3d(250, 210.5, 220));
  for (const char* bad : {"", "250x210", "250x210x", "ax2x3", "1x2x3x4", "0x1x1", "-1x2x3",
                          "1e999x1x1", "prusa", "10x10x10mm"}) {
    try {
      fab::parsePrinter(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const polyfab::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--printer"), std::string::npos) << e.what();
    }
  }
}

TEST(Printer, UnitsModelSizeAndClearance) {
  EXPECT_EQ(fab::unitScale("mm"), 1);
  EXPECT_EQ(fab::unitScale("cm"), 10);
  EXPECT_EQ(fab::unitScale("m"), 1000);
  EXPECT_EQ(fab::unitScale("in"), 25.4);
  EXPECT_THROW(fab::unitScale("ft"), polyfab::InputError);
  const std::vector<Vector3d> pts{Vector3d(0, 0, 0), Vector3d(2, 5, 1)};
  fab::ModelScale s;
  s.modelSize = 300;
  EXPECT_DOUBLE_EQ(fab::millimetresPerUnit(pts, s), 60);
  s.modelSize = -1;
  EXPECT_THROW(fab::millimetresPerUnit(pts, s), polyfab::InputError);
  s.modelSize = 10;
  EXPECT_THROW(fab::millimetresPerUnit({Vector3d(1, 1, 1)}, s), polyfab::InputError);
  const fab::Printer p = fab::parsePrinter("100x50x40");
  EXPECT_EQ(fab::usableVolume(p, 1), Vector3d(98, 48, 39));
  EXPECT_THROW(fab::usableVolume(p, 25), polyfab::InputError);
  EXPECT_THROW(fab::usableVolume(p, -1), polyfab::InputError);
}

TEST(Fit, PermutationsOfTheBox) {
  std::array<int, 3> perm;
  EXPECT_TRUE(fab::fitsIn(Vector3d(30, 10, 20), Vector3d(10, 20, 30), &perm));
  EXPECT_EQ(perm, (std::array<int, 3>{1, 2, 0}));
  EXPECT_FALSE(fab::fitsIn(Vector3d(31, 10, 20), Vector3d(10, 20, 30)));
  EXPECT_FALSE(fab::fitsIn(Vector3d(11, 11, 11), Vector3d(10, 20, 30)));
}

TEST(Fit, RotatedBoxHasItsOwnVolume) {
  // A 40 x 20 x 10 box turned by 30 degrees about z then 20 about x: its box is exact.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(20 * M_PI / 180, Vector3d::UnitX()) *
                             Eigen::AngleAxisd(30 * M_PI / 180, Vector3d::UnitZ()))
                                .toRotationMatrix();
  const auto pts = transformed(boxCorners(Vector3d(40, 20, 10)), r, Vector3d(5, -3, 7));
  // Frame given exactly (what the lattice frame is for an undistorted cuboid).
  const fab::BoxSearch s = fab::searchBoxes(pts, r, Vector3d(45, 45, 45));
  EXPECT_NEAR(s.smallest.volume(), 8000, 1e-6);
  EXPECT_TRUE(s.fits);
  // The axis-aligned box of the same points is much larger and would not fit 41 x 21 x 11.
  EXPECT_TRUE(fab::searchBoxes(pts, r, Vector3d(41, 21, 11)).fits);
  EXPECT_FALSE(
      fab::fitsIn(fab::boxInFrame(pts, Eigen::Matrix3d::Identity()).size(), Vector3d(41, 21, 11)));
  // With a wrong frame (identity), the principal axes and calipers still find it.
  EXPECT_NEAR(
      fab::searchBoxes(pts, Eigen::Matrix3d::Identity(), Vector3d(45, 45, 45)).smallest.volume(),
      8000, 1e-6);
}

TEST(Fit, WedgeBoxByHand) {
  // Right triangle legs 30 (x) and 40 (y), extruded 10 along z: every least rectangle of the
  // triangle has area 30 * 40 (legs, or hypotenuse 50 x height 24), so the box volume is 12000.
  std::vector<Vector3d> pts;
  for (double z : {0.0, 10.0})
    for (const Vector3d& p : {Vector3d(0, 0, z), Vector3d(30, 0, z), Vector3d(0, 40, z)})
      pts.push_back(p);
  const fab::BoxSearch s =
      fab::searchBoxes(pts, Eigen::Matrix3d::Identity(), Vector3d(100, 100, 100));
  EXPECT_NEAR(s.smallest.volume(), 12000, 1e-6);
  // It fits a 50 x 24 x 10 slot only along its hypotenuse.
  const fab::BoxSearch slot =
      fab::searchBoxes(pts, Eigen::Matrix3d::Identity(), Vector3d(50, 24, 10));
  ASSERT_TRUE(slot.fits);
  EXPECT_NEAR(slot.fitting.size().maxCoeff(), 50, 1e-9);
  EXPECT_FALSE(fab::searchBoxes(pts, Eigen::Matrix3d::Identity(), Vector3d(49, 24, 10)).fits);
}

TEST(Fit, ConvexHull2dDropsInnerAndCollinearPoints) {
  const auto h = fab::convexHull2d({{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(h.size(), 4u);
}

// The hull's vertices by brute force: the ends of the directed edges (a, b) with every point on
// their left or on the segment itself (exact on small integers).
std::vector<Eigen::Vector2d> bruteHull(const std::vector<Eigen::Vector2d>& p) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& a : p)
    for (const auto& b : p) {
      if (a == b) continue;
      bool edge = true;
      for (const auto& q : p) {
        const double c = (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
        const bool onSegment = c == 0 && (q - a).dot(q - b) <= 0;
        if (c < 0 || (c == 0 && !onSegment)) edge = false;
      }
      if (edge) out.push_back(a);
    }
  const auto less = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
    return x.x() < y.x() || (x.x() == y.x() && x.y() < y.y());
  };
  std::sort(out.begin(), out.end(), less);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TEST(Fit, ConvexHull2dMatchesBruteForceOnIntegerClouds) {
  // Small integer coordinates (exact crosses): many ties among the extremes, collinear points on
  // the edges and duplicates, in sets large enough for the Akl-Toussaint step (16 points on).
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + int(rng() % 120), range = 2 + int(rng() % 12);
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i < n; ++i)
      p.emplace_back(double(int(rng() % range)), double(int(rng() % range)) - 3);
    std::vector<Eigen::Vector2d> hull = fab::convexHull2d(p);
    for (std::size_t i = 0; hull.size() >= 3 && i < hull.size(); ++i) {  // counter-clockwise
      const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()],
                            c = hull[(i + 2) % hull.size()];
      EXPECT_GT((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0) << trial;
    }
    const auto less = [](const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
      return x.x() < y.x() || (x.x() == y.x() && x.y() < y.y());
    };
    std::sort(hull.begin(), hull.end(), less);
    const std::vector<Eigen::Vector2d> expected = bruteHull(p);
    if (expected.size() >= 3) {
      EXPECT_EQ(hull, expected) << trial << " n " << n;
    }
  }
}

}  // namespace
