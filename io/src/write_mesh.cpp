// The writers: OBJ (with groups and an .mtl of face colours), binary PLY, binary STL, and the
// volume formats legacy VTK and MEDIT; text formatted in parallel blocks, streamed, atomic.
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string_view>
#include <tuple>

#include "scanner.h"

namespace polyfab::io {

namespace fs = std::filesystem;

namespace {

using detail::isSpace;

/// Appends numbers and text; doubles in their shortest exactly round-tripping form. With a sink,
/// spill() hands every full chunk to it, so large files never sit in memory whole.
class TextOut {
 public:
  TextOut() = default;
  explicit TextOut(std::ostream& sink) : mSink(&sink) { mText.reserve(kChunk + 4096); }
  /// Write the buffered text to the sink once it holds a chunk.
  void spill() {
    if (mSink && mText.size() >= kChunk) flush();
  }
  void flush() {
    if (!mSink) return;
    mSink->write(mText.data(), static_cast<std::streamsize>(mText.size()));
    mText.clear();
  }
  TextOut& operator<<(std::string_view text) {
    mText += text;
    return *this;
  }
  /// Append a formatted block: with a sink, written to it straight after the buffered text
  /// (no copy into the buffer), else appended.
  void block(std::string_view text) {
    if (!mSink) {
      mText += text;
      return;
    }
    flush();
    mSink->write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  TextOut& operator<<(char c) {
    mText += c;
    return *this;
  }
  TextOut& operator<<(long long value) { return number(value); }
  TextOut& operator<<(int value) { return number(value); }
  TextOut& operator<<(std::size_t value) { return number(value); }
  TextOut& operator<<(double value) { return number(value); }
  TextOut& operator<<(float value) { return number(value); }
  TextOut& point(const Eigen::Vector3d& p) { return *this << p[0] << ' ' << p[1] << ' ' << p[2]; }
  /// The OBJ line "v x y z" of @a p: the bytes of `<< "v " .point(p) << '\n'`, composed on
  /// the stack and appended once.
  void vertexLine(const Eigen::Vector3d& p) {
    char buffer[4 + 3 * 32];
    char* at = buffer;
    *at++ = 'v';
    for (int axis = 0; axis < 3; ++axis) {
      *at++ = ' ';
      at = std::to_chars(at, buffer + sizeof buffer, p[axis]).ptr;
    }
    *at++ = '\n';
    mText.append(buffer, at);
  }
  /// The OBJ line "f a b c ..." of a face (1-based): the bytes of `<< 'f'`, `<< ' ' << v + 1`
  /// per vertex, `<< '\n'`, composed on the stack and appended once (faces of up to 16).
  template <class Face>
  void faceLine(const Face& face) {
    constexpr std::size_t kMost = 16;
    if (face.size() > kMost) {
      *this << 'f';
      for (int v : face) *this << ' ' << v + 1;
      *this << '\n';
      return;
    }
    char buffer[2 + kMost * 12];
    char* at = buffer;
    *at++ = 'f';
    for (int v : face) {
      *at++ = ' ';
      at = std::to_chars(at, buffer + sizeof buffer, v + 1).ptr;
    }
    *at++ = '\n';
    mText.append(buffer, at);
  }
  std::string& str() { return mText; }

 private:
  template <class T>
  TextOut& number(T value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    mText.append(buffer, result.ptr);
    return *this;
  }
  static constexpr std::size_t kChunk = std::size_t(1) << 20;
  std::string mText;
  std::ostream* mSink = nullptr;
};

template <class T>
void appendLittleEndian(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  std::reverse(bytes, bytes + sizeof(T));
#endif
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void writeText(const fs::path& path, const std::string& text, bool binary) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); },
      binary);
}

// Write a file atomically through a TextOut that streams to it (the body calls spill()).
template <class Body>
void writeStreamed(const fs::path& path, bool binary, const Body& body) {
  writeFileAtomically(
      path,
      [&](std::ostream& stream) {
        TextOut out(stream);
        body(out);
        out.flush();
      },
      binary);
}

// Append line(i) for i in [0, count) to @a out, in order: blocks of lines are formatted in
// parallel (each line depends only on its index), then written in sequence, a batch at a time.
template <class Line>
void formatLines(TextOut& out, std::size_t count, const Line& line) {
  constexpr std::size_t kBlock = 8192, kBatch = 64;
  std::vector<TextOut> parts(std::min(kBatch, (count + kBlock - 1) / kBlock));
  for (std::size_t first = 0; first < count; first += kBlock * kBatch) {
    const std::size_t blocks = std::min(kBatch, (count - first + kBlock - 1) / kBlock);
    tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
      TextOut& part = parts[b];
      part.str().clear();
      const std::size_t begin = first + b * kBlock, end = std::min(count, begin + kBlock);
      for (std::size_t i = begin; i < end; ++i) line(part, i);
    });
    for (std::size_t b = 0; b < blocks; ++b) out.block(parts[b].str());
  }
}

// Group name of face i: per face, or through WriteOptions::faceGroups.
const std::string& faceGroupName(const WriteOptions& options, std::size_t i) {
  return options.faceGroups.empty() ? options.groupNames[i]
                                    : options.groupNames[std::size_t(options.faceGroups[i])];
}

// Whether face i > 0 starts a new group (its name differs from face i - 1's); faces of one
// group index share a name without comparing it.
bool newGroup(const WriteOptions& options, std::size_t i) {
  if (!options.faceGroups.empty() && options.faceGroups[i] == options.faceGroups[i - 1])
    return false;
  return faceGroupName(options, i) != faceGroupName(options, i - 1);
}

void checkPoints(const fs::path& path, const std::vector<Eigen::Vector3d>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError(path.string(), 0, "point " + std::to_string(i) + " is not finite",
                       "only finite coordinates can be written");
}

template <class Elements>
void checkElements(const fs::path& path, const Elements& elements, std::size_t pointCount,
                   const char* what) {
  for (std::size_t i = 0; i < elements.size(); ++i)
    for (int index : elements[i])
      if (index < 0 || static_cast<std::size_t>(index) >= pointCount)
        throw InputError(path.string(), 0,
                         std::string(what) + " " + std::to_string(i) + " has vertex index " +
                             std::to_string(index) + " out of range (" +
                             std::to_string(pointCount) + " points)");
}

template <class Faces>
void checkSurface(const fs::path& path, const std::vector<Eigen::Vector3d>& points,
                  const Faces& faces, const WriteOptions& options) {
  checkPoints(path, points);
  checkElements(path, faces, points.size(), "face");
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (faces[i].size() < 3)
      throw InputError(path.string(), 0,
                       "face " + std::to_string(i) + " has " + std::to_string(faces[i].size()) +
                           " vertices; a face needs at least 3");
  const auto checkSize = [&](std::size_t size, const char* what) {
    if (size != 0 && size != faces.size())
      throw InputError(
          path.string(), 0,
          std::to_string(size) + " " + what + " for " + std::to_string(faces.size()) + " faces",
          "give one per face or none");
  };
  if (options.faceGroups.empty()) {
    checkSize(options.groupNames.size(), "group names");
  } else {
    checkSize(options.faceGroups.size(), "face groups");
    for (std::size_t i = 0; i < options.faceGroups.size(); ++i)
      if (options.faceGroups[i] < 0 ||
          static_cast<std::size_t>(options.faceGroups[i]) >= options.groupNames.size())
        throw InputError(path.string(), 0,
                         "face " + std::to_string(i) + " is in group " +
                             std::to_string(options.faceGroups[i]) + " of " +
                             std::to_string(options.groupNames.size()),
                         "give every face a group index into groupNames");
  }
  checkSize(options.faceColors.size(), "face colours");
}

void commentLines(TextOut& out, const std::string& comment, std::string_view prefix) {
  std::size_t start = 0;
  while (start <= comment.size() && !comment.empty()) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    out << prefix << std::string_view(comment).substr(start, end - start) << '\n';
    start = end + 1;
  }
}

std::string groupName(const std::string& name) {
  std::string clean = name.empty() ? "default" : name;
  for (char& c : clean)
    if (isSpace(c)) c = '_';
  return clean;
}

template <class Faces>
void writeObj(const fs::path& path, const std::vector<Eigen::Vector3d>& points, const Faces& faces,
              const WriteOptions& options) {
  // One material per distinct colour, numbered in order of first use.
  std::vector<int> material(options.faceColors.size());
  std::string mtllib;
  if (!options.faceColors.empty()) {
    std::map<std::tuple<float, float, float>, int> ids;
    TextOut mtl;
    mtl << "# materials of " << path.filename().string() << '\n';
    for (std::size_t i = 0; i < material.size(); ++i) {
      const Eigen::Vector3f& c = options.faceColors[i];
      if (i > 0 && c == options.faceColors[i - 1]) {  // runs of one colour: no lookup
        material[i] = material[i - 1];
        continue;
      }
      const auto [it, added] =
          ids.emplace(std::make_tuple(c[0], c[1], c[2]), static_cast<int>(ids.size()));
      if (added)
        mtl << "newmtl color" << it->second << "\nKd " << c[0] << ' ' << c[1] << ' ' << c[2]
            << '\n';
      material[i] = it->second;
    }
    fs::path mtlPath = path;
    mtlPath.replace_extension(".mtl");
    writeText(mtlPath, mtl.str(), false);
    mtllib = mtlPath.filename().string();
  }
  const bool groups = !options.groupNames.empty();
  writeStreamed(path, false, [&](TextOut& out) {
    commentLines(out, options.comment, "# ");
    if (!mtllib.empty()) out << "mtllib " << mtllib << '\n';
    formatLines(out, points.size(), [&](TextOut& o, std::size_t i) { o.vertexLine(points[i]); });
    formatLines(out, faces.size(), [&](TextOut& o, std::size_t i) {
      if (groups && (i == 0 || newGroup(options, i)))
        o << "g " << groupName(faceGroupName(options, i)) << '\n';
      if (!material.empty() && (i == 0 || material[i] != material[i - 1]))
        o << "usemtl color" << material[i] << '\n';
      o.faceLine(faces[i]);
    });
  });
}

std::uint8_t colorByte(float c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
}

template <class Faces>
void writePly(const fs::path& path, const std::vector<Eigen::Vector3d>& points, const Faces& faces,
              const WriteOptions& options) {
  std::size_t largest = 0;
  for (const auto& f : faces) largest = std::max(largest, f.size());
  const bool wideCounts = largest > 255;
  const bool colors = !options.faceColors.empty();
  writeStreamed(path, true, [&](TextOut& header) {
    header << "ply\nformat binary_little_endian 1.0\n";
    commentLines(header, options.comment, "comment ");
    header << "element vertex " << points.size()
           << "\nproperty double x\nproperty double y\nproperty double z\n"
           << "element face " << faces.size() << "\nproperty list "
           << (wideCounts ? "uint" : "uchar") << " int vertex_indices\n";
    if (colors) header << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    header << "end_header\n";
    std::string& out = header.str();
    for (const auto& p : points) {
      for (int axis = 0; axis < 3; ++axis) appendLittleEndian(out, p[axis]);
      header.spill();
    }
    for (std::size_t i = 0; i < faces.size(); ++i) {
      if (wideCounts)
        appendLittleEndian(out, static_cast<std::uint32_t>(faces[i].size()));
      else
        appendLittleEndian(out, static_cast<std::uint8_t>(faces[i].size()));
      for (int v : faces[i]) appendLittleEndian(out, static_cast<std::int32_t>(v));
      if (colors)
        for (int c = 0; c < 3; ++c) appendLittleEndian(out, colorByte(options.faceColors[i][c]));
      header.spill();
    }
  });
}

template <class Faces>
void writeStl(const fs::path& path, const std::vector<Eigen::Vector3d>& points, const Faces& faces,
              const WriteOptions& options) {
  std::size_t triangles = 0;
  for (const auto& f : faces) triangles += f.size() - 2;
  if (triangles > UINT32_MAX)
    throw InputError(path.string(), 0, "too many triangles for binary STL");
  writeStreamed(path, true, [&](TextOut& text) {
    std::string& out = text.str();
    out = "polyfab binary STL";
    if (!options.comment.empty()) out += ": " + options.comment;
    out.resize(80, '\0');
    appendLittleEndian(out, static_cast<std::uint32_t>(triangles));
    const auto appendVector = [&](const Eigen::Vector3d& v) {
      for (int axis = 0; axis < 3; ++axis) appendLittleEndian(out, static_cast<float>(v[axis]));
    };
    for (const auto& f : faces) {
      for (std::size_t k = 1; k + 1 < f.size(); ++k) {
        const Eigen::Vector3d &a = points[f[0]], &b = points[f[k]], &c = points[f[k + 1]];
        const Eigen::Vector3d normal = (b - a).cross(c - a);
        const double length = normal.norm();
        appendVector(length > 0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::Zero());
        appendVector(a);
        appendVector(b);
        appendVector(c);
        appendLittleEndian(out, std::uint16_t{0});
      }
      text.spill();
    }
  });
}

std::string volumeWriteFix() {
  return "writeVolumeMesh writes .vtk (legacy VTK) and .mesh (MEDIT)";
}

void writeVtk(const fs::path& path, const Mesh& mesh) {
  TextOut out;
  out << "# vtk DataFile Version 3.0\npolyfab volume mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << mesh.points.size() << " double\n";
  for (const auto& p : mesh.points) out.point(p) << '\n';
  const bool tets = mesh.kind() == ElementKind::Tetrahedra;
  const std::size_t count = tets ? mesh.tets.size() : mesh.hexes.size();
  const std::size_t corners = tets ? 4 : 8;
  out << "CELLS " << count << ' ' << count * (corners + 1) << '\n';
  const auto cell = [&](const auto& element) {
    out << corners;
    for (int v : element) out << ' ' << v;
    out << '\n';
  };
  if (tets)
    std::for_each(mesh.tets.begin(), mesh.tets.end(), cell);
  else
    std::for_each(mesh.hexes.begin(), mesh.hexes.end(), cell);
  out << "CELL_TYPES " << count << '\n';
  for (std::size_t i = 0; i < count; ++i) out << (tets ? "10\n" : "12\n");
  writeText(path, out.str(), false);
}

template <class Element>
void meditSection(TextOut& out, const char* name, const std::vector<Element>& elements) {
  if (elements.empty()) return;
  out << name << '\n' << elements.size() << '\n';
  for (const auto& element : elements) {
    for (int v : element) out << v + 1 << ' ';
    out << "0\n";
  }
}

void writeMedit(const fs::path& path, const Mesh& mesh) {
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<int, 4>> quads;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    if (f.size() == 3)
      triangles.push_back({f[0], f[1], f[2]});
    else if (f.size() == 4)
      quads.push_back({f[0], f[1], f[2], f[3]});
    else
      throw InputError(path.string(), 0,
                       "face " + std::to_string(i) + " has " + std::to_string(f.size()) +
                           " vertices; MEDIT stores triangles and quadrilaterals only");
  }
  TextOut out;
  out << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << mesh.points.size() << '\n';
  for (const auto& p : mesh.points) out.point(p) << " 0\n";
  meditSection(out, "Triangles", triangles);
  meditSection(out, "Quadrilaterals", quads);
  meditSection(out, "Tetrahedra", mesh.tets);
  meditSection(out, "Hexahedra", mesh.hexes);
  out << "End\n";
  writeText(path, out.str(), false);
}

template <class Faces>
void writeSurface(const fs::path& path, const std::vector<Eigen::Vector3d>& points,
                  const Faces& faces, const WriteOptions& options) {
  const MeshFormat format = formatFromPath(path);
  checkSurface(path, points, faces, options);
  switch (format) {
    case MeshFormat::Obj:
      writeObj(path, points, faces, options);
      return;
    case MeshFormat::Ply:
      writePly(path, points, faces, options);
      return;
    case MeshFormat::Stl:
      writeStl(path, points, faces, options);
      return;
    default:
      throw InputError(path.string(), 0,
                       "writeMesh cannot write '" + path.extension().string() + "'",
                       "writeMesh writes .obj, .ply and .stl");
  }
}

}  // namespace

void writeMesh(const fs::path& path, const std::vector<Eigen::Vector3d>& points,
               const FaceList& faces, const WriteOptions& options) {
  writeSurface(path, points, faces, options);
}

void writeQuadMesh(const fs::path& path, const std::vector<Eigen::Vector3d>& points,
                   const std::vector<std::array<int, 4>>& quads, const WriteOptions& options) {
  writeSurface(path, points, quads, options);
}

void writeTriangleMesh(const fs::path& path, const std::vector<Eigen::Vector3d>& points,
                       const std::vector<std::array<int, 3>>& triangles,
                       const WriteOptions& options) {
  writeSurface(path, points, triangles, options);
}

void writeVolumeMesh(const fs::path& path, const Mesh& mesh) {
  const MeshFormat format = formatFromPath(path);
  if (format != MeshFormat::Vtk && format != MeshFormat::Medit)
    throw InputError(path.string(), 0,
                     "writeVolumeMesh cannot write '" + path.extension().string() + "'",
                     volumeWriteFix());
  if (!mesh.isVolume())
    throw InputError(path.string(), 0, "writeVolumeMesh needs tetrahedra or hexahedra",
                     "write a surface with writeMesh");
  if (!mesh.tets.empty() && !mesh.hexes.empty())
    throw InputError(path.string(), 0, "mixed volume mesh: both tetrahedra and hexahedra",
                     "write all-tet or all-hex meshes");
  checkPoints(path, mesh.points);
  checkElements(path, mesh.faces, mesh.points.size(), "face");
  checkElements(path, mesh.tets, mesh.points.size(), "tetrahedron");
  checkElements(path, mesh.hexes, mesh.points.size(), "hexahedron");
  if (format == MeshFormat::Vtk)
    writeVtk(path, mesh);
  else
    writeMedit(path, mesh);
}

}  // namespace polyfab::io
