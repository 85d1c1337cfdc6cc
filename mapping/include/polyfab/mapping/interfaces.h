#pragma once
/// @file interfaces.h
/// @brief Positions of the vertices inside the polycube for surface pairs: a harmonic extension
///        over the interface graph, and the projection of interface patches onto fitted planes.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace polyfab::mapping {

/// @brief What harmonicExtension() did.
struct HarmonicStats {
  std::size_t unknowns = 0;
  std::size_t edges = 0;
  std::size_t isolatedComponents = 0;  ///< free components with no fixed vertex (kept at guess)
};

/// @brief Harmonic extension on a graph with uniform weights: every free vertex becomes the mean
///        of its neighbours; fixed vertices are Dirichlet values.
///
/// Solves the graph Laplacian of the free vertices (Eigen SimplicialLDLT, 3 right-hand sides).
/// A connected set of free vertices with no fixed vertex has no harmonic answer; it keeps its
/// input values (the warm start).
/// @param edges undirected edges (duplicates and both directions allowed)
/// @param fixed per vertex: nonzero = Dirichlet
/// @param values per vertex: fixed values in, free values in (guess) and out
/// @throw GeometryError when the factorization fails.
HarmonicStats harmonicExtension(const std::vector<std::array<int, 2>>& edges,
                                const std::vector<std::uint8_t>& fixed,
                                std::vector<Eigen::Vector3d>& values);

/// @brief Least-squares plane of a point set: centroid and unit normal (smallest eigenvector of
///        the covariance). The normal is zero for fewer than 3 points or a degenerate set.
struct FittedPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  bool valid() const { return normal.squaredNorm() > 0; }
  Eigen::Vector3d project(const Eigen::Vector3d& p) const {
    return p - normal * normal.dot(p - centroid);
  }
};
FittedPlane fitPlane(const std::vector<Eigen::Vector3d>& points);

/// @brief Flatten interface patches.
///
/// Rule: each patch gets a least-squares plane through all its vertices. A vertex that is not
/// @a pinned and belongs to exactly one patch is projected onto that plane; a vertex shared by
/// exactly two patches whose planes meet at more than 10 degrees is projected onto their line of
/// intersection; every other vertex (pinned = on the skin, shared by 3+ patches, or two nearly
/// parallel patches) stays where it is.
/// @param patchVertices per patch, the ids of its vertices (any order, duplicates allowed)
/// @param pinned per vertex: nonzero = never moves
/// @param positions per vertex, updated
void planarizePatches(const std::vector<std::vector<int>>& patchVertices,
                      const std::vector<std::uint8_t>& pinned,
                      std::vector<Eigen::Vector3d>& positions);

}  // namespace polyfab::mapping
