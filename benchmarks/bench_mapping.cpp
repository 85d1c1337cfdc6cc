// The mapping stage (mapPieces: quads, vertex numbering, skin and interface point location) and
// its ceiling, measured on the same query points in the same process:
//   mapping/engine          mapPieces on the decomposition (one piece per cuboid); queries = all
//                           vertices located (skin: Embree closest point, interface: tets)
//   mapping/embree          a bare rtcPointQuery loop over the skin vertices' lattice positions
//                           with the mapping's own closest-point callback (mapping/src/
//                           point_query.h) on a scene like SurfaceLocator's, TBB on all CPUs
//   mapping/embree_1thread  the same on one thread
//   mapping/octree          the baseline's octree (the paper's point location), one thread, on
//                           an evenly strided subset of the same points (at most kOctreeQueries)
#include <embree3/rtcore.h>
#include <polyfab/mapping/locate.h>
#include <polyfab/mapping/pieces.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <memory>
#include <stdexcept>

#include "bench_support.h"
#include "point_query.h"  // mapping/src: the mapping's own closest-point callback

namespace polyfab::bench {
namespace {

using Eigen::Vector3d;

constexpr std::size_t kOctreeQueries = 200000;

const std::vector<std::string>& mappingInputs() {
  static const std::vector<std::string> names = {"bunny", "hand", "asm_out", "random:7"};
  return names;
}

const std::vector<int>& mappingResolutions() {
  static const std::vector<int> r = {64, 128, 256, 512, 1024, 2048};
  return r;
}

/// The decomposition of the current (input, R) and the skin query points of its mapping.
struct MappingCase {
  std::string input;
  int resolution = 0;
  sweep::Decomposition decomposition;
  std::vector<Vector3d> skinPoints;  ///< lattice positions of the skin vertices
  double vertices = 0, skinVertices = 0;
};

MappingCase& mappingCase(const std::string& name, int r) {
  static std::unique_ptr<MappingCase> current;
  if (!current || current->input != name || current->resolution != r) {
    current.reset();
    current = std::make_unique<MappingCase>();
    current->input = name;
    current->resolution = r;
    current->decomposition = sweep::decompose(*prepare(name, r, true).lattice);
  }
  return *current;
}

void recordPoints(MappingCase& c, const mapping::Pieces& pieces) {
  if (!c.skinPoints.empty()) return;
  for (std::size_t i = 0; i < pieces.latticePoints.size(); ++i)
    if (pieces.onSkin[i]) c.skinPoints.push_back(pieces.latticePoints[i].cast<double>());
  c.vertices = double(pieces.points.size());
  c.skinVertices = double(c.skinPoints.size());
}

const std::vector<Vector3d>& skinPoints(const std::string& name, int r) {
  MappingCase& c = mappingCase(name, r);
  if (c.skinPoints.empty()) {
    const Prepared& p = prepare(name, r, true);
    recordPoints(c, mapping::mapPieces(input(name).pair, p.snapped, *p.lattice, c.decomposition));
  }
  return c.skinPoints;
}

double mapStage(const std::string& name, int r, Counters& counters) {
  MappingCase& c = mappingCase(name, r);
  const Prepared& p = prepare(name, r, true);
  mapping::Pieces pieces;
  const double t = seconds([&] {
    pieces = mapping::mapPieces(input(name).pair, p.snapped, *p.lattice, c.decomposition);
  });
  recordPoints(c, pieces);
  counters.queries = double(pieces.points.size());
  counters.pieces = double(pieces.pieces.size());
  counters.extra["vertices"] = double(pieces.points.size());
  counters.extra["skin_vertices"] = double(pieces.skinVertices);
  counters.extra["interface_vertices"] = double(pieces.interfaceVertices);
  return t;
}

// --- the bare Embree loop ---------------------------------------------------------------------

/// A triangle scene of the snapped polycube, built once per (input, R).
class RawScene {
 public:
  explicit RawScene(const vdbcore::SnappedPolycube& s)
      : mPoints(s.points), mTriangles(s.triangles) {
    mDevice = rtcNewDevice(nullptr);
    if (!mDevice) throw std::runtime_error("rtcNewDevice failed");
    mScene = rtcNewScene(mDevice);
    RTCGeometry g = rtcNewGeometry(mDevice, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mPoints.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mTriangles.size()));
    for (std::size_t i = 0; i < mPoints.size(); ++i)
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mPoints[i][k]);
    for (std::size_t i = 0; i < mTriangles.size(); ++i)
      for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(mTriangles[i][k]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(mScene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(mScene);
    if (rtcGetDeviceError(mDevice) != RTC_ERROR_NONE) throw std::runtime_error("Embree failed");
  }
  ~RawScene() {
    rtcReleaseScene(mScene);
    rtcReleaseDevice(mDevice);
  }
  RawScene(const RawScene&) = delete;
  RawScene& operator=(const RawScene&) = delete;

  /// Closest triangle of @a p within the mapping's initial radius (1e-2; skin points lie on the
  /// surface, so one query suffices); -1 when none.
  int locate(const Vector3d& p) const {
    mapping::detail::SurfaceQuery q{&mPoints, &mTriangles, p};
    mapping::detail::runPointQuery(mScene, p, 1e-2, mapping::detail::surfaceCallback, &q);
    return q.triangle;
  }

 private:
  std::vector<Vector3d> mPoints;
  std::vector<std::array<int, 3>> mTriangles;
  RTCDevice mDevice = nullptr;
  RTCScene mScene = nullptr;
};

const RawScene& rawScene(const std::string& name, int r) {
  static std::unique_ptr<RawScene> scene;
  static std::pair<std::string, int> key;
  if (!scene || key != std::make_pair(name, r)) {
    scene.reset();
    scene = std::make_unique<RawScene>(prepare(name, r).snapped);
    key = {name, r};
  }
  return *scene;
}

double embreeStage(const std::string& name, int r, Counters& counters) {
  const std::vector<Vector3d>& points = skinPoints(name, r);
  const RawScene& scene = rawScene(name, r);
  std::vector<int> hits(points.size());
  const double t = seconds([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i)
                          hits[i] = scene.locate(points[i]);
                      });
  });
  const auto found = std::count_if(hits.begin(), hits.end(), [](int h) { return h >= 0; });
  if (std::size_t(found) != points.size())
    throw std::runtime_error("raw Embree loop missed " + std::to_string(points.size() - found) +
                             " skin points");
  counters.queries = double(points.size());
  counters.extra["vertices"] = mappingCase(name, r).vertices;
  counters.extra["skin_vertices"] = double(points.size());
  return t;
}

// --- the baseline octree ----------------------------------------------------------------------

double octreeStage(const std::string& name, int r, Counters& counters) {
  const std::vector<Vector3d>& points = skinPoints(name, r);
  const vdbcore::SnappedPolycube& s = prepare(name, r).snapped;
  static std::unique_ptr<baseline::Octree> octree;
  static std::pair<std::string, int> key;
  if (!octree || key != std::make_pair(name, r)) {
    octree.reset();
    octree = std::make_unique<baseline::Octree>(s.points, s.triangles);
    key = {name, r};
  }
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kOctreeQueries);
  std::size_t count = 0, missed = 0;
  const double t = seconds([&] {
    for (std::size_t i = 0; i < points.size(); i += stride, ++count)
      missed += octree->locate(points[i]).triangle < 0;
  });
  if (missed) throw std::runtime_error("octree missed " + std::to_string(missed) + " points");
  counters.queries = double(count);
  counters.bytes = double(octree->memoryBytes());
  counters.extra["vertices"] = mappingCase(name, r).vertices;
  counters.extra["skin_vertices"] = double(points.size());
  return t;
}

void registerMapping() {
  const auto& in = mappingInputs();
  const auto& rs = mappingResolutions();
  registerStage("mapping", "engine", false, mapStage, in, rs);
  registerStage("mapping", "embree", false, embreeStage, in, rs);
  registerStage(
      "mapping", "embree_1thread", false,
      [](const std::string& name, int r, Counters& c) {
        const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        return embreeStage(name, r, c);
      },
      in, rs);
  registerStage("mapping", "octree", false, octreeStage, in, rs);
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  polyfab::bench::registerMapping();
  return polyfab::bench::runMain(argc, argv);
}
