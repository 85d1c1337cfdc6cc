#pragma once
/// @file voxel_polycube.h
/// @brief The polycube of a bare closed mesh: a union of lattice cells, each in when at least
///        half of it is inside the model, in a frame aligned with the model.

#include <polyfab/io/mesh.h>
#include <polyfab/vdbcore/lattice.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace polyfab::vdbcore {

/// @brief How the model is turned before the cells are laid.
enum class Align {
  Auto,  ///< frame of the smallest bounding box found (principal axes refined by rotations)
  None   ///< the model's own axes
};

/// @throw InputError for anything but "auto", "none".
Align alignFromString(const std::string& name);
const char* toString(Align align);

/// @brief Options of buildVoxelPolycube().
struct VoxelOptions {
  /// Cells along the longest side of the (aligned) bounding box; used when cellSize is 0.
  int cells = 12;
  /// Cell edge length in model units; 0 = from @c cells.
  double cellSize = 0;
  Align align = Align::Auto;
  /// Largest number of cells accepted (the grid is refused before any allocation above it).
  std::size_t maxCells = 64u << 20;
  Progress progress;
};

/// @brief A rigid frame with a cell size: lattice = (rotation * model - origin) / cellSize.
struct VoxelFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< proper rotation (det +1)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        ///< lattice 0 in the rotated frame
  double cellSize = 1;

  Eigen::Vector3d toLattice(const Eigen::Vector3d& p) const {
    return (rotation * p - origin) / cellSize;
  }
  Eigen::Vector3d toModel(const Eigen::Vector3d& l) const {
    return rotation.transpose() * (l * cellSize + origin);
  }
};

/// @brief The voxel polycube and how it was made.
struct VoxelPolycube {
  VoxelFrame frame;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< unit cells per axis, lattice [0, dims)
  /// Per unit cell (index (k * dims.y + j) * dims.x + i): 1 when in the polycube.
  std::vector<std::uint8_t> cells;
  /// Per unit cell: estimated fraction of its volume inside the model.
  std::vector<float> fraction;
  /// The cells as a Lattice (compressed on the planes where the cell set changes), ready for
  /// sweep::decompose().
  Lattice lattice;
  std::size_t cellCount = 0;   ///< cells in the polycube after cleaning
  std::size_t halfInside = 0;  ///< cells at least half inside, before cleaning
  std::size_t filled = 0;      ///< cells added by cleaning (cavities, one-cell holes, fans)
  std::size_t removed = 0;     ///< cells dropped by cleaning (corner/edge contacts, specks)
  int components = 0;          ///< face-connected components kept
  bool aligned = false;        ///< frame differs from the model's axes
  double boxVolumeGain = 1;    ///< model-axes bounding box volume / aligned box volume
  std::vector<std::string> warnings;

  std::size_t cellIndex(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims[1]) + std::size_t(j)) * std::size_t(dims[0]) +
           std::size_t(i);
  }
};

/// @brief The frame buildVoxelPolycube() uses: rotation from @a align, cell size from the options,
///        the cell grid centred on the model's box and nudged so that no model vertex lies on a
///        lattice plane (so that every cut crosses the surface transversally at vertices).
VoxelFrame voxelFrame(const io::TriMesh& model, const VoxelOptions& options,
                      Eigen::Vector3i* dims = nullptr);

/// @brief Build the voxel polycube of a closed surface.
///
/// The model is turned into the frame (voxelFrame()) and each cell's inside fraction measured by
/// 8 x 8 columns along z: the inside length of each column in the cell, from the surface's exact
/// winding number along it (which triangles a column crosses is decided in integers, so a column
/// through an edge or a vertex crosses exactly one triangle). A cell is in when at least half of
/// it is inside. (An OpenVDB level set, tools::meshToLevelSet at cellSize / 8, gives the same
/// fractions to sampling error and is the tests' twin; at a million triangles it is 25-40x slower,
/// as it computes a distance per voxel near every triangle where only the sign is needed.)
/// The cell set is then cleaned until
/// stable: cavities and one-cell holes (an empty cell with cells on both sides along two axes) are
/// filled; every lattice vertex is made well-composed (the in-cells and the out-cells of its 2x2x2
/// block are each face-connected, which makes the union's boundary a closed 2-manifold): a
/// disconnected in-part is dropped, a disconnected out-part filled, the cell with the least volume
/// error first; only the largest face-connected components are kept, one per outer shell of the
/// model.
/// @param model a closed outward surface (see checkClosedSurface())
/// @throw InputError for a bad option, a grid above maxCells, or a model thinner than a cell
///        everywhere (no cell at least half inside); Cancelled on request.
VoxelPolycube buildVoxelPolycube(const io::TriMesh& model, const VoxelOptions& options = {});

/// @brief Options of repairSurface().
struct RepairOptions {
  /// Level-set voxel in model units; 0 = longest bounding-box side / 256.
  double voxelSize = 0;
  /// volumeToMesh adaptivity in [0, 1] (0 = uniform, larger = fewer triangles on flat parts).
  double adaptivity = 0.1;
};

/// @brief What repairSurface() made.
struct RepairReport {
  double voxelSize = 0;
  /// Symmetric Hausdorff distance estimate between the input and the rebuilt surface (model
  /// units): the largest level-set distance of either surface's vertices to the other surface.
  double hausdorff = 0;
  std::size_t triangles = 0;
};

/// @brief Rebuild a closed, manifold, outward surface from a possibly broken one (holes, flipped
///        or non-manifold faces, self-intersections) through an OpenVDB level set
///        (tools::meshToLevelSet, then tools::volumeToMesh at the zero isovalue).
/// @throw InputError for an empty mesh or one with no inside at that voxel size.
io::TriMesh repairSurface(const io::TriMesh& mesh, const RepairOptions& options = {},
                          RepairReport* report = nullptr);

}  // namespace polyfab::vdbcore
