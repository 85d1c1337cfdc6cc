// Per-stage scaling, engine against the dense baseline at the same resolution:
//   snap       snapPolycube (shared by both: the baseline starts from the same snapped polycube)
//   rasterize  sparse exact rasterization  vs  dense per-column z-ray parity
//   concave    TBB pass over leaves/tiles  vs  per-voxel sweep over all lattice edges
//   decompose  concave edges + cuts + labelling on the compressed grid  vs  the per-voxel sweep,
//              whole-plane cuts and BFS over all voxels
#include <algorithm>

#include "bench_support.h"

namespace polyfab::bench {
namespace {

double latticeBytes(const vdbcore::Lattice& l) {
  return double(l.memoryBytes() + l.insideFlags().size());
}

void registerStages() {
  registerStage("snap", "engine", false, [](const std::string& name, int r, Counters& c) {
    const vdbcore::MeshPair& pair = input(name).pair;
    vdbcore::SnapOptions options;
    options.resolution = r;
    vdbcore::SnappedPolycube s;
    const double t = seconds([&] { s = vdbcore::snapPolycube(pair, options); });
    c.bytes = double(s.points.size() * sizeof(s.points[0]));
    return t;
  });

  registerStage("rasterize", "engine", false, [](const std::string& name, int r, Counters& c) {
    const Prepared& p = prepare(name, r);
    std::optional<vdbcore::Lattice> lattice;
    const double t = seconds([&] { lattice = vdbcore::rasterize(p.snapped); });
    c.voxels = double(lattice->activeVoxelCount());
    c.bytes = latticeBytes(*lattice);
    return t;
  });
  registerStage("rasterize", "baseline", true, [](const std::string& name, int r, Counters& c) {
    const Prepared& p = prepare(name, r);
    std::optional<baseline::DenseLattice> dense;
    const double t = seconds([&] { dense = baseline::voxelize(p.snapped); });
    c.voxels = double(dense->insideCount);
    c.bytes = double(dense->bytes());
    return t;
  });

  registerStage("concave", "engine", false, [](const std::string& name, int r, Counters& c) {
    const Prepared& p = prepare(name, r, true);
    std::vector<sweep::ConcaveEdge> edges;
    const double t = seconds([&] { edges = sweep::findConcaveEdges(*p.lattice); });
    c.voxels = double(p.lattice->activeVoxelCount());
    c.bytes = latticeBytes(*p.lattice) + double(edges.size() * sizeof(edges[0]));
    return t;
  });
  registerStage("concave", "baseline", true, [](const std::string& name, int r, Counters& c) {
    const Prepared& p = prepare(name, r, false, true);
    baseline::EdgeSweep edges;
    const double t = seconds([&] { edges = baseline::findConcaveEdges(*p.dense); });
    c.voxels = double(p.dense->insideCount);
    c.bytes = double(p.dense->bytes());
    c.planes = double(edges.planeCount());
    return t;
  });

  registerStage("decompose", "engine", false, [](const std::string& name, int r, Counters& c) {
    const Prepared& p = prepare(name, r, true);
    sweep::Decomposition d;
    const double t = seconds([&] { d = sweep::decompose(*p.lattice); });
    c.voxels = double(p.lattice->activeVoxelCount());
    c.bytes = latticeBytes(*p.lattice) + double(d.cellLabel.size() * sizeof(int));
    c.planes = double(cutPlaneCount(d));
    c.pieces = double(d.cuboids.size());
    return t;
  });
  registerStage("decompose", "baseline", true, [](const std::string& name, int r, Counters& c) {
    Prepared& p = prepare(name, r, false, true);
    // Labelling marks visited cells; start every run from the unvisited array (untimed).
    std::replace(p.dense->cells.begin(), p.dense->cells.end(), std::uint8_t(2), std::uint8_t(1));
    baseline::Labelling l;
    baseline::EdgeSweep edges;
    const double t = seconds([&] {
      edges = baseline::findConcaveEdges(*p.dense);
      l = baseline::labelPieces(*p.dense, edges);
    });
    c.voxels = double(p.dense->insideCount);
    c.bytes = double(p.dense->bytes() + l.peakQueueBytes);
    c.planes = double(edges.planeCount());
    c.pieces = double(l.pieces.size());
    return t;
  });
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  polyfab::bench::registerStages();
  return polyfab::bench::runMain(argc, argv);
}
