#include <polyfab/detail/memory.h>
#include <polyfab/io/enum_names.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/io/output_folder.h>
#include <polyfab/output/layout.h>
#include <polyfab/output/output.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace polyfab::output {

namespace fs = std::filesystem;

namespace {

using Eigen::Vector3d;

// Faces of one piece through @a remap, flipped for a mirrored model (STL writers split every
// quad along its 0-2 diagonal).
void appendFaces(const mapping::PieceMesh& piece, bool mirrored, const std::vector<int>& remap,
                 std::vector<std::array<int, 4>>& faces) {
  for (const auto& q : piece.quads) {
    const std::array<int, 4> f{remap[q[0]], remap[q[1]], remap[q[2]], remap[q[3]]};
    faces.push_back(mirrored ? std::array<int, 4>{f[0], f[3], f[2], f[1]} : f);
  }
}

// Quads and triangles (exact pieces) of one piece as polygons, quads first.
void appendPolygons(const mapping::PieceMesh& piece, bool mirrored, const std::vector<int>& remap,
                    std::vector<std::vector<int>>& faces) {
  std::vector<std::array<int, 4>> quads;
  appendFaces(piece, mirrored, remap, quads);
  for (const auto& q : quads) faces.push_back({q[0], q[1], q[2], q[3]});
  for (const auto& t : piece.triangles)
    faces.push_back(mirrored ? std::vector<int>{remap[t[0]], remap[t[2]], remap[t[1]]}
                             : std::vector<int>{remap[t[0]], remap[t[1]], remap[t[2]]});
}

// The faces of a file: quads only (lattice pieces, written without a heap allocation per face)
// or polygons once any piece has triangles; io writes the same bytes for the same faces.
struct FileFaces {
  bool polygons = false;
  std::vector<std::array<int, 4>> quads;
  std::vector<std::vector<int>> all;
  void clear() { quads.clear(), all.clear(); }
  void append(const mapping::PieceMesh& piece, bool mirrored, const std::vector<int>& remap) {
    if (polygons)
      appendPolygons(piece, mirrored, remap, all);
    else
      appendFaces(piece, mirrored, remap, quads);
  }
  void write(const fs::path& path, const std::vector<Vector3d>& points,
             const io::WriteOptions& options) const {
    if (polygons)
      io::writeMesh(path, points, all, options);
    else
      io::writeQuadMesh(path, points, quads, options);
  }
};

// The piece's own vertices in global id order (each once): stamp[v] == stamp marks seen ones.
std::vector<int> pieceVertices(const mapping::PieceMesh& piece, std::vector<int>& seen, int stamp) {
  std::vector<int> ids;
  auto see = [&](int v) {
    if (seen[v] != stamp) {
      seen[v] = stamp;
      ids.push_back(v);
    }
  };
  for (const auto& q : piece.quads)
    for (int v : q) see(v);
  for (const auto& t : piece.triangles)
    for (int v : t) see(v);
  std::sort(ids.begin(), ids.end());
  return ids;
}

// The points of @a ids, optionally translated; remap[ids[i]] = base + i.
std::vector<Vector3d> compactPoints(const mapping::Pieces& pieces, const std::vector<int>& ids,
                                    int base, std::vector<int>& remap, const Vector3d& shift) {
  std::vector<Vector3d> points(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    remap[ids[i]] = base + int(i);
    points[i] = pieces.points[ids[i]] + shift;
  }
  return points;
}

Vector3d boxCentre(const Vector3d& lo, const Vector3d& hi) { return 0.5 * (lo + hi); }

}  // namespace

namespace {
const io::EnumName<OutputFormat> kFormats[] = {{OutputFormat::Obj, "obj"},
                                               {OutputFormat::Stl, "stl"},
                                               {OutputFormat::Ply, "ply"},
                                               {OutputFormat::ThreeMf, "3mf"}};
}  // namespace

const char* toString(OutputFormat format) { return io::enumToString(format, kFormats); }

OutputFormat outputFormatFromString(const std::string& name) {
  return io::enumFromString(name, kFormats, "output format");
}

std::string pieceName(int id) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "piece_%03d", id);
  return buffer;
}

std::string pieceFileName(int id, OutputFormat format) {
  return pieceName(id) + "." + toString(format);
}

Eigen::Vector3f pieceColor(int id) {
  // Golden-ratio hue steps, fixed saturation / value: distinct and independent of the count.
  const double golden = 0.618033988749895;
  double h = std::fmod(0.11 + id * golden, 1.0) * 6.0;
  const double s = 0.65, v = 0.92;
  const int sector = int(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
  }
  return Eigen::Vector3f(float(r), float(g), float(b));
}

std::vector<std::string> writePieces(const fs::path& outdir, const mapping::Pieces& pieces,
                                     const OutputOptions& options) {
  io::OutputFolder folder(outdir);  // removes the staging folder unless committed
  std::size_t written = 0;
  const bool perPiece = options.perPiece && options.format != OutputFormat::ThreeMf;
  const std::size_t totalFiles = (perPiece ? pieces.pieces.size() : 0) + 2;
  auto done = [&](const std::string& name) {
    ++written;
    if (options.progress && !options.progress(double(written) / double(totalFiles), name.c_str()))
      throw Cancelled();
  };
  std::vector<int> remap(pieces.points.size(), -1), seen(pieces.points.size(), -1);
  std::vector<std::vector<int>> vertices(pieces.pieces.size());
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    vertices[p] = pieceVertices(pieces.pieces[p], seen, int(p));
  bool anyTriangles = false;
  for (const auto& piece : pieces.pieces) anyTriangles |= !piece.triangles.empty();
  FileFaces faces;
  faces.polygons = anyTriangles;
  if (perPiece) {
    for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
      const mapping::PieceMesh& piece = pieces.pieces[p];
      std::vector<Vector3d> pts = compactPoints(pieces, vertices[p], 0, remap, Vector3d::Zero());
      faces.clear();
      faces.append(piece, pieces.mirrored, remap);
      const std::string name = pieceFileName(piece.id, options.format);
      io::WriteOptions wo;
      wo.comment = "polyfab piece " + std::to_string(piece.id);
      faces.write(folder.file(name), pts, wo);
      done(name);
    }
  }
  // pieces.obj: every piece over the shared vertices; exploded.obj: per piece copies moved out.
  const double inf = std::numeric_limits<double>::infinity();
  Vector3d lo = Vector3d::Constant(inf), hi = Vector3d::Constant(-inf);
  std::size_t totalFaces = 0, totalVertices = 0;
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const mapping::PieceMesh& piece = pieces.pieces[p];
    totalFaces += piece.faceCount();
    totalVertices += vertices[p].size();
    if (piece.faceCount() > 0) {
      lo = lo.cwiseMin(piece.bboxMin);
      hi = hi.cwiseMax(piece.bboxMax);
    }
  }
  const Vector3d centre = lo.allFinite() ? boxCentre(lo, hi) : Vector3d::Zero();
  std::vector<int> identity(pieces.points.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = int(i);
  FileFaces allFaces, explodedFaces;
  allFaces.polygons = explodedFaces.polygons = anyTriangles;
  std::vector<Vector3d> explodedPoints;
  using polyfab::detail::reserveLarge;
  reserveLarge(allFaces.quads, anyTriangles ? 0 : totalFaces);
  reserveLarge(explodedFaces.quads, anyTriangles ? 0 : totalFaces);
  reserveLarge(explodedPoints, totalVertices);
  io::WriteOptions all;
  all.comment = "polyfab pieces";
  reserveLarge(all.faceGroups, totalFaces);
  reserveLarge(all.faceColors, totalFaces);
  for (const auto& piece : pieces.pieces) {
    // Skin faces in group piece_NNN, interface (cut) faces in piece_NNN_interface.
    const int group = int(all.groupNames.size());
    all.groupNames.push_back(pieceName(piece.id));
    all.groupNames.push_back(pieceName(piece.id) + "_interface");
    const Eigen::Vector3f colour = pieceColor(piece.id);
    allFaces.append(piece, pieces.mirrored, identity);
    for (const auto* tags : {&piece.tags, &piece.triangleTags})
      for (mapping::FaceTag tag : *tags) {
        all.faceGroups.push_back(group + (tag == mapping::FaceTag::Interface ? 1 : 0));
        all.faceColors.push_back(colour);
      }
  }
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const mapping::PieceMesh& piece = pieces.pieces[p];
    const Vector3d shift = options.explode * (boxCentre(piece.bboxMin, piece.bboxMax) - centre);
    const std::vector<Vector3d> pts =
        compactPoints(pieces, vertices[p], int(explodedPoints.size()), remap, shift);
    explodedPoints.insert(explodedPoints.end(), pts.begin(), pts.end());
    explodedFaces.append(piece, pieces.mirrored, remap);
  }
  allFaces.write(folder.file(layout::kPieces), pieces.points, all);
  done(layout::kPieces);
  io::WriteOptions exploded = std::move(all);
  exploded.comment = "polyfab exploded view, factor " + std::to_string(options.explode);
  explodedFaces.write(folder.file(layout::kExploded), explodedPoints, exploded);
  done(layout::kExploded);
  return folder.commit();
}

}  // namespace polyfab::output
