// The voxel polycube of a bare closed mesh and the level-set repair (voxel_polycube.h); the one
// file of this feature that includes OpenVDB.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <polyfab/detail/union_find.h>
#include <polyfab/io/error.h>
#include <polyfab/vdbcore/voxel_polycube.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "voxel_cleaning.h"
#include "voxel_fractions.h"

namespace polyfab::vdbcore {

void initializeOpenVdb();  // lattice.cpp

namespace {

// Fine level-set voxels per cell edge: one cell is one OpenVDB leaf node (8^3 voxels).
constexpr int kSub = 8;

// OpenVDB's interrupter protocol over polyfab's progress callback.
struct ProgressInterrupter {
  const Progress* progress;
  const char* stage;
  void start(const char* = nullptr) {}
  void end() {}
  bool wasInterrupted(int percent = -1) {
    return *progress && !(*progress)(percent < 0 ? 0.0 : percent / 100.0, stage);
  }
};

// Outer shells of the model: components with positive signed volume.
int outerShells(const io::TriMesh& model) {
  polyfab::detail::UnionFind shells(model.points.size());
  for (const auto& t : model.triangles) shells.unite(t[0], t[1]), shells.unite(t[0], t[2]);
  std::vector<double> volume(model.points.size(), 0);
  std::vector<std::uint8_t> isRoot(model.points.size(), 0);
  for (const auto& t : model.triangles) {
    const int root = shells.find(t[0]);
    volume[root] += model.points[t[0]].dot(model.points[t[1]].cross(model.points[t[2]]));
    isRoot[root] = 1;
  }
  int outer = 0;
  for (std::size_t v = 0; v < volume.size(); ++v) outer += isRoot[v] && volume[v] > 0;
  return std::max(1, outer);
}

openvdb::FloatGrid::Ptr levelSet(const std::vector<openvdb::Vec3s>& points,
                                 const std::vector<openvdb::Vec3I>& triangles,
                                 const openvdb::math::Transform& xform, float halfWidth,
                                 const Progress& progress, const char* stage) {
  initializeOpenVdb();
  ProgressInterrupter interrupter{&progress, stage};
  try {
    auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(interrupter, xform, points,
                                                                   triangles, halfWidth);
    if (interrupter.wasInterrupted()) throw Cancelled();
    return grid;
  } catch (const openvdb::Exception& e) {
    throw GeometryError(std::string("OpenVDB meshToLevelSet failed: ") + e.what());
  }
}

// Compress the unit cells onto the planes where the cell set changes, as a Lattice.
Lattice toLattice(const VoxelPolycube& p) {
  std::array<std::vector<int>, 3> planes;
  const Eigen::Vector3i d = p.dims;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    planes[a].push_back(0);
    for (int s = 1; s < d[a]; ++s) {
      bool differs = false;
      for (int v = 0; v < d[c] && !differs; ++v)
        for (int u = 0; u < d[b] && !differs; ++u) {
          Eigen::Vector3i lo, hi;
          lo[a] = s - 1, hi[a] = s, lo[b] = hi[b] = u, lo[c] = hi[c] = v;
          differs = p.cells[p.cellIndex(lo[0], lo[1], lo[2])] !=
                    p.cells[p.cellIndex(hi[0], hi[1], hi[2])];
        }
      if (differs) planes[a].push_back(s);
    }
    planes[a].push_back(d[a]);
  }
  const std::size_t n0 = planes[0].size() - 1, n1 = planes[1].size() - 1, n2 = planes[2].size() - 1;
  std::vector<std::uint8_t> inside(n0 * n1 * n2);
  for (std::size_t k = 0; k < n2; ++k)
    for (std::size_t j = 0; j < n1; ++j)
      for (std::size_t i = 0; i < n0; ++i)
        inside[(k * n1 + j) * n0 + i] =
            p.cells[p.cellIndex(planes[0][i], planes[1][j], planes[2][k])];
  const int longest = d.maxCoeff();
  return Lattice::fromCells(std::move(planes), std::move(inside), 1.0 / p.frame.cellSize,
                            Eigen::Vector3d::Zero(), longest);
}

}  // namespace

VoxelPolycube buildVoxelPolycube(const io::TriMesh& model, const VoxelOptions& options) {
  if (model.triangles.empty()) throw InputError("", 0, "the model has no triangles");
  VoxelPolycube result;
  result.frame = voxelFrame(model, options, &result.dims);
  result.aligned = !result.frame.rotation.isIdentity(0);
  {
    Eigen::Vector3d lo0 = model.points[0], hi0 = lo0, lo1 = result.frame.rotation * lo0, hi1 = lo1;
    for (const auto& p : model.points) {
      lo0 = lo0.cwiseMin(p), hi0 = hi0.cwiseMax(p);
      const Eigen::Vector3d q = result.frame.rotation * p;
      lo1 = lo1.cwiseMin(q), hi1 = hi1.cwiseMax(q);
    }
    result.boxVolumeGain = (hi0 - lo0).prod() / (hi1 - lo1).prod();
  }
  const std::size_t cellTotal = std::size_t(result.dims[0]) * result.dims[1] * result.dims[2];
  if (cellTotal > options.maxCells)
    throw InputError("", 0,
                     "the cell grid would have " + std::to_string(cellTotal) + " cells (limit " +
                         std::to_string(options.maxCells) + ")",
                     "give fewer --cells or a larger --cell-size");
  if (options.progress && !options.progress(0.0, "voxelize")) throw Cancelled();

  std::vector<Eigen::Vector3d> lattice(model.points.size());
  for (std::size_t v = 0; v < model.points.size(); ++v)
    lattice[v] = result.frame.toLattice(model.points[v]);

  detail::CellSet cells;
  cells.dims = result.dims;
  cells.fraction = detail::columnFractions(lattice, model.triangles, result.dims);
  cells.in.resize(cells.fraction.size());
  for (std::size_t c = 0; c < cells.in.size(); ++c) cells.in[c] = cells.fraction[c] >= 0.5f;
  const std::vector<std::uint8_t> initial = cells.in;
  result.halfInside = std::size_t(std::count(initial.begin(), initial.end(), 1));
  if (result.halfInside == 0)
    throw InputError("", 0,
                     "no cell of " + std::to_string(result.frame.cellSize) +
                         " is at least half inside the model (it is thinner than a cell)",
                     "give more --cells or a smaller --cell-size");

  const detail::CleanReport clean = detail::cleanCells(cells, outerShells(model));
  for (std::size_t c = 0; c < cells.in.size(); ++c) {
    result.filled += cells.in[c] && !initial[c];
    result.removed += !cells.in[c] && initial[c];
  }
  result.components = clean.components;
  if (clean.badVertices > 0)
    result.warnings.push_back(std::to_string(clean.badVertices) +
                              " lattice vertices of the voxel polycube stay non-manifold");
  result.cells = std::move(cells.in);
  result.fraction = std::move(cells.fraction);
  result.cellCount = std::size_t(std::count(result.cells.begin(), result.cells.end(), 1));
  if (result.cellCount == 0)
    throw InputError("", 0, "cleaning left no cell in the voxel polycube",
                     "give more --cells or a smaller --cell-size");
  result.lattice = toLattice(result);
  if (options.progress && !options.progress(1.0, "voxelize")) throw Cancelled();
  return result;
}

io::TriMesh repairSurface(const io::TriMesh& mesh, const RepairOptions& options,
                          RepairReport* report) {
  if (mesh.points.empty() || mesh.triangles.empty())
    throw InputError("", 0, "the mesh to repair is empty");
  Eigen::Vector3d lo = mesh.points[0], hi = mesh.points[0];
  for (const auto& p : mesh.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double voxel = options.voxelSize > 0 ? options.voxelSize : (hi - lo).maxCoeff() / 256;
  if (!(voxel > 0)) throw InputError("", 0, "the mesh to repair has no extent");
  const auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  // World coordinates relative to the box centre keep float precision.
  const Eigen::Vector3d centre = (lo + hi) / 2;
  std::vector<openvdb::Vec3s> points(mesh.points.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const Eigen::Vector3d x = mesh.points[v] - centre;
    points[v] = openvdb::Vec3s(float(x[0]), float(x[1]), float(x[2]));
  }
  std::vector<openvdb::Vec3I> triangles;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int v : tri)
      if (v < 0 || std::size_t(v) >= points.size())
        throw InputError("", 0,
                         "triangle " + std::to_string(t + 1) + " uses vertex " +
                             std::to_string(v + 1) + " of " + std::to_string(points.size()));
    triangles.emplace_back(tri[0], tri[1], tri[2]);
  }
  const Progress none;
  const auto grid = levelSet(points, triangles, *xform, 3.0f, none, "repair");

  std::vector<openvdb::Vec3s> outPoints;
  std::vector<openvdb::Vec3I> outTriangles;
  std::vector<openvdb::Vec4I> outQuads;
  openvdb::tools::volumeToMesh(*grid, outPoints, outTriangles, outQuads, 0.0,
                               std::clamp(options.adaptivity, 0.0, 1.0));
  io::TriMesh repaired;
  for (const auto& p : outPoints)
    repaired.points.push_back(Eigen::Vector3d(p[0], p[1], p[2]) + centre);
  // volumeToMesh winds faces clockwise seen from outside: reverse them.
  for (const auto& t : outTriangles)
    repaired.triangles.push_back({int(t[0]), int(t[2]), int(t[1])});
  for (const auto& q : outQuads) {
    repaired.triangles.push_back({int(q[0]), int(q[2]), int(q[1])});
    repaired.triangles.push_back({int(q[0]), int(q[3]), int(q[2])});
  }
  if (repaired.triangles.empty())
    throw InputError("", 0,
                     "the level set of the mesh has no inside at voxel " + std::to_string(voxel),
                     "the mesh may be an open sheet; close it in a mesh editor");
  if (io::signedVolume(repaired.points, repaired.triangles) < 0)
    for (auto& t : repaired.triangles) std::swap(t[1], t[2]);
  // A hole wider than a voxel lets the level set's sign leak: the rebuilt surface is then the
  // two sides of a thin shell, enclosing (almost) nothing.
  double area = 0;
  for (const auto& t : repaired.triangles)
    area += 0.5 * (repaired.points[t[1]] - repaired.points[t[0]])
                      .cross(repaired.points[t[2]] - repaired.points[t[0]])
                      .norm();
  if (io::signedVolume(repaired.points, repaired.triangles) < 2 * area * voxel)
    throw InputError("", 0,
                     "the repair could not close the surface (its level set has no inside at "
                     "voxel " +
                         std::to_string(voxel) + "): it has a hole or gap wider than that",
                     "close the holes in a mesh editor; --repair fixes flipped and non-manifold "
                     "faces, self-intersections and cracks narrower than a voxel");

  if (report) {
    report->voxelSize = voxel;
    report->triangles = repaired.triangles.size();
    // Both one-sided distances, each from one surface's vertices to the other's level set.
    std::vector<openvdb::Vec3s> rp(outPoints);
    std::vector<openvdb::Vec3I> rt;
    for (const auto& t : repaired.triangles) rt.emplace_back(t[0], t[1], t[2]);
    const auto back = levelSet(rp, rt, *xform, 6.0f, none, "repair");
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> toOriginal(*grid),
        toRepaired(*back);
    double h = 0;
    for (const auto& p : rp) h = std::max(h, std::abs(double(toOriginal.wsSample(p))));
    for (const auto& p : points) h = std::max(h, std::abs(double(toRepaired.wsSample(p))));
    report->hausdorff = h;
  }
  return repaired;
}

namespace detail {

namespace {

// Inside fraction of every unit cell: the share of its 8^3 voxels with a negative distance. A
// cell with no leaf node is uniform: the sign of its tile or background value.
std::vector<float> leafFractions(const openvdb::FloatGrid& grid, const Eigen::Vector3i& dims) {
  std::vector<float> fraction(std::size_t(dims.prod()), 0.f);
  tbb::parallel_for(tbb::blocked_range<int>(0, dims[2]), [&](const tbb::blocked_range<int>& r) {
    auto acc = grid.getConstAccessor();
    for (int k = r.begin(); k < r.end(); ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          const openvdb::Coord origin(kSub * i, kSub * j, kSub * k);
          const std::size_t c = (std::size_t(k) * dims[1] + j) * std::size_t(dims[0]) + i;
          if (const auto* leaf = acc.probeConstLeaf(origin)) {
            int in = 0;
            for (auto it = leaf->cbeginValueAll(); it; ++it) in += *it < 0;
            fraction[c] = float(in) / float(kSub * kSub * kSub);
          } else {
            fraction[c] = acc.getValue(origin) < 0 ? 1.f : 0.f;
          }
        }
  });
  return fraction;
}

}  // namespace

std::vector<float> levelSetFractions(const std::vector<Eigen::Vector3d>& lattice,
                                     const std::vector<std::array<int, 3>>& triangles,
                                     const Eigen::Vector3i& dims) {
  // Index space of the level set: voxel (x,y,z) is the fine voxel centred at lattice
  // ((x,y,z) + 0.5) / 8, so unit cell (i,j,k) is the leaf node at 8 (i,j,k).
  std::vector<openvdb::Vec3s> points(lattice.size());
  for (std::size_t v = 0; v < lattice.size(); ++v) {
    const Eigen::Vector3d x = lattice[v] * kSub - Eigen::Vector3d::Constant(0.5);
    points[v] = openvdb::Vec3s(float(x[0]), float(x[1]), float(x[2]));
  }
  std::vector<openvdb::Vec3I> faces(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    faces[t] = openvdb::Vec3I(triangles[t][0], triangles[t][1], triangles[t][2]);
  const auto xform = openvdb::math::Transform::createLinearTransform(1.0);
  // A narrow band of one voxel is enough: only the sign is used.
  const Progress none;
  return leafFractions(*levelSet(points, faces, *xform, 1.0f, none, "voxelize"), dims);
}

}  // namespace detail

}  // namespace polyfab::vdbcore
