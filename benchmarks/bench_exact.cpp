// Exact pieces against the lattice resampling (issue 9), on the same decomposition in one run:
//   exact/mapExact     the model's triangles cut by the cut planes, interfaces from tet sections
//   exact/mapPieces    the lattice skin (quads located on the model), the yardstick
// Counters: model_triangles (the pair's boundary), output_triangles (quads count twice),
// skin_triangles, interface_triangles, model_triangles_per_s. Writing the files is not timed.
//
//   exact_e2e/<skin>/<pair>_x<k>/<R>   end to end through the facade: read the two OBJ files,
//     decompose (snap, lattice, sweep, mapping, checks), write the output folder. The pair is a
//     cherchi2016 pair's boundary surfaces (model and polycube) midpoint-subdivided k times
//     (each triangle into 4; the polycube stays planar), written once beforehand, untimed.
//     Counters: per-stage ms, model_triangles, output_bytes (all files written), output
//     triangles, model_triangles_per_s (end to end), peak_rss_MiB (the process's peak so far:
//     run one benchmark per process for a clean figure), interface_triangles. x0 at R = 64 is
//     the CI smoke run; asm_out_x4 is 3.57 M triangles (exact also at R = 4096).
//   exact_merge/<kept_open|merged>/rockerArm_x<k>/<R>   end to end as exact_e2e on huang2014's
//     rockerArm (its polycube folds: cut pieces open), exact skin with open cut pieces kept and
//     merged (MappingOptions::mergeOpenPieces): the cost of the merge rounds.
//   exact_fidelity/<skin>/<pair>/<R>   the Hausdorff distance between the union of the skins and
//     the model surface (sampled at vertices and triangle centroids, both ways, exact
//     point-triangle distances), relative to the model's diagonal; R "auto" = the default.
#include <polyfab/io/mesh_io.h>
#include <polyfab/mapping/exact.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/polyfab.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "bench_support.h"

namespace polyfab::bench {
namespace {

const std::vector<std::string>& exactInputs() {
  static const std::vector<std::string> names = {"bunny", "asm_out", "random:7"};
  return names;
}

const std::vector<int>& exactResolutions() {
  static const std::vector<int> r = {64, 256, 1024};
  return r;
}

const sweep::Decomposition& decomposition(const std::string& name, int r) {
  static std::unique_ptr<std::pair<std::string, sweep::Decomposition>> current;
  const std::string key = name + "/" + std::to_string(r);
  if (!current || current->first != key)
    current = std::make_unique<std::pair<std::string, sweep::Decomposition>>(
        key, sweep::decompose(*prepare(name, r, true).lattice));
  return current->second;
}

double mapStage(const std::string& name, int r, Counters& counters, bool exact) {
  const sweep::Decomposition& d = decomposition(name, r);
  const Prepared& p = prepare(name, r, true);
  const auto& pair = input(name).pair;
  mapping::Pieces pieces;
  const double t = seconds([&] {
    pieces = exact ? mapping::mapExact(pair, p.snapped, *p.lattice, d)
                   : mapping::mapPieces(pair, p.snapped, *p.lattice, d);
  });
  double skin = 0, interface = 0, output = 0;
  for (const auto& piece : pieces.pieces) {
    output += double(piece.triangles.size() + 2 * piece.quads.size());
    const double perFace = piece.quads.empty() ? 1 : 2;
    skin += perFace * double(piece.skinFaces);
    interface += perFace * double(piece.interfaceFaces);
  }
  counters.pieces = double(pieces.pieces.size());
  counters.extra["model_triangles"] = double(pair.boundary.size());
  counters.extra["output_triangles"] = output;
  counters.extra["skin_triangles"] = skin;
  counters.extra["interface_triangles"] = interface;
  counters.extra["model_triangles_per_s"] = double(pair.boundary.size()) / t;
  return t;
}

namespace fs = std::filesystem;

// The boundary surfaces of a pair, midpoint-subdivided @a levels times, as two OBJ files.
struct SurfacePair {
  fs::path model, polycube;
  std::size_t triangles = 0;
  std::string missing;
};

const SurfacePair& surfacePair(const std::string& name, int levels) {
  static std::map<std::string, SurfacePair> made;
  const std::string key = name + "_x" + std::to_string(levels);
  auto [it, added] = made.try_emplace(key);
  SurfacePair& out = it->second;
  if (!added) return out;
  const Input& in = input(name);
  if (!in.missing.empty()) {
    out.missing = in.missing;
    return out;
  }
  std::vector<Eigen::Vector3d> model = in.pair.modelPoints, cube = in.pair.polycubePoints;
  std::vector<std::array<int, 3>> tris = in.pair.boundary;
  // Keep only the boundary's vertices (the volume's interior ones are not part of a surface).
  std::vector<int> used(model.size(), -1);
  std::vector<Eigen::Vector3d> m, c;
  for (auto& t : tris)
    for (int& v : t) {
      if (used[v] < 0) used[v] = int(m.size()), m.push_back(model[v]), c.push_back(cube[v]);
      v = used[v];
    }
  for (int level = 0; level < levels; ++level) tris = subdivideTriangles(tris, {&m, &c});
  const fs::path dir = fs::temp_directory_path() / ("polyfab_bench_exact_" + key);
  fs::create_directories(dir);
  out.model = dir / "model.obj";
  out.polycube = dir / "polycube.obj";
  io::writeTriangleMesh(out.model, m, tris);
  io::writeTriangleMesh(out.polycube, c, tris);
  out.triangles = tris.size();
  return out;
}

std::uintmax_t folderBytes(const fs::path& dir) {
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += e.file_size();
  return bytes;
}

// Skips the benchmark, saying why, when its input is absent (@a missing says which).
bool skipped(benchmark::State& state, const std::string& missing) {
  if (missing.empty()) return false;
  state.SkipWithError(missing.c_str());
  return true;
}

// Facade options of the end-to-end and fidelity runs: lattice resolution @a r, skin mode,
// whether open cut pieces are merged (MappingOptions::mergeOpenPieces).
Options runOptions(int r, mapping::SkinMode skin, bool merge = true) {
  Options options;
  options.lattice.resolution = r;
  options.mapping.skin = skin;
  options.mapping.mergeOpenPieces = merge;
  return options;
}

void endToEnd(benchmark::State& state, const std::string& name, int levels, int r,
              mapping::SkinMode skin, bool merge = true) {
  const SurfacePair& in = surfacePair(name, levels);
  if (skipped(state, in.missing)) return;
  const Options options = runOptions(r, skin, merge);
  OutputOptions output;
  output.timings = false;
  const fs::path out = fs::temp_directory_path() / "polyfab_bench_exact_out";
  std::map<std::string, double> stageMs;
  double total = 0, triangles = 0, interface = 0;
  std::size_t pieces = 0, balls = 0, mergeRounds = 0;
  for (auto _ : state) {
    fs::remove_all(out);
    const auto start = std::chrono::steady_clock::now();
    const Result result = decompose(in.model, in.polycube, options);
    const auto written = std::chrono::steady_clock::now();
    writeOutputs(result, out, output);
    const auto end = std::chrono::steady_clock::now();
    total = std::chrono::duration<double>(end - start).count();
    stageMs.clear();
    for (const auto& [stage, ms] : result.timingsMs) stageMs[stage] = ms;
    stageMs["write"] = std::chrono::duration<double, std::milli>(end - written).count();
    pieces = result.pieces.size();
    mergeRounds = result.mapped.exact.mergeRounds;
    balls = 0;
    triangles = interface = 0;
    for (const auto& p : result.pieces) {
      balls += p.check.isBall();
      triangles += double(p.triangles.size());
      interface += double(std::count(p.tags.begin(), p.tags.end(), mapping::FaceTag::Interface));
    }
    state.SetIterationTime(total);
  }
  for (const auto& [stage, ms] : stageMs) state.counters[stage + "_ms"] = ms;
  state.counters["model_triangles"] = double(in.triangles);
  state.counters["output_triangles"] = triangles;
  state.counters["interface_triangles"] = interface;
  state.counters["output_bytes"] = double(folderBytes(out));
  state.counters["pieces"] = double(pieces);
  state.counters["balls"] = double(balls);
  state.counters["merge_rounds"] = double(mergeRounds);
  state.counters["model_triangles_per_s"] = double(in.triangles) / total;
  state.counters["peak_rss_MiB"] = double(peakRssBytes()) / (1 << 20);
  fs::remove_all(out);
}

// Closest distance from points to a triangle surface: a uniform grid of the triangles' boxes,
// searched in growing shells (exact point-triangle distances, Ericson's region test).
class Distance {
 public:
  Distance(const std::vector<Eigen::Vector3d>& points, std::vector<std::array<int, 3>> triangles)
      : mPoints(points), mTriangles(std::move(triangles)) {
    mLo = mHi = points[mTriangles[0][0]];
    for (const auto& t : mTriangles)
      for (int v : t) mLo = mLo.cwiseMin(points[v]), mHi = mHi.cwiseMax(points[v]);
    const double cells = std::max(1.0, std::cbrt(double(mTriangles.size())));
    mCell = (mHi - mLo).maxCoeff() / cells + 1e-300;
    for (int a = 0; a < 3; ++a) mDims[a] = std::max(1, int(std::ceil((mHi[a] - mLo[a]) / mCell)));
    mGrid.resize(std::size_t(mDims[0]) * mDims[1] * mDims[2]);
    for (std::size_t t = 0; t < mTriangles.size(); ++t) {
      Eigen::Vector3d lo = points[mTriangles[t][0]], hi = lo;
      for (int v : mTriangles[t]) lo = lo.cwiseMin(points[v]), hi = hi.cwiseMax(points[v]);
      const Eigen::Vector3i a = cellOf(lo), b = cellOf(hi);
      for (int z = a[2]; z <= b[2]; ++z)
        for (int y = a[1]; y <= b[1]; ++y)
          for (int x = a[0]; x <= b[0]; ++x) mGrid[index({x, y, z})].push_back(int(t));
    }
  }

  double operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = cellOf(p);
    double best = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= mDims.maxCoeff(); ++ring) {
      for (int z = c[2] - ring; z <= c[2] + ring; ++z)
        for (int y = c[1] - ring; y <= c[1] + ring; ++y)
          for (int x = c[0] - ring; x <= c[0] + ring; ++x) {
            const Eigen::Vector3i q(x, y, z);
            if ((q - c).cwiseAbs().maxCoeff() != ring || (q.array() < 0).any() ||
                (q.array() >= mDims.array()).any())
              continue;
            for (int t : mGrid[index(q)]) best = std::min(best, toTriangle(p, mTriangles[t]));
          }
      // Every triangle within ring cells (beyond the point's own cell) has been seen.
      if (best <= ring * mCell) break;
    }
    return best;
  }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(std::floor((p[a] - mLo[a]) / mCell)), 0, mDims[a] - 1);
    return c;
  }
  std::size_t index(const Eigen::Vector3i& c) const {
    return (std::size_t(c[2]) * mDims[1] + c[1]) * mDims[0] + c[0];
  }
  double toTriangle(const Eigen::Vector3d& p, const std::array<int, 3>& t) const {
    const Eigen::Vector3d &a = mPoints[t[0]], &b = mPoints[t[1]], &c = mPoints[t[2]];
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.norm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
      return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
  }

  const std::vector<Eigen::Vector3d>& mPoints;
  std::vector<std::array<int, 3>> mTriangles;
  Eigen::Vector3d mLo, mHi;
  double mCell = 1;
  Eigen::Vector3i mDims;
  std::vector<std::vector<int>> mGrid;
};

// Largest distance from the vertices and triangle centroids of one surface to the other.
double oneSided(const std::vector<Eigen::Vector3d>& from,
                const std::vector<std::array<int, 3>>& fromTriangles, const Distance& to) {
  double worst = 0;
  for (const auto& t : fromTriangles) {
    for (int v : t) worst = std::max(worst, to(from[v]));
    worst = std::max(worst, to((from[t[0]] + from[t[1]] + from[t[2]]) / 3));
  }
  return worst;
}

//   exact_fidelity/<skin>/<pair>/<R>: the Hausdorff distance (sampled at vertices and triangle
//   centroids, both ways) between the union of the pieces' skins and the model surface,
//   relative to the model's bounding-box diagonal (counters skin_to_model, model_to_skin).
void fidelity(benchmark::State& state, const std::string& name, int r, mapping::SkinMode skin) {
  const Input& in = input(name);
  if (skipped(state, in.missing)) return;
  const Options options = runOptions(r, skin);
  Result result;
  for (auto _ : state) result = decompose(in.pair, options);
  std::vector<Eigen::Vector3d> skinPoints;
  std::vector<std::array<int, 3>> skinTriangles;
  for (const auto& p : result.pieces) {
    const int base = int(skinPoints.size());
    skinPoints.insert(skinPoints.end(), p.vertices.begin(), p.vertices.end());
    for (std::size_t f = 0; f < p.triangles.size(); ++f)
      if (p.tags[f] == mapping::FaceTag::Skin)
        skinTriangles.push_back(
            {base + p.triangles[f][0], base + p.triangles[f][1], base + p.triangles[f][2]});
  }
  const auto& M = in.pair.modelPoints;
  const auto [lo, hi] = io::boundingBox(M);
  const double diagonal = (hi - lo).norm();
  const Distance toModel(M, in.pair.boundary), toSkin(skinPoints, skinTriangles);
  state.counters["skin_to_model"] = oneSided(skinPoints, skinTriangles, toModel) / diagonal;
  state.counters["model_to_skin"] = oneSided(M, in.pair.boundary, toSkin) / diagonal;
  state.counters["skin_triangles"] = double(skinTriangles.size());
  state.counters["model_triangles"] = double(in.pair.boundary.size());
  std::size_t balls = 0;
  for (const auto& p : result.pieces) balls += p.check.isBall();
  state.counters["balls"] = double(balls);
  state.counters["pieces"] = double(result.pieces.size());
  state.SetLabel(mapping::toString(result.mapped.skin));
}

void registerEndToEnd() {
  for (const std::string name : {"bunny", "hand"})
    for (int r : {0, 64, 256})
      for (auto skin : {mapping::SkinMode::Exact, mapping::SkinMode::Lattice}) {
        const std::string id = std::string("exact_fidelity/") + mapping::toString(skin) + "/" +
                               name + "/" + (r ? std::to_string(r) : "auto");
        benchmark::RegisterBenchmark(
            id.c_str(), [name, r, skin](benchmark::State& s) { fidelity(s, name, r, skin); })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
      }
  struct Case {
    std::string name;
    int levels, r;
  };
  // R = 4096 in exact mode only (the scaling target; lattice pieces there would be
  // some 75 M triangles).
  const Case cases[] = {
      {"asm_out", 0, 64}, {"asm_out", 4, 256}, {"asm_out", 4, 1024}, {"asm_out", 4, 4096}};
  for (const Case& c : cases)
    for (auto skin : {mapping::SkinMode::Exact, mapping::SkinMode::Lattice}) {
      if (c.r > 1024 && skin == mapping::SkinMode::Lattice) continue;
      const std::string id = std::string("exact_e2e/") + mapping::toString(skin) + "/" + c.name +
                             "_x" + std::to_string(c.levels) + "/" + std::to_string(c.r);
      benchmark::RegisterBenchmark(
          id.c_str(), [c, skin](benchmark::State& s) { endToEnd(s, c.name, c.levels, c.r, skin); })
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->Iterations(1);
    }
  // What merging open cut pieces costs where the input polycube folds: rockerArm (50 of 214 cut
  // pieces open, 2 merge rounds) subdivided to 1.6 M triangles, exact skin kept open (one
  // mapping) against merged (three), default resolution.
  // x0 at R = 64 (its default) is the CI smoke run; x3 at the default ("auto").
  for (int levels : {0, 3})
    for (bool merge : {false, true}) {
      const int r = levels == 0 ? 64 : 0;
      const std::string id = std::string("exact_merge/") + (merge ? "merged" : "kept_open") +
                             "/rockerArm_x" + std::to_string(levels) + "/" +
                             (r ? std::to_string(r) : "auto");
      benchmark::RegisterBenchmark(id.c_str(),
                                   [levels, r, merge](benchmark::State& s) {
                                     endToEnd(s, "rockerArm", levels, r, mapping::SkinMode::Exact,
                                              merge);
                                   })
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime()
          ->Iterations(1);
    }
}

}  // namespace
}  // namespace polyfab::bench

int main(int argc, char** argv) {
  using namespace polyfab::bench;
  registerStage(
      "exact", "mapExact", false,
      [](const std::string& n, int r, Counters& c) { return mapStage(n, r, c, true); },
      exactInputs(), exactResolutions());
  registerStage(
      "exact", "mapPieces", false,
      [](const std::string& n, int r, Counters& c) { return mapStage(n, r, c, false); },
      exactInputs(), exactResolutions());
  registerEndToEnd();
  return runMain(argc, argv);
}
