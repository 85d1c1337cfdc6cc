// PLY: ascii and binary_little_endian; the vertex x, y, z and the face vertex_indices list.
#include <cstdint>
#include <cstring>

#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool plyType(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : kNames)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t plySize(PlyType type) {
  switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool plyIsInteger(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

/// What a property is to polyfab: a coordinate, the face's vertex list, or data to skip.
enum class PlyRole { Skip, X, Y, Z, Indices };

struct PlyProperty {
  PlyType type = PlyType::Float32;
  bool isList = false;
  PlyType countType = PlyType::UInt8;
  PlyRole role = PlyRole::Skip;
  std::string name;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  int line = 0;
  std::vector<PlyProperty> properties;
};

/// ASCII PLY body values: whitespace-separated tokens.
class PlyAsciiReader {
 public:
  explicit PlyAsciiReader(Scanner& s) : mScanner(s) {}
  long long integer(PlyType, const std::string& what) { return mScanner.readInt(what); }
  double real(PlyType) { return mScanner.readDouble("coordinate"); }
  int index(PlyType, std::size_t vertexCount) { return mScanner.readIndex(0, vertexCount); }
  void skip(PlyType) { mScanner.expect("a property value"); }
  void checkListCount(long long count) {
    mScanner.checkCount(count, mScanner.tokenLine(), "list entries");
  }
  void checkFaceSize(std::size_t size) const { detail::checkFaceSize(mScanner, size); }

 private:
  Scanner& mScanner;
};

/// Binary little-endian PLY body values. Errors name the line after end_header and the byte.
class PlyBinaryReader {
 public:
  PlyBinaryReader(const Scanner& s, std::size_t start, int line)
      : mScanner(s), mData(s.data()), mPos(start), mLine(line) {}

  long long integer(PlyType type, const std::string&) {
    const double value = load(type);
    return static_cast<long long>(value);
  }
  double real(PlyType type) {
    const std::size_t at = mPos;
    const double value = load(type);
    if (!std::isfinite(value)) fail("non-finite coordinate at byte " + std::to_string(at));
    return value;
  }
  int index(PlyType type, std::size_t vertexCount) {
    const std::size_t at = mPos;
    const long long value = integer(type, "");
    if (value < 0 || static_cast<unsigned long long>(value) >= vertexCount)
      fail("vertex index " + std::to_string(value) + " at byte " + std::to_string(at) +
               " out of range: the file has " + std::to_string(vertexCount) + " vertices",
           "fix the face or the vertex count");
    return static_cast<int>(value);
  }
  void skip(PlyType type) {
    need(plySize(type));
    mPos += plySize(type);
  }
  void checkListCount(long long count) { mScanner.checkCount(count, mLine, "list entries"); }
  std::size_t position() const { return mPos; }
  void checkFaceSize(std::size_t size) const {
    if (size < 3)
      fail("face with " + std::to_string(size) + " vertices", "a face needs at least 3 vertices");
  }

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& fix = {}) const {
    mScanner.fail(mLine, what + " (binary data after the header)", fix);
  }
  void need(std::size_t bytes) const {
    if (mData.size() - mPos < bytes)
      mScanner.fail(mLine,
                    "truncated file: the binary data ends at byte " + std::to_string(mData.size()) +
                        " before all declared elements are read",
                    "the file was cut short; export it again");
  }
  template <class T>
  T loadAs() {
    need(sizeof(T));
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, mData.data() + mPos, sizeof(T));
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    std::reverse(bytes, bytes + sizeof(T));
#endif
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    mPos += sizeof(T);
    return value;
  }
  double load(PlyType type) {
    switch (type) {
      case PlyType::Int8:
        return loadAs<std::int8_t>();
      case PlyType::UInt8:
        return loadAs<std::uint8_t>();
      case PlyType::Int16:
        return loadAs<std::int16_t>();
      case PlyType::UInt16:
        return loadAs<std::uint16_t>();
      case PlyType::Int32:
        return loadAs<std::int32_t>();
      case PlyType::UInt32:
        return loadAs<std::uint32_t>();
      case PlyType::Float32:
        return loadAs<float>();
      case PlyType::Float64:
        return loadAs<double>();
    }
    return 0;
  }

  const Scanner& mScanner;
  std::string_view mData;
  std::size_t mPos;
  int mLine;
};

template <class Reader>
void readPlyBody(Reader& reader, const std::vector<PlyElement>& elements, std::size_t vertexCount,
                 Mesh& mesh) {
  for (const PlyElement& element : elements) {
    const bool isVertex = element.name == "vertex";
    if (isVertex) mesh.points.reserve(static_cast<std::size_t>(element.count));
    bool faceElement = false;
    for (const PlyProperty& property : element.properties)
      faceElement = faceElement || property.role == PlyRole::Indices;
    if (faceElement)
      mesh.faces.reserve(mesh.faces.size() + static_cast<std::size_t>(element.count));
    std::vector<int> face;
    for (long long i = 0; i < element.count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      face.clear();
      bool hasFace = false;
      for (const PlyProperty& property : element.properties) {
        if (property.isList) {
          const long long count = reader.integer(property.countType, "a list count");
          reader.checkListCount(count);
          hasFace = hasFace || property.role == PlyRole::Indices;
          for (long long j = 0; j < count; ++j) {
            if (property.role == PlyRole::Indices)
              face.push_back(reader.index(property.type, vertexCount));
            else
              reader.skip(property.type);
          }
        } else if (property.role != PlyRole::Skip) {
          p[static_cast<int>(property.role) - static_cast<int>(PlyRole::X)] =
              reader.real(property.type);
        } else {
          reader.skip(property.type);
        }
      }
      if (isVertex) mesh.points.push_back(p);
      if (hasFace) {
        reader.checkFaceSize(face.size());
        mesh.faces.push_back(face.begin(), face.end());
      }
    }
  }
}

/// One warning naming the elements and properties polyfab skips (normals, colours, edges ...).
void warnIgnored(Scanner& s, int line, const std::vector<PlyElement>& elements) {
  std::string ignored;
  for (const PlyElement& element : elements) {
    const bool used = element.name == "vertex" || element.name == "face";
    if (!used) {
      ignored += std::string(ignored.empty() ? "" : "; ") + "element " + element.name + " (" +
                 std::to_string(element.count) + ")";
      continue;
    }
    std::string names;
    for (const PlyProperty& p : element.properties)
      if (p.role == PlyRole::Skip) names += " " + p.name;
    if (!names.empty())
      ignored += std::string(ignored.empty() ? "" : "; ") + element.name + " properties" + names;
  }
  if (!ignored.empty()) s.warn(line, "ignored PLY data polyfab does not use: " + ignored);
}

PlyType plyTypeToken(Scanner& s, int line) {
  const std::string_view name = s.nextInLine();
  PlyType type = PlyType::Float32;
  if (!plyType(name, type))
    s.fail(line, "unknown PLY property type '" + std::string(name) + "'",
           "use char, uchar, short, ushort, int, uint, float or double");
  return type;
}

PlyProperty plyProperty(Scanner& s, const PlyElement& element, int line) {
  PlyProperty property;
  std::string_view first = s.nextInLine();
  if (first == "list") {
    property.isList = true;
    property.countType = plyTypeToken(s, line);
    property.type = plyTypeToken(s, line);
  } else {
    PlyType type = PlyType::Float32;
    if (!plyType(first, type))
      s.fail(line, "unknown PLY property type '" + std::string(first) + "'",
             "use char, uchar, short, ushort, int, uint, float or double");
    property.type = type;
  }
  const std::string_view name = s.nextInLine();
  if (name.empty()) s.fail(line, "PLY property without a name");
  property.name = std::string(name.substr(0, 32));
  if (element.name == "vertex" && !property.isList && name.size() == 1 && name[0] >= 'x' &&
      name[0] <= 'z')
    property.role = static_cast<PlyRole>(static_cast<int>(PlyRole::X) + (name[0] - 'x'));
  if (element.name == "face" && property.isList &&
      (name == "vertex_indices" || name == "vertex_index")) {
    if (!plyIsInteger(property.countType) || !plyIsInteger(property.type))
      s.fail(line, "face vertex list with a floating-point count or index type",
             "declare it as `property list uchar int vertex_indices`");
    property.role = PlyRole::Indices;
  }
  if (property.isList && !plyIsInteger(property.countType))
    s.fail(line, "PLY list with a floating-point count type", "use an integer count type");
  return property;
}

Mesh readPlyScanner(Scanner& s) {
  if (s.nextInLine() != "ply")
    s.fail(1, "missing 'ply' magic on the first line", "a PLY file begins with the line `ply`");
  s.skipLine();
  bool binary = false, haveFormat = false;
  std::vector<PlyElement> elements;
  while (true) {
    if (s.remaining() == 0) s.failTruncated("end_header");
    const int line = s.line();
    const std::string_view key = s.nextInLine();
    if (key == "end_header") {
      s.skipLine();
      break;
    }
    if (key == "format") {
      const std::string_view format = s.nextInLine();
      if (format == "binary_big_endian")
        s.fail(line, "big-endian binary PLY is not supported",
               "convert it to binary_little_endian or ascii");
      if (format != "ascii" && format != "binary_little_endian")
        s.fail(line, "unknown PLY format '" + std::string(format) + "'",
               "use ascii or binary_little_endian");
      binary = format == "binary_little_endian";
      haveFormat = true;
    } else if (key == "element") {
      PlyElement element;
      element.name = std::string(s.nextInLine().substr(0, 64));
      element.count = s.toInt(s.nextInLine(), "an element count");
      element.line = line;
      elements.push_back(std::move(element));
    } else if (key == "property") {
      if (elements.empty()) s.fail(line, "PLY property before any element");
      elements.back().properties.push_back(plyProperty(s, elements.back(), line));
    } else if (!key.empty() && key != "comment" && key != "obj_info") {
      s.fail(line, "unexpected PLY header line '" + std::string(key) + " ...'",
             "the header has format, element, property, comment and end_header lines");
    }
    s.skipLine();
  }
  const int headerEnd = s.line() - 1;
  if (!haveFormat) s.fail(headerEnd, "PLY header without a format line");

  // Check every count against the bytes that follow before anything is reserved.
  std::size_t available = s.remaining() + (binary ? 0 : 1), vertexCount = 0;
  bool haveVertices = false;
  for (const PlyElement& element : elements) {
    std::size_t minBytes = 0;
    for (const PlyProperty& p : element.properties)
      minBytes += binary ? plySize(p.isList ? p.countType : p.type) : 2;
    minBytes = std::max<std::size_t>(minBytes, 1);
    const std::size_t count =
        s.checkCount(element.count, element.line, element.name + " elements", minBytes, available);
    available -= count * minBytes;
    if (element.name == "vertex") {
      int axes = 0;
      for (const PlyProperty& p : element.properties) axes += p.role != PlyRole::Skip;
      if (axes != 3)
        s.fail(element.line, "the vertex element lacks an x, y or z property",
               "declare `property float x` (and y, z)");
      vertexCount = count;
      haveVertices = true;
    }
  }
  if (!haveVertices) s.fail(headerEnd, "PLY header without a vertex element");
  warnIgnored(s, headerEnd, elements);

  Mesh mesh;
  if (binary) {
    PlyBinaryReader reader(s, s.position(), headerEnd + 1);
    readPlyBody(reader, elements, vertexCount, mesh);
    const std::size_t rest = s.data().size() - reader.position();
    if (rest > 0)
      s.warn(headerEnd, "ignored " + std::to_string(rest) +
                            " bytes after the last element declared in the header");
  } else {
    PlyAsciiReader reader(s);
    readPlyBody(reader, elements, vertexCount, mesh);
    warnTrailing(s, "the last element declared in the header");
  }
  return mesh;
}

}  // namespace

Mesh readPly(std::string_view data, const std::string& file) {
  return readWith(data, file, false, readPlyScanner);
}

}  // namespace polyfab::io::detail
