#pragma once
/// @file plan.h
/// @brief The print plan of a decomposition: merged pieces that fit the printer, their print
///        orientation and support, build plates, an assembly order, and the report's JSON.

#include <polyfab/fabrication/fit.h>
#include <polyfab/fabrication/merge.h>
#include <polyfab/fabrication/orient.h>
#include <polyfab/fabrication/printer.h>
#include <polyfab/fabrication/soup.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/sweep/decomposition.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace polyfab::fabrication {

/// @brief How pieces may be merged.
enum class MergeMode {
  None,  ///< keep the pieces (slivers are still merged)
  Box,   ///< every merged piece is a box on the lattice
  Free   ///< any connected set of pieces that fits and is not interlocked (interlock.h)
};
const char* toString(MergeMode mode);
/// @throw InputError for anything but "none", "box", "free".
MergeMode mergeModeFromString(const std::string& name);

/// @brief Options of makePlan().
struct PlanOptions {
  Printer printer = {"prusa-mk4", Eigen::Vector3d(250, 210, 220)};
  ModelScale scale;      ///< model units or model size
  double clearance = 1;  ///< mm free around every piece (sides, top) and between pieces
  MergeMode merge = MergeMode::Free;
  double minThickness = 3;  ///< mm: thinner pieces (along a cuboid-frame axis) are merged
  SupportOptions support;   ///< overhang angle, bed tolerance
  MergeOptions search;      ///< exact-search limits (capacity is set from the printer)
  BoxSearchOptions boxes;   ///< rotations tried by the fit test
  /// Free merges of more pieces than this (after the slivers) search over coarser nodes: the
  /// pieces agglomerated first into parts that fit a sixth of the printer along every side.
  /// Each union test reads its members' hull points, so the search's time grows faster than the
  /// count (a bare mesh of 3,221 pieces: 11 s of plan with coarse nodes, 19 s without).
  std::size_t coarsenAbove = 256;
};

/// @brief The print plan as a user asks for it: the text and numbers the CLI's flags and the
///        Python keywords give (their defaults are these).
struct PrintRequest {
  std::string printer;  ///< "WxDxH" in mm or a preset name; empty: no plan
  std::string units = "mm";
  double modelSize = 0;  ///< mm, the model's longest side; 0: use units
  double clearance = 1;
  std::string merge = "free";
  double minThickness = 3;
  double overhang = 45;
};

/// @brief The plan's options for a request (nullopt without a printer), validated: an unknown
///        printer, unit or merge mode, a negative model size or a clearance that leaves no room
///        is an InputError naming it.
std::optional<PlanOptions> planOptions(const PrintRequest& request);

/// @brief One piece of the plan (a cluster of the input pieces).
struct PlannedPiece {
  int id = 0;
  std::vector<int> sources;  ///< ids of the input pieces merged into this one
  std::vector<int> cuboids;  ///< their cuboids, sorted
  double volume = 0;         ///< mm^3
  OrientedBox box;           ///< least-volume fitting box (mm, assembled frame), else least volume
  bool fits = false;         ///< some orientation fits the usable volume
  double thickness = 0;      ///< mm: least extent along the cluster's lattice frame
  bool sliver = false;       ///< thinner than PlanOptions::minThickness (could not be merged)
  /// Free merges of several pieces: the lattice directions it can be taken out of the rest
  /// along (Removability::freeDirections() bits); 0x3f (not checked) otherwise.
  std::uint8_t freeDirections = 0x3f;
  Orientation orientation;  ///< chosen print orientation; pose includes the plate position
  int plate = 0;
  PieceSoup mesh;  ///< assembled position, mm; neighbours are plan piece ids
};

/// @brief A step of the assembly: a piece and the interfaces it shares with earlier pieces.
struct AssemblyStep {
  int piece = 0;
  std::vector<std::pair<int, double>> touches;  ///< (earlier piece, shared area mm^2)
};

/// @brief The whole plan.
struct Plan {
  Printer printer;
  double clearance = 1;
  double millimetresPerUnit = 1;
  Eigen::Vector3d usable = Eigen::Vector3d::Zero();
  MergeMode merge = MergeMode::Free;
  std::size_t piecesBefore = 0;
  int lowerBound = 0;
  std::size_t searchNodes = 0;  ///< nodes the merge search saw (after slivers, coarsening)
  bool exact = false;           ///< the merge optimum is proven (every component searched exactly)
  std::vector<PlannedPiece> pieces;
  int plates = 0;
  std::vector<AssemblyStep> assembly;
  std::vector<int> slivers;    ///< plan pieces that stay thinner than the minimum thickness
  std::vector<int> unfitting;  ///< plan pieces that fit no orientation
  double milliseconds = 0;
  /// Cuboid ids per plan piece: pass as mapPieces()'s pieceCuboids to re-map merged pieces.
  std::vector<std::vector<int>> pieceCuboids() const;
  /// A plan piece's mesh in its print pose (on its plate).
  std::vector<Eigen::Vector3d> posedPoints(int piece) const;
};

/// @brief Plan the print of mapped pieces.
/// @param pieces from mapping::mapPieces() (any grouping of cuboids into pieces)
/// @param decomposition the cuboids the pieces were made of
/// @throw InputError for bad options (printer, units, clearance, thickness, overhang).
Plan makePlan(const mapping::Pieces& pieces, const sweep::Decomposition& decomposition,
              const PlanOptions& options);

/// @brief The report's "print" section.
/// @param timings include the plan's time (false: the same plan gives the same bytes)
nlohmann::ordered_json planJson(const Plan& plan, bool timings = true);

/// @brief Write the plan's 3MF: object piece_NNN per plan piece in its print pose, its build
///        item translated by plate * (printer width + 10 mm) along x (plates side by side).
void writePlan3mf(const Plan& plan, const std::string& path);

/// @brief The plate offset writePlan3mf() uses.
Eigen::Vector3d plateOffset(const Plan& plan, int plate);

/// @brief Write one plate's 3MF: object piece_NNN per plan piece on @a plate, in its print pose
///        at its place on the bed (build items untranslated), so that a slicer takes the file as
///        one job on a bed of the printer's size.
/// @throw InputError when @a plate is not a plate of the plan; IoError when writing fails.
void writePlate3mf(const Plan& plan, int plate, const std::string& path);

}  // namespace polyfab::fabrication
