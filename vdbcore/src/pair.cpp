#include <polyfab/detail/rows.h>
#include <polyfab/detail/union_find.h>
#include <polyfab/io/error.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/vdbcore/pair.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <numeric>
#include <sstream>

#include "volume_repair.h"

namespace polyfab::vdbcore {

namespace {

constexpr std::array<std::array<int, 4>, 6> kHexTets{
    {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}}};

std::string elementString(io::FaceList::ConstFace e) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < e.size(); ++i) s << (i ? " " : "") << e[i] + 1;
  s << ")";
  return s.str();
}

// Elements of a mesh as vertex lists: surface faces, tets or hexes.
// Surface faces are returned as they are (no copy of millions of small vectors); tets and
// hexes are copied into @a storage.
const io::FaceList& elementsOf(const io::Mesh& m, io::FaceList& storage) {
  if (!m.tets.empty())
    for (const auto& t : m.tets) storage.push_back(t);
  else if (!m.hexes.empty())
    for (const auto& h : m.hexes) storage.push_back(h);
  else
    return m.faces;
  return storage;
}

// Same vertices (as sets)? Small elements on the stack.
bool sameVertexSet(io::FaceList::ConstFace a, io::FaceList::ConstFace b) {
  if (a.size() != b.size()) return false;
  if (a.size() > 8) {
    std::vector<int> x = a.vector(), y = b.vector();
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    return x == y;
  }
  std::array<int, 8> x, y;
  const std::size_t n = a.size();
  auto insertionSort = [n](std::array<int, 8>& v) {
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t k = i; k > 0 && v[k - 1] > v[k]; --k) std::swap(v[k - 1], v[k]);
  };
  std::copy(a.begin(), a.end(), x.begin());
  std::copy(b.begin(), b.end(), y.begin());
  insertionSort(x);
  insertionSort(y);
  return std::equal(x.begin(), x.begin() + std::ptrdiff_t(n), y.begin());
}

// Run @a first and @a second side by side; a failure is reported as when run one after the
// other: the first's.
template <class First, class Second>
void bothInOrder(const First& first, const Second& second) {
  std::exception_ptr firstError, secondError;
  auto guarded = [](const auto& f, std::exception_ptr& error) {
    try {
      f();
    } catch (...) {
      error = std::current_exception();
    }
  };
  tbb::parallel_invoke([&] { guarded(first, firstError); }, [&] { guarded(second, secondError); });
  if (firstError) std::rethrow_exception(firstError);
  if (secondError) std::rethrow_exception(secondError);
}

void checkIndicesAndPoints(const io::Mesh& m, const std::string& name) {
  const int n = int(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (!m.points[i].allFinite())
      throw InputError(name, 0, "vertex " + std::to_string(i + 1) + " has a non-finite coordinate",
                       "fix or remove the vertex");
  auto check = [&](const auto& elements, const char* what) {
    for (std::size_t e = 0; e < elements.size(); ++e)
      for (int v : elements[e])
        if (v < 0 || v >= n)
          throw InputError(name, 0,
                           std::string(what) + " " + std::to_string(e + 1) + " uses vertex " +
                               std::to_string(v + 1) + " but there are " + std::to_string(n) +
                               " vertices",
                           "fix the element's indices");
  };
  check(m.faces, "face");
  check(m.tets, "tetrahedron");
  check(m.hexes, "hexahedron");
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.faces[f].size() < 3)
      throw InputError(name, 0, "face " + std::to_string(f + 1) + " has fewer than 3 vertices",
                       "remove degenerate faces");
}

// 1-based number of vertex @a v in the files: a copy made by the volume repair (index >= the
// files' count) is named by the vertex it copies.
std::string vertexName(int v, const std::vector<int>& copies, std::size_t fileCount) {
  const std::size_t i = std::size_t(v);
  return std::to_string((i < fileCount ? v : copies[i - fileCount]) + 1);
}

// The first edge of one vertex's half-edges (2 x other vertex + (uses it as a < b)) that is not
// used once each way: {other vertex, forward uses, backward uses}, or {-1, 0, 0}; sorted.
std::array<int, 3> firstBadEdge(const std::int64_t* first, const std::int64_t* last) {
  for (const std::int64_t* it = first; it != last;) {
    int uses[2] = {0, 0};
    const std::int64_t* end = it;
    for (; end != last && *end / 2 == *it / 2; ++end) ++uses[*end % 2];
    if (uses[1] != 1 || uses[0] != 1) return {int(*it / 2), uses[1], uses[0]};
    it = end;
  }
  return {-1, 0, 0};
}

// Closed, manifold, consistently oriented? Throws InputError naming the first bad edge.
void checkClosedManifold(const std::vector<std::array<int, 3>>& tris, const std::string& name,
                         const std::vector<int>& copies = {}, std::size_t fileCount = SIZE_MAX) {
  const auto edgeName = [&](int a, int b) {
    return vertexName(a, copies, fileCount) + "-" + vertexName(b, copies, fileCount);
  };
  // Half-edges bucketed by their smaller vertex (counting sort), as 2 x larger + (a < b):
  // each bucket sorted and scanned in vertex order, so the first bad edge is the smallest.
  int n = 0;
  for (const auto& t : tris) n = std::max({n, t[0] + 1, t[1] + 1, t[2] + 1});
  detail::Rows<std::int64_t> half;
  half.build(std::size_t(n), [&](auto&& put) {
    for (const auto& t : tris)
      for (int i = 0; i < 3; ++i) {
        const int a = t[i], b = t[(i + 1) % 3];
        if (a != b) put(std::size_t(std::min(a, b)), 2 * std::int64_t(std::max(a, b)) + (a < b));
      }
  });
  // Per vertex: its first bad edge's larger vertex and face uses (forward, backward); -1: none.
  std::vector<std::array<int, 3>> bad(std::size_t(n), {-1, 0, 0});
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, std::size_t(n), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t v = range.begin(); v < range.end(); ++v) {
                        half.sortRow(v);
                        bad[v] = firstBadEdge(half[v].begin(), half[v].end());
                      }
                    });
  for (std::size_t v = 0; v < bad.size(); ++v) {
    const auto [b, forward, backward] = bad[v];
    if (b < 0) continue;
    const int total = forward + backward;
    const std::string edge = edgeName(int(v), b);
    const std::string problem =
        total == 1  ? "is open: edge " + edge + " has only one face"
        : total > 2 ? "is non-manifold: edge " + edge + " has " + std::to_string(total) + " faces"
                    : "is inconsistently oriented at edge " + edge;
    throw InputError(name, 0, "the polycube surface " + problem,
                     "the polycube must be a closed, oriented 2-manifold; repair the mesh");
  }
}

void surfaceTopology(const std::vector<std::array<int, 3>>& tris, std::size_t nPoints,
                     PairReport& report) {
  detail::UnionFind parts(nPoints);
  std::vector<char> used(nPoints, 0);
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) {
      used[t[i]] = 1;
      parts.unite(t[i], t[(i + 1) % 3]);
    }
  // Closed and manifold (checked before): every edge is shared by exactly two triangles.
  const std::size_t edges = tris.size() * 3 / 2;
  std::size_t vertices = 0, components = 0;
  for (std::size_t v = 0; v < nPoints; ++v)
    if (used[v]) {
      ++vertices;
      if (parts.find(int(v)) == int(v)) ++components;
    }
  long chi = long(vertices) - long(edges) + long(tris.size());
  report.components = int(components);
  report.genus = int((2 * long(components) - chi) / 2);
}

std::vector<std::array<int, 3>> fanFaces(const io::FaceList& faces) {
  std::vector<std::size_t> first(faces.size() + 1, 0);  // of each face's triangles
  for (std::size_t f = 0; f < faces.size(); ++f)
    first[f + 1] = first[f] + (faces[f].size() > 2 ? faces[f].size() - 2 : 0);
  std::vector<std::array<int, 3>> tris(first.back());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces.size(), 16384),
                    [&](const auto& range) {
                      for (std::size_t f = range.begin(); f != range.end(); ++f)
                        for (std::size_t i = 1; i + 1 < faces[f].size(); ++i)
                          tris[first[f] + i - 1] = {faces[f][0], faces[f][i], faces[f][i + 1]};
                    });
  return tris;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Build the boundary and tets of a volume pair with detail::repairVolume and report each repair.
std::size_t repairVolumePair(const io::Mesh& model, const io::Mesh& polycube,
                             const std::string& polycubeName, MeshPair& pair,
                             std::vector<int>& copies) {
  detail::RepairedVolume repaired;
  try {
    repaired = detail::repairVolume(polycube);
  } catch (const InputError& e) {
    throw InputError(polycubeName, 0, e.problem(), e.fix());
  }
  PairReport& r = pair.report;
  for (int v : repaired.duplicates) {
    pair.modelPoints.push_back(model.points[v]);
    pair.polycubePoints.push_back(polycube.points[v]);
  }
  // Hexes' centre vertices (repairVolume's tets use them): the mean of the hex's corners in each
  // mesh, so the split is the same in both.
  for (const auto& h : polycube.hexes) {
    Eigen::Vector3d pc = Eigen::Vector3d::Zero(), mc = Eigen::Vector3d::Zero();
    for (int v : h) pc += polycube.points[std::size_t(v)], mc += model.points[std::size_t(v)];
    pair.polycubePoints.push_back(pc / 8);
    pair.modelPoints.push_back(mc / 8);
  }
  r.splitVertices = repaired.duplicates.size();
  r.nonManifoldEdges = repaired.nonManifoldEdges;
  const std::size_t faces = repaired.boundaryFaces;
  r.flipped = repaired.reversedFaces * 2 > faces;
  r.reorientedFaces = r.flipped ? faces - repaired.reversedFaces : repaired.reversedFaces;
  if (r.flipped) r.warnings.push_back("the pair was oriented inward; flipped to outward");
  if (r.reorientedFaces > 0)
    r.warnings.push_back(plural(r.reorientedFaces, "boundary face", "boundary faces") + " of " +
                         std::to_string(faces) +
                         " disagreed with their element's orientation (folded or inverted "
                         "elements near the surface); oriented with the rest of the surface");
  if (r.splitVertices > 0)
    r.warnings.push_back("solids touch along " + plural(r.nonManifoldEdges, "edge", "edges") +
                         " or at vertices: split " + plural(r.splitVertices, "vertex", "vertices") +
                         " (first: vertex " + std::to_string(repaired.duplicates[0] + 1) +
                         ") so that the boundary is manifold; both meshes got the copies");
  pair.boundary = std::move(repaired.boundary);
  pair.tets = std::move(repaired.tets);
  copies = std::move(repaired.duplicates);
  return repaired.tetsPerElement;
}

// Count inverted and flat elements of both meshes against the boundary's orientation.
void countElements(MeshPair& pair, std::size_t tetsPerElement) {
  detail::RepairedVolume view;
  view.tets = pair.tets;
  view.tetsPerElement = tetsPerElement;
  PairReport& r = pair.report;
  const auto describe = [&](const char* mesh, const char* inverted, const detail::ElementSigns& s) {
    if (s.inverted == 0 && s.flat == 0) return;
    r.warnings.push_back(std::string("the ") + mesh + " has " + std::to_string(s.inverted) + " " +
                         inverted + " and " + std::to_string(s.flat) + " flat (zero-volume) of " +
                         std::to_string(r.elementCount) + " elements" +
                         (s.firstInverted >= 0
                              ? " (first: element " + std::to_string(s.firstInverted + 1) + ")"
                              : std::string()) +
                         "; the volume map uses the nearest element there");
  };
  const auto polycube = detail::countElementSigns(pair.polycubePoints, view, 1);
  const auto model = detail::countElementSigns(pair.modelPoints, view, r.modelMirrored ? -1 : 1);
  r.invertedPolycubeElements = polycube.inverted;
  r.flatPolycubeElements = polycube.flat;
  r.invertedModelElements = model.inverted;
  r.flatModelElements = model.flat;
  describe("polycube", "inverted", polycube);
  describe("model", "folded or inverted", model);
}

}  // namespace

std::vector<std::array<int, 3>> volumeBoundary(const io::Mesh& mesh) {
  detail::RepairedVolume repaired = detail::repairVolume(mesh);
  const int n = int(mesh.points.size());
  for (auto& t : repaired.boundary)
    for (int& v : t)
      if (v >= n) v = repaired.duplicates[std::size_t(v - n)];
  return repaired.boundary;
}

std::vector<std::array<int, 4>> splitIntoTets(const io::Mesh& mesh) {
  std::vector<std::array<int, 4>> tets = mesh.tets;
  tets.reserve(mesh.tets.size() + mesh.hexes.size() * 6);
  for (const auto& h : mesh.hexes)
    for (const auto& t : kHexTets) tets.push_back({h[t[0]], h[t[1]], h[t[2]], h[t[3]]});
  return tets;
}

MeshPair makePair(const io::Mesh& model, const io::Mesh& polycube, const std::string& modelName,
                  const std::string& polycubeName) {
  bothInOrder([&] { checkIndicesAndPoints(model, modelName); },
              [&] { checkIndicesAndPoints(polycube, polycubeName); });
  const std::string both = modelName + " and " + polycubeName;
  if (model.points.size() != polycube.points.size())
    throw InputError("", 0,
                     "vertex counts differ: " + modelName + " has " +
                         std::to_string(model.points.size()) + ", " + polycubeName + " has " +
                         std::to_string(polycube.points.size()),
                     "a polycube map has the model's vertices, one for one");
  if (model.kind() != polycube.kind())
    throw InputError("", 0,
                     std::string("element kinds differ: ") + modelName + " is " +
                         toString(model.kind()) + ", " + polycubeName + " is " +
                         toString(polycube.kind()),
                     "give a surface pair or a volume pair of the same element type");
  if (model.points.empty()) throw InputError(polycubeName, 0, "the mesh has no vertices");

  io::FaceList modelStorage, polycubeStorage;
  const auto& me = elementsOf(model, modelStorage);
  const auto& pe = elementsOf(polycube, polycubeStorage);
  const char* what = model.isVolume() ? "elements" : "faces";
  if (me.size() != pe.size())
    throw InputError("", 0,
                     std::string(what) + " counts differ: " + modelName + " has " +
                         std::to_string(me.size()) + ", " + polycubeName + " has " +
                         std::to_string(pe.size()),
                     "a polycube map has the model's elements, one for one");
  if (pe.empty()) throw InputError(polycubeName, 0, std::string("the mesh has no ") + what);
  // Compare elements as vertex sets; in the same order first, else as sets of sets.
  auto sorted = [](io::FaceList::ConstFace face) {
    std::vector<int> e = face.vector();
    std::sort(e.begin(), e.end());
    return e;
  };
  std::atomic<bool> differ{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pe.size(), 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end() && !differ; ++i)
      if (!sameVertexSet(me[i], pe[i])) differ = true;
  });
  const bool sameOrder = !differ;
  if (!sameOrder) {
    std::map<std::vector<int>, int> modelSet;
    for (const auto e : me) modelSet[sorted(e)]++;
    for (std::size_t i = 0; i < pe.size(); ++i) {
      auto it = modelSet.find(sorted(pe[i]));
      if (it == modelSet.end() || it->second == 0)
        throw InputError("", 0,
                         std::string(what) + " differ: " + polycubeName + " element " +
                             std::to_string(i + 1) + " " + elementString(pe[i]) + " is not in " +
                             modelName,
                         "both meshes must list the same elements over the same vertices");
      it->second--;
    }
  }

  MeshPair pair;
  pair.modelPoints = model.points;
  pair.polycubePoints = polycube.points;
  pair.report.kind = polycube.kind();
  pair.report.vertexCount = polycube.points.size();
  pair.report.elementCount = pe.size();
  std::vector<int> copies;
  std::size_t tetsPerElement = 0;
  if (polycube.isVolume()) {
    tetsPerElement = repairVolumePair(model, polycube, polycubeName, pair, copies);
  } else {
    pair.boundary = fanFaces(polycube.faces);
  }
  const std::size_t fileCount = polycube.points.size();
  // The surface's check, its topology and both volumes (which only read it) side by side; the
  // topology and volumes are used only when the check passes, the model's volume only when
  // the surface is not flipped below (else it is measured again).
  double pv = 0, mv = 0;
  bothInOrder(
      [&] { checkClosedManifold(pair.boundary, polycubeName, copies, fileCount); },
      [&] {
        tbb::parallel_invoke(
            [&] { surfaceTopology(pair.boundary, pair.polycubePoints.size(), pair.report); },
            [&] { pv = io::signedVolume(pair.polycubePoints, pair.boundary); },
            [&] { mv = io::signedVolume(pair.modelPoints, pair.boundary); });
      });
  if (polycube.isVolume()) {
    const auto [vertex, fans] =
        detail::firstNonManifoldVertex(pair.boundary, pair.polycubePoints.size());
    if (vertex >= 0)
      throw InputError(polycubeName, 0,
                       "the polycube surface is non-manifold at vertex " +
                           vertexName(vertex, copies, fileCount) + ": its faces there form " +
                           std::to_string(fans) + " separate fans",
                       "the solid pinches at that vertex; repair the mesh");
  }
  pair.report.boundaryTriangles = pair.boundary.size();

  if (!(std::abs(pv) > 0))
    throw InputError(polycubeName, 0, "the polycube encloses no volume",
                     "the polycube must be a closed solid");
  if (pv < 0) {
    for (auto& t : pair.boundary) std::swap(t[1], t[2]);
    for (auto& t : pair.tets) std::swap(t[1], t[2]);
    pv = -pv;
    pair.report.flipped = true;
    pair.report.warnings.push_back("the pair was oriented inward; flipped to outward");
  }
  pair.report.polycubeVolume = pv;
  pair.report.modelVolume =
      pair.report.flipped ? io::signedVolume(pair.modelPoints, pair.boundary) : mv;
  if (pair.report.modelVolume < 0) {
    pair.report.modelMirrored = true;
    pair.report.warnings.push_back(
        "the model's orientation is the mirror of the polycube's; output faces are flipped");
  }
  if (tetsPerElement > 0) countElements(pair, tetsPerElement);
  return pair;
}

MeshPair loadPair(const std::filesystem::path& model, const std::filesystem::path& polycube) {
  // The two files side by side (each reader is parallel too, but its opening, merging and
  // freeing are not).
  io::Mesh m, p;
  bothInOrder([&] { m = io::readMesh(model); }, [&] { p = io::readMesh(polycube); });
  MeshPair pair = makePair(m, p, model.string(), polycube.string());
  // What the readers ignored comes first: it is about the files, the repairs about the pair.
  std::vector<std::string> warnings = std::move(m.warnings);
  warnings.insert(warnings.end(), p.warnings.begin(), p.warnings.end());
  warnings.insert(warnings.end(), pair.report.warnings.begin(), pair.report.warnings.end());
  pair.report.warnings = std::move(warnings);
  // Millions of small face vectors each: freed side by side too.
  tbb::parallel_invoke([&] { m = io::Mesh(); }, [&] { p = io::Mesh(); });
  pair.modelPath = model.string();
  pair.polycubePath = polycube.string();
  return pair;
}

}  // namespace polyfab::vdbcore
