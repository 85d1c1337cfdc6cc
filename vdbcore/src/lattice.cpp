#include <openvdb/tools/Prune.h>
#include <polyfab/vdbcore/error.h>
#include <polyfab/vdbcore/lattice_grid.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <sys/sysinfo.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace polyfab::vdbcore {

void initializeOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

Lattice::Lattice() : mGrid(std::make_unique<detail::LatticeGrid>()) {
  mGrid->grid = openvdb::MaskGrid::create(false);
}
Lattice::~Lattice() = default;
Lattice::Lattice(Lattice&&) noexcept = default;
Lattice& Lattice::operator=(Lattice&&) noexcept = default;
Lattice::Lattice(const Lattice& o)
    : mPlanes(o.mPlanes),
      mInside(o.mInside),
      mScale(o.mScale),
      mOffset(o.mOffset),
      mResolution(o.mResolution),
      mGrid(std::make_unique<detail::LatticeGrid>()) {
  mGrid->grid = o.mGrid->grid->deepCopy();
}
Lattice& Lattice::operator=(const Lattice& o) {
  if (this != &o) *this = Lattice(o);
  return *this;
}

Eigen::Vector3i Lattice::cellDims() const {
  Eigen::Vector3i d;
  for (int a = 0; a < 3; ++a) d[a] = std::max<int>(0, int(mPlanes[a].size()) - 1);
  return d;
}

std::size_t Lattice::cellIndex(int i, int j, int k) const {
  const Eigen::Vector3i d = cellDims();
  return (std::size_t(k) * std::size_t(d[1]) + std::size_t(j)) * std::size_t(d[0]) + std::size_t(i);
}

bool Lattice::inside(int i, int j, int k) const {
  const Eigen::Vector3i d = cellDims();
  if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) return false;
  return mInside[cellIndex(i, j, k)] != 0;
}

Eigen::Vector3i Lattice::min() const {
  Eigen::Vector3i m = Eigen::Vector3i::Zero();
  for (int a = 0; a < 3; ++a)
    if (!mPlanes[a].empty()) m[a] = mPlanes[a].front();
  return m;
}

Eigen::Vector3i Lattice::max() const {
  Eigen::Vector3i m = Eigen::Vector3i::Zero();
  for (int a = 0; a < 3; ++a)
    if (!mPlanes[a].empty()) m[a] = mPlanes[a].back();
  return m;
}

bool Lattice::voxelInside(int i, int j, int k) const {
  return mGrid->grid->tree().isValueOn(openvdb::Coord(i, j, k));
}

std::uint64_t Lattice::activeVoxelCount() const { return mGrid->grid->activeVoxelCount(); }
std::size_t Lattice::leafCount() const { return mGrid->grid->tree().leafCount(); }
std::size_t Lattice::tileCount() const { return mGrid->grid->tree().activeTileCount(); }
std::size_t Lattice::memoryBytes() const { return std::size_t(mGrid->grid->memUsage()); }

Lattice Lattice::fromCells(std::array<std::vector<int>, 3> planes, std::vector<std::uint8_t> inside,
                           double scale, const Eigen::Vector3d& offset, int resolution) {
  initializeOpenVdb();
  Lattice lattice;
  for (int a = 0; a < 3; ++a) {
    if (planes[a].size() < 2 || !std::is_sorted(planes[a].begin(), planes[a].end()) ||
        std::adjacent_find(planes[a].begin(), planes[a].end()) != planes[a].end())
      throw InputError("", 0, "lattice planes must be at least two sorted distinct values per axis");
  }
  lattice.mPlanes = std::move(planes);
  const Eigen::Vector3i d = lattice.cellDims();
  if (inside.size() != std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]))
    throw InputError("", 0, "inside flags do not match the compressed grid size");
  lattice.mInside = std::move(inside);
  lattice.mScale = scale;
  lattice.mOffset = offset;
  lattice.mResolution = resolution;

  // Runs of inside cells along x become boxes, filled sparsely (tiles where they fit). Each row
  // (j,k) is filled into its own tree in parallel; the trees are merged in row order.
  const auto& P = lattice.mPlanes;
  using TreeT = openvdb::MaskTree;
  auto fillRows = [&](const tbb::blocked_range<int>& rows, TreeT& tree) {
    for (int row = rows.begin(); row != rows.end(); ++row) {
      const int j = row % d[1], k = row / d[1];
      int i = 0;
      while (i < d[0]) {
        if (!lattice.inside(i, j, k)) {
          ++i;
          continue;
        }
        int e = i;
        while (e < d[0] && lattice.inside(e, j, k)) ++e;
        openvdb::CoordBBox box(openvdb::Coord(P[0][i], P[1][j], P[2][k]),
                               openvdb::Coord(P[0][e] - 1, P[1][j + 1] - 1, P[2][k + 1] - 1));
        tree.sparseFill(box, true, true);
        i = e;
      }
    }
  };
  struct Body {
    decltype(fillRows)& fill;
    std::unique_ptr<TreeT> tree = std::make_unique<TreeT>(false);
    Body(decltype(fillRows)& f) : fill(f) {}
    Body(Body& o, tbb::split) : fill(o.fill) {}
    void operator()(const tbb::blocked_range<int>& r) { fill(r, *tree); }
    void join(Body& o) { tree->topologyUnion(*o.tree); }
  } body(fillRows);
  tbb::parallel_deterministic_reduce(tbb::blocked_range<int>(0, d[1] * d[2], 16), body);
  openvdb::tools::prune(*body.tree);
  lattice.mGrid->grid = openvdb::MaskGrid::create(openvdb::MaskTree::Ptr(body.tree.release()));
  lattice.mGrid->grid->setName("interior");
  lattice.mGrid->grid->setGridClass(openvdb::GRID_UNKNOWN);
  // Index space = lattice cells; world = polycube coordinates (lattice / scale + offset).
  auto xform = openvdb::math::Transform::createLinearTransform(1.0 / scale);
  xform->postTranslate(openvdb::Vec3d(offset[0], offset[1], offset[2]));
  lattice.mGrid->grid->setTransform(xform);
  return lattice;
}

namespace {

// Half-open point-in-triangle test in the xy-plane (top-left rule), so that a point on an edge
// shared by two triangles of one face counts for exactly one of them.
bool coversPoint(const Eigen::Vector2d& a, Eigen::Vector2d b, Eigen::Vector2d c,
                 const Eigen::Vector2d& p) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  double area = cross(b - a, c - a);
  if (area == 0) return false;
  if (area < 0) std::swap(b, c);
  const Eigen::Vector2d* v[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector2d &s = *v[e], &t = *v[(e + 1) % 3];
    double w = cross(t - s, p - s);
    if (w < 0) return false;
    if (w == 0) {
      // Edge owns the point only if it is a "top" or "left" edge of the CCW triangle.
      Eigen::Vector2d d = t - s;
      bool topLeft = (d.y() == 0 && d.x() < 0) || d.y() < 0;
      if (!topLeft) return false;
    }
  }
  return true;
}

}  // namespace

std::size_t estimateGridBytes(const SnappedPolycube& polycube) {
  double area = 0;
  for (const auto& t : polycube.triangles) {
    const auto& P = polycube.points;
    area += 0.5 * (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]).norm();
  }
  // Partial leaves (8^3 voxels) line the surface on both sides of every box face, each about
  // 200 bytes with its share of internal nodes; interior tiles are nearly free.
  double leaves = 2.0 * area / 64.0 + 64;
  return std::size_t(leaves * 200.0);
}

Lattice rasterize(const SnappedPolycube& polycube, const RasterOptions& options) {
  initializeOpenVdb();
  std::size_t limit = options.memoryLimit;
  if (limit == 0) {
    struct sysinfo info {};
    limit = sysinfo(&info) == 0 ? std::size_t(info.totalram) * info.mem_unit / 2
                                : std::size_t(8) << 30;
  }
  const std::size_t estimate = estimateGridBytes(polycube);
  if (estimate > limit)
    throw InputError("", 0,
                     "resolution " + std::to_string(polycube.resolution) + " needs about " +
                         std::to_string(estimate >> 20) + " MiB for the lattice, more than the " +
                         std::to_string(limit >> 20) + " MiB allowed",
                     "give a lower --resolution");

  std::array<std::vector<int>, 3> planes;
  for (int a = 0; a < 3; ++a)
    for (const auto& p : polycube.planes[a]) planes[a].push_back(p.lattice);
  Eigen::Vector3i d;
  for (int a = 0; a < 3; ++a) d[a] = int(planes[a].size()) - 1;
  const std::size_t nx = std::size_t(d[0]), ny = std::size_t(d[1]), nz = std::size_t(d[2]);

  // Winding count along +z: a -z face below a cell enters the solid (+1), a +z face leaves it.
  // delta[(k*ny + j)*nx + i] accumulates crossings on plane k for column (i,j).
  std::vector<int> zTriangles;
  for (std::size_t t = 0; t < polycube.triangles.size(); ++t)
    if (polycube.trianglePlane[t] >= 0 && facePlaneAxis(polycube.trianglePlane[t]) == 2)
      zTriangles.push_back(int(t));
  std::vector<int> delta((nz + 1) * ny * nx, 0);
  // A sample point strictly inside each compressed column, off any lattice-aligned line.
  auto sample = [&](int a, int i) {
    return planes[a][i] + 0.5 * (planes[a][i + 1] - planes[a][i]) + 1e-7 * (a + 1);
  };
  std::mutex deltaMutex;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, zTriangles.size(), 256), [&](const auto& r) {
    std::vector<std::pair<std::size_t, int>> local;
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const int t = zTriangles[n];
      const auto& tri = polycube.triangles[t];
      const auto& P = polycube.points;
      Eigen::Vector2d a = P[tri[0]].head<2>(), b = P[tri[1]].head<2>(), c = P[tri[2]].head<2>();
      double sign = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      if (sign == 0) continue;
      const int k = facePlaneIndex(polycube.trianglePlane[t]);
      const int contribution = sign > 0 ? -1 : +1;  // CCW seen from +z = normal +z = leaving
      Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
      int i0 = int(std::upper_bound(planes[0].begin(), planes[0].end(), lo.x()) - planes[0].begin()) - 1;
      int j0 = int(std::upper_bound(planes[1].begin(), planes[1].end(), lo.y()) - planes[1].begin()) - 1;
      i0 = std::max(i0, 0);
      j0 = std::max(j0, 0);
      for (int i = i0; i < d[0] && planes[0][i] < hi.x(); ++i)
        for (int j = j0; j < d[1] && planes[1][j] < hi.y(); ++j)
          if (coversPoint(a, b, c, {sample(0, i), sample(1, j)}))
            local.push_back({(std::size_t(k) * ny + std::size_t(j)) * nx + std::size_t(i), contribution});
    }
    std::lock_guard<std::mutex> lock(deltaMutex);
    for (const auto& [index, value] : local) delta[index] += value;
  });

  std::vector<std::uint8_t> inside(nx * ny * nz, 0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      int winding = 0;
      for (std::size_t k = 0; k < nz; ++k) {
        winding += delta[(k * ny + j) * nx + i];
        if (winding != 0 && winding != 1)
          throw GeometryError("the polycube overlaps itself: winding number " +
                              std::to_string(winding) + " at lattice cell column x=" +
                              std::to_string(planes[0][i]) + " y=" + std::to_string(planes[1][j]) +
                              " z=" + std::to_string(planes[2][k]) +
                              " (repair the polycube so that it bounds a solid once)");
        inside[(k * ny + j) * nx + i] = std::uint8_t(winding);
      }
      winding += delta[(nz * ny + j) * nx + i];
      if (winding != 0)
        throw GeometryError("the polycube is not closed along z at column x=" +
                            std::to_string(planes[0][i]) + " y=" + std::to_string(planes[1][j]));
    }
  if (options.progress && !options.progress(0.5, "rasterize")) throw Cancelled();
  return Lattice::fromCells(std::move(planes), std::move(inside), polycube.scale, polycube.offset,
                            polycube.resolution);
}

}  // namespace polyfab::vdbcore
