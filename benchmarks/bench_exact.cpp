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
//     run one benchmark per process for a clean figure). x0 at R = 64 is the CI smoke run;
//     asm_out_x4 is 3.57 M triangles.
#include <polyfab/io/mesh_io.h>
#include <polyfab/mapping/exact.h>
#include <polyfab/mapping/pieces.h>
#include <polyfab/polyfab.h>

#include <chrono>
#include <filesystem>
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
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto [slot, fresh] = mid.try_emplace(std::minmax(a, b), int(m.size()));
      if (fresh) m.push_back((m[a] + m[b]) / 2), c.push_back((c[a] + c[b]) / 2);
      return slot->second;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * tris.size());
    for (const auto& t : tris) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), d = midpoint(t[2], t[0]);
      next.push_back({t[0], a, d});
      next.push_back({t[1], b, a});
      next.push_back({t[2], d, b});
      next.push_back({a, b, d});
    }
    tris = std::move(next);
  }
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

void endToEnd(benchmark::State& state, const std::string& name, int levels, int r,
              mapping::SkinMode skin) {
  const SurfacePair& in = surfacePair(name, levels);
  if (!in.missing.empty()) {
    state.SkipWithError(in.missing.c_str());
    return;
  }
  Options options;
  options.lattice.resolution = r;
  options.mapping.skin = skin;
  OutputOptions output;
  output.timings = false;
  const fs::path out = fs::temp_directory_path() / "polyfab_bench_exact_out";
  std::map<std::string, double> stageMs;
  double total = 0, triangles = 0;
  std::size_t pieces = 0, balls = 0;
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
    balls = 0;
    triangles = 0;
    for (const auto& p : result.pieces) {
      balls += p.check.isBall();
      triangles += double(p.triangles.size());
    }
    state.SetIterationTime(total);
  }
  for (const auto& [stage, ms] : stageMs) state.counters[stage + "_ms"] = ms;
  state.counters["model_triangles"] = double(in.triangles);
  state.counters["output_triangles"] = triangles;
  state.counters["output_bytes"] = double(folderBytes(out));
  state.counters["pieces"] = double(pieces);
  state.counters["balls"] = double(balls);
  state.counters["model_triangles_per_s"] = double(in.triangles) / total;
  state.counters["peak_rss_MiB"] = double(peakRssBytes()) / (1 << 20);
  fs::remove_all(out);
}

void registerEndToEnd() {
  struct Case {
    std::string name;
    int levels, r;
  };
  const Case cases[] = {{"asm_out", 0, 64}, {"asm_out", 4, 256}, {"asm_out", 4, 1024}};
  for (const Case& c : cases)
    for (auto skin : {mapping::SkinMode::Exact, mapping::SkinMode::Lattice}) {
      const std::string id = std::string("exact_e2e/") + mapping::toString(skin) + "/" + c.name +
                             "_x" + std::to_string(c.levels) + "/" + std::to_string(c.r);
      benchmark::RegisterBenchmark(
          id.c_str(), [c, skin](benchmark::State& s) { endToEnd(s, c.name, c.levels, c.r, skin); })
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
