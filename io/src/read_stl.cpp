// STL, binary or ASCII: a triangle soup, welded into a mesh by identical coordinates.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "readers.h"
#include "scanner.h"

namespace polyfab::io::detail {

namespace {

/// Welds corners with bit-identical coordinates (+0 and -0 alike) into one vertex, numbered in
/// order of first use: the same file always gives the same mesh. Keyed by the coordinates' bits
/// (Word: std::uint32_t for a binary file's floats, which double holds exactly, std::uint64_t
/// for ASCII's doubles). An open-addressing table kept at most half full whose slots hold the
/// key beside its vertex, so a lookup reads one slot, not a slot and the vertex it names;
/// behind it a small table of recent corners that stays in the first-level cache (neighbouring
/// triangles share corners). The caller keeps the vertices: add() numbers a new one @a count,
/// the number it has so far.
template <class Word>
class Welder {
 public:
  using Key = std::array<Word, 3>;
  explicit Welder(std::size_t triangles) {
    std::size_t slots = 1024;
    while (slots < std::min<std::size_t>(triangles, std::size_t(1) << 26)) slots *= 2;
    mSlots.assign(slots, Slot{});
  }
  int add(const Key& key, std::size_t count) {
    const std::size_t h = hash(key);
    Slot& recent = mRecent[h & (kRecent - 1)];
    if (recent.vertex >= 0 && same(recent.key, key)) return recent.vertex;
    if (2 * (count + 1) > mSlots.size()) grow();
    const std::size_t mask = mSlots.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      Slot& slot = mSlots[i];
      if (slot.vertex < 0) {
        slot = {key, int(count)};
        recent = slot;
        return slot.vertex;
      }
      if (same(slot.key, key)) {
        recent = slot;
        return slot.vertex;
      }
    }
  }
  /// add(), appending the point of a new key to @a points.
  int add(const Key& key, std::vector<Eigen::Vector3d>& points) {
    const int v = add(key, points.size());
    if (std::size_t(v) == points.size()) points.push_back(point(key));
    return v;
  }
  static Key key(Eigen::Vector3d p) {
    static_assert(sizeof(Word) == sizeof(double));
    p += Eigen::Vector3d::Zero();  // -0 becomes +0
    Key k;
    std::memcpy(k.data(), p.data(), sizeof k);
    return k;
  }
  static Eigen::Vector3d point(const Key& key) {
    if constexpr (sizeof(Word) == sizeof(float)) {
      std::array<float, 3> f;
      std::memcpy(f.data(), key.data(), sizeof f);
      return Eigen::Vector3d(f[0], f[1], f[2]);
    } else {
      Eigen::Vector3d p;
      std::memcpy(p.data(), key.data(), sizeof key);
      return p;
    }
  }

 private:
  struct Slot {
    Key key{};
    int vertex = -1;
  };
  static constexpr std::size_t kRecent = 1024;
  // Word by word: std::array's == (and a memcmp) called memcmp here, 30% of the read.
  static bool same(const Key& a, const Key& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
  static std::size_t hash(const Key& k) {
    if constexpr (sizeof(Word) == sizeof(float)) {
      std::uint64_t h = (std::uint64_t(k[0]) << 32 | k[1]) * 0x9E3779B97F4A7C15ull;
      h = (h ^ (h >> 29) ^ k[2]) * 0xBF58476D1CE4E5B9ull;
      return std::size_t(h ^ (h >> 32));
    } else {
      std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
      h = (h ^ (h >> 29) ^ k[1]) * 0xBF58476D1CE4E5B9ull;
      h = (h ^ (h >> 32) ^ k[2]) * 0x94D049BB133111EBull;
      return std::size_t(h ^ (h >> 31));
    }
  }
  void grow() {
    std::vector<Slot> old(mSlots.size() * 2);
    old.swap(mSlots);
    const std::size_t mask = mSlots.size() - 1;
    for (const Slot& slot : old) {
      if (slot.vertex < 0) continue;
      std::size_t i = hash(slot.key) & mask;
      while (mSlots[i].vertex >= 0) i = (i + 1) & mask;
      mSlots[i] = slot;
    }
  }
  std::vector<Slot> mSlots;
  std::array<Slot, kRecent> mRecent{};
};
using FloatWelder = Welder<std::uint32_t>;   // binary files
using DoubleWelder = Welder<std::uint64_t>;  // ASCII files

// The key of corner k of triangle t (FloatWelder), or false if a coordinate is not finite.
bool corner(std::string_view data, std::uint64_t t, int k, FloatWelder::Key& key) {
  const char* record = data.data() + 84 + 50 * t + 12 + 12 * k;  // after the facet normal
  bool finite = true;
  for (int axis = 0; axis < 3; ++axis) {
    std::uint32_t bits;
    std::memcpy(&bits, record + 4 * axis, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    bits = __builtin_bswap32(bits);
#endif
    finite = finite && (bits & 0x7f800000u) != 0x7f800000u;
    key[std::size_t(axis)] = (bits & 0x7fffffffu) == 0 ? 0 : bits;  // -0 as +0
  }
  return finite;
}

[[noreturn]] void nonFinite(const std::string& file, std::uint64_t t, std::uint64_t k) {
  throw InputError(file, 0,
                   "non-finite coordinate in triangle " + std::to_string(t + 1) +
                       " (binary STL, byte " + std::to_string(84 + 50 * t + 12 + 12 * k) + ")",
                   "every coordinate must be a finite number");
}

/// One pass: every corner welded in file order.
Mesh readBinaryInOnePass(std::string_view data, const std::string& file, std::uint64_t count) {
  Mesh mesh;
  FloatWelder welder(count);
  mesh.faces.reserve(count);
  FloatWelder::Key key;
  for (std::uint64_t t = 0; t < count; ++t) {
    std::array<int, 3> face;
    for (int k = 0; k < 3; ++k) {
      if (!corner(data, t, k, key)) nonFinite(file, t, std::uint64_t(k));
      face[std::size_t(k)] = welder.add(key, mesh.points);
    }
    mesh.faces.push_back(face);
  }
  return mesh;
}

}  // namespace

// Blocks of triangles decoded and welded on any thread, each into its own vertices in order of
// first use; then the blocks' vertices welded into the mesh in block order, which numbers every
// vertex as one pass over the file does (a vertex is first used in the first block that uses
// it, in that block's order); then the faces renumbered on any thread. On one thread (or one
// block) the one pass, which is quicker alone; readStl() takes it on two threads too: the
// serial weld of the blocks' vertices misses the cache about as often as the whole one pass
// does (its small table of recent corners catches the rest), so two threads were slower
// (bench_io read/stl/1024: 1.2-1.3 GB/s in blocks, 1.6-1.7 GB/s in one pass).
Mesh readBinaryStl(std::string_view data, const std::string& file, std::uint64_t count,
                   bool inBlocks) {
  constexpr std::uint64_t kBlock = std::uint64_t(1) << 15;
  if (!inBlocks) return readBinaryInOnePass(data, file, count);
  constexpr std::uint64_t kNone = ~std::uint64_t(0);
  struct Block {
    std::vector<FloatWelder::Key> vertices;  ///< its own, in order of first use
    std::vector<int> corners;                ///< 3 per triangle, into vertices
    std::uint64_t bad = kNone;               ///< its first non-finite corner: triangle * 3 + corner
  };
  std::vector<Block> blocks(std::size_t((count + kBlock - 1) / kBlock));
  tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
    Block& block = blocks[b];
    const std::uint64_t first = b * kBlock, last = std::min(count, first + kBlock);
    FloatWelder welder(last - first);
    block.corners.reserve(3 * (last - first));
    FloatWelder::Key key;
    for (std::uint64_t t = first; t < last; ++t) {
      for (int k = 0; k < 3; ++k) {
        if (!corner(data, t, k, key)) {
          block.bad = 3 * t + std::uint64_t(k);
          return;
        }
        const int v = welder.add(key, block.vertices.size());
        if (std::size_t(v) == block.vertices.size()) block.vertices.push_back(key);
        block.corners.push_back(v);
      }
    }
  });
  for (const Block& block : blocks)
    if (block.bad != kNone) nonFinite(file, block.bad / 3, block.bad % 3);
  Mesh mesh;
  FloatWelder welder(count);
  std::vector<std::vector<int>> global(blocks.size());  // per block: its vertex -> the mesh's
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    global[b].reserve(blocks[b].vertices.size());
    for (const FloatWelder::Key& key : blocks[b].vertices)
      global[b].push_back(welder.add(key, mesh.points));
    blocks[b].vertices = {};
  }
  mesh.faces.assignUniform(count, 3);
  tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
    const std::vector<int>& corners = blocks[b].corners;
    const std::vector<int>& to = global[b];
    for (std::size_t i = 0; i + 2 < corners.size(); i += 3) {
      const FaceList::Face face = mesh.faces[b * kBlock + i / 3];
      for (std::size_t k = 0; k < 3; ++k) face[k] = to[std::size_t(corners[i + k])];
    }
  });
  return mesh;
}

namespace {

Mesh readBinary(std::string_view data, const std::string& file, std::uint64_t count) {
  const std::size_t threads =
      std::min(std::size_t(tbb::this_task_arena::max_concurrency()),
               tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  return readBinaryStl(data, file, count, threads > 2);
}

void expectWord(Scanner& s, std::string_view word) {
  const std::string_view token = s.expect("'" + std::string(word) + "'");
  if (!equalsIgnoreCase(token, word))
    s.fail(s.tokenLine(),
           "expected '" + std::string(word) + "', found '" + std::string(token.substr(0, 40)) + "'",
           "an ASCII STL facet is `facet normal n n n`, `outer loop`, three `vertex x y z`, "
           "`endloop`, `endfacet`");
}

Mesh readAscii(std::string_view data, const std::string& file) {
  Scanner s(file, data, false);
  Mesh mesh;
  DoubleWelder welder(data.size() / 200);
  bool inSolid = false, any = false;
  while (true) {
    const std::string_view key = s.next();
    if (key.empty()) break;
    if (!inSolid) {
      if (!equalsIgnoreCase(key, "solid")) {
        if (!any)
          s.fail(s.tokenLine(),
                 "not an STL file: it starts with '" + std::string(key.substr(0, 40)) + "'");
        const int line = s.tokenLine();
        const std::string text = std::string(key) + std::string(s.restOfLine());
        s.warn(line, "ignored the text after endsolid ('" + text.substr(0, 40) +
                         (text.size() > 40 ? " ...'" : "'") + ")");
        break;
      }
      s.restOfLine();  // the solid's name
      inSolid = any = true;
    } else if (equalsIgnoreCase(key, "endsolid")) {
      s.restOfLine();
      inSolid = false;
    } else if (equalsIgnoreCase(key, "facet")) {
      expectWord(s, "normal");
      s.readPoint();
      expectWord(s, "outer");
      expectWord(s, "loop");
      std::array<int, 3> face;
      for (int& v : face) {
        expectWord(s, "vertex");
        v = welder.add(DoubleWelder::key(s.readPoint()), mesh.points);
      }
      expectWord(s, "endloop");
      expectWord(s, "endfacet");
      mesh.faces.push_back(face);
    } else {
      s.fail(s.tokenLine(), "unexpected '" + std::string(key.substr(0, 40)) + "' in an STL solid",
             "a solid holds facets and ends with endsolid");
    }
  }
  if (inSolid) s.failTruncated("endsolid");
  mesh.warnings = s.takeWarnings();
  return mesh;
}

}  // namespace

Mesh readStl(std::string_view data, const std::string& file) {
  // Binary: an 80-byte header, a triangle count, 50 bytes per triangle. Its header may begin
  // with "solid" too, so the exact size decides first.
  if (data.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    count = __builtin_bswap32(count);
#endif
    const std::uint64_t expected = 84 + 50 * std::uint64_t(count);
    if (expected == data.size()) return readBinary(data, file, count);
    std::size_t start = 0;
    while (start < data.size() && isSpace(data[start])) ++start;
    const bool ascii = data.size() - start >= 5 && equalsIgnoreCase(data.substr(start, 5), "solid");
    if (!ascii) {
      if (expected > data.size())
        throw InputError(file, 0,
                         "truncated binary STL: the header declares " + std::to_string(count) +
                             " triangles (" + std::to_string(expected) +
                             " bytes) but the file has " + std::to_string(data.size()) + " bytes",
                         "the file was cut short; export it again");
      Mesh mesh = readBinary(data, file, count);
      mesh.warnings.push_back(file + ": ignored " + std::to_string(data.size() - expected) +
                              " bytes after the " + std::to_string(count) +
                              " triangles the binary STL header declares");
      return mesh;
    }
  }
  return readAscii(data, file);
}

}  // namespace polyfab::io::detail
