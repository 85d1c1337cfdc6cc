#pragma once
/// @file interlock.h
/// @brief Whether a cluster of cuboids can be taken out of the rest of the decomposition: the
///        "not interlocked" rule of free merges.
///
/// The rule: a set of cuboids is removable when it can be translated to infinity along at least
/// one of the six lattice directions (+x, -x, +y, -y, +z, -z) without passing through any other
/// cuboid of the decomposition (the rest of the model, held as one rigid body). On the lattice
/// that is: along +x, no lattice row (fixed y, z) holds a cell of the rest beyond (at a larger
/// x than) a cell of the set; likewise for the other directions. A set that is removable can be
/// the last piece put in (or the first taken out) of an assembly of the others; a set that is
/// not is interlocked with its surroundings (a dovetail, a hook, or a piece enclosed by the rest).

#include <polyfab/sweep/decomposition.h>

#include <array>
#include <cstdint>
#include <vector>

namespace polyfab::fabrication {

/// @brief Answers removability queries on one decomposition (precomputed lattice rows).
class Removability {
 public:
  /// @param decomposition kept by reference: it must outlive this object
  explicit Removability(const sweep::Decomposition& decomposition);

  /// @brief Bit 2a is set when @a cuboids (ids) can move along +axis a, bit 2a + 1 along -axis a.
  std::uint8_t freeDirections(const std::vector<int>& cuboids) const;

  /// @brief freeDirections() != 0.
  bool removable(const std::vector<int>& cuboids) const { return freeDirections(cuboids) != 0; }

 private:
  struct Run {
    int from = 0, to = 0;  ///< lattice coordinate range along the row's axis, [from, to)
    int cuboid = 0;
  };
  /// The rows along one axis, on the grid of the cuboids' own bounds in the two other axes (a
  /// row is then a bundle of lattice rows that meet the same cuboids).
  struct Rows {
    std::vector<int> u, v;               ///< sorted distinct bounds along the other two axes
    std::vector<std::vector<Run>> runs;  ///< per (u slab, v slab): runs sorted by from
  };
  const sweep::Decomposition& mD;
  std::array<Rows, 3> mRows;
};

}  // namespace polyfab::fabrication
