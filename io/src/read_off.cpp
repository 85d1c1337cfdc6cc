// OFF (and COFF, NOFF, STOFF, ...): a header with counts, vertices, then faces.
#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

Mesh readOffScanner(Scanner& s) {
  const std::string_view header = s.expect("the OFF header");
  const std::size_t at = header.size() >= 3 ? header.size() - 3 : std::string_view::npos;
  if (at == std::string_view::npos || header.substr(at) != "OFF")
    s.fail(s.tokenLine(), "missing OFF header: the file starts with '" + std::string(header) + "'",
           "an OFF file begins with OFF (or COFF, NOFF, STOFF, ...)");
  const std::string_view prefix = header.substr(0, at);
  if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
    s.fail(s.tokenLine(), "'" + std::string(header) + "' (4D or nD OFF) is not supported",
           "write 3D vertices");
  Mesh mesh;
  const std::size_t vertexCount = s.readCount("vertices");
  const std::size_t faceCount = s.readCount("faces");
  s.readInt("the number of edges");
  mesh.points.reserve(s.capacity(vertexCount, 6));
  for (std::size_t i = 0; i < vertexCount; ++i) {
    mesh.points.push_back(s.readPoint());
    s.skipLine();  // colours, normals or texture coordinates of the vertex
  }
  mesh.faces.reserve(s.capacity(faceCount, 8));
  std::vector<int> face;
  for (std::size_t i = 0; i < faceCount; ++i) {
    const std::size_t size = s.readCount("face vertices");
    checkFaceSize(s, size);
    face.clear();
    face.reserve(s.capacity(size, 2));
    for (std::size_t j = 0; j < size; ++j) face.push_back(s.readIndex(0, vertexCount));
    mesh.faces.push_back(face);
    s.skipLine();  // an optional face colour
  }
  return mesh;
}

}  // namespace

Mesh readOff(std::string_view data, const std::string& file) {
  return readWith(data, file, true, readOffScanner, "the last face");
}

}  // namespace polyfab::io::detail
