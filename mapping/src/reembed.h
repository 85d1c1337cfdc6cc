#pragma once
/// @file reembed.h
/// @brief Re-embed the folded parts of a snapped polycube's surface (private to the mapping
/// module).
///
/// Snapping straightens every chart onto its plane and every polycube edge onto its line; where
/// the input polycube was folded (or snapping pulled a vertex across a corner) whole fans turn
/// over, and a vertex-by-vertex repair (untangle.h) cannot undo them when the fold is pinned by
/// polycube corners. This pass rebuilds them wholesale, in place, before that repair:
///
///  - an edge chain (the mesh edges along one polycube edge, corner to corner) whose vertices do
///    not run strictly from one corner to the other is re-spaced along its line, in the window
///    around each disorder, proportionally to the model's own edge lengths;
///  - a chart (the connected triangles of one plane) with triangles facing the wrong way is
///    re-embedded around them by Tutte's barycentric map: the chart-interior vertices of a patch
///    of triangles around the turned ones go to the average of their neighbours with the patch
///    border held, the patch growing ring by ring (up to the whole chart) until no triangle of it
///    is turned; the smallest patch that works is kept, and a chart that no patch repairs keeps
///    the patch leaving the fewest turned triangles, if that is fewer than before.
///
/// Only coordinates within a vertex's planes change (edge vertices along their line, chart
/// vertices within their plane), so the planes, the chains and the lattice cells stay as they
/// were. Serial and deterministic.

#include <polyfab/vdbcore/pair.h>
#include <polyfab/vdbcore/snap.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace polyfab::mapping::detail {

struct ReembedStats {
  std::size_t chains = 0;   ///< edge chains re-spaced
  std::size_t patches = 0;  ///< chart patches re-embedded
};

/// @brief Re-embed folded edge chains and charts of @a points (the snapped polycube's, lattice
/// coordinates) in place.
ReembedStats reembedFolds(const vdbcore::MeshPair& pair, const vdbcore::SnappedPolycube& polycube,
                          std::vector<Eigen::Vector3d>& points);

}  // namespace polyfab::mapping::detail
