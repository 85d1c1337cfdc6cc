#include <polyfab/detail/memory.h>
#include <polyfab/io/enum_names.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/io/output_folder.h>
#include <polyfab/output/layout.h>
#include <polyfab/output/output.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace polyfab::output {

namespace fs = std::filesystem;

namespace {

using Eigen::Vector3d;

// What the faces of a file are: quads only (lattice pieces), triangles only (exact pieces) or
// polygons (pieces with both); io writes the same bytes for the same faces in any of them.
enum class FaceKind { Quads, Triangles, Polygons };

FaceKind faceKind(const mapping::Pieces& pieces) {
  bool quads = false, triangles = false;
  for (const auto& piece : pieces.pieces) {
    quads |= !piece.quads.empty();
    triangles |= !piece.triangles.empty();
  }
  return quads && triangles ? FaceKind::Polygons
                            : (triangles ? FaceKind::Triangles : FaceKind::Quads);
}

// The faces of a file, pieces filled in at their offsets (so in parallel): quads and triangles
// without a heap allocation per face; a piece's quads come before its triangles.
struct FileFaces {
  FaceKind kind = FaceKind::Quads;
  std::vector<std::array<int, 4>> quads;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::vector<int>> polygons;

  void resize(std::size_t count) {
    if (kind == FaceKind::Quads) polyfab::detail::reserveLarge(quads, count), quads.resize(count);
    if (kind == FaceKind::Triangles)
      polyfab::detail::reserveLarge(triangles, count), triangles.resize(count);
    if (kind == FaceKind::Polygons) polygons.resize(count);
  }
  // Faces [first, first + piece.faceCount()) from @a piece through @a map, flipped for a
  // mirrored model (STL writers split every quad along its 0-2 diagonal).
  template <class Map>
  void fill(const mapping::PieceMesh& piece, bool mirrored, const Map& map, std::size_t first) {
    for (const auto& q : piece.quads) {
      const std::array<int, 4> f =
          mirrored ? std::array<int, 4>{map(q[0]), map(q[3]), map(q[2]), map(q[1])}
                   : std::array<int, 4>{map(q[0]), map(q[1]), map(q[2]), map(q[3])};
      if (kind == FaceKind::Quads)
        quads[first++] = f;
      else
        polygons[first++] = {f[0], f[1], f[2], f[3]};
    }
    for (const auto& t : piece.triangles) {
      const std::array<int, 3> f = mirrored ? std::array<int, 3>{map(t[0]), map(t[2]), map(t[1])}
                                            : std::array<int, 3>{map(t[0]), map(t[1]), map(t[2])};
      if (kind == FaceKind::Triangles)
        triangles[first++] = f;
      else
        polygons[first++] = {f[0], f[1], f[2]};
    }
  }
  void write(const fs::path& path, const std::vector<Vector3d>& points,
             const io::WriteOptions& options) const {
    if (kind == FaceKind::Quads)
      io::writeQuadMesh(path, points, quads, options);
    else if (kind == FaceKind::Triangles)
      io::writeTriangleMesh(path, points, triangles, options);
    else
      io::writeMesh(path, points, polygons, options);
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

bool isPieceFileName(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || name.compare(0, 6, "piece_") != 0 || dot < 9) return false;
  if (!std::all_of(name.begin() + 6, name.begin() + std::ptrdiff_t(dot),
                   [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const std::string ext = name.substr(dot + 1);
  for (const auto& format : kFormats)
    if (ext == format.name) return true;
  return false;
}

bool isOutputName(const std::string& name) {
  for (const char* own : {layout::kPieces, layout::kExploded, layout::kCuboids, layout::kReport,
                          layout::kPreview, layout::kPlan3mf, layout::kPlanFolder})
    if (name == own) return true;
  return isPieceFileName(name);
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

namespace {

// A remap table per thread (Pieces::points ids to a file's own), reused across pieces: a piece
// reads only the entries of its own vertices, which it has just set.
using RemapTables = tbb::enumerable_thread_specific<std::vector<int>>;

// Files written in parallel at most this many at a time, then reported in order.
constexpr std::size_t kFilesPerGroup = 8;

// piece_NNN.<format>: the piece over its own vertices, in global id order.
void writePieceFile(const fs::path& path, const mapping::Pieces& pieces, std::size_t p,
                    const std::vector<int>& ids, FaceKind kind, std::vector<int>& remap) {
  const mapping::PieceMesh& piece = pieces.pieces[p];
  const std::vector<Vector3d> points = compactPoints(pieces, ids, 0, remap, Vector3d::Zero());
  FileFaces faces;
  faces.kind = kind;
  faces.resize(piece.faceCount());
  faces.fill(
      piece, pieces.mirrored, [&](int v) { return remap[v]; }, 0);
  io::WriteOptions options;
  options.comment = "polyfab piece " + std::to_string(piece.id);
  faces.write(path, points, options);
}

// Where each piece's faces start in pieces.obj / exploded.obj, and the total at the end.
std::vector<std::size_t> faceOffsets(const mapping::Pieces& pieces) {
  std::vector<std::size_t> offsets(pieces.pieces.size() + 1, 0);
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    offsets[p + 1] = offsets[p] + pieces.pieces[p].faceCount();
  return offsets;
}

// pieces.obj's groups and colours: skin faces in group piece_NNN, interface (cut) faces in
// piece_NNN_interface, one colour per piece.
io::WriteOptions assemblyGroups(const mapping::Pieces& pieces,
                                const std::vector<std::size_t>& offsets) {
  io::WriteOptions all;
  all.comment = "polyfab pieces";
  for (const auto& piece : pieces.pieces) {
    all.groupNames.push_back(pieceName(piece.id));
    all.groupNames.push_back(pieceName(piece.id) + "_interface");
  }
  polyfab::detail::reserveLarge(all.faceGroups, offsets.back());
  polyfab::detail::reserveLarge(all.faceColors, offsets.back());
  all.faceGroups.resize(offsets.back());
  all.faceColors.resize(offsets.back());
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    const mapping::PieceMesh& piece = pieces.pieces[p];
    const Eigen::Vector3f colour = pieceColor(piece.id);
    std::size_t f = offsets[p];
    for (const auto* tags : {&piece.tags, &piece.triangleTags})
      for (mapping::FaceTag tag : *tags) {
        all.faceGroups[f] = int(2 * p) + (tag == mapping::FaceTag::Interface ? 1 : 0);
        all.faceColors[f++] = colour;
      }
  });
  return all;
}

// exploded.obj's points and faces: per piece a copy of its vertices moved by
// explode * (its box centre - the model's box centre).
void explodedView(const mapping::Pieces& pieces, const std::vector<std::vector<int>>& vertices,
                  const std::vector<std::size_t>& offsets, double explode,
                  std::vector<Vector3d>& points, FileFaces& faces) {
  const double inf = std::numeric_limits<double>::infinity();
  Vector3d lo = Vector3d::Constant(inf), hi = Vector3d::Constant(-inf);
  std::vector<std::size_t> bases(pieces.pieces.size() + 1, 0);
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    const mapping::PieceMesh& piece = pieces.pieces[p];
    bases[p + 1] = bases[p] + vertices[p].size();
    if (piece.faceCount() > 0) {
      lo = lo.cwiseMin(piece.bboxMin);
      hi = hi.cwiseMax(piece.bboxMax);
    }
  }
  const Vector3d centre = lo.allFinite() ? boxCentre(lo, hi) : Vector3d::Zero();
  polyfab::detail::reserveLarge(points, bases.back());
  points.resize(bases.back());
  faces.resize(offsets.back());
  RemapTables remaps([&] { return std::vector<int>(pieces.points.size(), -1); });
  tbb::parallel_for(std::size_t(0), pieces.pieces.size(), [&](std::size_t p) {
    const mapping::PieceMesh& piece = pieces.pieces[p];
    const Vector3d shift = explode * (boxCentre(piece.bboxMin, piece.bboxMax) - centre);
    std::vector<int>& remap = remaps.local();
    const std::vector<Vector3d> own =
        compactPoints(pieces, vertices[p], int(bases[p]), remap, shift);
    std::copy(own.begin(), own.end(), points.begin() + std::ptrdiff_t(bases[p]));
    faces.fill(
        piece, pieces.mirrored, [&](int v) { return remap[v]; }, offsets[p]);
  });
}

}  // namespace

std::vector<std::string> writePieces(const fs::path& outdir, const mapping::Pieces& pieces,
                                     const OutputOptions& options) {
  io::OutputFolder folder(outdir);  // removes the staging folder unless committed
  std::size_t written = 0;
  const bool perPiece = options.perPiece && options.format != OutputFormat::ThreeMf;
  const std::size_t count = pieces.pieces.size(), totalFiles = (perPiece ? count : 0) + 2;
  // Progress is reported on the calling thread, file by file in order.
  auto done = [&](const std::string& name) {
    ++written;
    if (options.progress && !options.progress(double(written) / double(totalFiles), name.c_str()))
      throw Cancelled();
  };
  std::vector<int> seen(pieces.points.size(), -1);
  std::vector<std::vector<int>> vertices(count);
  for (std::size_t p = 0; p < count; ++p)
    vertices[p] = pieceVertices(pieces.pieces[p], seen, int(p));
  const FaceKind kind = faceKind(pieces);
  if (perPiece) {
    RemapTables remaps([&] { return std::vector<int>(pieces.points.size(), -1); });
    for (std::size_t first = 0; first < count; first += kFilesPerGroup) {
      const std::size_t last = std::min(count, first + kFilesPerGroup);
      tbb::parallel_for(first, last, [&](std::size_t p) {
        writePieceFile(folder.file(pieceFileName(pieces.pieces[p].id, options.format)), pieces, p,
                       vertices[p], kind, remaps.local());
      });
      for (std::size_t p = first; p < last; ++p)
        done(pieceFileName(pieces.pieces[p].id, options.format));
    }
  }
  // pieces.obj: every piece over the shared vertices; exploded.obj: per piece copies moved out.
  const std::vector<std::size_t> offsets = faceOffsets(pieces);
  FileFaces allFaces, explodedFaces;
  allFaces.kind = explodedFaces.kind = kind;
  allFaces.resize(offsets.back());
  tbb::parallel_for(std::size_t(0), count, [&](std::size_t p) {
    allFaces.fill(
        pieces.pieces[p], pieces.mirrored, [](int v) { return v; }, offsets[p]);
  });
  std::vector<Vector3d> explodedPoints;
  explodedView(pieces, vertices, offsets, options.explode, explodedPoints, explodedFaces);
  const io::WriteOptions all = assemblyGroups(pieces, offsets);
  io::WriteOptions exploded = all;
  exploded.comment = "polyfab exploded view, factor " + std::to_string(options.explode);
  tbb::parallel_invoke(
      [&] { allFaces.write(folder.file(layout::kPieces), pieces.points, all); },
      [&] { explodedFaces.write(folder.file(layout::kExploded), explodedPoints, exploded); });
  done(layout::kPieces);
  done(layout::kExploded);
  return folder.commit(isPieceFileName);  // no piece files of an earlier run left beside these
}

}  // namespace polyfab::output
