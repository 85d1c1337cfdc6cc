// polyfab::decompose: the stages in order, inside one task arena.
#include <polyfab/io/enum_names.h>
#include <polyfab/io/mesh_io.h>
#include <polyfab/polyfab.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>

namespace polyfab {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Runs @a f and records its time under @a name.
template <class F>
auto timed(Result& result, const char* name, F&& f) {
  const auto start = Clock::now();
  if constexpr (std::is_void_v<decltype(f())>) {
    f();
    result.timingsMs.emplace_back(name, msSince(start));
  } else {
    auto value = f();
    result.timingsMs.emplace_back(name, msSince(start));
    return value;
  }
}

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

void checkOptions(const Options& o) {
  if (o.threads < 0)
    throw InputError("", 0, "options.threads is " + std::to_string(o.threads),
                     "give options.threads >= 0 (0 = all cores)");
  if (o.mapping.quadSize < 1)
    throw InputError("", 0, "mapping.quadSize must be at least 1 lattice cell");
}

/// Piece @a index of the mapped pieces as its own compact triangle mesh (quads split along
/// their 0-2 diagonal, faces flipped for a mirrored map so that every piece is outward), its
/// vertices in order of first use. @a local: one entry per mapped point, -1 on entry and on
/// return (a table reused across pieces).
Piece compactPiece(const mapping::Pieces& mapped, std::size_t index, std::vector<int>& local) {
  const mapping::PieceMesh& m = mapped.pieces[index];
  Piece p;
  p.id = m.id;
  p.cuboids = m.cuboids;
  p.internal = m.internal;
  p.latticeMin = m.latticeMin;
  p.latticeMax = m.latticeMax;
  p.bboxMin = m.bboxMin;
  p.bboxMax = m.bboxMax;
  p.volume = m.volume;
  std::vector<int> globals;  // the piece's vertices, to reset @a local
  auto vertex = [&](int global) {
    int& id = local[std::size_t(global)];
    if (id < 0) {
      id = int(p.vertices.size());
      p.vertices.push_back(mapped.points[std::size_t(global)]);
      globals.push_back(global);
    }
    return id;
  };
  p.triangles.reserve(2 * m.quads.size() + m.triangles.size());
  p.tags.reserve(2 * m.quads.size() + m.triangles.size());
  for (std::size_t f = 0; f < m.quads.size(); ++f) {
    const auto& q = m.quads[f];
    const int a = vertex(q[0]), b = vertex(q[1]), c = vertex(q[2]), d = vertex(q[3]);
    if (mapped.mirrored) {
      p.triangles.push_back({a, c, b});
      p.triangles.push_back({a, d, c});
    } else {
      p.triangles.push_back({a, b, c});
      p.triangles.push_back({a, c, d});
    }
    p.tags.push_back(m.tags[f]);
    p.tags.push_back(m.tags[f]);
  }
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const int a = vertex(t[0]), b = vertex(t[1]), c = vertex(t[2]);
    p.triangles.push_back(mapped.mirrored ? std::array<int, 3>{a, c, b}
                                          : std::array<int, 3>{a, b, c});
    p.tags.push_back(m.triangleTags[f]);
  }
  for (int global : globals) local[std::size_t(global)] = -1;
  return p;
}

/// @param known checks the mapping made already (one per piece), else empty
void checkPieces(Result& r, const Options& o, std::vector<mapping::PieceCheck> known) {
  if (!o.checks) return;
  const auto checks = known.size() == r.mapped.pieces.size()
                          ? std::move(known)
                          : timed(r, "checks", [&] { return mapping::checkPieces(r.mapped); });
  for (std::size_t i = 0; i < r.pieces.size(); ++i) {
    r.pieces[i].check = checks[i];
    if (!checks[i].isBall())
      r.warnings.push_back(output::pieceName(r.pieces[i].id) +
                           " is not a closed ball: " + checks[i].describe());
  }
}

/// Each mapped piece as its own mesh, checked, then the print plan where one is asked for.
void finishPieces(Result& r, const Options& o, std::vector<mapping::PieceCheck> checks = {}) {
  r.pieces.resize(r.mapped.pieces.size());
  tbb::enumerable_thread_specific<std::vector<int>> tables(
      [&] { return std::vector<int>(r.mapped.points.size(), -1); });
  tbb::parallel_for(std::size_t(0), r.pieces.size(), [&](std::size_t i) {
    r.pieces[i] = compactPiece(r.mapped, i, tables.local());
  });
  checkPieces(r, o, std::move(checks));
  r.reached = Stage::Pieces;
  if (o.print)
    r.plan = timed(r, "plan",
                   [&] { return fabrication::makePlan(r.mapped, r.decomposition, *o.print); });
}

void runStages(Result& r, const Options& o) {
  r.polycube = timed(r, "snap", [&] { return vdbcore::snapPolycube(r.pair, o.lattice); });
  append(r.warnings, r.polycube.warnings);
  vdbcore::RasterOptions raster = o.raster;
  raster.progress = o.progress;
  r.lattice = timed(r, "rasterize", [&] { return vdbcore::rasterize(r.polycube, raster); });
  r.concaveEdges = timed(r, "concave_edges", [&] { return sweep::findConcaveEdges(r.lattice); });
  std::size_t touching = 0;
  const sweep::ConcaveEdge* first = nullptr;
  for (const auto& e : r.concaveEdges)
    if (e.nonManifold()) {
      touching += std::size_t(e.length);
      if (!first) first = &e;
    }
  if (first)
    r.warnings.push_back("the polycube touches itself along " + std::to_string(touching) +
                         " lattice edges, first at lattice (" + std::to_string(first->position[0]) +
                         ", " + std::to_string(first->position[1]) + ", " +
                         std::to_string(first->position[2]) + ") along " +
                         std::string(1, "xyz"[first->axis]));
  r.reached = Stage::Lattice;
  if (o.until == Stage::Lattice) return;

  sweep::SweepOptions sweepOptions = o.sweep;
  sweepOptions.progress = o.progress;
  r.decomposition = timed(r, "sweep", [&] { return sweep::decompose(r.lattice, sweepOptions); });
  append(r.warnings, r.decomposition.warnings);
  r.reached = Stage::Cuboids;
  if (o.until == Stage::Cuboids) return;

  mapping::MappingOptions mapOptions = o.mapping;
  mapOptions.progress = o.progress;
  std::vector<mapping::PieceCheck> checks;  // made by skin auto, so not made twice
  r.mapped = timed(r, "mapping", [&] {
    return mapping::mapSkin(r.pair, r.polycube, r.lattice, r.decomposition, {}, mapOptions,
                            &checks);
  });
  if (!r.mapped.skinMerge.empty())
    r.warnings.push_back("exact skin: " + r.mapped.skinMerge +
                         (r.mapped.exact.mergedPieces > 0
                              ? " (the input polycube folds there); give --keep-open (Python: "
                                "keep_open=True) to keep the cut pieces as they are"
                              : std::string(" (the input polycube folds there)")));
  if (!r.mapped.skinFallback.empty())
    r.warnings.push_back("exact skin: " + r.mapped.skinFallback +
                         "; the pieces are the lattice resampling instead (skin auto); give "
                         "skin exact to keep the exact pieces anyway");
  finishPieces(r, o, std::move(checks));
}

// The model as a pair over itself: its triangles, and in polycube space its lattice coordinates.
void fillBarePair(Result& r, io::TriMesh model, const std::string& name) {
  vdbcore::MeshPair& pair = r.pair;
  pair.modelPath = name;
  pair.polycubePoints.resize(model.points.size());
  for (std::size_t v = 0; v < model.points.size(); ++v)
    pair.polycubePoints[v] = r.voxels.frame.toLattice(model.points[v]);
  pair.modelPoints = std::move(model.points);
  pair.boundary = std::move(model.triangles);
  pair.report.kind = io::ElementKind::Surface;
  pair.report.vertexCount = pair.modelPoints.size();
  pair.report.elementCount = pair.report.boundaryTriangles = pair.boundary.size();
  pair.report.components = r.surface.components;
  // Closed surface: E = 3F/2, so genus = components - (V - E + F) / 2 (used vertices only).
  const long long euler = (long long)(r.surface.vertices - r.surface.unusedVertices) -
                          (long long)(3 * pair.boundary.size() / 2) +
                          (long long)pair.boundary.size();
  pair.report.genus = int(r.surface.components - euler / 2);
  pair.report.flipped = r.surface.flipped;
  pair.report.modelVolume = r.surface.volume;
  pair.report.polycubeVolume = double(r.voxels.cellCount);
  r.polycube.scale = 1 / r.voxels.frame.cellSize;
  r.polycube.resolution = r.voxels.dims.maxCoeff();
}

void runBareStages(Result& r, io::TriMesh model, const std::string& name, const Options& o) {
  if (o.repair) {
    model = timed(r, "repair",
                  [&] { return vdbcore::repairSurface(model, o.repairOptions, &r.repair); });
    r.repaired = true;
    r.warnings.push_back("the surface was rebuilt from a level set at voxel " +
                         std::to_string(r.repair.voxelSize) +
                         ": the skin is a close copy (Hausdorff distance estimate " +
                         std::to_string(r.repair.hausdorff) + "), not the original");
  }
  r.surface = timed(r, "check_surface", [&] { return vdbcore::checkClosedSurface(model, name); });
  if (r.surface.flipped) r.warnings.push_back("the surface was oriented inward and was flipped");
  vdbcore::VoxelOptions voxel = o.voxel;
  voxel.progress = o.progress;
  r.voxels = timed(r, "voxelize", [&] { return vdbcore::buildVoxelPolycube(model, voxel); });
  append(r.warnings, r.voxels.warnings);
  r.lattice = r.voxels.lattice;
  r.concaveEdges = timed(r, "concave_edges", [&] { return sweep::findConcaveEdges(r.lattice); });
  r.reached = Stage::Lattice;
  if (o.until != Stage::Lattice) {
    sweep::SweepOptions sweepOptions = o.sweep;
    sweepOptions.progress = o.progress;
    r.decomposition = timed(r, "sweep", [&] { return sweep::decompose(r.lattice, sweepOptions); });
    append(r.warnings, r.decomposition.warnings);
    r.reached = Stage::Cuboids;
  }
  if (o.until == Stage::Pieces) {
    mapping::PlanarOptions planar;
    planar.progress = o.progress;
    r.planar = timed(r, "cut", [&] {
      return mapping::cutPlanarPieces(model, r.voxels.frame, r.decomposition, planar);
    });
    r.mapped = mapping::toPieces(r.planar, r.decomposition);
    finishPieces(r, o);
  }
  fillBarePair(r, std::move(model), name);
}

}  // namespace

namespace {
const io::EnumName<Stage> kStages[] = {
    {Stage::Lattice, "lattice"}, {Stage::Cuboids, "cuboids"}, {Stage::Pieces, "pieces"}};
}  // namespace

const char* toString(Stage stage) { return io::enumToString(stage, kStages); }

Stage stageFromString(const std::string& name) {
  return io::enumFromString(name, kStages, "options.until");
}

Counts Result::counts() const {
  Counts c;
  c.pieces = decomposition.cuboids.size();
  c.internal = decomposition.internalCount();
  c.surface = c.pieces - c.internal;
  return c;
}

vdbcore::MeshPair readPair(const std::filesystem::path& model,
                           const std::filesystem::path& polycube) {
  return vdbcore::loadPair(model, polycube);
}

Result decompose(vdbcore::MeshPair pair, const Options& options) {
  checkOptions(options);
  Result result;
  result.pair = std::move(pair);
  result.options = options;
  result.options.progress = {};
  append(result.warnings, result.pair.report.warnings);
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute([&] { runStages(result, options); });
  } else {
    runStages(result, options);
  }
  return result;
}

io::TriMesh readSurface(const std::filesystem::path& model) {
  return vdbcore::surfaceOf(io::readMesh(model));
}

Result decomposeMesh(io::TriMesh model, const Options& options, const std::string& name) {
  checkOptions(options);
  Result result;
  result.bare = true;
  result.options = options;
  result.options.progress = {};
  result.options.voxel.progress = {};
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute([&] { runBareStages(result, std::move(model), name, options); });
  } else {
    runBareStages(result, std::move(model), name, options);
  }
  return result;
}

Result decomposeMesh(const std::filesystem::path& model, const Options& options) {
  checkOptions(options);
  const auto start = Clock::now();
  io::TriMesh surface = readSurface(model);
  const double readMs = msSince(start);
  Result result = decomposeMesh(std::move(surface), options, model.string());
  result.timingsMs.insert(result.timingsMs.begin(), {"read", readMs});
  return result;
}

Result decompose(const std::filesystem::path& model, const std::filesystem::path& polycube,
                 const Options& options) {
  checkOptions(options);
  const auto start = Clock::now();
  vdbcore::MeshPair pair = readPair(model, polycube);
  const double readMs = msSince(start);
  Result result = decompose(std::move(pair), options);
  result.timingsMs.insert(result.timingsMs.begin(), {"read", readMs});
  return result;
}

}  // namespace polyfab
