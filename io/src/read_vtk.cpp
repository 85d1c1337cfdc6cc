// Legacy ASCII VTK: UNSTRUCTURED_GRID (CELLS + CELL_TYPES) and POLYDATA (POLYGONS).
#include <map>

#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

/// Cells as read from a CELLS / POLYGONS section: vertex lists in one array.
struct VtkCells {
  std::vector<int> indices;
  std::vector<std::size_t> starts{0};
  std::size_t count() const { return starts.size() - 1; }
};

/// `CELLS n size` with `k i1 .. ik` per cell, or the VTK 5 layout with OFFSETS and CONNECTIVITY.
VtkCells readVtkCells(Scanner& s, std::size_t vertexCount) {
  const int line = s.tokenLine();
  VtkCells cells;
  const std::size_t count = s.readCount("cells");
  const std::size_t size = s.readCount("cell list entries");
  cells.indices.reserve(s.capacity(size, 2));
  cells.starts.reserve(s.capacity(count, 4) + 1);
  if (count == 0) return cells;
  std::string_view token = s.expect("the cell list");
  if (token == "OFFSETS") {  // VTK 5: `count` offsets, then `size` indices
    s.expect("the offsets type");
    long long previous = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const long long offset = s.readInt("an offset");
      if ((i == 0 && offset != 0) || offset < previous || offset > static_cast<long long>(size))
        s.fail(s.tokenLine(), "bad offset " + std::to_string(offset),
               "offsets start at 0, grow and end at the connectivity size");
      if (i > 0) cells.starts.push_back(static_cast<std::size_t>(offset));
      previous = offset;
    }
    if (cells.starts.back() != size)
      s.fail(s.tokenLine(), "the last offset is not the connectivity size " + std::to_string(size));
    if (s.expect("CONNECTIVITY") != "CONNECTIVITY")
      s.fail(s.tokenLine(), "expected CONNECTIVITY after the offsets");
    s.expect("the connectivity type");
    for (std::size_t i = 0; i < size; ++i) cells.indices.push_back(s.readIndex(0, vertexCount));
    return cells;
  }
  std::size_t used = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) token = s.expect("a cell");
    const long long k = s.toInt(token, "a cell size");
    if (k < 0 || static_cast<unsigned long long>(k) + 1 > size - used)
      s.fail(s.tokenLine(),
             "cell " + std::to_string(i) + " of size " + std::to_string(k) +
                 " does not fit in the list size " + std::to_string(size) + " declared on line " +
                 std::to_string(line),
             "fix the cell or the declared size");
    for (long long j = 0; j < k; ++j) cells.indices.push_back(s.readIndex(0, vertexCount));
    used += static_cast<std::size_t>(k) + 1;
    cells.starts.push_back(cells.indices.size());
  }
  if (used != size)
    s.fail(line,
           "the cell list size " + std::to_string(size) + " does not match its " +
               std::to_string(used) + " numbers",
           "fix the declared size");
  return cells;
}

/// Add cell @a i of VTK type @a type to @a mesh (5 triangle, 7 polygon, 8 pixel, 9 quad,
/// 10 tetrahedron, 11 voxel, 12 hexahedron; vertices, lines and polylines are dropped).
void addVtkCell(const Scanner& s, const VtkCells& cells, std::size_t i, long long type,
                Mesh& mesh) {
  const int* v = cells.indices.data() + cells.starts[i];
  const std::size_t size = cells.starts[i + 1] - cells.starts[i];
  static const std::map<long long, std::size_t> kSizes = {{5, 3},  {8, 4},  {9, 4},
                                                          {10, 4}, {11, 8}, {12, 8}};
  if (type == 1 || type == 2 || type == 3 || type == 4) return;
  const auto known = kSizes.find(type);
  if (type != 7 && known == kSizes.end())
    s.fail(s.tokenLine(), "VTK cell type " + std::to_string(type) + " is not supported",
           "polyfab reads triangles (5), polygons (7), quads (9), tetrahedra (10) and "
           "hexahedra (12)");
  if (known != kSizes.end() ? size != known->second : size < 3)
    s.fail(s.tokenLine(),
           "cell " + std::to_string(i) + " of type " + std::to_string(type) + " has " +
               std::to_string(size) + " vertices",
           "fix the cell or its type");
  if (type == 10) {
    if (!mesh.hexes.empty()) refuseMixed(s, s.tokenLine());
    mesh.tets.push_back({v[0], v[1], v[2], v[3]});
  } else if (type == 12 || type == 11) {
    if (!mesh.tets.empty()) refuseMixed(s, s.tokenLine());
    if (type == 12)
      mesh.hexes.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
    else  // voxel: lexicographic corner order
      mesh.hexes.push_back({v[0], v[1], v[3], v[2], v[4], v[5], v[7], v[6]});
  } else if (type == 8) {  // pixel: lexicographic corner order
    mesh.faces.push_back({v[0], v[1], v[3], v[2]});
  } else {
    mesh.faces.push_back(v, v + size);
  }
}

/// `FIELD name arrays` with `name components tuples type` and the values of each array.
void skipVtkField(Scanner& s) {
  s.expect("the field name");
  const std::size_t arrays = s.readCount("field arrays");
  for (std::size_t a = 0; a < arrays; ++a) {
    s.expect("an array name");
    const std::size_t components = s.readCount("array components");
    const std::size_t tuples = s.readCount("array tuples");
    s.expect("the array type");
    for (std::size_t i = 0; i < components * tuples; ++i) s.expect("an array value");
  }
}

Mesh readVtkScanner(Scanner& s) {
  if (s.restOfLine().rfind("# vtk DataFile Version", 0) != 0)
    s.fail(1, "not a legacy VTK file: the first line is not `# vtk DataFile Version ...`");
  s.restOfLine();  // title
  const std::string_view encoding = s.expect("ASCII or BINARY");
  if (equalsIgnoreCase(encoding, "BINARY"))
    s.fail(s.tokenLine(), "binary legacy VTK is not supported", "write the file as ASCII");
  if (!equalsIgnoreCase(encoding, "ASCII"))
    s.fail(s.tokenLine(), "expected ASCII on line 3, found '" + std::string(encoding) + "'");

  Mesh mesh;
  std::string dataset;
  bool havePoints = false, haveTypes = false, havePolygons = false;
  VtkCells cells;
  int cellsLine = 0;
  while (true) {
    const std::string_view key = s.next();
    if (key.empty()) break;
    const int line = s.tokenLine();
    const bool cellSection = equalsIgnoreCase(key, "CELLS") || equalsIgnoreCase(key, "POLYGONS") ||
                             equalsIgnoreCase(key, "VERTICES") || equalsIgnoreCase(key, "LINES");
    if (cellSection && !havePoints)
      s.fail(line, std::string(key) + " before POINTS", "write the POINTS section first");
    if (equalsIgnoreCase(key, "DATASET")) {
      dataset = std::string(s.expect("the dataset type"));
      if (dataset != "UNSTRUCTURED_GRID" && dataset != "POLYDATA")
        s.fail(line, "VTK dataset " + dataset + " is not supported",
               "write an UNSTRUCTURED_GRID or POLYDATA");
    } else if (equalsIgnoreCase(key, "POINTS")) {
      if (havePoints) s.fail(line, "a second POINTS section");
      const std::size_t count = s.readCount("points");
      s.expect("the point type");
      mesh.points.reserve(s.capacity(count, 6));
      for (std::size_t i = 0; i < count; ++i) mesh.points.push_back(s.readPoint());
      havePoints = true;
    } else if (equalsIgnoreCase(key, "CELLS")) {
      if (cellsLine != 0) s.fail(line, "a second CELLS section");
      cells = readVtkCells(s, mesh.points.size());
      cellsLine = line;
    } else if (equalsIgnoreCase(key, "POLYGONS")) {
      const VtkCells polygons = readVtkCells(s, mesh.points.size());
      for (std::size_t i = 0; i < polygons.count(); ++i) addVtkCell(s, polygons, i, 7, mesh);
      havePolygons = true;
    } else if (equalsIgnoreCase(key, "VERTICES") || equalsIgnoreCase(key, "LINES")) {
      readVtkCells(s, mesh.points.size());
    } else if (equalsIgnoreCase(key, "CELL_TYPES")) {
      if (cellsLine == 0) s.fail(line, "CELL_TYPES before CELLS", "write the CELLS section first");
      const std::size_t count = s.readCount("cell types");
      if (count != cells.count())
        s.fail(line,
               "CELL_TYPES lists " + std::to_string(count) + " types but CELLS on line " +
                   std::to_string(cellsLine) + " has " + std::to_string(cells.count()) + " cells",
               "the two counts must agree");
      for (std::size_t i = 0; i < count; ++i)
        addVtkCell(s, cells, i, s.readInt("a cell type"), mesh);
      haveTypes = true;
    } else if (equalsIgnoreCase(key, "POINT_DATA") || equalsIgnoreCase(key, "CELL_DATA")) {
      break;  // attributes follow the geometry; polyfab uses none of them
    } else if (equalsIgnoreCase(key, "FIELD")) {
      skipVtkField(s);
    } else if (equalsIgnoreCase(key, "METADATA")) {
      s.skipLine();
      s.skipToBlankLine();
    } else if (equalsIgnoreCase(key, "TRIANGLE_STRIPS")) {
      s.fail(line, "VTK triangle strips are not supported", "triangulate the strips");
    } else if (havePoints && (dataset == "POLYDATA" ? havePolygons : haveTypes)) {
      // The dataset is complete: what follows (a solver's abort message ...) is not VTK.
      const std::string text = std::string(key) + std::string(s.restOfLine());
      s.warn(line, "ignored the text after the complete dataset ('" + text.substr(0, 40) +
                       (text.size() > 40 ? " ...'" : "'") + ")");
      break;
    } else {
      s.fail(line, "unexpected VTK keyword '" + std::string(key) + "'",
             "polyfab reads DATASET, POINTS, CELLS, CELL_TYPES and POLYGONS");
    }
  }
  if (dataset.empty()) s.fail(s.endLine(), "missing DATASET line");
  if (!havePoints) s.fail(s.endLine(), "missing POINTS section");
  if (dataset == "UNSTRUCTURED_GRID" && (cellsLine == 0 || !haveTypes))
    s.fail(s.endLine(),
           std::string("missing ") + (cellsLine == 0 ? "CELLS" : "CELL_TYPES") + " section");
  return mesh;
}

}  // namespace

Mesh readVtk(std::string_view data, const std::string& file) {
  return readWith(data, file, false, readVtkScanner);
}

}  // namespace polyfab::io::detail
