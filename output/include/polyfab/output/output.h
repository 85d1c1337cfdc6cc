#pragma once
/// @file output.h
/// @brief Write mapped pieces: one file per piece, the assembly and an exploded view.

#include <polyfab/mapping/pieces.h>
#include <polyfab/vdbcore/lattice.h>

#include <filesystem>
#include <string>
#include <vector>

namespace polyfab::output {

/// @brief Format of the per-piece files. ThreeMf (triangles, lib3mf) is written by the facade
///        (polyfab::writeOutputs(), through fabrication/threemf.h): writePieces() leaves its
///        per-piece files out.
enum class OutputFormat { Obj, Stl, Ply, ThreeMf };

/// @brief "obj", "stl", "ply" or "3mf".
const char* toString(OutputFormat format);
/// @throw InputError for anything but "obj", "stl", "ply", "3mf" (case-insensitive).
OutputFormat outputFormatFromString(const std::string& name);

/// @brief Options of writePieces().
struct OutputOptions {
  OutputFormat format = OutputFormat::Obj;  ///< of the per-piece files
  /// exploded.obj moves every piece by explode * (piece centre - model centre), both the centres
  /// of bounding boxes. Default 0.3.
  double explode = 0.3;
  bool perPiece = true;  ///< write piece_NNN.<format> (not for ThreeMf, see OutputFormat)
  /// Called after each file is written (fraction, file name); false cancels (nothing is kept).
  polyfab::Progress progress;
};

/// @brief "piece_NNN", NNN zero-padded to 3 digits or more (the OBJ group name of a piece).
std::string pieceName(int id);

/// @brief Name of piece @a id's file: piece_NNN.<format>, NNN zero-padded to 3 digits or more.
std::string pieceFileName(int id, OutputFormat format);

/// @brief Whether @a name is a piece file's name: piece_NNN.<format> of any format.
bool isPieceFileName(const std::string& name);

/// @brief Whether @a name is one of the output folder's own entries (the layout's names, piece
///        files, the print folder): what an earlier run may have left that this run replaces.
bool isOutputName(const std::string& name);

/// @brief Stable colour of piece @a id (golden-ratio hues), RGB in [0,1].
Eigen::Vector3f pieceColor(int id);

/// @brief Write piece_NNN.<format> (quads kept for OBJ / PLY, triangles for STL; exact pieces'
///        triangles after their quads), pieces.obj (one
///        `g piece_NNN` group and colour per piece) and exploded.obj into @a outdir. Faces are
///        flipped when Pieces::mirrored.
///
/// Atomic as a whole (io::OutputFolder): the files go to a staging folder beside @a outdir
/// and are moved in only when all are complete; a new @a outdir is created by renaming the
/// staging folder in one step. The parent of @a outdir must exist.
/// @return the names of the files written (with the writers' side files, e.g. .mtl), sorted.
/// @throw IoError naming the path that failed; Cancelled when the progress callback says stop.
///        In both cases nothing new remains in @a outdir.
std::vector<std::string> writePieces(const std::filesystem::path& outdir,
                                     const mapping::Pieces& pieces,
                                     const OutputOptions& options = {});

}  // namespace polyfab::output
