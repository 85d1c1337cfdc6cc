#pragma once
/// @file orient.h
/// @brief Print orientation of a piece: which face goes on the bed, and the support it then needs.

#include <polyfab/fabrication/fit.h>
#include <polyfab/fabrication/soup.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace polyfab::fabrication {

/// @brief Rigid motion from the assembled (scaled, mm) position to the print pose:
///        p_print = rotation * p + translation.
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

/// @brief Options of the support estimate.
struct SupportOptions {
  /// A downward face needs support when its overhang angle (between the face and the vertical:
  /// 0 for a wall, 90 for a ceiling) exceeds this, i.e. when -n.z > sin(overhang).
  double overhangDegrees = 45;
  /// Faces whose three vertices are within this height (mm) of the bed rest on it.
  double bedTolerance = 0.2;
};

/// @brief Support a posed piece needs.
struct Support {
  double area = 0;    ///< mm^2: total area of the faces needing support
  double volume = 0;  ///< mm^3: per face, its area projected on the bed x the free height below
  std::size_t faces = 0;
};

/// @brief Owns the Embree device the support rays use (RAII); one per plan.
class SupportEstimator {
 public:
  SupportEstimator();
  ~SupportEstimator();
  SupportEstimator(const SupportEstimator&) = delete;
  SupportEstimator& operator=(const SupportEstimator&) = delete;

  /// @brief Support of a surface in print pose (resting on z = 0); see SupportScene.
  Support estimate(const std::vector<Eigen::Vector3d>& posed,
                   const std::vector<std::array<int, 3>>& triangles,
                   const SupportOptions& options) const;

  struct Impl;
  const Impl& impl() const { return *mImpl; }

 private:
  std::unique_ptr<Impl> mImpl;
};

/// @brief One piece's surface in an Embree scene, built once and asked for the support of any
///        pose: the free height below a face needing support is the distance, from its
///        centroid straight down in the pose, to the piece itself (a ray) or else to the bed.
class SupportScene {
 public:
  /// @throw GeometryError on an Embree failure.
  SupportScene(const SupportEstimator& estimator, const std::vector<Eigen::Vector3d>& points,
               const std::vector<std::array<int, 3>>& triangles);
  ~SupportScene();
  SupportScene(const SupportScene&) = delete;
  SupportScene& operator=(const SupportScene&) = delete;
  Support estimate(const Pose& pose, const SupportOptions& options) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

/// @brief One candidate orientation.
struct Orientation {
  /// "interface:N" (cut face to cluster N down), "+x" ... "-z" (frame axis), "assembled" (the
  /// model's own z up) or "box" / "box-flipped" (the fitting box's pose)
  std::string base;
  Eigen::Vector3d down = Eigen::Vector3d::Zero();  ///< the assembled direction that points down
  Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< posed bounding box, mm
  bool fits = false;                               ///< size inside the usable volume
  Support support;
};

/// @brief Options of chooseOrientation().
struct OrientOptions {
  SupportOptions support;
  int angleSamples = 90;  ///< turns about z tried when the least-area footprint does not fit
  double clearance = 1;   ///< the pose puts the footprint's low corner at (clearance, clearance)
};

/// @brief Candidates, then the choice: among those that fit, least support volume, then area,
///        then height, then candidate order; when none fits, the same over all of them.
///
/// For each candidate the piece is turned so that @c down points to -z, then about z so that its
/// footprint is the least-area rectangle that fits (rotating calipers on the footprint hull, then
/// even angles), its long side along the bed's long side; it rests on z = 0.
/// @param soup the piece, points in mm (assembled position)
/// @param frame the piece's lattice frame (latticeFrame()), giving the 6 axis candidates
/// @param usable the printer box less clearance (usableVolume())
/// @param box when not null and fitting: two more candidates, "box" and "box-flipped", the
///        fitting oriented box's own pose in its permutation (so a piece that fits gets a pose
///        that fits) and upside down
/// @param candidates when not null, receives every candidate, each with its support (without
///        it, the support of a candidate that does not fit is only estimated when none fits)
/// @param hull when not null, points whose convex hull is the soup's (poses use only these);
///        else computed
Orientation chooseOrientation(const PieceSoup& soup, const Eigen::Matrix3d& frame,
                              const Eigen::Vector3d& usable, const SupportEstimator& estimator,
                              const OrientOptions& options = {}, const BoxSearch* box = nullptr,
                              std::vector<Orientation>* candidates = nullptr,
                              const std::vector<Eigen::Vector3d>* hull = nullptr);

}  // namespace polyfab::fabrication
