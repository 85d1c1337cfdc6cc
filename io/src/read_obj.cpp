// OBJ: `v x y z` and `f a b c ...`, read in chunks of whole lines in parallel.
#include <tbb/parallel_for.h>

#include <cstring>

#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

/// Statements that carry nothing polyfab uses but are valid OBJ: skipped without a word.
bool isKnownObjStatement(std::string_view key) {
  static const std::string_view kKnown[] = {
      "vt",        "vn",     "vp",     "l",      "p",        "g",        "o",    "s",
      "mg",        "usemtl", "mtllib", "usemap", "maplib",   "cstype",   "deg",  "bmat",
      "step",      "curv",   "curv2",  "surf",   "parm",     "trim",     "hole", "scrv",
      "sp",        "end",    "con",    "bevel",  "c_interp", "d_interp", "lod",  "shadow_obj",
      "trace_obj", "ctech",  "stech",  "call",   "csh"};
  return std::find(std::begin(kKnown), std::end(kKnown), key) != std::end(kKnown);
}

/// What one chunk of lines holds. Face corners are global 0-based vertex indices, except the
/// relative ones (`-k`), which hold (vertices of this chunk before the face) - k until merged.
struct ObjChunk {
  std::vector<Eigen::Vector3d> points;
  std::vector<int> corners;
  std::vector<std::size_t> faceEnds;
  std::vector<std::size_t> relative;                      // positions in corners
  std::vector<std::pair<std::size_t, int>> forwardFaces;  // (face, line), first chunk only
  std::size_t unknown = 0;                                // unknown statements
  int unknownLine = 0;
  std::string unknownKey;
};

/// The vertex index of an OBJ face corner `v`, `v/vt`, `v//vn` or `v/vt/vn` (1-based or negative).
long long objCorner(const Scanner& s, std::string_view token) {
  const std::size_t slash = token.find('/');
  const long long index =
      s.toInt(slash == std::string_view::npos ? token : token.substr(0, slash), "a vertex index");
  if (index == 0)
    s.fail(s.tokenLine(), "vertex index 0 is invalid", "OBJ indices start at 1 (or are negative)");
  return index;
}

void readFace(Scanner& s, bool first, ObjChunk& c) {
  bool forward = false;
  const auto count = static_cast<long long>(c.points.size());
  const std::size_t begin = c.corners.size();
  for (std::string_view token = s.nextInLine(); !token.empty(); token = s.nextInLine()) {
    long long index = objCorner(s, token);
    if (index < 0) {
      if (first && count + index < 0)
        s.fail(s.tokenLine(),
               "relative vertex index " + std::to_string(index) + " out of range: only " +
                   std::to_string(count) + " vertices precede it",
               "fix the face");
      if (count + index < INT_MIN) s.fail(s.tokenLine(), "relative vertex index out of range");
      c.relative.push_back(c.corners.size());
      index = count + index;
    } else {
      if (index > INT_MAX) s.checkIndex(index, index - 1, 1, c.points.size());
      forward = forward || index > count;
      --index;
    }
    c.corners.push_back(static_cast<int>(index));
  }
  checkFaceSize(s, c.corners.size() - begin);
  if (forward && first) c.forwardFaces.emplace_back(c.faceEnds.size(), s.tokenLine());
  c.faceEnds.push_back(c.corners.size());
}

/// Parse whole lines of OBJ; @a first: the chunk starts the file (relative indices are checked).
void readChunk(Scanner& s, bool first, ObjChunk& c) {
  while (!s.atEnd()) {
    const std::string_view key = s.nextInLine();
    if (key == "v") {
      Eigen::Vector3d p;
      for (int axis = 0; axis < 3; ++axis) {
        const std::string_view token = s.nextInLine();
        if (token.empty())
          s.fail(s.line(), "vertex with fewer than 3 coordinates", "write `v x y z`");
        p[axis] = s.toDouble(token, "coordinate");
      }
      c.points.push_back(p);
    } else if (key == "f") {
      readFace(s, first, c);
    } else if (!isKnownObjStatement(key) && c.unknown++ == 0) {
      c.unknownLine = s.tokenLine();
      c.unknownKey = std::string(key.substr(0, 32));
    }
    s.skipLine();
  }
}

/// Concatenate the chunks in order into a mesh; false when an index is out of range (the caller
/// then reads the file in one pass for the exact error).
bool merge(std::vector<ObjChunk>& chunks, Scanner& s, Mesh& mesh) {
  std::vector<std::size_t> pointStart(chunks.size() + 1, 0), faceStart(chunks.size() + 1, 0);
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    pointStart[i + 1] = pointStart[i] + chunks[i].points.size();
    faceStart[i + 1] = faceStart[i] + chunks[i].faceEnds.size();
  }
  const std::size_t total = pointStart.back();
  std::vector<std::size_t> cornerStart(chunks.size() + 1, 0);
  for (std::size_t i = 0; i < chunks.size(); ++i)
    cornerStart[i + 1] = cornerStart[i] + chunks[i].corners.size();
  for (const auto& [face, line] : chunks[0].forwardFaces) {
    const ObjChunk& c = chunks[0];
    for (std::size_t k = face ? c.faceEnds[face - 1] : 0; k < c.faceEnds[face]; ++k)
      if (static_cast<std::size_t>(c.corners[k]) >= total)
        s.fail(line,
               "vertex index " + std::to_string(c.corners[k] + 1) + " out of range: the file has " +
                   std::to_string(total) + " vertices",
               "fix the face or add the missing vertices");
  }
  mesh.points.resize(total);
  std::vector<int> corners(cornerStart.back());
  std::vector<std::size_t> ends(faceStart.back());
  std::atomic<bool> ok{true};
  tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t i) {
    ObjChunk& c = chunks[i];
    for (std::size_t k : c.relative) c.corners[k] += static_cast<int>(pointStart[i]);
    std::copy(c.points.begin(), c.points.end(),
              mesh.points.begin() + std::ptrdiff_t(pointStart[i]));
    for (int v : c.corners)
      if (v < 0 || static_cast<std::size_t>(v) >= total) ok = false;
    std::copy(c.corners.begin(), c.corners.end(), corners.begin() + std::ptrdiff_t(cornerStart[i]));
    for (std::size_t f = 0; f < c.faceEnds.size(); ++f)
      ends[faceStart[i] + f] = cornerStart[i] + c.faceEnds[f];
    c = ObjChunk();
  });
  mesh.faces = FaceList(std::move(corners), std::move(ends));
  return ok;
}

void warnUnknown(const std::vector<ObjChunk>& chunks, Scanner& s) {
  std::size_t unknown = 0;
  const ObjChunk* first = nullptr;
  for (const ObjChunk& c : chunks) {
    unknown += c.unknown;
    if (!first && c.unknown > 0) first = &c;
  }
  if (first)
    s.warn(first->unknownLine, "ignored " + std::to_string(unknown) + " unknown OBJ statement" +
                                   (unknown == 1 ? "" : "s") + ", the first '" + first->unknownKey +
                                   "'");
}

Mesh readChunks(std::string_view data, const std::string& file, std::size_t chunkBytes) {
  // Chunk boundaries just after a newline, so that every chunk holds whole lines.
  std::vector<std::size_t> starts{0};
  while (data.size() - starts.back() > 2 * chunkBytes) {
    const std::size_t from = starts.back() + chunkBytes;
    const void* newline = std::memchr(data.data() + from, '\n', data.size() - from);
    if (!newline) break;
    starts.push_back(std::size_t(static_cast<const char*>(newline) - data.data()) + 1);
  }
  starts.push_back(data.size());
  const std::size_t n = starts.size() - 1;
  // Chunks count their lines from 1: only a warning needs the global line (errors are reported
  // by the one-pass reader), so the lines before a chunk are counted only then.
  std::vector<ObjChunk> chunks(n);
  std::atomic<bool> failed{false};
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    Scanner s(file, data.substr(starts[i], starts[i + 1] - starts[i]), true);
    if (n == 1) return readChunk(s, true, chunks[i]);  // errors propagate as they are
    try {
      readChunk(s, i == 0, chunks[i]);
    } catch (const Error&) {
      failed = true;
    }
  });
  for (std::size_t i = 0; i < n; ++i)
    if (chunks[i].unknown > 0) {
      chunks[i].unknownLine +=
          int(std::count(data.begin(), data.begin() + std::ptrdiff_t(starts[i]), '\n'));
      break;
    }
  Scanner whole(file, data, true);
  if (failed) return readObjSequential(data, file);
  warnUnknown(chunks, whole);
  Mesh mesh;
  if (!merge(chunks, whole, mesh)) return readObjSequential(data, file);
  mesh.warnings = whole.takeWarnings();
  return mesh;
}

}  // namespace

Mesh readObjSequential(std::string_view data, const std::string& file) {
  std::vector<ObjChunk> chunks(1);
  Scanner s(file, data, true);
  readChunk(s, true, chunks[0]);
  warnUnknown(chunks, s);
  Mesh mesh;
  if (!merge(chunks, s, mesh))  // a relative index of the first chunk is checked while reading
    s.fail(s.endLine(), "vertex index out of range");
  mesh.warnings = s.takeWarnings();
  return mesh;
}

Mesh readObj(std::string_view data, const std::string& file) {
  return readChunks(data, file, std::size_t(1) << 20);
}

}  // namespace polyfab::io::detail
