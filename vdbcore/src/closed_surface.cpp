// Closed-surface checks of a bare model (closed_surface.h).
#include <polyfab/detail/union_find.h>
#include <polyfab/io/error.h>
#include <polyfab/vdbcore/closed_surface.h>
#include <polyfab/vdbcore/pair.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace polyfab::vdbcore {

namespace {

const char* const kRepairHint =
    "fix the mesh in a mesh editor, or run with --repair to rebuild it from a level set";

// One directed use of an undirected edge: (lo, hi) and which way the triangle runs.
struct HalfEdge {
  int lo, hi, tri;
  bool forward;  // the triangle runs lo -> hi
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : tri < o.tri;
  }
};

std::string edgeText(const HalfEdge& e) {
  return "edge (" + std::to_string(e.lo + 1) + ", " + std::to_string(e.hi + 1) + ")";
}

void checkElements(const io::TriMesh& mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw InputError(name, 0, "the surface has no triangles");
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (!mesh.points[v].allFinite())
      throw InputError(name, 0, "vertex " + std::to_string(v + 1) + " is not finite");
  const int n = int(mesh.points.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int v : tri)
      if (v < 0 || v >= n)
        throw InputError(name, 0,
                         "triangle " + std::to_string(t + 1) + " uses vertex " +
                             std::to_string(v + 1) + " of " + std::to_string(n));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError(name, 0,
                       "triangle " + std::to_string(t + 1) + " repeats a vertex (degenerate)",
                       kRepairHint);
  }
}

std::vector<HalfEdge> sortedHalfEdges(const io::TriMesh& mesh) {
  std::vector<HalfEdge> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), int(t), a < b});
    }
  // Keys are unique (the triangle is part of them): the same order for any thread count.
  tbb::parallel_sort(edges.begin(), edges.end());
  return edges;
}

// Every edge twice, in opposite directions; corners around each vertex joined across edges.
void checkEdges(const io::TriMesh& mesh, const std::string& name, detail::UnionFind& corners) {
  const std::vector<HalfEdge> edges = sortedHalfEdges(mesh);
  auto corner = [&](int tri, int vertex) {
    const auto& t = mesh.triangles[tri];
    return 3 * tri + (t[0] == vertex ? 0 : t[1] == vertex ? 1 : 2);
  };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const HalfEdge& e = edges[i];
    if (j - i == 1)  // (the message is built only here: this loop runs once per edge)
      throw InputError(name, 0,
                       "the surface is open: " + edgeText(e) + " of triangle " +
                           std::to_string(e.tri + 1) + " has no neighbour (a hole)",
                       kRepairHint);
    if (j - i > 2)
      throw InputError(name, 0,
                       "the surface is not manifold: " + edgeText(e) + " is shared by " +
                           std::to_string(j - i) + " triangles (first " +
                           std::to_string(e.tri + 1) + ")",
                       kRepairHint);
    if (edges[i].forward == edges[i + 1].forward)
      throw InputError(name, 0,
                       "inconsistent orientation: triangles " + std::to_string(edges[i].tri + 1) +
                           " and " + std::to_string(edges[i + 1].tri + 1) + " run " + edgeText(e) +
                           " the same way (a flipped face)",
                       kRepairHint);
    corners.unite(corner(edges[i].tri, e.lo), corner(edges[i + 1].tri, e.lo));
    corners.unite(corner(edges[i].tri, e.hi), corner(edges[i + 1].tri, e.hi));
    i = j;
  }
}

void checkVertexFans(const io::TriMesh& mesh, const std::string& name, detail::UnionFind& corners) {
  std::vector<int> fan(mesh.points.size(), -1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k], root = corners.find(int(3 * t + k));
      if (fan[v] == -1) fan[v] = root;
      if (fan[v] != root)
        throw InputError(name, 0,
                         "the surface is not manifold at vertex " + std::to_string(v + 1) +
                             ": two fans of triangles meet there (two shells touch)",
                         kRepairHint);
    }
}

}  // namespace

io::TriMesh surfaceOf(const io::Mesh& mesh) {
  io::TriMesh out;
  out.points = mesh.points;
  if (mesh.isVolume()) {
    out.triangles = volumeBoundary(mesh);
    return out;
  }
  for (const auto& f : mesh.faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) out.triangles.push_back({f[0], f[k], f[k + 1]});
  return out;
}

SurfaceReport checkClosedSurface(io::TriMesh& mesh, const std::string& name) {
  checkElements(mesh, name);
  detail::UnionFind corners(3 * mesh.triangles.size());
  checkEdges(mesh, name, corners);
  checkVertexFans(mesh, name, corners);

  SurfaceReport report;
  report.vertices = mesh.points.size();
  report.triangles = mesh.triangles.size();
  detail::UnionFind shells(mesh.points.size());
  std::vector<std::uint8_t> used(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles) {
    shells.unite(t[0], t[1]);
    shells.unite(t[0], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  report.unusedVertices = std::size_t(std::count(used.begin(), used.end(), 0));
  // Volume per shell, accumulated at the shell's root vertex (a map per triangle is slow).
  std::vector<double> rootVolume(mesh.points.size(), 0);
  std::vector<std::uint8_t> isRoot(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.points[t[0]];
    const int root = shells.find(t[0]);
    rootVolume[root] += a.dot(mesh.points[t[1]].cross(mesh.points[t[2]])) / 6.0;
    isRoot[root] = 1;
  }
  std::map<int, double> shellVolume;
  for (std::size_t v = 0; v < isRoot.size(); ++v)
    if (isRoot[v]) shellVolume[int(v)] = rootVolume[v];
  report.components = int(shellVolume.size());
  for (const auto& [root, volume] : shellVolume) report.volume += volume;
  if (report.volume < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    report.volume = -report.volume;
    report.flipped = true;
  }
  for (const auto& [root, volume] : shellVolume)
    if ((report.flipped ? -volume : volume) > 0) ++report.outerShells;
  if (!(report.volume > 0))
    throw InputError(name, 0, "the surface encloses no volume", kRepairHint);
  return report;
}

}  // namespace polyfab::vdbcore
