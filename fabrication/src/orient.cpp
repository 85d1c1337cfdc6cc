#include <polyfab/fabrication/fit.h>
#include <polyfab/fabrication/orient.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "hull_points.h"

namespace polyfab::fabrication {

namespace {

// Turn the piece so @a down points to -z, then about z for a fitting footprint, then rest it on
// the bed with the footprint's low corner at (clearance, clearance).
Orientation poseFor(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& down,
                    const Eigen::Vector3d& usable, const OrientOptions& options) {
  Orientation o;
  o.down = down.normalized();
  const Eigen::Matrix3d tilt =
      Eigen::Quaterniond::FromTwoVectors(o.down, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector2d> flat;
  for (const auto& p : points) {
    const Eigen::Vector3d q = tilt * p;
    flat.emplace_back(q.x(), q.y());
  }
  const std::vector<Eigen::Vector2d> hull = convexHull2d(flat);
  std::vector<double> angles;
  for (std::size_t i = 0; hull.size() >= 3 && i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    angles.push_back(std::atan2(e.y(), e.x()));
  }
  for (int s = 0; s < std::max(options.angleSamples, 1); ++s)
    angles.push_back(M_PI / 2 * s / std::max(options.angleSamples, 1));
  // Least-area footprint that fits (turned so its long side lies along the bed's long side),
  // else the least-area one.
  const bool xLong = usable.x() >= usable.y();
  double bestArea = INFINITY, bestTurn = 0;
  bool bestFits = false;
  for (double a : angles) {
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const auto& h : hull) {
      const Eigen::Vector2d r(c * h.x() - s * h.y(), s * h.x() + c * h.y());
      lo = lo.cwiseMin(r);
      hi = hi.cwiseMax(r);
    }
    Eigen::Vector2d size = hi - lo;
    double turn = a;
    if ((size.x() < size.y()) == xLong) {
      turn += M_PI / 2;
      size = Eigen::Vector2d(size.y(), size.x());
    }
    const bool fits = size.x() <= usable.x() * (1 + 1e-12) && size.y() <= usable.y() * (1 + 1e-12);
    const double area = size.prod();
    if ((fits && !bestFits) || (fits == bestFits && area < bestArea * (1 - 1e-12))) {
      bestFits = fits;
      bestArea = area;
      bestTurn = turn;
    }
  }
  o.pose.rotation = Eigen::AngleAxisd(bestTurn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = o.pose.rotation * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  o.pose.translation = Eigen::Vector3d(options.clearance, options.clearance, 0) - lo;
  o.size = hi - lo;
  o.fits = (o.size.array() <= usable.array() * (1 + 1e-12)).all();
  return o;
}

// The pose that puts box axis permutation[i] along printer axis i (one axis negated if needed
// to make it a rotation), optionally turned upside down about x.
Orientation boxPose(const std::vector<Eigen::Vector3d>& points, const BoxSearch& box, bool flip,
                    const Eigen::Vector3d& usable, const OrientOptions& options) {
  Orientation o;
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) r.row(i) = box.fitting.axes.col(box.permutation[i]).transpose();
  if (r.determinant() < 0) r.row(0) = -r.row(0);
  if (flip) {
    r.row(1) = -r.row(1);
    r.row(2) = -r.row(2);
  }
  o.pose.rotation = r;
  o.down = -r.row(2).transpose();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = r * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  o.pose.translation = Eigen::Vector3d(options.clearance, options.clearance, 0) - lo;
  o.size = hi - lo;
  o.fits = (o.size.array() <= usable.array() * (1 + 1e-12)).all();
  o.base = flip ? "box-flipped" : "box";
  return o;
}

// Less support volume, then area, then a lower piece (steadier, fewer layers).
bool lessSupport(const Orientation& a, const Orientation& b) {
  const auto less = [](double x, double y) { return x < y - 1e-9 * (1 + std::abs(y)); };
  if (less(a.support.volume, b.support.volume)) return true;
  if (less(b.support.volume, a.support.volume)) return false;
  if (less(a.support.area, b.support.area)) return true;
  if (less(b.support.area, a.support.area)) return false;
  return less(a.size.z(), b.size.z());
}

}  // namespace

Orientation chooseOrientation(const PieceSoup& soup, const Eigen::Matrix3d& frame,
                              const Eigen::Vector3d& usable, const SupportEstimator& estimator,
                              const OrientOptions& options, const BoxSearch* box,
                              std::vector<Orientation>* candidates,
                              const std::vector<Eigen::Vector3d>* hullIn) {
  std::vector<Orientation> all;
  // Poses need only the hull's vertices (same boxes, same footprints).
  const std::vector<Eigen::Vector3d> hull = hullIn ? *hullIn : detail::hullCandidates(soup.points);
  // Interfaces: the area-weighted mean outward normal of the faces shared with each neighbour.
  std::map<int, Eigen::Vector3d> normals;
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    if (soup.neighbours[t] < 0) continue;
    const auto& f = soup.triangles[t];
    const Eigen::Vector3d n =
        (soup.points[f[1]] - soup.points[f[0]]).cross(soup.points[f[2]] - soup.points[f[0]]);
    auto [it, added] = normals.emplace(soup.neighbours[t], Eigen::Vector3d::Zero());
    it->second += n;
  }
  for (const auto& [neighbour, n] : normals) {
    if (n.norm() == 0) continue;
    all.push_back(poseFor(hull, n, usable, options));
    all.back().base = "interface:" + std::to_string(neighbour);
  }
  const char* axisNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d d = frame.col(k / 2) * (k % 2 ? -1.0 : 1.0);
    all.push_back(poseFor(hull, d, usable, options));  // "-z": the frame's -z side down
    all.back().base = axisNames[k];
  }
  // As modelled (the assembled z up), turned about z only: what a user would print by default.
  all.push_back(poseFor(hull, -Eigen::Vector3d::UnitZ(), usable, options));
  all.back().base = "assembled";
  if (box && box->fits)
    for (bool flip : {false, true}) all.push_back(boxPose(hull, *box, flip, usable, options));
  bool anyFits = false;
  for (const auto& o : all) anyFits = anyFits || o.fits;
  // The support of the candidates the choice looks at (those that fit, if any do), or of every
  // one when they are all asked for; each pose on its own (any thread: a plan often has fewer
  // pieces than threads).
  const SupportScene scene(estimator, soup.points, soup.triangles);
  tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
    Orientation& o = all[i];
    if (candidates || o.fits || !anyFits) o.support = scene.estimate(o.pose, options.support);
  });
  std::size_t best = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (anyFits && !all[i].fits) continue;
    if ((anyFits && !all[best].fits) || lessSupport(all[i], all[best])) best = i;
  }
  Orientation chosen = all.empty() ? Orientation{} : all[best];
  if (candidates) *candidates = std::move(all);
  return chosen;
}

}  // namespace polyfab::fabrication
