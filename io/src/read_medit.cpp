// MEDIT .mesh (ASCII): Vertices, Triangles, Quadrilaterals, Tetrahedra, Hexahedra, End.
#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

/// Numbers per entry of the MEDIT sections polyfab skips (their entries carry no geometry).
std::size_t meditSkipWidth(std::string_view key) {
  static const std::pair<std::string_view, std::size_t> kWidths[] = {
      {"Edges", 3},
      {"Corners", 1},
      {"Ridges", 1},
      {"RequiredVertices", 1},
      {"RequiredEdges", 1},
      {"RequiredTriangles", 1},
      {"RequiredQuadrilaterals", 1},
      {"Normals", 3},
      {"Tangents", 3},
      {"NormalAtVertices", 2},
      {"TangentAtVertices", 2},
      {"NormalAtTriangleVertices", 3},
      {"NormalAtQuadrilateralVertices", 3},
      {"TangentAtEdgeVertices", 3}};
  for (const auto& [name, width] : kWidths)
    if (name == key) return width;
  return 0;
}

/// @a count elements of @a K 1-based vertex indices, each followed by a reference number.
template <std::size_t K>
std::vector<std::array<int, K>> readMeditElements(Scanner& s, std::size_t vertexCount) {
  const std::size_t count = s.readCount("elements");
  std::vector<std::array<int, K>> elements;
  elements.reserve(s.capacity(count, 2 * (K + 1)));
  for (std::size_t i = 0; i < count; ++i) {
    std::array<int, K> element;
    for (int& index : element) index = s.readIndex(1, vertexCount);
    s.readInt("an element reference");
    elements.push_back(element);
  }
  return elements;
}

template <std::size_t K>
void appendFaces(const std::vector<std::array<int, K>>& elements, FaceList& faces) {
  for (const auto& e : elements) faces.push_back(e);
}

Mesh readMeditScanner(Scanner& s) {
  Mesh mesh;
  bool haveDimension = false, haveVertices = false, haveEnd = false;
  while (!haveEnd) {
    const std::string_view key = s.next();
    if (key.empty()) break;
    const int line = s.tokenLine();
    const bool elements =
        key == "Triangles" || key == "Quadrilaterals" || key == "Tetrahedra" || key == "Hexahedra";
    if (elements && !haveVertices)
      s.fail(line, std::string(key) + " before Vertices", "write the Vertices section first");
    if (key == "MeshVersionFormatted") {
      s.readInt("the mesh version");
    } else if (key == "Dimension") {
      const long long dimension = s.readInt("the dimension");
      if (dimension != 3)
        s.fail(s.tokenLine(), "Dimension " + std::to_string(dimension) + " is not supported",
               "polyfab reads 3D meshes");
      haveDimension = true;
    } else if (key == "Vertices") {
      if (haveVertices) s.fail(line, "a second Vertices section");
      const std::size_t count = s.readCount("vertices");
      mesh.points.reserve(s.capacity(count, 8));
      for (std::size_t i = 0; i < count; ++i) {
        mesh.points.push_back(s.readPoint());
        s.readInt("a vertex reference");
      }
      haveVertices = true;
    } else if (key == "Triangles") {
      appendFaces(readMeditElements<3>(s, mesh.points.size()), mesh.faces);
    } else if (key == "Quadrilaterals") {
      appendFaces(readMeditElements<4>(s, mesh.points.size()), mesh.faces);
    } else if (key == "Tetrahedra") {
      if (!mesh.hexes.empty()) refuseMixed(s, line);
      auto tets = readMeditElements<4>(s, mesh.points.size());
      mesh.tets.insert(mesh.tets.end(), tets.begin(), tets.end());
    } else if (key == "Hexahedra") {
      if (!mesh.tets.empty()) refuseMixed(s, line);
      auto hexes = readMeditElements<8>(s, mesh.points.size());
      mesh.hexes.insert(mesh.hexes.end(), hexes.begin(), hexes.end());
    } else if (key == "End") {
      haveEnd = true;
    } else if (const std::size_t width = meditSkipWidth(key)) {
      const std::size_t count = s.readCount(std::string(key));
      const std::string entry = "an entry of " + std::string(key);
      for (std::size_t i = 0; i < count * width; ++i) s.expect(entry);
    } else {
      s.fail(line, "unknown MEDIT section '" + std::string(key) + "'",
             "polyfab reads Vertices, Triangles, Quadrilaterals, Tetrahedra and Hexahedra and "
             "skips Edges, Corners, Ridges, Required*, Normals and Tangents");
    }
  }
  if (!haveEnd)
    s.fail(s.endLine(), "truncated file: no End keyword", "a MEDIT file ends with `End`");
  if (!haveDimension) s.fail(1, "missing Dimension", "write `Dimension 3` after the version");
  if (!haveVertices) s.fail(s.endLine(), "missing Vertices section");
  return mesh;
}

}  // namespace

Mesh readMedit(std::string_view data, const std::string& file) {
  return readWith(data, file, true, readMeditScanner, "End");
}

}  // namespace polyfab::io::detail
