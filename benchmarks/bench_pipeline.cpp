// The whole pipeline to cuboids (snap, rasterize, concave edges, cuts, labelling) from the loaded
// pair, engine (all threads and one thread) against the dense baseline at the same resolution.
#include <tbb/global_control.h>

#include "bench_support.h"

namespace polyfab::bench {
namespace {

vdbcore::SnappedPolycube snap(const std::string& name, int r) {
  vdbcore::SnapOptions options;
  options.resolution = r;
  return vdbcore::snapPolycube(input(name).pair, options);
}

double engine(const std::string& name, int r, Counters& c) {
  sweep::Decomposition d;
  std::size_t bytes = 0;
  double voxels = 0;
  const double t = seconds([&] {
    const vdbcore::Lattice lattice = vdbcore::rasterize(snap(name, r));
    d = sweep::decompose(lattice);
    bytes = lattice.memoryBytes() + lattice.insideFlags().size() + d.cellLabel.size() * sizeof(int);
    voxels = double(lattice.activeVoxelCount());
  });
  c.voxels = voxels;
  c.bytes = double(bytes);
  c.planes = double(cutPlaneCount(d));
  c.pieces = double(d.cuboids.size());
  return t;
}

void registerPipeline() {
  registerStage("pipeline", "engine", false, engine);
  registerStage("pipeline", "engine_1thread", false,
                [](const std::string& name, int r, Counters& c) {
                  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
                  return engine(name, r, c);
                });
  registerStage("pipeline", "baseline", true, [](const std::string& name, int r, Counters& c) {
    baseline::Labelling l;
    std::size_t planes = 0, bytes = 0;
    double voxels = 0;
    const double t = seconds([&] {
      baseline::DenseLattice dense = baseline::voxelize(snap(name, r));
      const baseline::EdgeSweep edges = baseline::findConcaveEdges(dense);
      l = baseline::labelPieces(dense, edges);
      planes = edges.planeCount();
      bytes = dense.bytes() + l.peakQueueBytes;
      voxels = double(dense.insideCount);
    });
    c.voxels = voxels;
    c.bytes = double(bytes);
    c.planes = double(planes);
    c.pieces = double(l.pieces.size());
    return t;
  });
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  polyfab::bench::registerPipeline();
  return polyfab::bench::runMain(argc, argv);
}
