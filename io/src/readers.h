#pragma once
// The mesh readers, one per format (read_<format>.cpp), over a whole file in memory (private to
// polyfab_io). Each returns the mesh with the warnings of tolerant reading; errors are
// InputErrors naming @a file and the line.

#include <polyfab/io/mesh.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace polyfab::io::detail {

/// OBJ: parsed in chunks of whole lines in parallel, merged in order (the same mesh, warnings
/// and errors as readObjSequential()).
Mesh readObj(std::string_view data, const std::string& file);
/// OBJ in one pass over the whole file: the reference readObj() must agree with.
Mesh readObjSequential(std::string_view data, const std::string& file);
Mesh readOff(std::string_view data, const std::string& file);
/// PLY: ascii and binary_little_endian.
Mesh readPly(std::string_view data, const std::string& file);
/// MEDIT .mesh (ASCII).
Mesh readMedit(std::string_view data, const std::string& file);
/// Legacy ASCII VTK: UNSTRUCTURED_GRID and POLYDATA.
Mesh readVtk(std::string_view data, const std::string& file);
/// STL, ASCII or binary, identical vertices welded in order of first use.
Mesh readStl(std::string_view data, const std::string& file);
/// The @a count triangles of a binary STL (@a data the whole file), welded in blocks of
/// triangles in parallel with @a inBlocks (as readStl() does on more than one thread), else in
/// one pass over the file: the same mesh and errors either way.
Mesh readBinaryStl(std::string_view data, const std::string& file, std::uint64_t count,
                   bool inBlocks);

}  // namespace polyfab::io::detail
