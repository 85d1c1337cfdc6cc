#pragma once
/// @file mesh_io.h
/// @brief Mesh readers (OBJ, OFF, PLY, MEDIT .mesh, legacy VTK, STL) and writers (OBJ, PLY,
///        binary STL, VTK, MEDIT).

#include <polyfab/io/mesh.h>

#include <array>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace polyfab::io {

/// @brief File formats polyfab reads or writes, chosen by file extension.
enum class MeshFormat { Obj, Off, Ply, Medit, Vtk, Stl };

/// @brief The format for a path's extension (.obj .off .ply .mesh .vtk .stl, case-insensitive).
/// @throw InputError naming the extension and the supported ones.
MeshFormat formatFromPath(const std::filesystem::path& path);

/// @brief Read a mesh; the format comes from the extension and the content must match it.
///
/// Reading is tolerant where the format allows it, and says so in Mesh::warnings: text after a
/// complete dataset (VTK, after MEDIT's `End`, after STL's `endsolid`, after the last element of
/// OFF and PLY), unknown OBJ statements, PLY elements and properties polyfab does not use.
/// Counts a header declares are checked against the file size before anything is allocated.
/// @throw IoError when the file cannot be opened; InputError (with file and line) for content
///        that is truncated, garbled, out of range or non-finite.
Mesh readMesh(const std::filesystem::path& path);

/// @brief readMesh() on bytes in memory: the same mesh, warnings and errors as a file holding
///        @a bytes in @a format.
/// @param name the name errors and warnings give for the data (a file name, or "<memory>")
/// @throw InputError as readMesh().
Mesh readMeshFromMemory(std::string_view bytes, MeshFormat format,
                        const std::string& name = "<memory>");

/// @brief Optional per-face data for writers.
struct WriteOptions {
  /// Group name per face (OBJ `g`); empty = no groups. Consecutive equal names form one group.
  /// With @c faceGroups, the table of names instead.
  std::vector<std::string> groupNames;
  /// Optional: group of each face as an index into @c groupNames (compact for many faces).
  std::vector<int> faceGroups;
  /// Colour per face (RGB in [0,1]); OBJ writes them via an accompanying `usemtl` + .mtl file,
  /// PLY as face properties. Empty = no colour.
  std::vector<Eigen::Vector3f> faceColors;
  /// Header comment (OBJ / PLY).
  std::string comment;
};

/// @brief Write a polygon surface (faces of any size; STL fans them into triangles).
/// @throw IoError when the file cannot be written. The write is atomic: the data goes to a
///        temporary file beside @a path that is renamed over it only when complete.
void writeMesh(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& points,
               const FaceList& faces, const WriteOptions& options = {});

/// @brief writeMesh() for quads (STL splits each along its 0-2 diagonal), without a heap
///        allocation per face; the same bytes as writeMesh() with the same faces.
/// @throw as writeMesh().
void writeQuadMesh(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& points,
                   const std::vector<std::array<int, 4>>& quads, const WriteOptions& options = {});

/// @brief writeMesh() for triangles, without a heap allocation per face; the same bytes as
///        writeMesh() with the same faces.
/// @throw as writeMesh().
void writeTriangleMesh(const std::filesystem::path& path,
                       const std::vector<Eigen::Vector3d>& points,
                       const std::vector<std::array<int, 3>>& triangles,
                       const WriteOptions& options = {});

/// @brief Write a volume mesh (tets or hexes, plus its points) as legacy ASCII VTK (.vtk) or
///        MEDIT (.mesh), atomically. VTK gets the volume cells only; MEDIT also the boundary
///        faces (triangles and quadrilaterals; other face sizes are refused).
/// @throw InputError for another extension or a surface mesh; IoError when it cannot be written.
void writeVolumeMesh(const std::filesystem::path& path, const Mesh& mesh);

/// @brief Write @a writer's output to @a path atomically (temp file + fsync-free rename).
/// @throw IoError when the temporary file cannot be created, the writer fails or the stream
///        reports an error; the temporary is removed and @a path is left untouched.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& writer, bool binary = false);

}  // namespace polyfab::io
