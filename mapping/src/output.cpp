#include <polyfab/mapping/output.h>
#include <polyfab/vdbcore/error.h>
#include <polyfab/vdbcore/io.h>
#include <polyfab/vdbcore/output_folder.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace polyfab::mapping {

namespace fs = std::filesystem;

namespace {

using Eigen::Vector3d;

// Faces of one piece, flipped for a mirrored model, triangulated along the 0-2 diagonal if asked.
void appendFaces(const PieceMesh& piece, bool mirrored, bool triangles,
                 const std::vector<int>& remap, std::vector<std::vector<int>>& faces) {
  for (const auto& q : piece.quads) {
    std::array<int, 4> f{remap[q[0]], remap[q[1]], remap[q[2]], remap[q[3]]};
    if (mirrored) f = {f[0], f[3], f[2], f[1]};
    if (triangles) {
      faces.push_back({f[0], f[1], f[2]});
      faces.push_back({f[0], f[2], f[3]});
    } else {
      faces.push_back({f[0], f[1], f[2], f[3]});
    }
  }
}

// The piece's own vertices, compacted (in global id order), optionally translated.
// remap[global id] = base + local id for the piece's vertices (other entries are left alone).
std::vector<Vector3d> compactPoints(const Pieces& pieces, const PieceMesh& piece, int base,
                                    std::vector<int>& remap, const Vector3d& shift) {
  std::vector<int> ids;
  ids.reserve(4 * piece.quads.size());
  for (const auto& q : piece.quads) ids.insert(ids.end(), q.begin(), q.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<Vector3d> points(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    remap[ids[i]] = base + int(i);
    points[i] = pieces.points[ids[i]] + shift;
  }
  return points;
}

Vector3d boxCentre(const Vector3d& lo, const Vector3d& hi) { return 0.5 * (lo + hi); }

}  // namespace

const char* toString(OutputFormat format) {
  switch (format) {
    case OutputFormat::Obj:
      return "obj";
    case OutputFormat::Stl:
      return "stl";
    case OutputFormat::Ply:
      return "ply";
  }
  return "obj";
}

OutputFormat outputFormatFromString(const std::string& name) {
  std::string lower = name;
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "obj") return OutputFormat::Obj;
  if (lower == "stl") return OutputFormat::Stl;
  if (lower == "ply") return OutputFormat::Ply;
  throw InputError("", 0, "unknown output format '" + name + "'", "use obj, stl or ply");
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

std::vector<std::string> writePieces(const fs::path& outdir, const Pieces& pieces,
                                     const OutputOptions& options) {
  vdbcore::OutputFolder folder(outdir);  // removes the staging folder unless committed
  std::size_t written = 0;
  const std::size_t totalFiles = (options.perPiece ? pieces.pieces.size() : 0) + 2;
  auto done = [&](const std::string& name) {
    ++written;
    if (options.progress && !options.progress(double(written) / double(totalFiles), name.c_str()))
      throw Cancelled();
  };
  std::vector<int> remap(pieces.points.size(), -1);
  if (options.perPiece) {
    for (const auto& piece : pieces.pieces) {
      std::vector<Vector3d> pts = compactPoints(pieces, piece, 0, remap, Vector3d::Zero());
      std::vector<std::vector<int>> faces;
      appendFaces(piece, pieces.mirrored, options.format == OutputFormat::Stl, remap, faces);
      const std::string name = pieceFileName(piece.id, options.format);
      vdbcore::WriteOptions wo;
      wo.comment = "polyfab piece " + std::to_string(piece.id);
      vdbcore::writeMesh(folder.file(name), pts, faces, wo);
      done(name);
    }
  }
  // pieces.obj: every piece over the shared vertices; exploded.obj: per piece copies moved out.
  const double inf = std::numeric_limits<double>::infinity();
  Vector3d lo = Vector3d::Constant(inf), hi = Vector3d::Constant(-inf);
  for (const auto& piece : pieces.pieces)
    if (!piece.quads.empty()) {
      lo = lo.cwiseMin(piece.bboxMin);
      hi = hi.cwiseMax(piece.bboxMax);
    }
  const Vector3d centre = lo.allFinite() ? boxCentre(lo, hi) : Vector3d::Zero();
  std::vector<int> identity(pieces.points.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = int(i);
  std::vector<std::vector<int>> allFaces, explodedFaces;
  std::vector<Vector3d> explodedPoints;
  vdbcore::WriteOptions all, exploded;
  all.comment = "polyfab pieces";
  exploded.comment = "polyfab exploded view, factor " + std::to_string(options.explode);
  for (const auto& piece : pieces.pieces) {
    const std::string groupName = pieceName(piece.id);
    const Eigen::Vector3f colour = pieceColor(piece.id);
    const std::size_t before = allFaces.size();
    appendFaces(piece, pieces.mirrored, false, identity, allFaces);
    const Vector3d shift = options.explode * (boxCentre(piece.bboxMin, piece.bboxMax) - centre);
    const std::vector<Vector3d> pts =
        compactPoints(pieces, piece, int(explodedPoints.size()), remap, shift);
    explodedPoints.insert(explodedPoints.end(), pts.begin(), pts.end());
    appendFaces(piece, pieces.mirrored, false, remap, explodedFaces);
    // Skin faces in group piece_NNN, interface (cut) faces in piece_NNN_interface.
    const std::string interfaceName = groupName + "_interface";
    for (std::size_t f = before; f < allFaces.size(); ++f) {
      const bool cut = piece.tags[f - before] == FaceTag::Interface;
      all.groupNames.push_back(cut ? interfaceName : groupName);
      all.faceColors.push_back(colour);
      exploded.groupNames.push_back(cut ? interfaceName : groupName);
      exploded.faceColors.push_back(colour);
    }
  }
  vdbcore::writeMesh(folder.file("pieces.obj"), pieces.points, allFaces, all);
  done("pieces.obj");
  vdbcore::writeMesh(folder.file("exploded.obj"), explodedPoints, explodedFaces, exploded);
  done("exploded.obj");
  return folder.commit();
}

}  // namespace polyfab::mapping
